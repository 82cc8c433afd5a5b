# Issue 11 design set for the second round of improvements (ctrl2): family mixed seeds 2000-2059
# ([2000, 2060] is half-open), inside the design range 2000-4999, never the held-out 5001-5200,
# 7001-7200 or 9001-9200. Same faults and jitter as the held-out specs, 1 200 s cap for quick rounds.
name: design-improved
description: "improved.yaml on 60 design worlds (mixed 2000-2059), 1200 s cap"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
worlds: [{generate: {seeds: [2000, 2060], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 1200          # s
batch: 5
