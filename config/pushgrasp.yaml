# Parameters of the pushgrasp node (`pushgrasp serve --params FILE`, or
# `ros2 run pushgrasp_ros pushgrasp_node --ros-args --params-file FILE`).
pushgrasp:
  ros__parameters:
    detections_topic: detections
    joint_states_topic: joint_states
    trajectory_topic: planned_trajectory
    markers_topic: markers
    robot_description_topic: robot_description   # the world-rooted URDF, latched
    service_name: plan_push_grasp
    frame_id: world
    detection_timeout: 10.0      # s; older detection sets are ignored
    joint_state_timeout: 2.0     # s; older joint states are not used as the start
    default_samples: 30          # pose samples per object when a request says 0
    max_samples: 500             # most samples per object a request may ask for
    max_objects: 64              # most objects in a detection set
    max_sample_poses: 1000       # most distinct pose samples of all objects together
    time_budget: 5.0             # s, when a request says 0
    default_planner: pushgrasp   # pushgrasp | tsr
    seed: 0
    max_collision_risk: 0.05     # reject plans that touch another object in more of 1000 fresh pose draws
    min_capture_estimate: 0.0    # plan only pushes that capture at least this share of 1000 fresh goal samples
    support_friction: 0.6        # object-table friction up to which no push may tip the goal over (0: nothing tips)
    clearance: 0.005             # m kept between the hand at a grasp or push start and every obstacle sample (the goal: the robot file's grasp.palm_clearance)
    view_dir: ""                 # a directory: a 3-D view (HTML) of every successful plan; empty: off
    robot: wam_barrett           # config/robots/<robot>.yaml: wam_barrett | panda
    robot_config: ""             # a robot file instead (empty: the robot's)
    planner_config: ""
    capture_config: ""
