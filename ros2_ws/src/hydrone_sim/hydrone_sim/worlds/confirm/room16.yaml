# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room16
description: confirmation room 16 (seed [22000022, 36])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [2.3, -3.7, 2.5]
- [2.5, 2.3, 3.1]
- [3.9, -2.5, 3.3]
- [-1.5, -1.5, 3.3]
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
- center: [2.99, 0.09, 2.5]
  size: [0.78, 0.52, 5.0]
  rpy_deg: [0.0, 0.0, 64.4]
- center: [0.28, -2.89, 2.5]
  size: [1.1, 1.17, 5.0]
  rpy_deg: [0.0, 0.0, 141.9]
- center: [-4.29, -0.75, 2.5]
  size: [1.13, 0.58, 5.0]
  rpy_deg: [0.0, 0.0, -37.3]
- center: [-1.94, 2.35, 0.54]
  size: [0.94, 1.12, 1.07]
  rpy_deg: [0.0, 0.0, -154.9]
- center: [1.79, -2.24, 3.72]
  size: [0.94, 0.82, 0.56]
  rpy_deg: [0.0, 0.0, 74.5]
cylinders:
- center: [-3.47, -1.54, 2.05]
  radius: 0.11
  length: 4.49
  rpy_deg: [24.5, 0.0, -114.4]
- center: [-0.41, 3.37, 1.96]
  radius: 0.08
  length: 3.82
  rpy_deg: [24.2, 0.0, 24.2]
- center: [2.77, -0.29, 3.32]
  radius: 0.09
  length: 2.83
  rpy_deg: [90.0, 0.0, 27.3]
