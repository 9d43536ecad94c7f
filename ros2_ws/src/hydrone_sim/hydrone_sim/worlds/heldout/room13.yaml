# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room13
description: held-out room 13 (seed [22000022, 13])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [1.3, -0.1, 0.5]
- [-1.1, 3.7, 2.9]
- [-0.5, -2.5, 0.5]
- [0.3, 3.5, 0.7]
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
- center: [2.58, -2.24, 2.5]
  size: [1.19, 0.59, 5.0]
  rpy_deg: [0.0, 0.0, 137.7]
- center: [-3.21, -3.87, 2.5]
  size: [0.58, 1.02, 5.0]
  rpy_deg: [0.0, 0.0, -105.3]
- center: [3.13, -0.83, 0.46]
  size: [0.78, 0.95, 0.91]
  rpy_deg: [0.0, 0.0, 2.3]
- center: [-2.39, 1.34, 3.79]
  size: [0.85, 0.7, 0.53]
  rpy_deg: [0.0, 0.0, 169.3]
cylinders:
- center: [1.49, 1.35, 2.5]
  radius: 0.32
  length: 5.0
- center: [3.34, -2.86, 2.5]
  radius: 0.37
  length: 5.0
- center: [-0.87, 2.03, 2.5]
  radius: 0.5
  length: 5.0
- center: [-2.44, 4.39, 2.5]
  radius: 0.17
  length: 5.0
- center: [1.98, -3.41, 1.93]
  radius: 0.12
  length: 3.01
  rpy_deg: [28.4, 0.0, 66.1]
- center: [2.02, 2.79, 3.1]
  radius: 0.09
  length: 2.65
  rpy_deg: [90.0, 0.0, 160.3]
