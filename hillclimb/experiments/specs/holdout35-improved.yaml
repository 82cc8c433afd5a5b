# Seventh round's second evaluation: fresh held-out 35001-35200, declared with its twin set (33001-33200)
# before either ran (chart at the commit that adds these specs: DECOY_DOWN with DECOY_EDGE 3, the latter designed
# on design worlds after holdout29/31 had run); both are reported. Family mixed, never used or looked at in
# design or tuning; thesis faults, 5 cm / 10 deg start jitter, 3 600 s cap. Decision rule, declared here:
# DECOY_EDGE 3 stays the default unless, paired over the pooled 400 worlds, holdout*-no-decoy-edge wins more
# worlds than holdout*-improved.
name: holdout35-improved
description: "Issue 11 seventh round held-out evaluation: improved controller, mixed worlds 35001-35200"
# It ran with DECOY_EDGE 3 as the default; by the rule above DECOY_EDGE went back to 0 afterwards (no-decoy-edge won
# 2 worlds, this 0), so the value that ran is pinned here.
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {DECOY_EDGE: 3}
worlds: [{generate: {seeds: [35001, 35201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
