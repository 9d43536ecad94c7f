# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room00
description: confirmation room 0 (seed [22000022, 20])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-2.1, 0.9, 1.7]
- [2.7, -1.9, 2.9]
- [-2.3, 3.3, 0.5]
- [-1.9, -0.9, 3.5]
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
- center: [0.32, -1.12, 0.56]
  size: [1.18, 1.18, 1.12]
  rpy_deg: [0.0, 0.0, -151.7]
- center: [2.19, 0.3, 0.82]
  size: [1.02, 0.91, 1.64]
  rpy_deg: [0.0, 0.0, 91.6]
cylinders:
- center: [-0.1, -3.5, 2.29]
  radius: 0.1
  length: 4.09
  rpy_deg: [28.6, 0.0, -53.1]
