# A scene for the Unitree Z1 (`pushgrasp plan --robot z1 --scene config/scenes/z1.yaml`): a can of
# 2 cm radius, the size its hinged jaw holds (README, "The Unitree Z1"), in the band its level
# pushes reach from beside the table, with the juice box behind it.
table: {height: 0.74, size: [1.2, 0.8], center: [0.6, 0.0]}
objects:
  - id: can
    shape: cylinder
    dims: {radius: 0.02, height: 0.1}
    pose: [0.52, 0.0, 0.0]
    sigma: [0.003, 0.003, 0.0]
  - id: juice_box
    shape: box
    dims: {x: 0.039, y: 0.058, z: 0.113}
    pose: [0.62, 0.15, 0.5]
    sigma: [0.005, 0.005, 0.05]
goal: can
