# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room15
description: confirmation room 15 (seed [22000022, 35])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [1.9, -1.9, 2.3]
- [3.5, 1.7, 0.5]
- [-3.9, 1.7, 2.5]
- [-2.1, -1.5, 2.1]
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
- center: [-2.05, 0.27, 2.5]
  size: [0.71, 0.68, 5.0]
  rpy_deg: [0.0, 0.0, -165.8]
- center: [-2.74, 3.67, 3.83]
  size: [0.92, 0.85, 0.49]
  rpy_deg: [0.0, 0.0, 107.7]
cylinders:
- center: [2.65, 3.96, 2.5]
  radius: 0.41
  length: 5.0
- center: [-4.31, -1.71, 2.5]
  radius: 0.56
  length: 5.0
- center: [1.78, -3.52, 2.5]
  radius: 0.19
  length: 5.0
- center: [-3.69, 3.58, 2.5]
  radius: 0.11
  length: 5.0
- center: [-0.08, -4.22, 1.97]
  radius: 0.09
  length: 3.66
  rpy_deg: [38.9, 0.0, 51.6]
- center: [-3.94, -2.46, 3.25]
  radius: 0.08
  length: 2.94
  rpy_deg: [90.0, 0.0, -133.9]
