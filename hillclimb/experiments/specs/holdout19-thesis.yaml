# Fifth round, a replicate fresh held-out set (declared after holdout17 ran, before this one ran: both are reported).
# Issue 11 final evaluation, thesis controller: 200 fresh held-out worlds (family mixed - with the decoy
# kind since the decoy merge -, seeds 19001-19200; [A, B] is half-open) that neither the design of
# improved.yaml nor any tuning used, nor looked at; thesis faults, 5 cm / 10 deg start jitter, 3 600 s cap
# (as holdout-thesis.yaml). Its twin holdout19-improved.yaml runs the improved chart on the same worlds.
name: holdout19-thesis
description: "Issue 11 final held-out evaluation: thesis controller, mixed worlds 19001-19200"
controller:
  kind: c
worlds: [{generate: {seeds: [19001, 19201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
