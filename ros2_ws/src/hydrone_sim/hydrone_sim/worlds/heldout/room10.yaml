# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room10
description: held-out room 10 (seed [22000022, 10])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-2.3, -0.9, 1.5]
- [0.9, -1.9, 2.5]
- [3.3, -0.5, 1.3]
- [-2.3, 1.1, 3.3]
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
- center: [-4.3, -1.37, 2.5]
  size: [0.54, 1.11, 5.0]
  rpy_deg: [0.0, 0.0, 95.1]
- center: [-0.9, -0.51, 0.82]
  size: [0.91, 0.73, 1.64]
  rpy_deg: [0.0, 0.0, -170.8]
cylinders:
- center: [2.82, 2.14, 2.5]
  radius: 0.51
  length: 5.0
- center: [4.27, -1.51, 1.86]
  radius: 0.11
  length: 3.7
  rpy_deg: [26.7, 0.0, 141.7]
- center: [-3.12, -1.72, 3.0]
  radius: 0.12
  length: 2.59
  rpy_deg: [90.0, 0.0, -98.6]
