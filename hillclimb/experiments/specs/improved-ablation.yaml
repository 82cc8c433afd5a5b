# Issue 11 ablations of improved.yaml on DESIGN worlds (family mixed seeds 1-39 - [1, 40] is half-open -, a
# subset of the design range 1-400; never the held-out 5001-5200): the default, then each change switched back to the thesis.
name: improved-ablation
description: "improved.yaml: each change with and without it (design worlds)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}                                # improved.yaml as committed
  - {HILL_TICKS: 1}                   # a hill is one tilted sample (thesis 3.2.3)
  - {SEARCH_SPEED: 40, TURN_SPEED: 50, CLIMB_SPEED: 40}   # the thesis's speeds
  - {WALL_FOLLOW: false}              # the grid's straight legs only (thesis 3.2.2)
  - {REBUMP_BACKUP: 0}                # always back up 25 mm (thesis 3.2.4)
  - {AIM: false}                      # drive up along the arrival heading
  - {REALIGN: false}                  # one Turn Up, then drive blind (thesis 3.3.3)
  - {SIDE_STEP: false}                # a side cliff gets the 60 deg / 200 mm obstacle manoeuvre
  - {AVOID_CLIFFS: false}             # the avoid drive does not watch the cliff sensors
  - {CLIMB_TURN_SPEED: 150}           # turn on the ramp as fast as in the search
worlds: [{generate: {seeds: [1, 40], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 1200          # s
batch: 5
