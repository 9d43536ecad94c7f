# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room03
description: held-out room 3 (seed [22000022, 3])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [2.9, 0.3, 0.9]
- [-2.1, -2.5, 1.7]
- [0.9, -3.5, 1.3]
- [-3.9, 0.7, 2.9]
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
- center: [-0.12, 3.32, 0.48]
  size: [0.98, 1.15, 0.97]
  rpy_deg: [0.0, 0.0, 104.1]
- center: [-3.16, -4.05, 3.79]
  size: [0.86, 0.75, 0.41]
  rpy_deg: [0.0, 0.0, 155.8]
cylinders:
- center: [-4.25, 3.66, 2.5]
  radius: 0.37
  length: 5.0
- center: [1.02, 1.11, 2.5]
  radius: 0.18
  length: 5.0
- center: [-0.21, 1.46, 2.5]
  radius: 0.12
  length: 5.0
- center: [-2.53, -0.8, 2.5]
  radius: 0.19
  length: 5.0
- center: [1.53, 2.82, 2.37]
  radius: 0.12
  length: 3.02
  rpy_deg: [39.5, 0.0, -3.3]
- center: [-2.35, 2.73, 1.97]
  radius: 0.11
  length: 4.15
  rpy_deg: [26.0, 0.0, -124.4]
- center: [4.23, -3.95, 3.23]
  radius: 0.09
  length: 2.97
  rpy_deg: [90.0, 0.0, 66.8]
