# Held-out room, for scoring only (docs/worlds.md); regenerate: python -m hydrone_sim.heldout write
name: room05
description: held-out room 5 (seed [22000022, 5])
start:
  position: [0.0, 0.0, 2.5]
  yaw_deg: 0.0
goal_region:
  x: [-4.0, 4.0]
  y: [-4.0, 4.0]
  z: [0.5, 3.5]
eval_targets:
- [2.9, 3.7, 1.9]
- [-0.5, -0.7, 0.5]
- [2.1, -0.3, 0.9]
- [-3.5, 0.9, 0.9]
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
- center: [1.31, 3.59, 2.5]
  size: [0.55, 0.98, 5.0]
  rpy_deg: [0.0, 0.0, -29.7]
- center: [0.1, -3.73, 0.96]
  size: [0.7, 1.18, 1.92]
  rpy_deg: [0.0, 0.0, -33.7]
- center: [-0.61, -3.74, 0.41]
  size: [0.61, 0.87, 0.81]
  rpy_deg: [0.0, 0.0, 135.5]
- center: [1.85, 1.99, 3.77]
  size: [0.86, 1.09, 0.37]
  rpy_deg: [0.0, 0.0, 149.2]
cylinders:
- center: [-2.62, 2.16, 2.5]
  radius: 0.19
  length: 5.0
- center: [1.57, -2.73, 2.29]
  radius: 0.1
  length: 3.41
  rpy_deg: [36.5, 0.0, 86.3]
- center: [-2.17, 0.91, 1.98]
  radius: 0.09
  length: 3.55
  rpy_deg: [30.4, 0.0, -140.6]
- center: [3.55, -3.62, 3.06]
  radius: 0.11
  length: 2.11
  rpy_deg: [90.0, 0.0, -84.8]
