# The Unitree Z1 (`--robot z1`), a 6-DoF tabletop arm with a one-jaw gripper, from example-robot-data,
# in the world (table) frame: z up, metres, radians.
robot:
  name: z1
  example_robot_data: z1           # z1_description/urdf/z1.urdf (primitive links, mesh gripper)
  arm_joints: [joint1, joint2, joint3, joint4, joint5, joint6]
  # The gripper's jaws open in its link's x-z plane: the stator's lower jaw is fixed, the mover's
  # upper jaw turns about the hinge's y axis (jointGripper, 0.049 m along the stator).  A push holds
  # that plane level: the tool's z (the push) is the stator's x, its y (towards the left finger,
  # the mover) the stator's z, its x the stator's y.  The tool sits on the gripper's axis at the
  # front of the hinge's housing (0.033 m ahead of the hinge): the palm an object is pushed against.
  tool_frame: pushgrasp_tool
  tool_parent: gripperStator
  tool_origin: [0.082, 0.0, 0.0, 1.5707963267948966, 0.0, 1.5707963267948966]
  # Beside the table, 10 cm behind its near edge and 12 cm below its top, facing it (+x).  A push
  # holds the gripper level 5 cm above the table with the wrist 0.25 m behind the tool, and the
  # wrist's pitch (joint4) stops at 87 deg: mounted on the table top (shoulder 10 cm above it)
  # no level push within 0.45-0.75 m of the base has an IK; below the top the arm reaches up to
  # it.  Each 5 cm lower moves the band it reaches 10 cm nearer; the upper arm then meets the
  # table's edge for far pushes.  From here, level pushes reach about x = 0.45-0.6 (README, "Robots").
  base: [-0.10, 0.0, 0.62, 0.0]
  # Home: the forearm above the table, the gripper level and pointing forward 0.25 m up.
  home_joints: [0.0, 1.2, -1.2, 0.0, 0.0, 0.0]
hand:
  # jaw: the stator is the palm and the right (fixed) jaw, cut at its hinge housing's front
  # (stator x 0.082); the mover is the left jaw, its hub (mover x < 0.030) apart from its blade.
  kind: jaw
  joints: [jointGripper]
  palm: gripperStator
  fingers: [gripperMover, gripperStator]
  links: [gripperStator, gripperMover]
  split: {gripperStator: 0.082, gripperMover: 0.030}
  # A hinged jaw closing on an object pushes it out of the wedge unless friction holds it: the
  # jaws' angle where the mover first meets the object within 2 atan(mu).  A capture counts only
  # where that angle, for where the push leaves the object, is within 2 atan(hold_friction):
  # 0.3, the lowest finger friction of the 3-D checks (33.4 deg).  The mover opens to 90 deg;
  # past 57 deg (open_limit, rad) its blade turns behind its own hub and the mouth narrows again.
  open_limit: -1.0
  hold_friction: 0.3
  # 3-D execution: the jaw stalls at 2 N m (25 N at its 8 cm tip) 0.25 rad short of closed.  The
  # URDF's effort, 30 N m (360 N at the tip), squeezed a can out of the wedge in MuJoCo.
  stall_force: 2.0
  stall_error: 0.25
  apertures: [0.090, 0.080, 0.070, 0.060]
grasp:
  # Measured in MuJoCo (README, "The Unitree Z1"), on the 2 cm can it holds:
  # - palm_clearance: a static grasp holds nothing here (no line of the region captures without
  #   a push: the wedge must close on it), so the gap is measured at the push's start
  #   (python -m pushgrasp_ros.validation.grasp_margins --robot z1 --object
  #   cylinder:radius=0.02,height=0.1 --push-start): every trial lifted at every gap from the
  #   planned 1.1 cm down to touching.  5 mm keeps room for the approach's tracking.
  # - centre_depth: a static grasp's; unused (no static grasp).
  # - capture_margin: 10 mm gave 0 false positives in 1800 MuJoCo pushes at 0.060
  #   (pushgrasp validate-capture --robot z1 --object cylinder:radius=0.02,height=0.1
  #   --aperture 0.06 --trials 200).
  palm_clearance: 0.005
  centre_depth: 0.010
  capture_margin: 0.010
table:
  height: 0.74
  size: [1.2, 0.8]
  center: [0.6, 0.0]
  thickness: 0.04
push:
  # The jaws are 8.2 cm tall about the tool's axis: 4.1 cm below it, and 5 mm of clearance.
  height: 0.050
sim:
  # 3-D execution: servo stiffness (N m/rad).  From the arm's inertia at 6 Hz the wrist's roll
  # (joint6, the gripper's axis) got 1.6 N m/rad and turned 0.86 rad off its set point: these
  # hold every joint within the checks' tracking bound under the arm's own weight.
  arm_kp: [300.0, 800.0, 500.0, 200.0, 100.0, 60.0]
