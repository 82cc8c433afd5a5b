#!/usr/bin/env bash
# The whole test suite (and the linters), on a fresh machine as on a developer's.
set -euo pipefail
cd "$(dirname "$0")"
source scripts/bootstrap.sh
# compile the numba kernels once while the linters run, so the test processes load them (a cold cache
# otherwise costs every pytest worker and subprocess ~2 CPU-minutes: scripts/warm_kernels.py)
python scripts/warm_kernels.py &
warm=$!
ruff check .
mypy
wait "$warm" || echo "[warm] the warm-up failed; the tests compile the kernels themselves" >&2
exec python -m pytest -n 2 -q "$@"
