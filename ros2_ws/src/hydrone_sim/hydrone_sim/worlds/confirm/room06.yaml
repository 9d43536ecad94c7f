# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room06
description: confirmation room 6 (seed [22000022, 26])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [2.7, 0.3, 1.1]
- [-2.9, 0.5, 0.7]
- [2.9, 3.5, 1.1]
- [-1.3, -1.3, 1.3]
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
- center: [0.9, 3.86, 2.5]
  size: [1.01, 0.65, 5.0]
  rpy_deg: [0.0, 0.0, 61.3]
- center: [-3.71, 3.14, 2.5]
  size: [0.56, 1.02, 5.0]
  rpy_deg: [0.0, 0.0, 122.6]
- center: [0.18, -1.77, 0.34]
  size: [0.95, 0.89, 0.69]
  rpy_deg: [0.0, 0.0, -71.7]
- center: [-3.62, 2.35, 3.66]
  size: [0.62, 0.95, 0.34]
  rpy_deg: [0.0, 0.0, 134.3]
cylinders:
- center: [-1.52, 0.52, 2.5]
  radius: 0.44
  length: 5.0
- center: [-0.32, -2.3, 2.5]
  radius: 0.42
  length: 5.0
- center: [-0.41, -2.8, 2.5]
  radius: 0.48
  length: 5.0
- center: [-2.2, -2.58, 2.5]
  radius: 0.12
  length: 5.0
- center: [4.33, -1.49, 2.5]
  radius: 0.12
  length: 5.0
- center: [3.0, -0.86, 1.85]
  radius: 0.11
  length: 3.83
  rpy_deg: [37.7, 0.0, -175.7]
- center: [-1.98, 1.46, 2.13]
  radius: 0.09
  length: 4.24
  rpy_deg: [30.6, 0.0, -67.2]
