# A batch of n-step transitions sent by one exploring actor to the learner.
# N = batch_size transitions, D = obs_dim, A = act_dim. Arrays are flat and row-major so a
# numpy array of shape (N, D) maps to obs without per-element conversion (array.array('f')).

std_msgs/Header header        # stamp: wall time of sending; frame_id unused
uint32 actor_id               # id of the actor that produced the batch (1..K-1 explore)
uint64 policy_version         # version of the PolicyWeights that chose these actions (0 = random)
uint64 sequence               # per-actor batch counter, starts at 0; a gap means dropped batches
uint32 batch_size             # N
uint32 obs_dim                # D
uint32 act_dim                # A

float32[] obs                 # N*D, observation at time t
float32[] actions             # N*A, action at time t, in [-1, 1] (tanh space, before scaling)
float32[] rewards             # N, discounted n-step reward sum  r_t + g r_{t+1} + ... + g^(k-1) r_{t+k-1}
float32[] next_obs            # N*D, observation at time t+k (the bootstrap state)
uint8[] n_steps               # N, k: steps summed in rewards (1..n; fewer at an episode end)
uint8[] terminated            # N, 1 when the episode terminated inside the k steps (no bootstrap);
                              #    0 otherwise, including time-limit truncation (bootstrap)
float32[] priorities          # N initial priorities, or empty: the learner then uses its maximum

# Authentication (pdsac_learner.auth; all zero / empty when the graph runs without a key):
uint64 auth_nonce             # the learner's run nonce (from PolicyWeights) the batch is signed for
uint64 actor_session          # random per actor process: (actor_id, actor_session, sequence) is unique
uint8[] signature             # HMAC-SHA256 of the content and the fields above; empty = unsigned
