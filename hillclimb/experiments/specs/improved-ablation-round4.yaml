# Issue 11, fourth round: the committed improved.yaml and one setting per change switched off, on the 400
# DESIGN worlds the tune validated on (family mixed seeds 2200-2599; [A, B] is half-open), never the
# held-out 13001-13200; same faults, jitter and 3 600 s cap as the held-out specs.
name: improved-ablation-round4
description: "improved.yaml fourth round: ablations on 400 design worlds (mixed 2200-2599)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {BUMP_FOLLOW: false}
  - {FOLLOW_CLOSE: 0.0}
  - {SEARCH_SPEED: 350}
  - {SEARCH_SPEED: 350, FOLLOW_SPEED: 250, FOLLOW_DISTANCE: 8000, FOLLOW_CLOSE: 1.5, SEARCH_DISTANCE: 5000}
  - {BUMP_FOLLOW: false, FOLLOW_CLOSE: 0.0, SEARCH_SPEED: 350, FOLLOW_SPEED: 250, FOLLOW_DISTANCE: 8000, SEARCH_DISTANCE: 5000}
worlds: [{generate: {seeds: [2200, 2600], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
