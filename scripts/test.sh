#!/usr/bin/env bash
# The whole test suite: lint, then pytest over every package's test/ and the cross-package
# tests/. Extra arguments go to pytest (e.g. `make test ARGS="-k sim"`).
# --fast (make test-fast): the ROS-free unit tests only (no `ros` or `slow` marker), on two
# pytest-xdist workers: under a minute on an idle 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
. scripts/env.sh
echo "== ruff"
ruff check .
if [ "${1:-}" = "--fast" ]; then
  shift
  echo "== pytest (fast lane: not ros, not slow)"
  exec python -m pytest -m "not ros and not slow" -n 2 -q "$@"
fi
echo "== pytest"
# The 20 slowest tests close the log: the suite's budget is 15 minutes, and they are where it goes.
exec python -m pytest --durations=20 "$@"
