# Issue 11 ablations of improved.yaml on DESIGN worlds (family mixed seeds 1-40, a subset of the design
# range 1-400; never the held-out 5001-5200): the default, then each change switched back to the thesis.
name: improved-ablation
description: "improved.yaml: each change with and without it (design worlds)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {HILL_TICKS: 1}
  - {SEARCH_SPEED: 40, TURN_SPEED: 50, CLIMB_SPEED: 40}
  - {AIM: false}
  - {REALIGN: false}
  - {SIDE_STEP: false}
  - {AVOID_CLIFFS: false}
worlds: [{generate: {seeds: [1, 40], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 1200          # s
batch: 5
