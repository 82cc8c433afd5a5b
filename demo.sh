#!/usr/bin/env bash
# The main job on its built-in defaults: the thesis controller (sismic) on a mission in the thesis world
# NHC1, printing the outcome and writing a picture of the trajectory to out/mission-nhc1.png.
set -euo pipefail
cd "$(dirname "$0")"
source scripts/bootstrap.sh
mkdir -p out
exec hillclimb run --world nhc1 --seed 1 --plot out/mission-nhc1.png --trace out/mission-nhc1.npz "$@"
