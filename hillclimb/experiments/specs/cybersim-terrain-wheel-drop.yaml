# Sensitivity to the wheel-drop depth (see wheel-drop-improved.yaml) on CyberSim's "Ramps and hills"
# (imported from ../shared/cybersim when the sweep starts), improved controller, the conditions of
# cybersim-terrain-improved.yaml.
name: cybersim-terrain-wheel-drop
description: "Wheel-drop depth 1.5 / 2 / 3 cm: improved.yaml on CyberSim Ramps and hills"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {sim.wheel_drop_depth: 0.015}
  - {sim.wheel_drop_depth: 0.03}
worlds: [ramps-and-hills]
seeds: 50
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
