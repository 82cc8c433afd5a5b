# Issue 11: the climb changes of improved.yaml whose effect improved-ablation (39 design worlds) could not
# resolve, on 99 design worlds (family mixed seeds 1-99; never the held-out 5001-5200). Runs shared with
# improved-ablation in one database are reused.
name: improved-ablation-climb
description: "improved.yaml: climb changes with and without them (99 design worlds)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {HILL_TICKS: 1}
  - {AIM: false}
  - {REALIGN: false}
  - {SIDE_STEP: false}
worlds: [{generate: {seeds: [1, 100], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 1200          # s
batch: 5
