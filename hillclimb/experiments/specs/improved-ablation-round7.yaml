# Issue 11, seventh round: the chart's defaults (DECOY_DOWN on), the option DECOY_EDGE 3, DECOY_DOWN off (the
# sixth round's chart)
# and the faster follower probed this round (FOLLOW_SPEED 350 / 425, with and without DECOY_DOWN), on the
# same 1 600 DESIGN worlds as improved-ablation-round5.yaml (family mixed 2000-2599 and 3000-3999; [A, B]
# is half-open), never a held-out set; same faults, jitter and 3 600 s cap as the held-out specs.
name: improved-ablation-round7
description: "improved.yaml seventh round: DECOY_DOWN and a faster follower on 1 600 design worlds (mixed 2000-2599, 3000-3999)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {DECOY_EDGE: 3}
  - {DECOY_DOWN: false}
  - {FOLLOW_SPEED: 350}
  - {FOLLOW_SPEED: 350, DECOY_DOWN: false}
  - {FOLLOW_SPEED: 425, DECOY_DOWN: false}
worlds: [{generate: {seeds: [2000, 2600], family: mixed}}, {generate: {seeds: [3000, 4000], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
