# Issue 11 item 3, reading traces: the thesis controller in 20 worlds of the family kind `decoys` (a hill
# and one or two dead-end ramps against a backstop; seeds 9001-9020, [A, B] is half-open, never used in
# design or tuning), thesis faults, 5 cm / 10 deg start jitter, 3 600 s cap. Findings: docs/decoys.md.
# Its twin decoys-improved.yaml runs the improved chart on the same worlds and seeds.
name: decoys-thesis
description: "Issue 11: decoy worlds 9001-9020, thesis controller"
controller:
  kind: c
worlds: [{generate: {seeds: [9001, 9021], family: decoys}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
