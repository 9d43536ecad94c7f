#!/bin/bash
# Entrypoint of the Hydrone PDSAC image: ROS 2 Jazzy, then the workspace overlay, then the command,
# e.g. `ros2 run pdsac_learner learner --ros-args -p method:=pdsac-p`. With no command: a shell.
set -e
# The setup files read unset variables, so no `set -u` around them.
source /opt/ros/jazzy/setup.bash
source /opt/hydrone/ws/install/local_setup.bash
if [ "$#" -eq 0 ]; then
  set -- bash
fi
exec "$@"
