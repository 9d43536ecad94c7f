# The state of all N envs of a sim node after one CommandBatch (/hydrone/batch/state, reliable):
# stepped envs at their new step, reset envs at step 0. One stamp for the whole batch.
# Arrays are flat and row-major; values are exactly the core's (ranges float32 as LaserScan,
# poses float64 as nav_msgs/Odometry), so a client's NavTask computes the in-process numbers.

std_msgs/Header header        # stamp: simulated time of this step; frame_id: odom frame
uint64 sequence               # the sequence of the CommandBatch this answers
string error                  # empty, or why the command batch was refused (then no env moved
                              #    and every array below is empty)
uint32 n_envs                 # N
uint32 n_ranges               # R: beams per env (n_beams, + up/down with vertical_rangefinders)
float32[] ranges              # N*R m, lidar per env (beam order as LaserScan), +inf = no return
float64[] positions           # N*3 m, x y z of base_link in the odom frame
float64[] quaternions         # N*4 orientation x y z w in the odom frame
uint8[] in_contact            # N, 1 = the body touched an obstacle or wall during this step
uint32[] step                 # N, control steps since each env's last reset (0 = just reset)
uint64[] episode              # N, reset counter of each env
float64[] goals               # N*3 m, each env's current goal in the odom frame
