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
echo "== pytest (two xdist workers; the ros tests one after another on one of them)"
# Two workers: a test mostly waits on its child processes and the suite used one core of two.
# --dist loadgroup keeps every `ros` test on one worker in turn (conftest.py), so no two node
# graphs or timing checks run at once; ARGS="-n 0" runs it all in one process as before.
# The 20 slowest tests close the log: the suite's budget is 15 minutes, and they are where it goes.
exec python -m pytest -n 2 --dist loadgroup --durations=20 "$@"
