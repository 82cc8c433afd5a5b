# Sixth round's candidate on the fresh held-out set: DOWN_TURN_FAST, AVOID_TURN_FAST, STOP_TICKS and
# DOWN_SPEED on (the chart's defaults at 6b7564b, when the set ran; declared with its twin sets before
# either ran). It lost more worlds than it won against the defaults (README), so the defaults stayed the
# fifth round's and this is an option. Same worlds, seeds, faults, jitter and cap as
# holdout27-improved.yaml (family mixed 27001-27200).
name: holdout27-sixth-round
description: "Issue 11 held-out 27001-27200: improved chart with the sixth round's option on"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {DOWN_TURN_FAST: 100, AVOID_TURN_FAST: 150, STOP_TICKS: 10, DOWN_SPEED: 250}
worlds: [{generate: {seeds: [27001, 27201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
