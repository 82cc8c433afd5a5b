# Issue 11 ablations of the changes made after the first held-out evaluation, on DESIGN worlds (family
# mixed seeds 1-100 - [1, 101] is half-open -, with the decoy kind since the decoy merge; never the held-out
# 5001-5200 or 7001-7200), 3 600 s cap: the committed chart, then each change switched back to the thesis.
name: improved-ablation-recovery
description: "improved.yaml: stall, tilt hold, search cliffs, dead ends - with and without (design worlds)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}                                # improved.yaml as committed
  - {GIVE_UP: 0}                      # never give a ramp up (no dead-end handling)
  - {STALL_TICKS: 0}                  # back up until the distance, however long (thesis 3.2.4)
  - {TILT_HOLD: false}                # wall-signal turn in Test for Hill even while tilted
  - {SEARCH_CLIFFS: false}            # the search reacts to bumps and the wall sensor only (thesis)
worlds: [{generate: {seeds: [1, 101], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
