# The paper's environment 2: four full-height pillars (schema: hydrone_sim/world.py).
name: env2
description: room with four cylinders r 0.6 at (+-2, +-2), full height
start: {position: [0.0, 0.0, 2.5], yaw_deg: 0.0}
goal_region: {x: [-4.0, 4.0], y: [-4.0, 4.0], z: [0.5, 3.5]}   # the code: [-3.5, 3.5], without the corners of the targets
eval_targets:
  - [3.75, 3.75, 2.5]
  - [-3.75, 3.75, 2.5]
  - [-3.75, -3.75, 2.5]
  - [3.75, -3.75, 2.5]
walls:                       # 10 x 10 m room: walls 0.2 m thick, 5 m high, inner faces at +-4.9
  - {center: [5.0, 0.0, 2.5], size: [0.2, 10.2, 5.0]}
  - {center: [-5.0, 0.0, 2.5], size: [0.2, 10.2, 5.0]}
  - {center: [0.0, 5.0, 2.5], size: [10.2, 0.2, 5.0]}
  - {center: [0.0, -5.0, 2.5], size: [10.2, 0.2, 5.0]}
cylinders:
  - {center: [2.0, 2.0, 2.5], radius: 0.6, length: 5.0}
  - {center: [-2.0, 2.0, 2.5], radius: 0.6, length: 5.0}
  - {center: [-2.0, -2.0, 2.5], radius: 0.6, length: 5.0}
  - {center: [2.0, -2.0, 2.5], radius: 0.6, length: 5.0}
