# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room01
description: confirmation room 1 (seed [22000022, 21])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-0.5, 2.9, 0.5]
- [3.9, 2.1, 1.5]
- [-1.5, 3.1, 2.7]
- [2.1, -1.7, 0.9]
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
- center: [-2.34, 0.97, 2.5]
  size: [0.79, 0.57, 5.0]
  rpy_deg: [0.0, 0.0, -134.7]
- center: [0.41, -2.22, 2.5]
  size: [0.67, 0.91, 5.0]
  rpy_deg: [0.0, 0.0, -103.4]
- center: [-1.54, -0.28, 0.35]
  size: [1.09, 1.18, 0.71]
  rpy_deg: [0.0, 0.0, 7.0]
- center: [1.45, 2.7, 0.44]
  size: [0.95, 1.08, 0.88]
  rpy_deg: [0.0, 0.0, 114.4]
cylinders:
- center: [2.08, 2.29, 2.5]
  radius: 0.46
  length: 5.0
- center: [-3.3, 3.06, 2.5]
  radius: 0.51
  length: 5.0
- center: [2.14, 1.8, 2.5]
  radius: 0.18
  length: 5.0
- center: [3.89, -0.8, 2.5]
  radius: 0.13
  length: 5.0
- center: [-0.86, -0.77, 2.5]
  radius: 0.11
  length: 5.0
- center: [-2.16, 1.74, 2.5]
  radius: 0.19
  length: 5.0
- center: [4.13, -2.01, 2.18]
  radius: 0.1
  length: 4.15
  rpy_deg: [26.3, 0.0, -134.5]
- center: [3.88, 3.39, 1.84]
  radius: 0.11
  length: 3.63
  rpy_deg: [39.0, 0.0, 142.1]
