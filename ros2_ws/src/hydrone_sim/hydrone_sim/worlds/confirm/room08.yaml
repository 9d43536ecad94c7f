# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room08
description: confirmation room 8 (seed [22000022, 28])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [2.3, -0.1, 2.3]
- [1.1, -3.3, 1.7]
- [3.5, -3.3, 0.5]
- [2.5, 2.5, 2.1]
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
- center: [-3.4, -3.98, 2.5]
  size: [0.9, 0.98, 5.0]
  rpy_deg: [0.0, 0.0, 52.6]
- center: [3.91, 3.73, 0.57]
  size: [0.83, 0.95, 1.14]
  rpy_deg: [0.0, 0.0, -120.7]
- center: [-3.56, -0.0, 0.49]
  size: [0.85, 0.62, 0.98]
  rpy_deg: [0.0, 0.0, -35.3]
- center: [3.12, 2.92, 3.7]
  size: [0.97, 0.63, 0.44]
  rpy_deg: [0.0, 0.0, 24.8]
cylinders:
- center: [-2.24, -1.22, 2.5]
  radius: 0.5
  length: 5.0
- center: [-2.42, 3.44, 2.5]
  radius: 0.46
  length: 5.0
- center: [2.25, -3.68, 2.35]
  radius: 0.1
  length: 4.43
  rpy_deg: [38.6, 0.0, 4.4]
- center: [-3.83, 2.42, 3.02]
  radius: 0.09
  length: 2.55
  rpy_deg: [90.0, 0.0, -107.4]
