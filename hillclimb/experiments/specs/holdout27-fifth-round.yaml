# Sixth round, after-the-fact ablation on the fresh held-out set: the committed chart with the sixth
# round's changes switched off (the fifth round's controller), same worlds, seeds, faults, jitter and cap
# as holdout27-improved.yaml (family mixed 27001-27200).
name: holdout27-fifth-round
description: "Issue 11 held-out 27001-27200: improved chart with the sixth round's changes off"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {DOWN_TURN_FAST: 50, AVOID_TURN_FAST: 50, STOP_TICKS: 0, DOWN_SPEED: 150}
worlds: [{generate: {seeds: [27001, 27201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
