# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room02
description: held-out room 2 (seed [22000022, 2])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [0.9, -2.3, 2.7]
- [-2.3, -1.7, 2.1]
- [2.7, -3.5, 1.3]
- [-3.7, 1.5, 0.7]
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
- center: [4.14, 4.12, 2.5]
  size: [1.11, 0.63, 5.0]
  rpy_deg: [0.0, 0.0, -80.9]
- center: [2.35, 3.92, 0.44]
  size: [0.95, 0.77, 0.88]
  rpy_deg: [0.0, 0.0, 52.4]
- center: [-1.08, -2.65, 3.54]
  size: [0.97, 1.2, 0.34]
  rpy_deg: [0.0, 0.0, 52.4]
cylinders:
- center: [-0.66, 4.04, 2.5]
  radius: 0.57
  length: 5.0
- center: [4.11, -1.98, 2.5]
  radius: 0.52
  length: 5.0
- center: [-1.45, -0.45, 2.5]
  radius: 0.16
  length: 5.0
- center: [-2.7, 1.59, 2.5]
  radius: 0.14
  length: 5.0
- center: [3.26, 3.6, 2.5]
  radius: 0.14
  length: 5.0
- center: [1.33, 0.79, 2.23]
  radius: 0.09
  length: 4.38
  rpy_deg: [29.5, 0.0, 121.2]
- center: [3.05, -2.23, 2.01]
  radius: 0.1
  length: 3.32
  rpy_deg: [36.5, 0.0, -91.3]
- center: [3.86, 2.59, 3.26]
  radius: 0.11
  length: 2.42
  rpy_deg: [90.0, 0.0, -99.1]
