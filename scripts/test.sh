#!/usr/bin/env bash
# The whole test suite: lint, then pytest over every package's test/ and the cross-package
# tests/. Extra arguments go to pytest (e.g. `make test ARGS="-k sim"`).
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
. scripts/env.sh
echo "== ruff"
ruff check .
echo "== pytest"
exec python -m pytest "$@"
