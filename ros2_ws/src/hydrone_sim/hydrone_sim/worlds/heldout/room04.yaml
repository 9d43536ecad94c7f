# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room04
description: held-out room 4 (seed [22000022, 4])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-2.7, -2.3, 2.5]
- [-1.1, 3.9, 1.5]
- [2.7, -0.1, 1.5]
- [0.3, -3.3, 3.5]
walls:
- center: [5.0, 0.0, 2.5]
  size: [0.2, 10.2, 5.0]
- center: [-5.0, 0.0, 2.5]
  size: [0.2, 10.2, 5.0]
- center: [0.0, 5.0, 2.5]
  size: [10.2, 0.2, 5.0]
- center: [0.0, -5.0, 2.5]
  size: [10.2, 0.2, 5.0]
cylinders:
- center: [-1.4, -0.64, 2.5]
  radius: 0.48
  length: 5.0
- center: [3.41, 3.33, 2.5]
  radius: 0.11
  length: 5.0
- center: [1.61, 2.1, 2.5]
  radius: 0.2
  length: 5.0
- center: [-1.46, -4.28, 2.5]
  radius: 0.14
  length: 5.0
- center: [3.21, -3.98, 2.5]
  radius: 0.19
  length: 5.0
- center: [-3.44, -3.45, 3.26]
  radius: 0.11
  length: 2.08
  rpy_deg: [90.0, 0.0, -153.9]
