# Issue 11: the CyberSim worlds with a ramp (NHC1, NHC3, south ramp left; 'Ramps and hills' needs the
# terrain branch), improved controller, thesis faults, 5 cm / 10 deg start jitter, 3 600 s cap.
name: cybersim-improved
description: "Issue 11: CyberSim ramp worlds, improved controller"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
worlds: [nhc1, nhc3, south-ramp-left]
seeds: 50
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
