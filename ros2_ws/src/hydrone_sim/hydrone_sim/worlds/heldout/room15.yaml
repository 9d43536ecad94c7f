# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room15
description: held-out room 15 (seed [22000022, 15])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [0.7, 2.9, 3.3]
- [-2.9, -3.7, 0.9]
- [0.5, -2.5, 0.9]
- [3.7, 2.7, 0.9]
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
- center: [2.19, 2.09, 2.5]
  size: [0.82, 0.56, 5.0]
  rpy_deg: [0.0, 0.0, 116.5]
- center: [-2.22, 4.28, 2.5]
  size: [0.79, 0.91, 5.0]
  rpy_deg: [0.0, 0.0, -131.9]
- center: [-2.39, -0.02, 2.5]
  size: [0.7, 0.75, 5.0]
  rpy_deg: [0.0, 0.0, -54.1]
- center: [-0.86, 1.3, 0.43]
  size: [1.19, 0.98, 0.86]
  rpy_deg: [0.0, 0.0, -89.3]
- center: [3.46, 1.36, 3.62]
  size: [0.73, 1.02, 0.53]
  rpy_deg: [0.0, 0.0, 63.5]
cylinders:
- center: [-0.78, 3.23, 2.5]
  radius: 0.2
  length: 5.0
- center: [-1.52, -3.69, 2.5]
  radius: 0.2
  length: 5.0
- center: [0.2, -1.28, 2.5]
  radius: 0.14
  length: 5.0
- center: [1.6, 2.86, 2.02]
  radius: 0.09
  length: 4.44
  rpy_deg: [34.9, 0.0, 87.9]
- center: [-0.68, -1.72, 2.33]
  radius: 0.09
  length: 3.64
  rpy_deg: [24.1, 0.0, 132.5]
