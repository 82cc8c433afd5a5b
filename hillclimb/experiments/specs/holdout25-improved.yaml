# Sixth round's evaluation: fresh held-out 25001-25200, declared with its twin set (25001-25200,
# 27001-27200) before either ran; both are reported. The chart's defaults here are the fifth round's (the
# sixth round's option: holdout25-sixth-round.yaml).
# Issue 11 final evaluation, improved controller: the same 200 fresh held-out worlds, seeds, faults, jitter
# and cap as holdout25-thesis.yaml (family mixed seeds 25001-25200, never used or looked at in design).
name: holdout25-improved
description: "Issue 11 final held-out evaluation: improved controller, mixed worlds 25001-25200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
worlds: [{generate: {seeds: [25001, 25201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
