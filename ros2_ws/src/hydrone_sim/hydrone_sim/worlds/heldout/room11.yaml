# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room11
description: held-out room 11 (seed [22000022, 11])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [0.7, -2.1, 1.5]
- [-3.7, -2.7, 0.5]
- [3.7, -0.3, 3.1]
- [-0.3, 1.9, 0.5]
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
- center: [-0.11, 3.95, 0.36]
  size: [1.19, 1.12, 0.72]
  rpy_deg: [0.0, 0.0, -10.7]
- center: [3.13, 0.93, 0.64]
  size: [0.63, 0.94, 1.27]
  rpy_deg: [0.0, 0.0, 19.4]
cylinders:
- center: [-3.05, -4.39, 2.5]
  radius: 0.41
  length: 5.0
- center: [3.25, -2.55, 2.5]
  radius: 0.47
  length: 5.0
- center: [1.99, 3.16, 2.5]
  radius: 0.5
  length: 5.0
- center: [-1.95, -0.99, 2.5]
  radius: 0.12
  length: 5.0
- center: [-3.88, 0.31, 3.14]
  radius: 0.1
  length: 2.86
  rpy_deg: [90.0, 0.0, -62.8]
