# The paper's environment 1: the empty 10 x 10 m room (schema: hydrone_sim/world.py).
name: env1
description: empty room, walls only
start: {position: [0.0, 0.0, 2.5], yaw_deg: 0.0}
goal_region: {x: [-3.5, 3.5], y: [-3.5, 3.5], z: [0.5, 3.5]}
eval_targets:
  - [3.0, 3.0, 1.5]
  - [-3.0, 3.0, 1.5]
  - [-3.0, -3.0, 1.5]
  - [3.0, -3.0, 1.5]
walls:                       # 10 x 10 m room: walls 0.2 m thick, 5 m high, inner faces at +-4.9
  - {center: [5.0, 0.0, 2.5], size: [0.2, 10.2, 5.0]}
  - {center: [-5.0, 0.0, 2.5], size: [0.2, 10.2, 5.0]}
  - {center: [0.0, 5.0, 2.5], size: [10.2, 0.2, 5.0]}
  - {center: [0.0, -5.0, 2.5], size: [10.2, 0.2, 5.0]}
