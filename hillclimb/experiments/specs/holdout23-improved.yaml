# Fifth round's final evaluation (after AVOID_EDGES): fresh held-out 23001-23200, declared with its twin set (21001-21200, 23001-23200) before either ran; both are reported.
# Issue 11 final evaluation, improved controller: the same 200 fresh held-out worlds, seeds, faults, jitter
# and cap as holdout23-thesis.yaml (family mixed seeds 23001-23200, never used or looked at in design).
name: holdout23-improved
description: "Issue 11 final held-out evaluation: improved controller, mixed worlds 23001-23200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
worlds: [{generate: {seeds: [23001, 23201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
