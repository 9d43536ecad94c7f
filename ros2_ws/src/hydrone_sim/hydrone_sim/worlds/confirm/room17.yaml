# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room17
description: confirmation room 17 (seed [22000022, 37])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-1.7, -0.9, 3.1]
- [2.1, 1.9, 1.7]
- [-3.5, 2.5, 2.7]
- [0.3, -2.5, 1.1]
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
- center: [-0.99, 4.22, 2.5]
  size: [0.56, 0.76, 5.0]
  rpy_deg: [0.0, 0.0, -49.0]
- center: [1.51, -0.62, 0.94]
  size: [1.1, 1.14, 1.87]
  rpy_deg: [0.0, 0.0, -150.9]
- center: [-2.8, 1.46, 0.53]
  size: [0.63, 0.93, 1.05]
  rpy_deg: [0.0, 0.0, -10.7]
cylinders:
- center: [1.53, -0.39, 2.5]
  radius: 0.55
  length: 5.0
- center: [-0.24, -3.88, 2.5]
  radius: 0.37
  length: 5.0
- center: [1.31, -2.99, 2.5]
  radius: 0.18
  length: 5.0
- center: [-1.81, 2.91, 2.5]
  radius: 0.17
  length: 5.0
- center: [-0.78, 0.63, 3.25]
  radius: 0.11
  length: 2.44
  rpy_deg: [90.0, 0.0, 121.4]
