# Defaults of the PDSAC actor node (ros2 run pdsac_actor actor --ros-args -p actor_id:=1 ...).
# The network size, n-step and gamma come from pdsac_learner.config (config/pdsac.yaml and its
# profile, what the learner uses), so actor and learner agree unless told otherwise.
/**:
  ros__parameters:
    actor_id: 1                 # 0 = the evaluation agent, 1..K-1 explore
    role: explore               # explore | evaluate (evaluate: deterministic, no transitions)
    profile: ""                 # pdsac.yaml profile (tuned | paper); "" = the default, tuned
    world: env1                 # hydrone_sim world name or path (must match the sim's)
    learner_domain: 10          # ROS_DOMAIN_ID of the learner (experience, weights, episodes)
    sim_domain_base: 11         # this actor's sim is on sim_domain_base + actor_id
    pdsac_config: ""            # path of a pdsac.yaml; "" = the installed one
    sim_config: ""              # path of a hydrone_sim sim.yaml; "" = the installed one
    batch_size: 50              # transitions per TransitionBatch and env (Ape-X local batches; n_envs N: N x 50)
    outbox_batches: 400         # batches kept while the learner is away; oldest dropped beyond
    eval_goals: targets         # evaluate role: targets (the world's 4 fixed ones) | training
    step_timeout: 5.0           # s to wait for a step's scan/odom/status before a new reset
    reset_timeout: 5.0          # s to wait for the sim's reset service
    max_backoff: 5.0            # s, cap of the retry backoff while the sim is away
    seed: 0                     # actor RNG seed is seed + actor_id (sim reseeded likewise)
    max_episodes: 0             # stop after this many episodes (0 = run until stopped)
    torch_threads: 1            # intra-op threads of the policy forward pass
    log_every: 30.0             # s between progress lines
    n_envs: 1                   # explore role: envs run at once through the sim's batch topics (the sim's n_envs must match)
    auth_key_file: ""           # shared key: sign experience, accept only signed weights; "" = $HYDRONE_AUTH_KEY_FILE or none
