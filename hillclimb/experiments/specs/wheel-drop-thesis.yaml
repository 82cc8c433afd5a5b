# Sensitivity to the wheel-drop depth (see wheel-drop-improved.yaml): the thesis controller at its
# defaults in the thesis worlds NHC1 and NHC3, thesis faults, the reproduction's jitter and cap.
name: wheel-drop-thesis
description: "Wheel-drop depth 1.5 / 2 / 3 cm: the thesis controller in NHC1 and NHC3"
controller:
  kind: c
settings:
  - {}
  - {sim.wheel_drop_depth: 0.015}
  - {sim.wheel_drop_depth: 0.03}
worlds: [nhc1, nhc3]
seeds: 50
faults: thesis
start_jitter:
  position_sd: 0.02     # m
  heading_sd_deg: 2.0
max_time: 7200          # s
batch: 10
