# Ninth round's evaluation, the comparison: the eighth round's chart (BLIND_FOLLOW false) on the fresh
# held-out 45001-45200; the candidate and the decision rule: holdout45-improved.yaml.
name: holdout45-eighth-round
description: "Issue 11 ninth round held-out evaluation: the eighth round's chart (BLIND_FOLLOW false), mixed worlds 45001-45200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {BLIND_FOLLOW: false}
worlds: [{generate: {seeds: [45001, 45201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
