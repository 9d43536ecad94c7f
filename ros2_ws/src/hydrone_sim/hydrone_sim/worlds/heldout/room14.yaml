# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room14
description: held-out room 14 (seed [22000022, 14])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [2.3, 3.1, 3.1]
- [3.7, 0.5, 0.9]
- [0.5, -2.7, 1.1]
- [-0.7, 3.1, 1.7]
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
- center: [-4.07, 2.44, 0.6]
  size: [0.86, 0.97, 1.21]
  rpy_deg: [0.0, 0.0, -38.2]
- center: [1.55, -1.36, 3.57]
  size: [0.83, 0.68, 0.43]
  rpy_deg: [0.0, 0.0, -31.7]
cylinders:
- center: [3.08, 3.95, 2.5]
  radius: 0.13
  length: 5.0
- center: [-0.23, 4.37, 2.5]
  radius: 0.17
  length: 5.0
- center: [-3.54, -3.87, 2.5]
  radius: 0.1
  length: 5.0
- center: [-4.29, 1.41, 2.5]
  radius: 0.19
  length: 5.0
- center: [2.47, 3.55, 1.82]
  radius: 0.09
  length: 3.58
  rpy_deg: [29.5, 0.0, 101.8]
- center: [3.19, 4.24, 2.36]
  radius: 0.08
  length: 3.81
  rpy_deg: [20.1, 0.0, -84.2]
