# Ninth round's evaluation, the comparison: the eighth round's chart (BLIND_FOLLOW false) on the fresh
# held-out 47001-47200; the candidate and the decision rule: holdout47-improved.yaml.
name: holdout47-eighth-round
description: "Issue 11 ninth round held-out evaluation: the eighth round's chart (BLIND_FOLLOW false), mixed worlds 47001-47200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {BLIND_FOLLOW: false}
worlds: [{generate: {seeds: [47001, 47201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
