# Issue 11 "Done when" item 2: CyberSim's "Ramps and hills" (20 m x 20 m mesh terrain: hills, a curved
# ramp, a platform with ramps and steps; every slope of it is hill ground, there are no boards), improved
# controller (statecharts/charts/improved.yaml), thesis faults, 5 cm / 10 deg jitter around the file's
# start, 3 600 s cap. The world `ramps-and-hills` is imported from ../shared/cybersim when the sweep starts
# (sim/world/builtin.py); without that folder it stops with one clear error. Twin: cybersim-terrain-thesis.
name: cybersim-terrain-improved
description: "Issue 11: CyberSim Ramps and hills (mesh terrain), improved controller"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
worlds: [ramps-and-hills]
seeds: 50
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
