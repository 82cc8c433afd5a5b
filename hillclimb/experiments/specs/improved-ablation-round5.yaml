# Issue 11, fifth round: the committed improved.yaml and each fifth-round change switched off (AVOID_FAN,
# AVOID_GIVE_UP, AVOID_EDGES; the three together: the fourth round), on 1 600
# DESIGN worlds (family mixed 2000-2599 and 3000-3999; [A, B] is half-open), never the held-out
# 17001-17200; same faults, jitter and 3 600 s cap as the held-out specs.
name: improved-ablation-round5
description: "improved.yaml fifth round: ablations on 1 600 design worlds (mixed 2000-2599, 3000-3999)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {AVOID_FAN: false}
  - {AVOID_GIVE_UP: false}
  - {AVOID_FAN_MAX: 90}
  - {AVOID_FAN: false, AVOID_GIVE_UP: false, AVOID_EDGES: false}
  - {AVOID_EDGES: false}
worlds: [{generate: {seeds: [2000, 2600], family: mixed}}, {generate: {seeds: [3000, 4000], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
