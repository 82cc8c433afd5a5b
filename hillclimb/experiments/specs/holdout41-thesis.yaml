# Eighth round's second evaluation: fresh held-out 41001-41200, declared with its twin set (43001-43200)
# before either ran; both are reported. Family mixed, never used or looked at in design or tuning; thesis
# faults, 5 cm / 10 deg start jitter, 3 600 s cap. The candidate is RAY_MIN_FREE 3 (the grid scores a ray
# that runs 3 cells free by the mean visits of its cells, docs/navigation.md), chosen on the 1 600 design
# worlds (97.3 % -> 98.0 %, 22 won / 11 lost, median 341 -> 341 s). Decision rule, declared here:
# RAY_MIN_FREE 3 becomes the chart's default if and only if, paired over the pooled 400 worlds,
# holdout*-ray-min-free solves more worlds that holdout*-improved fails than the reverse. Both improved
# specs pin the value they run with.
name: holdout41-thesis
description: "Issue 11 eighth round held-out evaluation: thesis controller, mixed worlds 41001-41200"
controller:
  kind: c
worlds: [{generate: {seeds: [41001, 41201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
