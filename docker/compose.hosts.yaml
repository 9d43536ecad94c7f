# Override for running the pairs on several machines: every container on its host's network, so
# DDS announces addresses that other hosts can reach (a bridge network's addresses are private to
# one host). Use with compose.yaml on each host and start only that host's services:
#   docker compose -f docker/compose.yaml -f docker/compose.hosts.yaml up learner sim_0 actor_0
#   ROS_STATIC_PEERS=HOST_A docker compose -f docker/compose.yaml -f docker/compose.hosts.yaml \
#     up sim_1 actor_1
services:
  learner:
    network_mode: host
  sim_0:
    network_mode: host
  actor_0:
    network_mode: host
  sim_1:
    network_mode: host
  actor_1:
    network_mode: host
