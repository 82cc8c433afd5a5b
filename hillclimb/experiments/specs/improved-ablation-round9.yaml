# Issue 11, ninth round: BLIND_FOLLOW (a bump the wall sensor never sees while Bump Turn turns
# BUMP_TURN_LIMIT is followed, veering toward it) off (the eighth round) and on, on the same 1 600 DESIGN
# worlds as improved-ablation-round8.yaml (family mixed 2000-2599 and 3000-3999; [A, B] is half-open), with
# ten jittered starts per world (16 000 runs per setting: per-world search times are chaotic, and ten
# starts resolve a few per cent), never a held-out set. Taken to the fresh sets holdout45-* / holdout47-*.
name: improved-ablation-round9
description: "improved.yaml ninth round: BLIND_FOLLOW on 1 600 design worlds x 10 starts (mixed 2000-2599, 3000-3999)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {BLIND_FOLLOW: false}
  - {BLIND_FOLLOW: true}
worlds: [{generate: {seeds: [2000, 2600], family: mixed}}, {generate: {seeds: [3000, 4000], family: mixed}}]
seeds: 10
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
