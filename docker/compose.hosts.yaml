# Override for running the pairs on several machines: every container on its host's network, so
# DDS announces addresses that other hosts can reach (a bridge network's addresses are private to
# one host). Use with compose.yaml on each host and start only that host's services:
#   docker compose -f docker/compose.yaml -f docker/compose.hosts.yaml up learner sim_0 actor_0
#   ROS_STATIC_PEERS=HOST_A docker compose -f docker/compose.yaml -f docker/compose.hosts.yaml \
#     up sim_1 actor_1
# Across hosts the learner domain is reachable by anyone on the network, so the learner and the
# actors sign what they send (pdsac_learner.auth) with a shared key, required here: make one with
#   python -m pdsac_learner.auth keygen ~/.config/hydrone/auth.key     (mode 0600)
# copy it to every host (scp -p keeps the mode) and export HYDRONE_AUTH_KEY_FILE=<that path>.
# Compose mounts it read-only at /run/secrets/hydrone_auth_key (with the host file's mode).
x-auth: &auth
  HYDRONE_AUTH_KEY_FILE: /run/secrets/hydrone_auth_key

services:
  learner:
    network_mode: host
    environment: *auth
    secrets: [hydrone_auth_key]
  sim_0:
    network_mode: host
  actor_0:
    network_mode: host
    environment: *auth
    secrets: [hydrone_auth_key]
  sim_1:
    network_mode: host
  actor_1:
    network_mode: host
    environment: *auth
    secrets: [hydrone_auth_key]

secrets:
  hydrone_auth_key:
    file: ${HYDRONE_AUTH_KEY_FILE:?export HYDRONE_AUTH_KEY_FILE=the shared key file (see above)}
