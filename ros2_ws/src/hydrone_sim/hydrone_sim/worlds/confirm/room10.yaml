# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room10
description: confirmation room 10 (seed [22000022, 30])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-1.1, 2.9, 3.3]
- [0.1, -2.1, 1.5]
- [-1.9, -0.3, 1.1]
- [2.7, 0.7, 3.1]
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
- center: [4.31, -0.46, 2.5]
  size: [0.74, 1.03, 5.0]
  rpy_deg: [0.0, 0.0, -141.2]
- center: [-3.64, -0.62, 2.5]
  size: [0.86, 0.88, 5.0]
  rpy_deg: [0.0, 0.0, -85.6]
- center: [0.98, 1.2, 0.47]
  size: [0.82, 1.14, 0.93]
  rpy_deg: [0.0, 0.0, 69.9]
cylinders:
- center: [1.54, 2.45, 2.5]
  radius: 0.31
  length: 5.0
- center: [2.34, 2.87, 2.5]
  radius: 0.14
  length: 5.0
- center: [-1.36, -3.32, 2.5]
  radius: 0.13
  length: 5.0
- center: [-2.51, -2.89, 2.27]
  radius: 0.12
  length: 3.8
  rpy_deg: [29.0, 0.0, -35.8]
- center: [-2.08, 0.34, 2.14]
  radius: 0.09
  length: 4.3
  rpy_deg: [31.1, 0.0, 58.9]
- center: [2.96, 3.04, 3.2]
  radius: 0.1
  length: 2.44
  rpy_deg: [90.0, 0.0, -9.3]
