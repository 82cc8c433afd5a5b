# Issue 11 "Done when" item 2: CyberSim's "Ramps and hills" (20 m x 20 m mesh terrain: hills, a curved
# ramp, a platform with ramps and steps; every slope of it is hill ground, there are no boards), thesis
# controller, thesis faults, 5 cm / 10 deg start jitter around the file's start, 3 600 s cap. The world
# `ramps-and-hills` is imported from ../shared/cybersim when the sweep starts (sim/world/builtin.py); without
# that folder the sweep stops with one clear error. Its twin: cybersim-terrain-improved.yaml.
name: cybersim-terrain-thesis
description: "Issue 11: CyberSim Ramps and hills (mesh terrain), thesis controller"
controller:
  kind: c
worlds: [ramps-and-hills]
seeds: 50
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
