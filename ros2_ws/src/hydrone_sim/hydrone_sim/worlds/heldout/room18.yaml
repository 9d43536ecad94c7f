# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room18
description: held-out room 18 (seed [22000022, 18])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [1.9, -2.3, 2.1]
- [-2.5, 3.1, 3.5]
- [-3.9, -3.5, 0.9]
- [2.1, 3.3, 1.5]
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
- center: [4.36, 2.67, 2.5]
  radius: 0.48
  length: 5.0
- center: [-3.98, 3.22, 2.19]
  radius: 0.1
  length: 3.34
  rpy_deg: [32.5, 0.0, 178.9]
- center: [-3.83, 0.81, 3.14]
  radius: 0.1
  length: 2.73
  rpy_deg: [90.0, 0.0, -173.9]
