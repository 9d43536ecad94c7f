# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room18
description: confirmation room 18 (seed [22000022, 38])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [2.9, -3.1, 1.5]
- [-0.5, 2.1, 2.3]
- [2.7, 1.7, 1.7]
- [-2.9, 3.1, 1.3]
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
- center: [1.64, -3.85, 2.5]
  size: [1.13, 0.45, 5.0]
  rpy_deg: [0.0, 0.0, 42.8]
- center: [4.33, 3.33, 2.5]
  size: [0.75, 0.89, 5.0]
  rpy_deg: [0.0, 0.0, 90.2]
- center: [1.18, -1.71, 2.5]
  size: [0.8, 1.19, 5.0]
  rpy_deg: [0.0, 0.0, -43.9]
- center: [-3.92, -3.16, 0.41]
  size: [1.15, 1.05, 0.82]
  rpy_deg: [0.0, 0.0, -14.5]
- center: [-0.3, 1.51, 3.6]
  size: [1.16, 1.02, 0.32]
  rpy_deg: [0.0, 0.0, -121.1]
cylinders:
- center: [-2.51, 1.73, 2.5]
  radius: 0.36
  length: 5.0
- center: [2.33, 3.18, 2.5]
  radius: 0.46
  length: 5.0
- center: [-4.35, -1.92, 2.5]
  radius: 0.1
  length: 5.0
- center: [-2.92, 0.53, 2.5]
  radius: 0.17
  length: 5.0
- center: [-2.16, 1.45, 1.96]
  radius: 0.12
  length: 4.23
  rpy_deg: [20.5, 0.0, -99.3]
- center: [3.82, -3.7, 2.12]
  radius: 0.09
  length: 3.8
  rpy_deg: [24.4, 0.0, -158.2]
- center: [3.65, -2.51, 3.29]
  radius: 0.09
  length: 2.8
  rpy_deg: [90.0, 0.0, -48.5]
