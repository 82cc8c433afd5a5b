# Fifth round, a replicate fresh held-out set (declared after holdout17 ran, before this one ran: both are reported).
# Issue 11 final evaluation, improved controller: the same 200 fresh held-out worlds, seeds, faults, jitter
# and cap as holdout19-thesis.yaml (family mixed seeds 19001-19200, never used or looked at in design).
name: holdout19-improved
description: "Issue 11 final held-out evaluation: improved controller, mixed worlds 19001-19200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
worlds: [{generate: {seeds: [19001, 19201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
