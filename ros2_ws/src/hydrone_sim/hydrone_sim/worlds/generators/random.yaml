# world:=random: the default generator spec (schema: hydrone_sim/generator.py). A room of the
# paper's size (env1.yaml's walls) with a random number of the obstacles env 2 and env 3 use.
# Lengths in m, angles in deg; each [lo, hi] is drawn uniformly (counts: integers, inclusive).
name: random
generator:
  start: {position: [0.0, 0.0, 2.5], yaw_deg: 0.0}        # env 1-3's start
  goal_region: {x: [-4.0, 4.0], y: [-4.0, 4.0], z: [0.5, 3.5]}   # env 2/3's goal region
  place_region: {x: [-4.4, 4.4], y: [-4.4, 4.4]}            # obstacle centres
  start_clearance: 1.0   # m: no obstacle comes closer to the start (0.65 m is a collision)
  path_clearance: 0.8    # m: flood-fill clearance on a 0.2 m grid, so a 0.1 m grid finds the
                         # same ways at >= 0.7 m (the check env 3's targets pass)
  goal_clearance: 0.8    # m: TaskConfig.goal_clearance's default; every such cell is reachable
  cell: 0.2              # m, flood-fill grid spacing
  n_targets: 4           # eval targets, as the paper's rooms have
  target_spacing: 2.0    # m from the start and from each other
  max_tries: 50          # rooms drawn before giving up
  obstacles:
    pillar:       {count: [0, 3], radius: [0.3, 0.6]}                    # env 2's pillars
    thin_bar:     {count: [0, 4], radius: [0.1, 0.2]}                    # env 3's thin pillars
    box:          {count: [0, 3], size: [0.4, 1.2]}                      # env 3's full-height boxes
    tilted_bar:   {count: [0, 2], radius: [0.08, 0.12], length: [3.0, 4.5], z: [1.8, 2.4],
                   tilt_deg: [20.0, 40.0]}
    overhead_bar: {count: [0, 1], radius: [0.08, 0.12], length: [2.0, 3.0], z: [3.0, 3.4]}
    low_block:    {count: [0, 2], size: [0.6, 1.2], height: [0.6, 2.0]}  # env 3's low block/wall
    hanging_box:  {count: [0, 1], size: [0.6, 1.2], height: [0.3, 0.6], bottom: [3.3, 3.6]}
