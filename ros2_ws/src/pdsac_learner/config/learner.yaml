# Node-only parameters of the PDSAC learner node (ros2 run pdsac_learner learner). The learning
# settings (method, profile, networks, replay, max_updates, replay_ratio, min_replay, ...) are
# those of config/pdsac.yaml with its `tuned` profile (pdsac_learner.config), declared as
# parameters too; -p overrides either (-p profile:=paper for the paper's settings). The node
# joins one ROS domain: that of its ROS_DOMAIN_ID environment variable.
/**:
  ros__parameters:
    run_dir: runs/learner       # checkpoints/, metrics.csv, episodes.csv, tb/ go here
    resume: false               # continue from the latest checkpoint in run_dir
    init_policy: ""             # a checkpoint whose policy starts a new run (e.g. imitation's); its critics, temperature and counters are not taken; "" = none
    weights_every: 100          # updates between PolicyWeights publications (the paper: 100)
    keep_checkpoints: 3         # newest checkpoint files kept in run_dir/checkpoints
    n_actors: 0                 # actors 0..n_actors-1 are known (0 = n_explorers + 1)
    sim_config: ""              # hydrone_sim sim.yaml for the task bounds; "" = installed
    log_every: 10.0             # s between console progress lines / metrics.csv rows
    max_batch_rows: 4096        # larger TransitionBatch messages are rejected
    final_eval_episodes: 20     # after max_updates: evaluator episodes of the final policy
    final_eval_timeout: 300.0   # s to wait for them (then report what arrived)
    auth_key_file: ""           # shared key: sign weights, accept only signed experience; "" = $HYDRONE_AUTH_KEY_FILE or none

