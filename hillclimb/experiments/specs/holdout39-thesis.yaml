# Eighth round's evaluation: fresh held-out 39001-39200, declared with its twin set (37001-37200)
# before either ran; both are reported. Family mixed, never used or looked at in design or tuning; thesis
# faults, 5 cm / 10 deg start jitter, 3 600 s cap. The candidate is the best setting of
# `hillclimb tune tune-improved-follow` (the wall follower's shape, trained on design worlds 3000-3399).
# Decision rule, declared here: the tuned follower becomes the chart's default if and only if, paired over
# the pooled 400 worlds, holdout*-follow-tune fails no more worlds that holdout*-improved solves than the
# reverse, and its median successful mission is lower. Both improved specs pin the follower they run with.
name: holdout39-thesis
description: "Issue 11 eighth round held-out evaluation: thesis controller, mixed worlds 39001-39200"
controller:
  kind: c
worlds: [{generate: {seeds: [39001, 39201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
