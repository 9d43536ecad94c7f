# One lockstep command for all N envs of a sim node (/hydrone/batch/cmd, reliable): every env
# either steps one control period with its velocity command or, when flagged, is reset. The sim
# answers with exactly one StateBatch carrying the same sequence.
# N = n_envs of the sim; arrays are flat and row-major (numpy (N, 3) -> 3*N values).

uint64 sequence               # client's counter, echoed by the StateBatch that answers
uint32 n_envs                 # N; a batch whose N or array lengths differ from the sim's is
                              #    refused (counted, StateBatch.error says why, nothing moves)
float64[] cmd                 # N*3 body-frame velocity per env: linear_x m/s, angular_z rad/s,
                              #    linear_z m/s (a batch with a value beyond the limits,
                              #    NaN or inf is refused); ignored where reset = 1.
                              #    float64, as geometry_msgs/Twist: the ROS path stays bit-identical
                              #    to the in-process env
uint8[] reset                 # N flags: 1 = reset this env instead of stepping it (world start or
                              #    a random training start, as /hydrone/reset without use_start)
uint8[] use_goal              # N flags or empty: 1 = the reset of that env uses goal below
                              #    (empty or 0: the sim samples a training goal)
float64[] goal                # N*3 m in the odom frame, or empty; read only where use_goal = 1
                              #    (outside the world's extent: refused)
bool use_seed                 # true: every env reset in this batch first reseeds its stream
int64 seed                    #    from this seed (env i: hydrone_sim.vector.env_seed(seed, i))
