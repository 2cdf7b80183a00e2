# Built-in blocked scene: the juice bottle behind a can, with a can on each side. No push-grasp
# reaches it; `pushgrasp plan --planner rearrange --scene config/scenes/blocked.yaml` moves cans first.
table: {height: 0.74, size: [1.2, 0.8], center: [0.6, 0.0]}
objects:
  - id: bottle
    shape: cylinder
    dims: {radius: 0.034, height: 0.177}
    pose: [0.72, 0.0, 0.0]
    sigma: [0.005, 0.005, 0.0]
  - id: front
    shape: cylinder
    dims: {radius: 0.033, height: 0.12}
    pose: [0.613, 0.0, 0.0]
    sigma: [0.003, 0.003, 0.0]
  - id: side0
    shape: cylinder
    dims: {radius: 0.033, height: 0.12}
    pose: [0.73, 0.157, 0.0]
    sigma: [0.003, 0.003, 0.0]
  - id: side1
    shape: cylinder
    dims: {radius: 0.033, height: 0.12}
    pose: [0.73, -0.157, 0.0]
    sigma: [0.003, 0.003, 0.0]
goal: bottle
samples: 30
