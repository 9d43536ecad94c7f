# Node-only parameters of the PDSAC learner node (ros2 run pdsac_learner learner). The learning
# settings (method, networks, replay, max_updates, replay_ratio, min_replay, ...) are those of
# config/pdsac.yaml, declared as parameters too; -p overrides either.
/**:
  ros__parameters:
    run_dir: runs/learner       # checkpoints/, metrics.csv, episodes.csv, tb/ go here
    learner_domain: -1          # ROS_DOMAIN_ID of the learner graph; -1 = the environment's
    resume: false               # continue from the latest checkpoint in run_dir
    weights_every: 100          # updates between PolicyWeights publications (the paper: 100)
    keep_checkpoints: 3         # newest checkpoint files kept in run_dir/checkpoints
    n_actors: 0                 # actors 0..n_actors-1 are known (0 = n_explorers + 1)
    sim_config: ""              # hydrone_sim sim.yaml for the task bounds; "" = installed
    log_every: 10.0             # s between console progress lines / metrics.csv rows
    max_batch_rows: 4096        # larger TransitionBatch messages are rejected
    final_eval_episodes: 20     # after max_updates: evaluator episodes of the final policy
    final_eval_timeout: 300.0   # s to wait for them (then report what arrived)
    auth_key_file: ""           # shared key: sign weights, accept only signed experience; "" = $HYDRONE_AUTH_KEY_FILE or none

    # --- learning settings of the distributed graph: pdsac.yaml keys set here apply to every
    # method run through this node (and the actors read them too); -p still overrides. Chosen
    # for the 20-minute main job on 2 cores (scripts/train.sh); the method presets stay as is.
    actor_hidden: [256, 256]    # the authors' code size; ~1.5x the update rate of 3 x 256
    critic_hidden: [256, 256]   # the authors' code size
    n_step: 10                  # n-step returns (gamma^k bootstrap; the authors stored 5):
                                # env 2 went from 75 % at best to 100 % from 70k updates
    init_alpha: 0.05            # temperature start: at 1.0 the entropy bonus (~2/step) swamps
                                # the sparse 200 / -20 rewards for the first ~5k updates
    tau: 0.005                  # Polyak factor (standard SAC; 0.001 is slow for a short run)
    gamma: 0.995                # discount: at 0.99 a goal 250 steps away is worth 200 x 0.08
                                # and the critic's Q from env 2's start was flat
    mirror_augment: 0.5         # left-right mirror images (NavTask.mirror()): env 2 went
                                # from 50 % (one turning side) to 75 % with it
    replay_ratio: 0.25          # updates per inserted transition (4 env steps per update)
    min_replay: 2000            # transitions before the first update
