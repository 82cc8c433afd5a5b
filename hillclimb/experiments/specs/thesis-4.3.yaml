# Thesis Table 4.3 (drive speed), rerun with 100 seeded runs per setting instead of two (SPEC §6).
# The other two parameters stay at the thesis defaults (20°, 350 mm, 40 mm/s; thesis chapter 4).
name: thesis-4.3
description: "Thesis Table 4.3: drive speed in Navigation and Hill Climb 1 and 3"
controller:
  kind: c           # the generated C controller (same trace as sismic, ~25x faster); --controller sismic
base:
  N_DIRECTIONS: 18
  CELL_SIZE: 350
grid:
  DRIVE_SPEED: [20, 40, 60, 80, 100]
worlds: [nhc1, nhc3]
seeds: 100
# Clean sensors: the simulator's physics is deterministic, the small start jitter makes runs differ.
# `--faults thesis` reruns with the sensor quirks of thesis 4.4 (docs: README, Experiments).
faults: clean
start_jitter:
  position_sd: 0.02     # m
  heading_sd_deg: 2.0
max_time: 7200          # s
batch: 25              # seeds per task: 4 tasks per (setting, world), 40 per table (benchmarks/sweep_speed.py)
