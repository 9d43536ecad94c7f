# Statistics of one finished episode, published by every actor (the evaluator's are the
# training curve of the paper's Fig. 3).

uint8 OUTCOME_ARRIVED=1       # within the arrival radius of the goal
uint8 OUTCOME_COLLISION=2     # collision rule or contact
uint8 OUTCOME_TIMEOUT=3       # step limit reached (truncation)
uint8 OUTCOME_ABORTED=4       # episode cut short (sim lost, shutdown)

builtin_interfaces/Time stamp # wall time when the episode ended
uint32 actor_id
string role                   # "explore" or "evaluate"
uint64 policy_version         # weights used for the episode (the last ones, if they changed)
uint64 episode                # per-actor episode counter, starts at 0
float32 episode_return        # undiscounted sum of task rewards
uint32 steps                  # control steps taken
uint8 outcome                 # one of OUTCOME_*
float32 final_distance        # m, distance to the goal at the last step
float32 duration              # s of simulated time
geometry_msgs/Point goal      # m, in the odom frame

# Authentication (pdsac_learner.auth; all zero / empty when the graph runs without a key):
# (actor_id, actor_session, episode) is unique; the learner drops replays.
uint64 auth_nonce             # the learner's run nonce (from PolicyWeights) the message is signed for
uint64 actor_session          # random per actor process
uint8[] signature             # HMAC-SHA256 of the content and the fields above; empty = unsigned
