# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room06
description: held-out room 6 (seed [22000022, 6])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-2.1, 1.5, 3.1]
- [1.1, -1.9, 0.7]
- [-2.5, 1.5, 1.1]
- [1.7, 0.3, 0.9]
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
- center: [-1.27, 3.23, 2.5]
  size: [0.95, 0.67, 5.0]
  rpy_deg: [0.0, 0.0, 139.6]
- center: [2.17, 3.38, 2.5]
  size: [1.05, 1.14, 5.0]
  rpy_deg: [0.0, 0.0, -16.1]
- center: [0.44, 3.39, 2.5]
  size: [1.18, 0.97, 5.0]
  rpy_deg: [0.0, 0.0, -84.5]
- center: [3.06, 1.74, 0.66]
  size: [0.84, 0.89, 1.31]
  rpy_deg: [0.0, 0.0, 39.6]
- center: [-3.89, -0.67, 0.93]
  size: [1.02, 0.77, 1.85]
  rpy_deg: [0.0, 0.0, -77.7]
- center: [-3.99, -2.19, 3.69]
  size: [0.64, 0.66, 0.5]
  rpy_deg: [0.0, 0.0, -68.1]
cylinders:
- center: [3.69, -0.11, 2.5]
  radius: 0.49
  length: 5.0
- center: [2.71, 2.56, 2.12]
  radius: 0.12
  length: 4.18
  rpy_deg: [20.7, 0.0, 164.4]
- center: [-2.45, -2.95, 3.06]
  radius: 0.09
  length: 2.47
  rpy_deg: [90.0, 0.0, 90.0]
