# Sourced (not run) by setup.bash and by the scripts: puts the project's venv, the colcon
# overlay and the ROS defaults into the current shell. Works in bash and in `set -u` scripts.
_hydrone_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export HYDRONE_ROOT="$_hydrone_root"
if [ -f "$_hydrone_root/.venv/bin/activate" ]; then
  # shellcheck disable=SC1091
  VIRTUAL_ENV_DISABLE_PROMPT=${VIRTUAL_ENV_DISABLE_PROMPT:-} . "$_hydrone_root/.venv/bin/activate"
  # The ROS wheels re-execute Python once to set LD_LIBRARY_PATH (about 0.4 s a process);
  # setting it here once makes every python start as fast as a plain one.
  _site="$_hydrone_root/.venv/lib/python3.11/site-packages"
  _ld="$_hydrone_root/.venv/lib"
  for _d in "$_site"/ros_*.libs; do [ -d "$_d" ] && _ld="$_ld:$_d"; done
  case ":${LD_LIBRARY_PATH:-}:" in *":$_hydrone_root/.venv/lib:"*) ;; *)
    export LD_LIBRARY_PATH="$_ld${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" ;; esac
  export _ROS_WHEELS_BOOTSTRAP_COMPLETE=1
  # The wheels install an ament index into the venv; the overlay below extends it.
  case ":${AMENT_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;; *)
    export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;; esac
  export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
  unset _site _ld _d
fi
if [ -f "$_hydrone_root/ros2_ws/install/local_setup.bash" ]; then
  # local_setup (not setup) so the overlay chains onto what is already in the environment.
  # shellcheck disable=SC1091
  _hydrone_u=$(set +o | grep nounset); set +u
  COLCON_CURRENT_PREFIX="$_hydrone_root/ros2_ws/install" . "$_hydrone_root/ros2_ws/install/local_setup.bash"
  eval "$_hydrone_u"; unset _hydrone_u
fi
# Sane defaults: a domain of our own and discovery that never leaves this host. Both can be
# overridden by exporting them before sourcing.
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-17}"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export PYTHONUNBUFFERED=1
unset _hydrone_root
