# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room13
description: confirmation room 13 (seed [22000022, 33])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-3.1, -3.5, 3.3]
- [-2.1, -0.3, 2.5]
- [1.9, -1.9, 3.3]
- [1.5, 3.5, 1.5]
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
- center: [3.5, 3.72, 2.5]
  size: [0.44, 1.12, 5.0]
  rpy_deg: [0.0, 0.0, 63.1]
- center: [4.26, -4.3, 2.5]
  size: [0.55, 0.76, 5.0]
  rpy_deg: [0.0, 0.0, -46.5]
cylinders:
- center: [1.17, 1.35, 2.5]
  radius: 0.13
  length: 5.0
- center: [1.53, -3.21, 2.5]
  radius: 0.13
  length: 5.0
- center: [-1.63, -2.85, 2.5]
  radius: 0.19
  length: 5.0
- center: [-1.99, 2.93, 2.5]
  radius: 0.15
  length: 5.0
- center: [2.44, 3.08, 3.25]
  radius: 0.09
  length: 2.56
  rpy_deg: [90.0, 0.0, -96.1]
