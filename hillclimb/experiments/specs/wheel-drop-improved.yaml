# Sensitivity to the wheel-drop depth (sim.wheel_drop_depth: ground this far below a drive wheel's
# contact point drops it, and a dropped drive wheel has no traction, SPEC §2). No source pins it down
# (the Create's wheel travel before its wheel-drop switch is not in the Open Interface spec); 2 cm is
# the default, 1.5 cm (the highest step a wheel climbs, max_step) and 3 cm (about the wheel radius,
# 3.17 cm) bracket it. The improved controller on the 1 600 DESIGN worlds of improved-ablation-round5
# (never a held-out set), same faults, jitter and cap as the held-out specs. Twins:
# wheel-drop-thesis.yaml (NHC1, NHC3), cybersim-terrain-wheel-drop.yaml (Ramps and hills).
name: wheel-drop-improved
description: "Wheel-drop depth 1.5 / 2 / 3 cm: improved.yaml on 1 600 design worlds (mixed 2000-2599, 3000-3999)"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {}
  - {sim.wheel_drop_depth: 0.015}
  - {sim.wheel_drop_depth: 0.03}
worlds: [{generate: {seeds: [2000, 2600], family: mixed}}, {generate: {seeds: [3000, 4000], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
