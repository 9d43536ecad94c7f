# Defaults of `evaluate` (pdsac_learner.evaluate reads this file for both its CLI and its ROS
# parameters; pass another with --config or --ros-args --params-file). The paper's protocol:
# the world's four fixed targets, 25 trials each, deterministic policy, reward 200 / -20 / 0.
/**:
  ros__parameters:
    checkpoint: ""              # learner checkpoint to evaluate (required)
    world: env1                 # env1 | env2 | env3 | path to a world YAML
    backend: inprocess          # inprocess (pybullet in this process) | ros (a sim node)
    trials_per_target: 25       # the paper: 25 per target, 4 targets = 100 trials
    targets: ""                 # YAML/CSV file of targets [[x, y, z], ...]; "": the world's four
    seed: 0                     # per-trial seeds are derived from it (same for both back ends)
    out: ""                     # output folder; "": <checkpoint folder>/eval
    bag: false                  # also write a rosbag2 (mcap) of the evaluation episodes
    plot: true                  # also draw the trajectories (PNG + PDF)
    video: false                # also render video_<world>_target<i>.mp4 (pybullet, headless)
    ros_domain: -1              # ros back end: the sim's ROS_DOMAIN_ID; -1 picks a free one
    sim_timeout: 10.0           # s to wait for the sim node's reply to a reset or a command
    sim_params: ""              # simulator settings for both back ends: "lidar_noise:=0.02 ..."
    sim_config: ""              # the run's settings; "": <run>/sim_params.yaml next to checkpoints/
    protocol: paper             # paper (the 4 targets above) | navigation (the world's 100 episodes)
    robustness: false           # true: lidar noise 0.02 m on every trial of the protocol
    episodes: ""                # navigation: episode file; "": the world's packaged one
