# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room07
description: held-out room 7 (seed [22000022, 7])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [1.1, -0.5, 0.9]
- [-1.5, -2.5, 1.9]
- [-2.9, -3.9, 2.9]
- [-3.9, 1.3, 2.1]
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
- center: [1.43, -3.72, 3.75]
  size: [1.1, 0.73, 0.48]
  rpy_deg: [0.0, 0.0, -174.8]
cylinders:
- center: [1.82, -3.3, 2.5]
  radius: 0.31
  length: 5.0
- center: [3.3, 0.38, 2.5]
  radius: 0.57
  length: 5.0
- center: [-2.91, -0.04, 1.84]
  radius: 0.12
  length: 4.16
  rpy_deg: [38.7, 0.0, -135.3]
- center: [0.76, 2.63, 1.82]
  radius: 0.09
  length: 4.48
  rpy_deg: [25.7, 0.0, 19.0]
- center: [2.03, 4.35, 3.18]
  radius: 0.1
  length: 2.46
  rpy_deg: [90.0, 0.0, -94.2]
