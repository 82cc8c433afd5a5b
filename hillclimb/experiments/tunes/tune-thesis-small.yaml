# A small tune of the thesis controller's three studied parameters (thesis chapter 4: angle size, cell
# size, drive speed) within their declared ranges, on generated worlds; the best setting is compared
# with the chart's default on 20 validation worlds the search never saw. Small on purpose: 16 trials of
# 20 runs and 80 validation runs per setting (`hillclimb tune tune-thesis-small -o tune.db`).
name: tune-thesis-small
description: "TPE search of N_DIRECTIONS, CELL_SIZE, DRIVE_SPEED of the thesis controller"
controller:
  kind: c
parameters:
  N_DIRECTIONS: [4, 72]     # declared [2, 360]
  CELL_SIZE: [100, 750]     # mm, declared [10, 5000]; the thesis tried 100..750
  DRIVE_SPEED: [20, 200]    # mm/s, declared [1, 500]; the thesis tried 20..100
trials: 16
sampler:
  seed: 11
  startup_trials: 6
training:
  worlds:
    - generate: {seeds: [1001, 1011]}
  seeds: 2
validation:
  worlds:
    - generate: {seeds: [5001, 5021]}
  seeds: {start: 100, count: 2}
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 1800          # s
batch: 2
