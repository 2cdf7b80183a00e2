# Built-in default scene: the juice bottle in front of the robot with a box and a can beside it.
table: {height: 0.74, size: [1.2, 0.8], center: [0.6, 0.0]}
objects:
  - id: bottle
    shape: cylinder
    dims: {radius: 0.034, height: 0.177}
    pose: [0.62, 0.0, 0.0]
    sigma: [0.02, 0.02, 0.175]
  - id: poptarts
    shape: box
    dims: {x: 0.093, y: 0.097, z: 0.141}
    pose: [0.66, 0.2, 0.4]
    sigma: [0.01, 0.01, 0.1]
  - id: fuze
    shape: cylinder
    dims: {radius: 0.036, height: 0.216}
    pose: [0.7, -0.22, 0.0]
    sigma: [0.01, 0.01, 0.0]
goal: bottle
samples: 50
