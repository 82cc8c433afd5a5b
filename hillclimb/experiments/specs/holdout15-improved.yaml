# Fourth round, a second fresh held-out set (a replicate of holdout13, declared before it ran: both are reported).
# Issue 11 final evaluation, improved controller: the same 200 fresh held-out worlds, seeds, faults, jitter
# and cap as holdout15-thesis.yaml (family mixed seeds 15001-15200, never used or looked at in design).
name: holdout15-improved
description: "Issue 11 final held-out evaluation: improved controller, mixed worlds 15001-15200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
worlds: [{generate: {seeds: [15001, 15201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
