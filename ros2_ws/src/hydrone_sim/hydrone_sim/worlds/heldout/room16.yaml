# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room16
description: held-out room 16 (seed [22000022, 16])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-2.5, -3.7, 3.1]
- [-0.3, -2.3, 2.1]
- [-3.1, 3.9, 2.3]
- [-1.5, 2.5, 1.7]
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
- center: [1.75, -1.08, 3.74]
  size: [1.12, 0.99, 0.44]
  rpy_deg: [0.0, 0.0, 52.1]
cylinders:
- center: [2.48, -0.4, 1.83]
  radius: 0.08
  length: 3.3
  rpy_deg: [34.4, 0.0, -119.3]
- center: [2.92, 0.35, 2.21]
  radius: 0.1
  length: 3.62
  rpy_deg: [28.5, 0.0, 158.2]
- center: [-3.1, -0.58, 3.33]
  radius: 0.09
  length: 2.26
  rpy_deg: [90.0, 0.0, 36.1]
