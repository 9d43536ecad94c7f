# The paper's environment 3: 15 obstacles in all three dimensions (schema: hydrone_sim/world.py).
# Positions of the first nine follow the authors' world; the rest are ours, placed so that the
# four evaluation targets stay reachable. Several are out of the start altitude's scan plane
# (the low block, the hanging box, the overhead bar, the low wall): only contact reveals them.
name: env3
description: obstacles at varying altitudes (boxes, thin pillars, tilted and overhead bars)
start: {position: [0.0, 0.0, 2.5], yaw_deg: 0.0}
goal_region: {x: [-4.0, 4.0], y: [-4.0, 4.0], z: [0.5, 3.5]}
eval_targets:
  - [-3.5, 0.0, 1.5]
  - [0.0, 3.5, 1.5]
  - [0.0, -3.5, 1.5]
  - [3.5, 3.0, 1.5]
walls:                       # 10 x 10 m room: walls 0.2 m thick, 5 m high, inner faces at +-4.9
  - {center: [5.0, 0.0, 2.5], size: [0.2, 10.2, 5.0]}
  - {center: [-5.0, 0.0, 2.5], size: [0.2, 10.2, 5.0]}
  - {center: [0.0, 5.0, 2.5], size: [10.2, 0.2, 5.0]}
  - {center: [0.0, -5.0, 2.5], size: [10.2, 0.2, 5.0]}
boxes:
  - {center: [-2.0, -4.4, 2.5], size: [1.0, 0.5, 5.0]}
  - {center: [-2.0, -3.4, 2.5], size: [1.0, 0.5, 5.0]}
  - {center: [4.4, -1.5, 2.5], size: [0.5, 1.0, 5.0]}
  - {center: [3.4, -1.5, 2.5], size: [0.5, 1.0, 5.0]}
  - {center: [0.0, -1.5, 0.5], size: [1.0, 1.0, 1.0]}     # low block
  - {center: [2.0, -3.0, 3.75], size: [1.0, 1.0, 0.5]}    # hanging box, 3.5 to 4.0 m
  - {center: [-3.0, -1.8, 1.0], size: [1.0, 0.5, 2.0]}    # low wall, 2 m high
cylinders:
  - {center: [2.0, 2.0, 2.5], radius: 0.2, length: 5.0}
  - {center: [0.95, 2.5, 2.5], radius: 0.2, length: 5.0}
  - {center: [-3.5, 3.0, 2.5], radius: 0.2, length: 5.0}
  - {center: [-2.0, 2.8, 2.5], radius: 0.2, length: 5.0}
  - {center: [-3.0, 1.5, 2.5], radius: 0.2, length: 5.0}
  - {center: [-1.5, 0.5, 2.0], radius: 0.1, length: 4.0, rpy_deg: [30.0, 0.0, 0.0]}   # tilted bar
  - {center: [1.5, -0.5, 2.0], radius: 0.1, length: 4.0, rpy_deg: [0.0, 35.0, 0.0]}   # tilted bar
  - {center: [2.8, 0.75, 3.2], radius: 0.1, length: 2.5, rpy_deg: [90.0, 0.0, 0.0]}  # overhead bar
