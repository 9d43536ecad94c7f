# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room05
description: confirmation room 5 (seed [22000022, 25])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [0.1, 2.1, 0.5]
- [-1.9, -1.5, 2.3]
- [1.9, 0.9, 1.1]
- [-3.7, -2.1, 1.1]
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
- center: [-0.04, -2.97, 2.5]
  size: [0.91, 1.17, 5.0]
  rpy_deg: [0.0, 0.0, -173.8]
cylinders:
- center: [-0.91, -1.74, 2.5]
  radius: 0.11
  length: 5.0
- center: [-2.1, 2.36, 2.5]
  radius: 0.12
  length: 5.0
- center: [-3.43, 4.31, 2.5]
  radius: 0.18
  length: 5.0
- center: [1.64, -2.38, 2.5]
  radius: 0.13
  length: 5.0
- center: [1.6, -0.63, 3.02]
  radius: 0.11
  length: 2.34
  rpy_deg: [90.0, 0.0, -50.7]
