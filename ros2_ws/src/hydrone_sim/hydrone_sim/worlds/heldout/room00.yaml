# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room00
description: held-out room 0 (seed [22000022, 0])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-1.9, 0.5, 2.9]
- [2.9, 2.7, 0.9]
- [-3.3, 1.9, 0.7]
- [-3.3, 3.5, 2.3]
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
- center: [0.21, 3.4, 0.89]
  size: [0.79, 0.8, 1.78]
  rpy_deg: [0.0, 0.0, -103.0]
- center: [4.04, 0.69, 3.71]
  size: [0.97, 1.18, 0.53]
  rpy_deg: [0.0, 0.0, -7.4]
cylinders:
- center: [1.14, 1.31, 2.5]
  radius: 0.42
  length: 5.0
- center: [-2.17, -1.96, 2.5]
  radius: 0.53
  length: 5.0
- center: [-0.93, -4.3, 2.5]
  radius: 0.1
  length: 5.0
- center: [-4.19, -0.95, 2.18]
  radius: 0.11
  length: 3.18
  rpy_deg: [26.9, 0.0, 32.3]
- center: [-3.81, 0.36, 3.23]
  radius: 0.09
  length: 2.66
  rpy_deg: [90.0, 0.0, 169.0]
