# Issue 11, eighth round: the wall follower's shape and the search speeds, one change at a time and the
# combinations probed, plus the best setting of `hillclimb tune tune-improved-follow`, on the same 1 600
# DESIGN worlds as improved-ablation-round7.yaml (family mixed 2000-2599 and 3000-3999; [A, B] is
# half-open), never a held-out set. The follower takes 57 % of a mean successful mission (docs/improved.md,
# eighth round); every setting here moves the design median by at most ~25 s either way and the success
# by at most ~1 pp except FOLLOW_INNER (a wider veer loses the wall). Picture:
# `python scripts/follow_round_pictures.py abl8.db`.
name: improved-follow-round8
description: "improved.yaml eighth round: wall-follower shape and search speeds on 1 600 design worlds (mixed 2000-2599, 3000-3999)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {FOLLOW_BUMP_TURN: 20}
  - {FOLLOW_BUMP_TURN: 30}
  - {FOLLOW_NEAR: 800}
  - {FOLLOW_FAR: 150}
  - {FOLLOW_FAR: 185}
  - {FOLLOW_INNER: 50}
  - {FOLLOW_INNER: 150}
  - {FOLLOW_SPEED: 325}
  - {SEARCH_SPEED: 350}
  - {TURN_SPEED: 200}
  - {FOLLOW_BUMP_TURN: 30, FOLLOW_NEAR: 700}
  - {FOLLOW_BUMP_TURN: 30, FOLLOW_NEAR: 800, FOLLOW_SPEED: 300}
  - {FOLLOW_BUMP_TURN: 48, FOLLOW_FAR: 185, FOLLOW_INNER: 102, FOLLOW_NEAR: 620, FOLLOW_SPEED: 283}
worlds: [{generate: {seeds: [2000, 2600], family: mixed}}, {generate: {seeds: [3000, 4000], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
