# syntax=docker/dockerfile:1
# Hydrone PDSAC on a standard ROS 2 Jazzy install (Ubuntu Noble, Python 3.12, ROS from apt).
# Build from the repository root:
#   docker build -f docker/Dockerfile -t hydrone-pdsac:jazzy .
# Run any executable of the workspace with the real ros2cli:
#   docker run --rm hydrone-pdsac:jazzy ros2 run pdsac_learner learner --ros-args -p method:=sac
FROM ros:jazzy-ros-base

SHELL ["/bin/bash", "-o", "pipefail", "-c"]
ARG DEBIAN_FRONTEND=noninteractive

# ROS comes from apt here, never from the lock file's ros-* wheels. ros-base already holds most of
# these; they are named so the image states what the package.xml files need
# (tests/test_docker_image.py checks that). python3-dev and build-essential: pybullet 3.2.7 has no
# Python 3.12 wheel and compiles from source. tini: PID 1 that forwards signals to the node.
RUN apt-get update && apt-get install -y --no-install-recommends \
        build-essential \
        python3-dev \
        python3-venv \
        python3-colcon-common-extensions \
        tini \
        ros-jazzy-action-msgs \
        ros-jazzy-ament-cmake \
        ros-jazzy-ament-index-python \
        ros-jazzy-builtin-interfaces \
        ros-jazzy-geometry-msgs \
        ros-jazzy-nav-msgs \
        ros-jazzy-rcl-interfaces \
        ros-jazzy-rclpy \
        ros-jazzy-rmw-fastrtps-cpp \
        ros-jazzy-ros2cli-common-extensions \
        ros-jazzy-rosgraph-msgs \
        ros-jazzy-rosidl-default-generators \
        ros-jazzy-rosidl-default-runtime \
        ros-jazzy-sensor-msgs \
        ros-jazzy-std-msgs \
        ros-jazzy-std-srvs \
        ros-jazzy-tf2-msgs \
        ros-jazzy-visualization-msgs \
    && rm -rf /var/lib/apt/lists/*

# Noble's Python is externally managed (PEP 668), so the Python extras go into a venv.
# --system-site-packages keeps what apt installed for ROS visible (colcon, empy, lark, catkin_pkg;
# rclpy itself comes through PYTHONPATH from /opt/ros/jazzy/setup.bash).
ENV VIRTUAL_ENV=/opt/hydrone/venv
ENV PATH=${VIRTUAL_ENV}/bin:${PATH}
RUN python3 -m venv --system-site-packages "${VIRTUAL_ENV}"

# Versions: requirements.lock is the project's single source. The direct packages are pinned here
# (test_docker_image.py checks each pin against the lock) and -c holds every dependency pip pulls
# in to the lock's version too. The PyTorch CPU index offers torch 2.13.0+cpu, which pip prefers
# over PyPI's CUDA build of the same release (a local version sorts higher).
COPY requirements.lock /opt/hydrone/requirements.lock
RUN pip install --no-cache-dir --disable-pip-version-check \
        --extra-index-url https://download.pytorch.org/whl/cpu \
        -c /opt/hydrone/requirements.lock \
        torch==2.13.0 \
        numpy==2.4.6 \
        pybullet==3.2.7 \
        gymnasium==1.4.0 \
        cpprb==11.0.0 \
        tensorboard==2.22.0 \
        matplotlib==3.11.2 \
        rich==15.0.0 \
        tqdm==4.70.1 \
        rosbags==0.11.9 \
        onnx==1.23.2 \
        onnxruntime==1.32.0 \
        imageio==2.38.2 \
        imageio-ffmpeg==0.8.2 \
        rliable==1.2.0 \
        pandas==2.3.3 \
        scipy==1.17.1 \
        pyyaml==6.0.5

# The workspace, built by colcon running on the venv's Python (colcon builds with
# sys.executable), so the executables' shebangs name the venv interpreter and `ros2 run` starts
# them with torch and pybullet importable.
COPY ros2_ws/src /opt/hydrone/ws/src
RUN source /opt/ros/jazzy/setup.bash \
    && cd /opt/hydrone/ws \
    && python "$(command -v colcon)" build --event-handlers console_direct- \
        --cmake-args -Wno-dev -DBUILD_TESTING=OFF \
    && rm -rf build log

COPY docker/fastdds_udp.xml /opt/hydrone/fastdds_udp.xml
COPY --chmod=755 docker/entrypoint.sh /opt/hydrone/entrypoint.sh
# Shared memory needs a shared IPC namespace, which separate containers do not have: UDP only.
# Discovery must reach other containers and hosts (rcl takes an unset range as localhost only).
ENV FASTRTPS_DEFAULT_PROFILES_FILE=/opt/hydrone/fastdds_udp.xml
ENV ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET
ENV RMW_IMPLEMENTATION=rmw_fastrtps_cpp
ENV PYTHONUNBUFFERED=1

# Fails the build, not the first run, if the venv's numpy 2 and the apt-built ROS messages
# (numpy 1 headers) disagree, if ros2cli's Python (/usr/bin/python3, for `ros2 topic echo`)
# cannot load the workspace's messages, or if an executable is missing. A message with fixed-size
# arrays (Odometry's covariances) goes through the C type support both ways.
RUN /opt/hydrone/entrypoint.sh python -c "\
import numpy, torch, pybullet, gymnasium, cpprb, rclpy; \
from rclpy.serialization import deserialize_message, serialize_message; \
from nav_msgs.msg import Odometry; import hydrone_msgs.msg; \
msg = Odometry(); msg.pose.covariance[0] = 1.5; \
assert deserialize_message(serialize_message(msg), Odometry).pose.covariance[0] == 1.5" \
    && /opt/hydrone/entrypoint.sh /usr/bin/python3 -c "import hydrone_msgs.msg, nav_msgs.msg" \
    && for executable in "pdsac_learner learner" "pdsac_actor actor" "hydrone_sim sim"; do \
         /opt/hydrone/entrypoint.sh ros2 pkg executables "${executable% *}" \
           | grep -x "${executable}" >/dev/null \
         || { echo "no executable: ${executable}" >&2; exit 1; }; \
       done

# Interactive shells (`docker exec -it CONTAINER bash`) get the same environment.
RUN echo 'source /opt/ros/jazzy/setup.bash && source /opt/hydrone/ws/install/local_setup.bash' \
        >> /root/.bashrc

# Run directories go under /runs; mount a volume there (compose.yaml does).
RUN mkdir -p /runs
WORKDIR /runs
# tini -g passes SIGINT/SIGTERM to the whole process group: `ros2 run` and the node it starts.
# SIGINT lets `ros2 run` wait for the node, which writes its final checkpoint before exiting.
STOPSIGNAL SIGINT
ENTRYPOINT ["/usr/bin/tini", "-g", "--", "/opt/hydrone/entrypoint.sh"]
CMD ["bash"]
