# The Barrett WAM with the BarrettHand BH8-280 (`--robot wam_barrett`, the default), in the
# world (table) frame: z up, metres, radians.
robot:
  name: wam_barrett
  urdf: urdf/wam_barrett.urdf      # relative to the repository / package share
  arm_joints: [wam_j1, wam_j2, wam_j3, wam_j4, wam_j5, wam_j6, wam_j7]
  tool_frame: bh_tool              # in the URDF: palm centre on the palm, z out of it, y towards F3
  # Base bottom of the WAM. HERB's shoulders are about 0.91 m above the floor and the
  # shoulder is 0.346 m above the base bottom (robot-facts.md): z = 0.564.  The base sits
  # 0.25 m behind the table's near edge (x = 0), facing the table (+x).
  base: [-0.25, 0.0, 0.564, 0.0]   # x, y, z, yaw
  # Home: elbow up, hand 0.27 m above the near edge of the table, fingers down.
  home_joints: [0.0, 0.3, 0.0, 2.6, 0.0, 0.5, 0.0]
hand:
  # barrett: an aperture maps to spread 0 and one proximal angle for F1, F2, F3 by the
  # BH8-280's finger kinematics (pushgrasp_ros/hand/barrett.py, which the URDF is written from).
  kind: barrett
  joints: [bh_f1_spread, bh_f1_proximal, bh_f2_proximal, bh_f3_proximal]
  links: [bh_base, bh_f1_proximal_link, bh_f1_distal_link, bh_f2_proximal_link, bh_f2_distal_link, bh_f3_proximal_link, bh_f3_distal_link]
  # m between the fingertips' centre lines; capture regions are precomputed for each
  apertures: [0.30, 0.26, 0.22, 0.18, 0.14, 0.12]
  # 3-D execution: the finger servos stall at the BH8-280's 5 N m (the URDF's effort), which
  # they reach 0.25 rad short of closed (stiffness 20 N m / rad).
  stall_force: 5.0
  stall_error: 0.25
grasp:
  # Measured in MuJoCo (README, "Robots"): at a = 0.26 m a box pushed by the wide hand rests
  # 6-9 mm further out than the quasi-static model puts it, so a push must leave the object's
  # centre 10 mm inside the hand polygon; a static grasp wants the same depth, and 5 mm between
  # the palm and every goal sample.
  palm_clearance: 0.005
  centre_depth: 0.010
  capture_margin: 0.010
sim:
  # The arm's servo stiffness (N m / rad), tuned on the WAM's 3-D executions: 4-42 Hz against
  # its inertia at home.  Another robot may leave this out: then M_ii (2 pi servo_frequency)^2.
  arm_kp: [800.0, 800.0, 400.0, 400.0, 200.0, 200.0, 100.0]
table:
  height: 0.74                     # top surface above the floor
  size: [1.2, 0.8]                 # x, y extent of the top
  center: [0.6, 0.0]               # x, y of the top's centre
  thickness: 0.04
push:
  # Tool frame (palm centre) height above the table top while pushing: the palm (r 0.0445)
  # and the lower fingers (0.025 + 0.010 below the centre) clear the table.
  height: 0.055
