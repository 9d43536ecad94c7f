# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room02
description: confirmation room 2 (seed [22000022, 22])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-1.7, -2.9, 1.5]
- [3.7, 0.5, 0.9]
- [1.5, -2.7, 2.7]
- [1.9, 3.3, 3.1]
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
- center: [3.12, 2.23, 2.5]
  size: [0.89, 1.14, 5.0]
  rpy_deg: [0.0, 0.0, -29.5]
- center: [-3.63, -3.34, 2.5]
  size: [0.84, 0.73, 5.0]
  rpy_deg: [0.0, 0.0, -51.2]
- center: [-3.93, 3.14, 2.5]
  size: [1.05, 0.53, 5.0]
  rpy_deg: [0.0, 0.0, 148.5]
- center: [3.92, 0.23, 3.79]
  size: [1.18, 1.05, 0.47]
  rpy_deg: [0.0, 0.0, 25.3]
cylinders:
- center: [3.49, -0.99, 2.12]
  radius: 0.09
  length: 3.07
  rpy_deg: [32.9, 0.0, -109.1]
- center: [3.92, -0.97, 2.3]
  radius: 0.12
  length: 3.58
  rpy_deg: [37.4, 0.0, -74.8]
