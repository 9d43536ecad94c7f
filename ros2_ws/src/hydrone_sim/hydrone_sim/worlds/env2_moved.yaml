# The paper's environment 2 with its four pillars moved (issue 22: "env 2 with its pillars
# moved"; for scoring only, docs/worlds.md). Derived from env2.yaml by hand: everything is
# env2's (start, goal region, the four eval targets, walls, pillar size) except the pillars'
# centres, each moved 0.75 m in its own direction, a quarter turn apart:
#   (2, 2) +x -> (2.75, 2.0)    (-2, 2) +y -> (-2.0, 2.75)
#   (-2, -2) -x -> (-2.75, -2.0)    (2, -2) -y -> (2.0, -2.75)
# The targets keep 2.0 m from the nearest pillar axis (1.4 m clearance) and stay reachable by
# the flood fill the tests apply to env2 (test_eval_targets_are_the_papers_clear_and_reachable).
name: env2_moved
description: env2 with each cylinder r 0.6 moved 0.75 m (to (2.75, 2), (-2, 2.75), (-2.75, -2), (2, -2.75)), full height
start: {position: [0.0, 0.0, 2.5], yaw_deg: 0.0}
goal_region: {x: [-4.0, 4.0], y: [-4.0, 4.0], z: [0.5, 3.5]}   # env2's
eval_targets:                # env2's (the paper's four)
  - [3.75, 3.75, 2.5]
  - [-3.75, 3.75, 2.5]
  - [-3.75, -3.75, 2.5]
  - [3.75, -3.75, 2.5]
walls:                       # env2's: 10 x 10 m room, walls 0.2 m thick, 5 m high, inner faces at +-4.9
  - {center: [5.0, 0.0, 2.5], size: [0.2, 10.2, 5.0]}
  - {center: [-5.0, 0.0, 2.5], size: [0.2, 10.2, 5.0]}
  - {center: [0.0, 5.0, 2.5], size: [10.2, 0.2, 5.0]}
  - {center: [0.0, -5.0, 2.5], size: [10.2, 0.2, 5.0]}
cylinders:                   # env2's pillars, each moved 0.75 m
  - {center: [2.75, 2.0, 2.5], radius: 0.6, length: 5.0}
  - {center: [-2.0, 2.75, 2.5], radius: 0.6, length: 5.0}
  - {center: [-2.75, -2.0, 2.5], radius: 0.6, length: 5.0}
  - {center: [2.0, -2.75, 2.5], radius: 0.6, length: 5.0}
