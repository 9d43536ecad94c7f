# Defaults of the Hydrone simulator and the paper's task (hydrone_sim.config.SimConfig and
# TaskConfig, which document each field). ROS parameter-file format, so the sim node takes this
# file as --params-file; the ROS-free core reads it with hydrone_sim.config.load_sim_params.
/**:
  ros__parameters:
    # --- simulator (SimConfig) ---
    world: env1                # or random / a generator spec file (docs/worlds.md)
    world_every: 1             # episodes per generated room (world: random only)
    control_period: 0.2        # s of simulated time per control step
    max_substep: 0.1           # m between contact checks
    max_linear: 0.25           # m/s
    max_angular: 0.1           # rad/s
    max_vertical: 0.25         # m/s
    response_lag: 0.0          # s, first-order time constant (0: instantaneous)
    cmd_noise: 0.0             # std as a fraction of each limit
    drone_radius: 0.25         # m
    drone_height: 0.2          # m
    n_beams: 23
    fov: 6.283185307179586     # rad (360 deg)
    range_min: 0.5             # m
    range_max: 10.0            # m
    lidar_noise: 0.0           # m, std of Gaussian noise on finite returns
    lidar_dropout: 0.0         # fraction of beams that read +inf, drawn per scan
    # Domain randomisation (off): per episode, fixed value + uniform(0, randomize_*), drawn
    # from the reset's seed (DroneSim.reseed), so the same seed gives the same drone.
    randomize_lidar_noise: 0.0     # m, extra lidar_noise, up to this
    randomize_lidar_dropout: 0.0   # extra lidar_dropout fraction, up to this
    randomize_cmd_noise: 0.0       # extra cmd_noise (fraction of each limit), up to this
    randomize_response_lag: 0.0    # s, extra response_lag, up to this
    randomize_drone_size: 0.0      # drone_radius and drone_height x uniform(1 - this, 1 + this)
    vertical_rangefinders: false
    # --- task (TaskConfig) ---
    arrival_radius: 0.85       # m
    collision_range: 0.65      # m
    z_min: 0.2                 # m
    z_max: 4.0                 # m
    arrival_reward: 200.0
    collision_reward: -20.0
    step_reward: 0.0
    max_steps: 500
    shaping: 0.0               # off in every reported number
    include_prev_action: false
    observe_altitude: false    # not in the paper: (z - z_min) / (z_max - z_min) joins the input
    scan_history: 1            # scans in the input, newest first; 1: the paper's (not in it: > 1)
    scan_grid: 0               # cells per side of a scan-outline clearance grid in the input; 0: off
    scan_grid_extent: 1.5      # m, the grid spans +-this around the drone (body frame)
    scan_grid_range: 0.6       # m, a clearance of this or more reads 1 (free)
    clearance_penalty: 0.0     # per step and m inside clearance_margin; off in every reported number
    clearance_margin: 1.0      # m, nearest horizontal return below this costs clearance_penalty
    goal_clearance: 0.8        # m
    min_goal_distance: 1.0     # m
    # Not in the paper (every episode of its code starts at the world's start): half of the
    # training episodes start at a random pose, so goals behind obstacles are common. Without
    # it PDSAC-P never learned env2's corner targets, which lie straight behind the pillars.
    random_start: 0.5
    # Not in the paper either: random starts lie within this distance (m) of the episode's goal,
    # a reverse curriculum (0: anywhere in the goal region). With it PDSAC-P reached one of
    # env2's corner targets (25 %) and env3's goals more often; without it, none.
    start_radius: 3.0
    # Not in the paper: with this probability a random-start episode's start reaches its goal
    # only through a way narrower than narrow_width (m; 0.7 m at least everywhere): a curriculum
    # of the narrow ways the generated rooms' held-out episodes fail on (0: off).
    narrow_fraction: 0.0
    narrow_width: 1.1
