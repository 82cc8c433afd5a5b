# Fifth round's final evaluation (after AVOID_EDGES): fresh held-out 21001-21200, declared with its twin set (21001-21200, 23001-23200) before either ran; both are reported.
# Issue 11 final evaluation, thesis controller: 200 fresh held-out worlds (family mixed - with the decoy
# kind since the decoy merge -, seeds 21001-21200; [A, B] is half-open) that neither the design of
# improved.yaml nor any tuning used, nor looked at; thesis faults, 5 cm / 10 deg start jitter, 3 600 s cap
# (as holdout-thesis.yaml). Its twin holdout21-improved.yaml runs the improved chart on the same worlds.
name: holdout21-thesis
description: "Issue 11 final held-out evaluation: thesis controller, mixed worlds 21001-21200"
controller:
  kind: c
worlds: [{generate: {seeds: [21001, 21201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
