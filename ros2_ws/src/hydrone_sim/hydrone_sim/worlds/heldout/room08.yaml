# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room08
description: held-out room 8 (seed [22000022, 8])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-0.1, -3.3, 2.1]
- [-2.7, -3.1, 1.9]
- [-1.1, 0.7, 0.5]
- [-3.1, 3.3, 2.5]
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
- center: [0.64, 2.28, 2.5]
  size: [0.95, 0.77, 5.0]
  rpy_deg: [0.0, 0.0, 111.3]
- center: [0.32, 3.67, 3.77]
  size: [0.9, 0.93, 0.56]
  rpy_deg: [0.0, 0.0, -147.6]
cylinders:
- center: [1.33, 2.02, 2.5]
  radius: 0.15
  length: 5.0
- center: [3.38, -1.71, 2.26]
  radius: 0.11
  length: 3.4
  rpy_deg: [25.1, 0.0, -173.5]
