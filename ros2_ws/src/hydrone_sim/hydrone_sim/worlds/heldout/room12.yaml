# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room12
description: held-out room 12 (seed [22000022, 12])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-0.7, 1.7, 1.7]
- [2.3, -3.5, 2.1]
- [-0.1, 3.7, 1.1]
- [2.1, -1.7, 3.1]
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
- center: [-1.82, -2.5, 2.5]
  size: [0.43, 0.45, 5.0]
  rpy_deg: [0.0, 0.0, 142.2]
- center: [-2.0, 0.93, 2.5]
  size: [0.76, 0.64, 5.0]
  rpy_deg: [0.0, 0.0, -39.6]
- center: [0.02, -2.87, 0.66]
  size: [0.78, 0.71, 1.32]
  rpy_deg: [0.0, 0.0, -152.4]
- center: [-2.45, -2.68, 3.63]
  size: [1.04, 0.75, 0.38]
  rpy_deg: [0.0, 0.0, -8.6]
cylinders:
- center: [-2.87, -2.04, 2.5]
  radius: 0.47
  length: 5.0
- center: [-3.62, 2.66, 2.5]
  radius: 0.13
  length: 5.0
- center: [-4.26, -3.03, 2.5]
  radius: 0.15
  length: 5.0
- center: [2.5, 3.43, 2.5]
  radius: 0.16
  length: 5.0
- center: [-3.41, 1.66, 2.5]
  radius: 0.18
  length: 5.0
- center: [2.91, -2.39, 1.88]
  radius: 0.08
  length: 4.1
  rpy_deg: [25.8, 0.0, -43.5]
- center: [0.63, -1.24, 2.12]
  radius: 0.09
  length: 3.47
  rpy_deg: [22.1, 0.0, 38.0]
- center: [-2.27, -4.16, 3.35]
  radius: 0.08
  length: 2.17
  rpy_deg: [90.0, 0.0, 128.8]
