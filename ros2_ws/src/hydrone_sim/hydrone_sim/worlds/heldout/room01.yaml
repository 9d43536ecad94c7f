# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room01
description: held-out room 1 (seed [22000022, 1])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [-2.1, -0.3, 1.3]
- [-2.9, -3.9, 2.3]
- [3.7, 1.1, 3.1]
- [3.7, 3.7, 3.5]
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
- center: [2.14, 3.18, 0.59]
  size: [0.93, 0.69, 1.18]
  rpy_deg: [0.0, 0.0, 12.9]
- center: [1.74, -1.01, 0.73]
  size: [1.15, 0.71, 1.46]
  rpy_deg: [0.0, 0.0, 165.4]
- center: [-1.86, 3.15, 3.64]
  size: [0.69, 0.9, 0.38]
  rpy_deg: [0.0, 0.0, -139.7]
cylinders:
- center: [0.44, 2.1, 2.5]
  radius: 0.59
  length: 5.0
- center: [2.87, -3.61, 2.5]
  radius: 0.55
  length: 5.0
- center: [-2.49, -2.95, 2.5]
  radius: 0.18
  length: 5.0
- center: [1.98, 0.62, 2.09]
  radius: 0.11
  length: 3.08
  rpy_deg: [20.5, 0.0, 59.5]
- center: [1.38, -2.73, 2.25]
  radius: 0.11
  length: 4.49
  rpy_deg: [26.2, 0.0, -141.1]
- center: [0.06, 2.42, 3.37]
  radius: 0.12
  length: 2.48
  rpy_deg: [90.0, 0.0, 73.0]
