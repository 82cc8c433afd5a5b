# Issue 11 evaluation, improved controller: the same 200 held-out worlds, seeds, faults, jitter and cap as
# holdout-thesis.yaml (family mixed, seeds 5001-5200, never used while designing improved.yaml).
name: holdout-improved
description: "Issue 11 held-out evaluation: improved controller, mixed worlds 5001-5200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
worlds: [{generate: {seeds: [5001, 5201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
