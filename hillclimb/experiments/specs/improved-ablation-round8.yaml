# Issue 11, eighth round: the grid's ray score, RAY_MIN_FREE 0 (thesis Figure 3.5: an obstacle costs the
# highest count per missing cell) against 2 / 3 / 5 (a ray running that many cells free is scored by the
# mean visits of its cells; docs/navigation.md), on the same 1 600 DESIGN worlds as
# improved-ablation-round7.yaml (family mixed 2000-2599 and 3000-3999; [A, B] is half-open), never a
# held-out set. 3 was taken to the fresh sets holdout41-* / holdout43-*.
name: improved-ablation-round8
description: "improved.yaml eighth round: RAY_MIN_FREE on 1 600 design worlds (mixed 2000-2599, 3000-3999)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {RAY_MIN_FREE: 2}
  - {RAY_MIN_FREE: 3}
  - {RAY_MIN_FREE: 5}
worlds: [{generate: {seeds: [2000, 2600], family: mixed}}, {generate: {seeds: [3000, 4000], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
