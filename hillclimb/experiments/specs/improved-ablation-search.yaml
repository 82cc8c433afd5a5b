# Issue 11, second round (ctrl2): the new changes of improved.yaml with and without them on 200 DESIGN
# worlds (family mixed seeds 2000-2199; [A, B] is half-open), never the held-out 5001-5200, 7001-7200 or
# 9001-9200; same faults, jitter and 3 600 s cap as the held-out specs.
name: improved-ablation-search
description: "improved.yaml second round: grid marks along wall following, faster climb, follow spacing (200 design worlds)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}                                                  # improved.yaml as committed
  - {FOLLOW_MARK: false}                                # the grid learns only the bumps of a wall follow
  - {CLIMB_SPEED: 100, TOP_BACKUP: 0}                   # the first round's climb: 100 mm/s, turn at the top edge at once
  - {TOP_BACKUP: 0}                                     # 150 mm/s on the ramp, but turn at the top edge at once
  - {FOLLOW_EVERY: 2}                                   # two grid legs between wall follows (1: as the first round)
  - {FOLLOW_MARK: false, CLIMB_SPEED: 100, TOP_BACKUP: 0}   # the chart before this round
worlds: [{generate: {seeds: [2000, 2200], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
