# The robot's set-up in the world (table) frame: z up, metres, radians.
robot:
  urdf: urdf/wam_barrett.urdf      # relative to the repository / package share
  # Base bottom of the WAM. HERB's shoulders are about 0.91 m above the floor and the
  # shoulder is 0.346 m above the base bottom (robot-facts.md): z = 0.564.  The base sits
  # 0.25 m behind the table's near edge (x = 0), facing the table (+x).
  base: [-0.25, 0.0, 0.564, 0.0]   # x, y, z, yaw
  # Home: elbow up, hand 0.27 m above the near edge of the table, fingers down.
  home_joints: [0.0, 0.3, 0.0, 2.6, 0.0, 0.5, 0.0]
table:
  height: 0.74                     # top surface above the floor
  size: [1.2, 0.8]                 # x, y extent of the top
  center: [0.6, 0.0]               # x, y of the top's centre
  thickness: 0.04
push:
  # Tool frame (palm centre) height above the table top while pushing: the palm (r 0.0445)
  # and the lower fingers (0.025 + 0.010 below the centre) clear the table.
  height: 0.055
