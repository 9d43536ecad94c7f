# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room12
description: confirmation room 12 (seed [22000022, 32])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-2.1, -1.9, 2.1]
- [-2.5, 3.5, 1.1]
- [-3.3, -3.7, 3.1]
- [-3.7, -0.7, 1.9]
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
- center: [-3.1, 0.46, 2.5]
  size: [0.45, 0.59, 5.0]
  rpy_deg: [0.0, 0.0, 32.7]
- center: [1.56, -1.28, 2.5]
  size: [0.68, 0.56, 5.0]
  rpy_deg: [0.0, 0.0, -132.3]
- center: [3.09, -3.48, 2.5]
  size: [0.71, 0.72, 5.0]
  rpy_deg: [0.0, 0.0, 67.0]
- center: [3.02, 2.61, 0.51]
  size: [0.74, 0.63, 1.01]
  rpy_deg: [0.0, 0.0, -14.9]
cylinders:
- center: [-1.01, -4.31, 2.5]
  radius: 0.34
  length: 5.0
- center: [4.31, -0.17, 2.5]
  radius: 0.16
  length: 5.0
- center: [2.78, -3.68, 2.5]
  radius: 0.12
  length: 5.0
- center: [0.35, 3.2, 2.5]
  radius: 0.11
  length: 5.0
- center: [1.72, -1.81, 3.06]
  radius: 0.08
  length: 2.93
  rpy_deg: [90.0, 0.0, 167.5]
