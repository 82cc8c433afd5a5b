# Issue 11: Optuna TPE over the improved chart's search parameters (speeds, wall following, the grid's
# heading choice, the hill test) on 200 DESIGN worlds (mixed 2000-2199), the best setting then compared
# with the chart's default on 400 other design worlds (mixed 2200-2599). Neither range is held out: the
# final evaluation of a kept setting runs on fresh worlds (docs/improved.md, fourth round). The objective
# is the mean mission time with a failure at the cap: the chart succeeds in ~95 % of these worlds, and
# its median (issue 11 asks <= 300 s) is the open question.
# `hillclimb tune tune-improved-search -o tune-improved.db`
name: tune-improved-search
description: "TPE search of the improved chart's search parameters on 200 design worlds"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
parameters:
  SEARCH_SPEED: [250, 500]      # mm/s, declared [1, 500]
  TURN_SPEED: [100, 300]        # mm/s per wheel, declared [1, 500]
  FOLLOW_SPEED: [150, 400]      # mm/s, declared [1, 500]
  FOLLOW_DISTANCE: [2000, 16000]  # mm, declared [1, 100000]
  FOLLOW_EVERY: [1, 3]          # grid turns between two follows, declared [1, 1000]
  N_DIRECTIONS: [8, 36]         # declared [2, 360]
  SEARCH_DISTANCE: [2000, 10000]  # mm, declared [0, 100000]
  HILL_TICKS: [4, 12]           # declared [1, 1000]
  FOLLOW_CLOSE: [0.5, 3.0]      # cells, declared [0.0, 100.0]
trials: 40
objective: mean-time
sampler:
  seed: 13
  startup_trials: 10
training:
  worlds:
    - generate: {seeds: [2000, 2200], family: mixed}
  seeds: 1
validation:
  worlds:
    - generate: {seeds: [2200, 2600], family: mixed}
  seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
