# Ninth round's evaluation: fresh held-out 47001-47200, declared with its twin set before either ran
# (see holdout47-improved.yaml for the candidate and the decision rule). Thesis controller, same task.
name: holdout47-thesis
description: "Issue 11 ninth round held-out evaluation: thesis controller, mixed worlds 47001-47200"
controller:
  kind: c
worlds: [{generate: {seeds: [47001, 47201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
