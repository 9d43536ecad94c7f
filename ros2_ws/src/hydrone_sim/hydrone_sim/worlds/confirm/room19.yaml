# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room19
description: confirmation room 19 (seed [22000022, 39])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-0.7, -1.1, 0.9]
- [2.1, 1.1, 3.5]
- [0.5, 2.9, 1.5]
- [3.7, 1.1, 0.7]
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
- center: [2.66, -4.23, 2.5]
  size: [0.71, 0.83, 5.0]
  rpy_deg: [0.0, 0.0, 78.4]
- center: [2.37, -2.49, 0.33]
  size: [1.02, 1.14, 0.66]
  rpy_deg: [0.0, 0.0, -20.2]
- center: [3.46, -0.42, 3.69]
  size: [1.19, 0.73, 0.51]
  rpy_deg: [0.0, 0.0, 84.3]
cylinders:
- center: [2.74, -2.4, 2.5]
  radius: 0.32
  length: 5.0
- center: [-1.34, 0.49, 2.12]
  radius: 0.1
  length: 4.08
  rpy_deg: [20.0, 0.0, -174.8]
- center: [-1.51, 1.92, 1.97]
  radius: 0.11
  length: 3.14
  rpy_deg: [23.2, 0.0, -167.8]
- center: [-2.04, -2.3, 3.05]
  radius: 0.09
  length: 2.11
  rpy_deg: [90.0, 0.0, -170.8]
