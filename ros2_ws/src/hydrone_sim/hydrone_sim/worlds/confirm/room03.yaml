# Confirmation room, scored once per final method (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write-confirm
name: room03
description: confirmation room 3 (seed [22000022, 23])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-1.9, 1.5, 1.7]
- [-3.5, -3.9, 2.7]
- [3.5, 2.1, 1.9]
- [0.1, 2.1, 0.9]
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
- center: [-0.73, 0.76, 0.73]
  size: [0.96, 0.86, 1.46]
  rpy_deg: [0.0, 0.0, -148.1]
- center: [-0.38, -0.2, 3.83]
  size: [1.15, 0.83, 0.51]
  rpy_deg: [0.0, 0.0, -175.6]
cylinders:
- center: [2.46, 0.32, 2.5]
  radius: 0.16
  length: 5.0
- center: [-2.86, 2.44, 2.5]
  radius: 0.14
  length: 5.0
- center: [-0.63, -1.86, 2.5]
  radius: 0.15
  length: 5.0
- center: [-0.96, -0.93, 1.89]
  radius: 0.08
  length: 4.47
  rpy_deg: [20.1, 0.0, -159.1]
