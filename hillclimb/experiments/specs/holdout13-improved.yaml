# Fourth round (chart frozen after the BUMP_FOLLOW / FOLLOW_CLOSE change, designed on mixed 2000-2599 only).
# Issue 11 final evaluation, improved controller: the same 200 fresh held-out worlds, seeds, faults, jitter
# and cap as holdout13-thesis.yaml (family mixed seeds 13001-13200, never used or looked at in design).
name: holdout13-improved
description: "Issue 11 final held-out evaluation: improved controller, mixed worlds 13001-13200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
worlds: [{generate: {seeds: [13001, 13201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
