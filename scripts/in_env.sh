#!/usr/bin/env bash
# Runs a command inside the project environment (venv + overlay + ROS defaults).
set -euo pipefail
# shellcheck disable=SC1091
. "$(cd "$(dirname "$0")" && pwd)/env.sh"
exec "$@"
