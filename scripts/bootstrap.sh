#!/usr/bin/env bash
# Brings a checkout to a working state, doing only what is missing or out of date:
#   1. .venv with every package pinned in requirements.lock (reinstalled when the lock changes);
#   2. a `ros2` command in the venv, unless a real ros2cli is already installed;
#   3. colcon build --symlink-install of ros2_ws (rebuilt when a file is added or removed, or a
#      non-Python file changes; Python edits take effect without a rebuild).
# A second run with nothing changed takes well under 10 s.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
state="$root/.bootstrap"
mkdir -p "$state"
die() { echo "bootstrap: $*" >&2; exit 1; }
# One bootstrap at a time per checkout (two colcon builds in one workspace corrupt it).
exec 9>"$state/lock"
flock 9

python_bin="${HYDRONE_PYTHON:-python3.11}"
command -v "$python_bin" >/dev/null 2>&1 || python_bin=python3
"$python_bin" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' 2>/dev/null \
  || die "Python 3.11 is required (the ROS 2 Jazzy wheels are built for it); set HYDRONE_PYTHON to one"

# 1. venv and pinned packages
if [ ! -x .venv/bin/python ]; then
  echo "bootstrap: creating .venv"
  "$python_bin" -m venv .venv || die "could not create .venv with $python_bin"
fi
lock_hash=$(sha256sum requirements.lock | cut -d' ' -f1)
# The stamp lives in the venv, so a deleted or recreated .venv is always refilled.
lock_stamp=.venv/hydrone-lock.sha
if [ "$(cat "$lock_stamp" 2>/dev/null)" != "$lock_hash" ]; then
  echo "bootstrap: installing the pinned packages of requirements.lock (about a minute)"
  log="$state/pip-install.log"
  # Plain pip on purpose: it finds the local CPU build of torch 2.13.0 (uv/poetry would not).
  if ! .venv/bin/python -m pip install --disable-pip-version-check -r requirements.lock >"$log" 2>&1; then
    why=$(grep -m1 -E '^ERROR' "$log" || tail -n 1 "$log")
    die "package install failed: ${why} (full log: $log)"
  fi
  echo "$lock_hash" >"$lock_stamp"
fi

# The rest runs inside the project environment.
# shellcheck disable=SC1091
. "$root/scripts/env.sh"

# 2. a ros2 command (only where no real ros2cli exists: never shadow it)
real_ros2=$(PATH="${PATH#"$root/.venv/bin:"}" command -v ros2 2>/dev/null || true)
if [ -n "$real_ros2" ] && ! grep -q "ros2lite" "$real_ros2" 2>/dev/null; then
  rm -f .venv/bin/ros2
else
  cat >.venv/bin/ros2.tmp <<SHIM
#!/usr/bin/env bash
# ros2lite: the subset of ros2cli this project's users need (no ros2cli wheels exist).
# Installed by scripts/bootstrap.sh only because no real ros2 was found on PATH.
export PYTHONPATH="$root/tools\${PYTHONPATH:+:\$PYTHONPATH}"
exec "$root/.venv/bin/python" -m ros2lite "\$@"
SHIM
  chmod +x .venv/bin/ros2.tmp && mv .venv/bin/ros2.tmp .venv/bin/ros2
fi

# 3. colcon build of the workspace: ros2_ws/src (the project's packages) and ros2_ws/vendor (the
# interfaces pip-only installs lack: tf2_msgs' TFMessage, identical to ROS 2's).
# Python sources are symlinked (--symlink-install), so only the other files (package.xml,
# setup.py/cfg, CMakeLists, msg/srv, config and world YAML) decide whether to rebuild.
ws_hash=$(find ros2_ws/src ros2_ws/vendor -type f \( ! -name '*.py' -o -name setup.py \) ! -path '*/__pycache__/*' \
            ! -path '*/test/*' ! -name '*.pyc' -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum \
          | sha256sum | cut -d' ' -f1)
if [ "$(cat "$state/ws.sha" 2>/dev/null)" != "$ws_hash" ] || [ ! -f ros2_ws/install/local_setup.bash ]; then
  echo "bootstrap: colcon build of ros2_ws"
  log="$state/colcon-build.log"
  if ! (cd ros2_ws && colcon build --symlink-install --event-handlers console_direct- \
          --cmake-args -Wno-dev -DBUILD_TESTING=OFF) >"$log" 2>&1; then
    why=$(grep -m1 -E 'Failed|Error|error:' "$log" || tail -n 1 "$log")
    die "colcon build failed: ${why} (full log: $log)"
  fi
  echo "$ws_hash" >"$state/ws.sha"
fi
