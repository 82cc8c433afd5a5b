# Issue 11 evaluation, thesis controller: the 200 held-out worlds (family mixed, seeds 5001-5200; [A, B] is half-open) that
# neither the design of improved.yaml nor any tuning used; thesis faults, 5 cm / 10 deg start jitter,
# 3 600 s cap. Its twin holdout-improved.yaml runs the improved chart on the same worlds and seeds.
name: holdout-thesis
description: "Issue 11 held-out evaluation: thesis controller, mixed worlds 5001-5200"
controller:
  kind: c
worlds: [{generate: {seeds: [5001, 5201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
