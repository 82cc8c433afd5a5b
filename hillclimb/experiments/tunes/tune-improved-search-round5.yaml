# Issue 11, fifth round: the search tune again, on the fifth round's chart (the climb changed), with
# SEARCH_SPEED widened to [150, 350] (the fourth round's best, 265, sat near its old lower bound of 250),
# FOLLOW_EVERY left at 1; training on DESIGN worlds mixed 3000-3199, validation on 3200-3599. Its best
# validated at 98.0 % / 348 s against the default's 95.8 % / 375 s (log-rank p = 0.23) but not on the
# 1 000 design worlds it did not touch (97.7 % / 327 s vs 97.3 % / 336 s, sign p = 0.63): not adopted
# (docs/improved.md, fifth round). The chart's defaults have since gained AVOID_EDGES, so a re-run
# validates a slightly different chart. `hillclimb tune tune-improved-search-round5 -o tune5.db`
name: tune-improved-search-round5
description: "fifth round: TPE search of the improved chart's search parameters (design 3000-3199)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
parameters:
  SEARCH_SPEED: [150, 350]      # mm/s, declared [1, 500]
  TURN_SPEED: [100, 300]        # mm/s per wheel, declared [1, 500]
  FOLLOW_SPEED: [150, 400]      # mm/s, declared [1, 500]
  FOLLOW_DISTANCE: [4000, 16000]  # mm, declared [1, 100000]
  N_DIRECTIONS: [8, 36]         # declared [2, 360]
  SEARCH_DISTANCE: [2000, 10000]  # mm, declared [0, 100000]
  HILL_TICKS: [4, 12]           # declared [1, 1000]
  FOLLOW_CLOSE: [0.5, 3.0]      # cells, declared [0.0, 100.0]
trials: 30
objective: mean-time
sampler:
  seed: 17
  startup_trials: 10
training:
  worlds:
    - generate: {seeds: [3000, 3200], family: mixed}
  seeds: 1
validation:
  worlds:
    - generate: {seeds: [3200, 3600], family: mixed}
  seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
