# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room19
description: held-out room 19 (seed [22000022, 19])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-2.9, -3.3, 0.9]
- [-3.7, 0.1, 2.5]
- [-1.5, 2.3, 2.5]
- [3.5, 2.5, 3.1]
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
- center: [1.38, 1.87, 0.46]
  size: [0.73, 0.77, 0.92]
  rpy_deg: [0.0, 0.0, 162.9]
- center: [-0.3, 2.42, 0.69]
  size: [1.18, 1.1, 1.39]
  rpy_deg: [0.0, 0.0, 19.1]
- center: [-0.95, -2.75, 3.67]
  size: [0.82, 0.88, 0.36]
  rpy_deg: [0.0, 0.0, -175.7]
cylinders:
- center: [-2.84, 3.08, 2.5]
  radius: 0.58
  length: 5.0
- center: [3.21, 1.27, 2.5]
  radius: 0.2
  length: 5.0
- center: [3.9, -0.86, 2.5]
  radius: 0.2
  length: 5.0
- center: [-3.92, 1.2, 2.5]
  radius: 0.14
  length: 5.0
- center: [1.48, -0.59, 2.32]
  radius: 0.11
  length: 3.3
  rpy_deg: [27.5, 0.0, -152.4]
- center: [1.28, -3.13, 2.23]
  radius: 0.12
  length: 3.78
  rpy_deg: [35.9, 0.0, 175.7]
