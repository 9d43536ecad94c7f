# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room14
description: confirmation room 14 (seed [22000022, 34])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [2.1, 2.5, 2.9]
- [0.7, 3.7, 1.9]
- [2.1, 0.5, 2.9]
- [2.5, -3.1, 0.7]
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
- center: [-3.42, -0.22, 2.5]
  size: [1.1, 0.98, 5.0]
  rpy_deg: [0.0, 0.0, 173.4]
- center: [-0.68, -3.11, 2.5]
  size: [0.45, 0.68, 5.0]
  rpy_deg: [0.0, 0.0, 160.8]
- center: [4.32, 1.87, 2.5]
  size: [0.63, 0.83, 5.0]
  rpy_deg: [0.0, 0.0, 158.4]
- center: [0.57, -3.04, 3.77]
  size: [0.84, 1.02, 0.35]
  rpy_deg: [0.0, 0.0, -10.5]
cylinders:
- center: [0.0, -3.35, 2.5]
  radius: 0.17
  length: 5.0
- center: [-0.83, -3.76, 2.5]
  radius: 0.15
  length: 5.0
- center: [-2.29, -2.75, 1.89]
  radius: 0.09
  length: 3.38
  rpy_deg: [34.0, 0.0, -12.7]
- center: [2.12, -2.59, 3.15]
  radius: 0.09
  length: 2.89
  rpy_deg: [90.0, 0.0, -55.5]
