# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room09
description: confirmation room 9 (seed [22000022, 29])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-0.1, -2.9, 1.3]
- [3.3, 0.1, 2.7]
- [0.9, 3.9, 1.1]
- [3.3, -3.7, 0.9]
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
- center: [-3.19, -1.1, 2.5]
  size: [0.4, 1.05, 5.0]
  rpy_deg: [0.0, 0.0, 151.8]
- center: [-0.79, 4.3, 2.5]
  size: [0.48, 1.05, 5.0]
  rpy_deg: [0.0, 0.0, 171.4]
- center: [-3.92, -3.92, 0.62]
  size: [0.71, 1.19, 1.24]
  rpy_deg: [0.0, 0.0, -162.4]
- center: [-3.65, 2.3, 3.7]
  size: [1.04, 0.95, 0.56]
  rpy_deg: [0.0, 0.0, -13.6]
cylinders:
- center: [-2.98, 3.77, 2.5]
  radius: 0.49
  length: 5.0
- center: [-0.23, -2.01, 1.81]
  radius: 0.08
  length: 3.75
  rpy_deg: [30.8, 0.0, -49.3]
- center: [-0.75, 3.51, 3.15]
  radius: 0.09
  length: 2.51
  rpy_deg: [90.0, 0.0, -64.8]
