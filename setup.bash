# source setup.bash : the project's venv, the ros2_ws overlay, `ros2`, and ROS defaults
# (ROS_DOMAIN_ID=17 unless set, discovery on localhost) in this shell. Run `make setup` first.
_hydrone_here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ ! -f "$_hydrone_here/.venv/bin/activate" ] || [ ! -f "$_hydrone_here/ros2_ws/install/local_setup.bash" ]; then
  echo "hydrone: not set up yet; run 'make setup' (or 'make test') in $_hydrone_here first" >&2
else
  . "$_hydrone_here/scripts/env.sh"
fi
unset _hydrone_here
