# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room09
description: held-out room 9 (seed [22000022, 9])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [3.9, 2.9, 2.1]
- [-3.3, -0.7, 1.3]
- [2.3, -1.9, 3.3]
- [-3.5, -0.1, 3.3]
walls:
- center: [5.0, 0.0, 2.5]
  size: [0.2, 10.2, 5.0]
- center: [-5.0, 0.0, 2.5]
  size: [0.2, 10.2, 5.0]
- center: [0.0, 5.0, 2.5]
  size: [10.2, 0.2, 5.0]
- center: [0.0, -5.0, 2.5]
  size: [10.2, 0.2, 5.0]
boxes:
- center: [-0.49, 3.31, 3.53]
  size: [0.91, 0.79, 0.4]
  rpy_deg: [0.0, 0.0, 172.8]
cylinders:
- center: [-2.38, -3.66, 2.5]
  radius: 0.17
  length: 5.0
- center: [-0.05, 2.87, 2.05]
  radius: 0.11
  length: 4.19
  rpy_deg: [25.6, 0.0, -125.3]
- center: [-0.05, -3.92, 3.21]
  radius: 0.09
  length: 2.29
  rpy_deg: [90.0, 0.0, -97.0]
