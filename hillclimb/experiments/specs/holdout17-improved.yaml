# Fifth round, a fresh held-out set (declared before it ran; 13001-13200 and 15001-15200 were read in design this round).
# Issue 11 final evaluation, improved controller: the same 200 fresh held-out worlds, seeds, faults, jitter
# and cap as holdout17-thesis.yaml (family mixed seeds 17001-17200, never used or looked at in design).
name: holdout17-improved
description: "Issue 11 final held-out evaluation: improved controller, mixed worlds 17001-17200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
worlds: [{generate: {seeds: [17001, 17201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
