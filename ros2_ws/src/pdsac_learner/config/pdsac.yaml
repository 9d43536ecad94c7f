# Settings of the PDSAC learning core: the one source of every learner setting, read by
# pdsac_learner.config.load_config into a LearnerConfig (one typed field per key below, no
# defaults in Python; a key here that is no field, or a missing one, is an error) for
# train_local, the learner node, the actors and the benchmarks alike. The comments are the
# nodes' parameter descriptions. The values below are the paper's (REFERENCE.md section 3).
# `profiles.<name>` changes some of them: `paper` none, `tuned` (the default of every entry
# point: train_local, `make train`, the learner and actor nodes) the project's settings for
# short runs on 2 cores; how each was found is in docs/experiments.md. Then
# `presets.<method with - as _>` sets the keys of each method; -p / --set overrides win last.
/**:
  ros__parameters:
    method: pdsac-p                 # sac | sac-p | pdsac | pdsac-p (sets the three keys below)
    critic: categorical             # mlp (SAC) | categorical (C51 atoms, the paper) | quantile
    prioritized: true               # proportional PER (Schaul et al.)
    n_explorers: 4                  # exploring actors (the evaluator comes on top)

    # networks: 3 x 256 ReLU (paper; the authors' code used 2 x 256)
    actor_hidden: [256, 256, 256]   # policy MLP hidden layer widths (ReLU)
    critic_hidden: [256, 256, 256]  # each twin critic's hidden layer widths (ReLU)
    log_std_min: -5.0               # clamp of the Gaussian policy's log-std
    log_std_max: 2.0                # upper clamp of the log-std

    # SAC
    actor_lr: 0.0005                # Adam learning rate of the policy
    critic_lr: 0.0005               # Adam learning rate of the twin critics
    alpha_lr: 0.0005                # Adam learning rate of the log-temperature
    batch_size: 256                 # transitions per update
    gamma: 0.99                     # discount per control step (0.2 s)
    tau: 0.001                      # Polyak factor, applied every update
    init_alpha: 1.0                 # initial entropy temperature
    target_entropy_per_dim: -1.0    # target entropy = this * |A| (-3 for the drone)
    n_step: 1                       # 1..20, bootstrap gamma^k * (1 - terminated)
    mirror_augment: 0.0             # probability of a sample's left-right mirror image (not in
                                    # the paper; needs a task with a mirror: HydroneNav)
    critic_warmup: 0                # updates at the start of a run in which only the critics
                                    # learn, the policy and temperature held: for a policy that
                                    # starts trained (the learner's init_policy); 0 = off

    # distributional critics
    n_atoms: 51                     # categorical: atoms evenly spaced on [v_min, v_max]
    v_min: -20.0                    # categorical: lowest atom (return units)
    v_max: 200.0                    # categorical: highest atom (return units)
    n_quantiles: 51                 # quantile: quantiles per twin
    top_quantiles_to_drop: 0        # TQC truncation: drop this many of the 2*n_quantiles pooled
    huber_kappa: 1.0                # quantile: Huber threshold of the quantile loss (return units)

    # replay
    replay_capacity: 1000000        # transitions kept (oldest overwritten)
    per_alpha: 0.6                  # PER priority exponent (0 = uniform)
    per_beta0: 0.4                  # annealed linearly to 1.0 over max_updates
    per_eps: 0.0001                 # PER: added to |TD error| so no priority is 0

    # schedule (learner node and train_local)
    max_updates: 500000             # learner updates of the run
    replay_ratio: 1.0               # learner updates per inserted transition
    explorer_steps_per_update: 0.0  # > 0: each explorer waits while it is this many env steps
                                    # per learner update ahead, and the learner's ratio becomes
                                    # 1 / (explorers x this), replacing replay_ratio: K explorers
                                    # give K x as much data per update, as the paper's real-time
                                    # Gazebos did (pdsac_actor.pacing); 0 = off
    min_replay: 5000                # transitions stored before the first update
    torch_threads: 1                # best on 2 shared cores: 2 threads collapse under load (bench)
    precision: fp32                 # fp32 | bf16 | auto: bf16 = CPU autocast of the networks'
                                    # matrix products (fp32 weights, optimizer, losses); auto =
                                    # bf16 only on a CPU with AMX / AVX-512-bf16 (else emulated:
                                    # far slower, make bench-learner)
    compile: false                  # torch.compile the update's losses (about a minute of
                                    # compiling at the first update; eager fallback, one log line)
    seed: 0                         # RNG seed of torch, numpy, the replay and the env

    # train_local
    env: HydroneNav-v0              # any gymnasium id; HydroneNav-v0 gets world=<world>
    world: env1                     # hydrone_sim world name or path
    max_episode_steps: 0            # 0: the env's own time limit
    checkpoint_every: 10000         # updates between checkpoints (0: only at the end)

    profiles:
      paper: {}
      tuned:
        actor_hidden: [256, 256]    # the authors' code size: ~1.5x the update rate of 3 x 256
        critic_hidden: [256, 256]
        n_step: 10                  # n-step returns, gamma^k bootstrap
        init_alpha: 0.05            # temperature start
        tau: 0.005                  # Polyak factor per update
        gamma: 0.995                # discount per control step (0.2 s)
        mirror_augment: 0.5         # probability of a sample's left-right mirror image
        replay_ratio: 0.25          # learner updates per inserted transition
        min_replay: 2000            # transitions stored before the first update

    presets:
      sac: {critic: mlp, prioritized: false, n_explorers: 1}
      sac_p: {critic: mlp, prioritized: true, n_explorers: 1}
      pdsac: {critic: categorical, prioritized: false, n_explorers: 4}
      pdsac_p: {critic: categorical, prioritized: true, n_explorers: 4}
