# A scene for the Panda (`pushgrasp plan --robot panda --scene config/scenes/panda.yaml`): the
# juice bottle in front of the table-mounted arm, with a juice box and a soup can beside it.
table: {height: 0.74, size: [1.2, 0.8], center: [0.6, 0.0]}
objects:
  - id: bottle
    shape: cylinder
    dims: {radius: 0.034, height: 0.177}
    pose: [0.5, 0.05, 0.0]
    sigma: [0.008, 0.008, 0.1]
  - id: juice_box
    shape: box
    dims: {x: 0.039, y: 0.058, z: 0.113}
    pose: [0.55, 0.25, 0.5]
    sigma: [0.005, 0.005, 0.05]
  - id: soup_can
    shape: cylinder
    dims: {radius: 0.033, height: 0.101}
    pose: [0.62, -0.15, 0.0]
    sigma: [0.005, 0.005, 0.0]
goal: bottle
samples: 30
