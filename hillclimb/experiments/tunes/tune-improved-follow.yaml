# Issue 11, eighth round: TPE over the wall follower's shape - the parameters no earlier tune searched
# (tune-improved-search took its speed, distance and loop closure). The follower is where a median
# mission's time goes: on 60 design worlds (mixed 2000-2059) the follow states take 298 s of a mean
# successful mission's 520 s (Follow Straight 155, Toward 74, Turn 33, Backup 19, Away 18), the grid's
# Drive 88. Training on DESIGN worlds mixed 3000-3399, validation on 3400-3999 (design too: the
# decision is made on fresh worlds declared before they run, docs/improved.md, eighth round).
# Result (30 trials, 12 min on 2 workers): trial 0 (the defaults) 662.6 s, 14 failures / 400, median
# 353 s; best trial 27 626.7 s, 12 failures, median 339 s (FOLLOW_BUMP_TURN 48, FOLLOW_FAR 185,
# FOLLOW_INNER 102, FOLLOW_NEAR 620, FOLLOW_SPEED 283). Validation: best 587 / 600 (97.8 %), median 296 s
# vs the default's 589 / 600, 341 s (log-rank p = 0.69). On the 600 design worlds the tune never touched
# (mixed 2000-2599): 97.3 % / 341 s vs 97.0 % / 335 s. Judged on holdout37-* / holdout39-*.
# `hillclimb tune tune-improved-follow -o tune8.db`
name: tune-improved-follow
description: "eighth round: TPE search of the improved chart's wall-follower shape (design 3000-3399)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
parameters:
  FOLLOW_BUMP_TURN: [15, 60]    # deg turned CCW after a bump while following, declared [1, 179]
  FOLLOW_NEAR: [400, 1200]      # wallSignal above which it veers away, declared [0, 4095]
  FOLLOW_FAR: [100, 400]        # wallSignal below which it veers toward the wall, declared [0, 4095]
  FOLLOW_INNER: [0, 150]        # mm/s, inner wheel while veering, declared [-500, 500]
  FOLLOW_SPEED: [225, 350]      # mm/s, outer wheel, declared [1, 500]
trials: 30
objective: mean-time
sampler:
  seed: 8
  startup_trials: 10
training:
  worlds:
    - generate: {seeds: [3000, 3400], family: mixed}
  seeds: 1
validation:
  worlds:
    - generate: {seeds: [3400, 4000], family: mixed}
  seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
