# The Franka Emika Panda and its parallel gripper (`--robot panda`), from example-robot-data,
# in the world (table) frame: z up, metres, radians.
robot:
  name: panda
  example_robot_data: panda        # the loader's name: panda_description/urdf/panda.urdf (mesh links, box fingers)
  arm_joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  # The tool frame is made on panda_hand's z axis at the front of the hand's collision mesh
  # (the palm, 0.066 m out of the flange): z out of the palm, y towards the left finger.
  tool_frame: pushgrasp_tool
  tool_parent: panda_hand
  # Mounted on the table top, 5 cm in from its near edge (x = 0), facing the table (+x).
  base: [0.05, 0.0, 0.74, 0.0]     # x, y, z, yaw of panda_link0
  # Home: Franka's "ready" pose, the hand pointing down 0.59 m above the table.
  home_joints: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
hand:
  # parallel: one finger joint (panda_finger_joint2 is its URDF mimic); the aperture map and the
  # planar hand come from the fingers' collision boxes (pushgrasp_ros/hand/parallel.py).
  kind: parallel
  joints: [panda_finger_joint1]
  palm: panda_hand
  fingers: [panda_leftfinger, panda_rightfinger]
  links: [panda_hand, panda_leftfinger, panda_rightfinger]
  # m between the fingertips' centre lines: the rubber pads are 15.2 mm thick, so the jaws' gap
  # is 0.0152 m less (0.08 m wide open at 0.0952).  Objects up to 7.98 cm wide fit at 0.095.
  apertures: [0.095, 0.088, 0.080, 0.072]
  # 3-D execution: Franka Hand's continuous grasping force is 70 N; its servo reaches it 2 cm
  # short of closed (stiffness 3.5 kN/m: 14 kN/m on the 15 g jaws was at the edge of stability at
  # MuJoCo's 2 ms step, and a closing jaw sent a world flying).
  stall_force: 70.0
  stall_error: 0.02
grasp:
  # Measured in MuJoCo (python -m pushgrasp_ros.validation.grasp_margins --robot panda --object
  # tomato_soup_can | juice_box; README, "Robots"): a static grasp lifted every trial with the
  # object touching the palm, and with its centre 2 mm (the soup can) or 6 mm (the juice box)
  # inside the fingertip line; none at 0 and 4 mm.  So: 2 mm from the palm, 8 mm deep.
  palm_clearance: 0.002
  centre_depth: 0.008
  # The capture margin stays 10 mm (deeper leaves the bottle, 3.4 cm in radius, no room in
  # 4.7 cm deep fingers).  A juice box at 0.095 still turning flush against the palm when the
  # quasi-static push ended (validate-capture: 1 false positive in 1800 pushes) was in after
  # 3 cm more: every push goes 4 cm further (0 false positives in the same 1800).
  capture_margin: 0.010
  settle_push: 0.04
  # Plans only whose push captures at least 93 % of 1000 fresh goal samples (a floor under the
  # planner's min_capture_estimate): the 8 cm hand captures every planner sample of a goal 2 cm
  # uncertain where fresh ones fall out.  Table I's sigma3 scenes of `bench execution --3d`
  # (bottle and juice box, seeds 0-2, no and medium clutter, 40 trials a plan): 12 plans, 0.925
  # in 3-D without it (the worst, estimate 0.86, 27/40); at 0.93 11 plans, 0.959; at 0.95 2 plans.
  # Its sigma2 scenes plan 48 either way.
  min_capture_estimate: 0.93
table:
  height: 0.74
  size: [1.2, 0.8]
  center: [0.6, 0.0]
  thickness: 0.04
push:
  # Tool frame (palm centre) height above the table top while pushing: the wrist flange
  # (panda_link7, coaxial with the tool) reaches 0.044 m below it, the hand's body 0.032 m, and
  # the arm keeps safety.arm_table_clearance (5 mm) from the table.
  height: 0.055
