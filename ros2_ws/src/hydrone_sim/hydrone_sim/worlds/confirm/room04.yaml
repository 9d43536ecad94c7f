# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room04
description: confirmation room 4 (seed [22000022, 24])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-0.1, -2.9, 3.5]
- [1.7, 1.9, 2.5]
- [2.1, 0.3, 0.7]
- [3.1, 0.3, 2.9]
walls:
- center: [5.0, 0.0, 2.5]
  size: [0.2, 10.2, 5.0]
- center: [-5.0, 0.0, 2.5]
  size: [0.2, 10.2, 5.0]
- center: [0.0, 5.0, 2.5]
  size: [10.2, 0.2, 5.0]
- center: [0.0, -5.0, 2.5]
  size: [10.2, 0.2, 5.0]
cylinders:
- center: [-3.27, 0.62, 2.5]
  radius: 0.41
  length: 5.0
- center: [0.24, -4.05, 2.14]
  radius: 0.1
  length: 3.04
  rpy_deg: [31.0, 0.0, -109.7]
- center: [0.89, 4.28, 1.94]
  radius: 0.09
  length: 4.12
  rpy_deg: [33.4, 0.0, 158.3]
- center: [-2.0, -3.07, 3.21]
  radius: 0.08
  length: 2.48
  rpy_deg: [90.0, 0.0, 146.0]
