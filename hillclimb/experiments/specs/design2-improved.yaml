# Issue 11, third round: the committed improved.yaml on 400 more DESIGN worlds (family mixed seeds
# 2200-2599; [A, B] is half-open), never the held-out 5001-5200, 7001-7200 or 9001-9200; same faults,
# jitter and 3 600 s cap as the held-out specs. With `benchmarks/improved_evaluation.py DB --clearance`
# it gives success by the hill's ramp clearance (docs/improved.md, third round).
name: design2-improved
description: "improved.yaml on 400 design worlds (mixed 2200-2599), 3600 s cap"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
worlds: [{generate: {seeds: [2200, 2600], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
