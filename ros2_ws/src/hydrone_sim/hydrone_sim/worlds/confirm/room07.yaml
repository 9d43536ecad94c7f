# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room07
description: confirmation room 7 (seed [22000022, 27])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [2.1, -3.5, 2.3]
- [-3.1, -2.9, 1.1]
- [-0.5, -0.9, 0.5]
- [2.1, 2.5, 2.5]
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
- center: [0.22, 4.02, 2.5]
  size: [1.03, 0.99, 5.0]
  rpy_deg: [0.0, 0.0, 129.7]
- center: [4.23, 0.06, 2.5]
  size: [0.99, 0.73, 5.0]
  rpy_deg: [0.0, 0.0, -162.6]
- center: [4.07, 2.39, 2.5]
  size: [0.76, 1.03, 5.0]
  rpy_deg: [0.0, 0.0, -8.7]
- center: [4.28, -4.31, 3.86]
  size: [1.18, 0.66, 0.56]
  rpy_deg: [0.0, 0.0, 83.1]
cylinders:
- center: [0.76, 1.36, 2.5]
  radius: 0.52
  length: 5.0
- center: [-2.42, 2.61, 2.5]
  radius: 0.16
  length: 5.0
- center: [0.5, 2.28, 2.5]
  radius: 0.1
  length: 5.0
- center: [-1.32, 1.99, 2.5]
  radius: 0.13
  length: 5.0
- center: [3.8, 3.57, 2.5]
  radius: 0.16
  length: 5.0
- center: [-2.84, -0.82, 2.13]
  radius: 0.11
  length: 4.05
  rpy_deg: [31.3, 0.0, 66.4]
