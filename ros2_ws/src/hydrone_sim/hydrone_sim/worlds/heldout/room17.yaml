# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room17
description: held-out room 17 (seed [22000022, 17])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-0.7, -3.1, 1.7]
- [-2.1, 1.3, 1.7]
- [1.3, -3.3, 2.9]
- [-0.7, 2.5, 0.7]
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
- center: [-3.97, 1.6, 2.5]
  size: [0.66, 0.77, 5.0]
  rpy_deg: [0.0, 0.0, 97.9]
- center: [-2.15, -2.11, 0.65]
  size: [0.85, 0.82, 1.3]
  rpy_deg: [0.0, 0.0, -19.5]
- center: [-1.02, 0.19, 0.68]
  size: [1.15, 0.65, 1.36]
  rpy_deg: [0.0, 0.0, -91.0]
cylinders:
- center: [-3.58, -2.57, 2.5]
  radius: 0.51
  length: 5.0
