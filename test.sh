#!/usr/bin/env bash
# The whole test suite (and the linters), on a fresh machine as on a developer's.
set -euo pipefail
cd "$(dirname "$0")"
source scripts/bootstrap.sh
ruff check .
mypy
exec python -m pytest -n 2 -q "$@"
