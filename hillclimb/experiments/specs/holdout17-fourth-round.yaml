# Fifth round, after-the-fact ablation on the fresh held-out set: the committed chart with the fifth
# round's changes switched off (the fourth round's controller), same worlds, seeds, faults, jitter and cap
# as holdout17-improved.yaml (family mixed 17001-17200).
name: holdout17-fourth-round
description: "Issue 11 held-out 17001-17200: improved chart with the fifth round's changes off"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {AVOID_FAN: false, AVOID_GIVE_UP: false, AVOID_EDGES: false}
worlds: [{generate: {seeds: [17001, 17201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
