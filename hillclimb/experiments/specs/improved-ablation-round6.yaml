# Issue 11, sixth round: the chart's defaults (the fifth round's values), the sixth round's option
# (DOWN_TURN_FAST 100, AVOID_TURN_FAST 150, STOP_TICKS 10, DOWN_SPEED 250) and that option with each of
# its four changes switched back, on the same 1 600 DESIGN worlds as improved-ablation-round5.yaml
# (family mixed 2000-2599 and 3000-3999; [A, B] is half-open), never a held-out set; same faults,
# jitter and 3 600 s cap as the held-out specs.
name: improved-ablation-round6
description: "improved.yaml sixth round: the option and its ablations on 1 600 design worlds (mixed 2000-2599, 3000-3999)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {DOWN_TURN_FAST: 100, AVOID_TURN_FAST: 150, STOP_TICKS: 10, DOWN_SPEED: 250}
  - {DOWN_TURN_FAST: 50, AVOID_TURN_FAST: 150, STOP_TICKS: 10, DOWN_SPEED: 250}
  - {DOWN_TURN_FAST: 100, AVOID_TURN_FAST: 50, STOP_TICKS: 10, DOWN_SPEED: 250}
  - {DOWN_TURN_FAST: 100, AVOID_TURN_FAST: 150, STOP_TICKS: 0, DOWN_SPEED: 250}
  - {DOWN_TURN_FAST: 100, AVOID_TURN_FAST: 150, STOP_TICKS: 10, DOWN_SPEED: 150}
worlds: [{generate: {seeds: [2000, 2600], family: mixed}}, {generate: {seeds: [3000, 4000], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
