# Per-step status of the simulator, published with the same stamp as the scan and odometry of
# that step, so a lockstep client can match the three.

std_msgs/Header header        # stamp: simulated time; frame_id: "odom"
uint64 episode                # reset counter of the sim
uint32 step                   # control steps since the last reset (0 right after a reset)
bool in_contact               # the drone's body touches an obstacle or wall
geometry_msgs/Point goal      # m, current goal in the odom frame
