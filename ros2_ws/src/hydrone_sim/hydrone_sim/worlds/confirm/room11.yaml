# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room11
description: confirmation room 11 (seed [22000022, 31])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-2.5, -2.9, 2.7]
- [-3.5, -3.1, 0.9]
- [2.7, -0.3, 3.3]
- [1.5, -3.1, 1.9]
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
- center: [1.14, 1.75, 0.71]
  size: [0.9, 0.73, 1.42]
  rpy_deg: [0.0, 0.0, -126.6]
- center: [2.77, 0.4, 0.88]
  size: [1.01, 0.78, 1.75]
  rpy_deg: [0.0, 0.0, -155.4]
cylinders:
- center: [3.8, -0.55, 1.9]
  radius: 0.09
  length: 3.31
  rpy_deg: [29.1, 0.0, -0.6]
