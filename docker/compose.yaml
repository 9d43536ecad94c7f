# Hydrone PDSAC as containers: the learner plus K = 2 sim + actor pairs, one process each.
# Actor 0 evaluates (sends no experience), actor 1 explores. Each pair talks on its own
# ROS_DOMAIN_ID (sim_domain_base + actor_id); each actor also joins the learner's domain.
# From the repository root:
#   docker compose -f docker/compose.yaml up --build          (Ctrl-C stops it, final checkpoint)
#   HYDRONE_METHOD=pdsac HYDRONE_WORLD=env2 docker compose -f docker/compose.yaml up
# More pairs (the paper's K = 5): copy the sim_1 and actor_1 blocks with the next id and domain,
# and raise the learner's n_actors (docker/README.md). tests/test_docker_compose.py checks every
# executable, parameter and domain here against the packages.
name: hydrone-pdsac

x-node: &node
  image: hydrone-pdsac:jazzy
  build:
    context: ..
    dockerfile: docker/Dockerfile
  # SIGINT: `ros2 run` waits for the node, which saves its state; tini (the image's PID 1) passes
  # the signal to both.
  stop_signal: SIGINT
  stop_grace_period: 60s
  restart: on-failure

# Every container: UDP-only Fast DDS (containers share no IPC namespace, so no shared memory)
# and discovery on the compose network. ROS_STATIC_PEERS is passed through for actors on other
# hosts (docker/README.md).
x-ros-env: &ros-env
  FASTRTPS_DEFAULT_PROFILES_FILE: /opt/hydrone/fastdds_udp.xml
  RMW_IMPLEMENTATION: rmw_fastrtps_cpp
  ROS_AUTOMATIC_DISCOVERY_RANGE: SUBNET
  ROS_STATIC_PEERS: ${ROS_STATIC_PEERS:-}

services:
  # resume:=true: a restart (after a crash, or `up` again) continues from the run directory's
  # newest checkpoint, or starts fresh when there is none; a new HYDRONE_RUN starts a new run.
  learner:
    <<: *node
    environment:
      <<: *ros-env
      ROS_DOMAIN_ID: "10"
    volumes:
      - runs:/runs
    command:
      - ros2
      - run
      - pdsac_learner
      - learner
      - --ros-args
      - -p
      - method:=${HYDRONE_METHOD:-pdsac-p}
      - -p
      - world:=${HYDRONE_WORLD:-env1}
      - -p
      - n_actors:=2
      - -p
      - run_dir:=/runs/${HYDRONE_RUN:-compose}
      - -p
      - resume:=true

  sim_0:
    <<: *node
    environment:
      <<: *ros-env
      ROS_DOMAIN_ID: "11"
    command: [ros2, run, hydrone_sim, sim, --ros-args, -p, "world:=${HYDRONE_WORLD:-env1}"]

  actor_0:
    <<: *node
    environment:
      <<: *ros-env
      ROS_DOMAIN_ID: "11"
    command:
      - ros2
      - run
      - pdsac_actor
      - actor
      - --ros-args
      - -p
      - actor_id:=0
      - -p
      - role:=evaluate
      - -p
      - world:=${HYDRONE_WORLD:-env1}
      - -p
      - learner_domain:=10
      - -p
      - sim_domain_base:=11

  sim_1:
    <<: *node
    environment:
      <<: *ros-env
      ROS_DOMAIN_ID: "12"
    command: [ros2, run, hydrone_sim, sim, --ros-args, -p, "world:=${HYDRONE_WORLD:-env1}"]

  actor_1:
    <<: *node
    environment:
      <<: *ros-env
      ROS_DOMAIN_ID: "12"
    command:
      - ros2
      - run
      - pdsac_actor
      - actor
      - --ros-args
      - -p
      - actor_id:=1
      - -p
      - role:=explore
      - -p
      - world:=${HYDRONE_WORLD:-env1}
      - -p
      - learner_domain:=10
      - -p
      - sim_domain_base:=11

volumes:
  runs:
