# Sixth round's final evaluation: fresh held-out 25001-25200, declared with its twin set (25001-25200, 27001-27200) before either ran; both are reported.
# Issue 11 final evaluation, thesis controller: 200 fresh held-out worlds (family mixed - with the decoy
# kind since the decoy merge -, seeds 25001-25200; [A, B] is half-open) that neither the design of
# improved.yaml nor any tuning used, nor looked at; thesis faults, 5 cm / 10 deg start jitter, 3 600 s cap
# (as holdout-thesis.yaml). Its twin holdout25-improved.yaml runs the improved chart on the same worlds.
name: holdout25-thesis
description: "Issue 11 final held-out evaluation: thesis controller, mixed worlds 25001-25200"
controller:
  kind: c
worlds: [{generate: {seeds: [25001, 25201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
