# Push-grasp planner search and budgets (pushgrasp_ros/planning/options.py: PlannerOptions).
search:
  direction_step_deg: 10       # push directions over [0, 360)
  # apertures: [0.30, 0.26]    # m; default: the robot's hand.apertures (config/robots/*.yaml)
  offset_step: 0.01            # lateral offset step (m), over +-aperture/2
  backoff_margin: 0.01         # extra back-up past the first clear hand pose (m)
  min_push: 0.05               # m; push-grasps push at least this far where they can (0: static grasps first, as the paper)
samples:
  default: 30                  # pose samples per object when the scene gives none
  fresh: 1000                  # independent goal samples for the capture estimate
budget:
  time: 5.0                    # s per plan
  max_full_checks: 60          # candidates checked with IK, sweep and RRT
  ik_restarts: 8
  fallback_time: 0.3           # s for the approach against every sample
  max_sample_poses: 1000       # distinct pose samples of all objects together (each one a collision object)
grasp:
  lift_height: 0.10            # m the closed hand rises with the goal after the close (checked, in every trajectory)
  min_capture_estimate: 0.0    # plans only whose push captures at least this share of 1000 fresh goal samples (0: the paper's: every planner sample)
approach:
  time_limit: 1.0              # s
  max_iterations: 20000
  # ompl: OMPL's RRTConnect.  vamp: VAMP's first (`make vamp`; arms it models: the Panda), its path
  # used where our Coal scene passes it, OMPL's otherwise; another arm, or no VAMP: OMPL alone.
  planner: ompl
trajectory:
  push_speed: 0.05             # m/s
  push_accel: 0.25             # m/s^2
safety:
  clearance: 0.005             # m between the hand at a static grasp or push start and every obstacle sample (the goal: grasp.palm_clearance of config/robots/)
  arm_table_clearance: 0.005   # m between the arm's links (not the hand's) and the table top, every stage
  max_collision_risk: 0.05     # reject candidates whose trajectory touches other objects in more of the fresh draws
  collision_draws: 1000        # fresh joint draws of the objects' poses for that collision estimate
  support_friction: 0.6        # object-table friction up to which no push may tip the goal over (0: nothing tips)
