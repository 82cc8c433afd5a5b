# Sensitivity of the reproduction's conclusions to the simulator settings no source pins down (issue 9
# item 6; README "Thesis reproduction"): each of collision deceleration time (default 30 ms; 15-60 ms),
# accelerometer x/y noise (0.003 g; 0.003-0.02 g) and wheel acceleration (0.5 m/s^2; 0.5-2 m/s^2) is
# moved one at a time to the ends of its plausible range, at the settings the conclusions are about:
# 40 mm/s (the default), 80 mm/s (fails with the thesis faults), 100 mm/s (the false hill), and 750 mm
# cells (the worst cell size). 28 settings x 30 seeds in NHC1, thesis faults, cap 3600 s (affordable on
# two busy cores; the thesis tables use 7200 s, so rates here are not the tables' rates: compare
# each setting with its own default-simulator row).
name: sensitivity
description: "Sensitivity of the speed and cell-size conclusions to collision deceleration, accelerometer noise and wheel acceleration"
controller:
  kind: c
settings:
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 350}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 350, sim.contact_decel_time: 0.015}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 350, sim.contact_decel_time: 0.06}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 350, sim.faults.accel_noise_sd: 0.01}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 350, sim.faults.accel_noise_sd: 0.02}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 350, sim.wheel_accel: 1.0}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 350, sim.wheel_accel: 2.0}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 80, CELL_SIZE: 350}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 80, CELL_SIZE: 350, sim.contact_decel_time: 0.015}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 80, CELL_SIZE: 350, sim.contact_decel_time: 0.06}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 80, CELL_SIZE: 350, sim.faults.accel_noise_sd: 0.01}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 80, CELL_SIZE: 350, sim.faults.accel_noise_sd: 0.02}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 80, CELL_SIZE: 350, sim.wheel_accel: 1.0}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 80, CELL_SIZE: 350, sim.wheel_accel: 2.0}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 100, CELL_SIZE: 350}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 100, CELL_SIZE: 350, sim.contact_decel_time: 0.015}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 100, CELL_SIZE: 350, sim.contact_decel_time: 0.06}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 100, CELL_SIZE: 350, sim.faults.accel_noise_sd: 0.01}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 100, CELL_SIZE: 350, sim.faults.accel_noise_sd: 0.02}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 100, CELL_SIZE: 350, sim.wheel_accel: 1.0}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 100, CELL_SIZE: 350, sim.wheel_accel: 2.0}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 750}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 750, sim.contact_decel_time: 0.015}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 750, sim.contact_decel_time: 0.06}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 750, sim.faults.accel_noise_sd: 0.01}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 750, sim.faults.accel_noise_sd: 0.02}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 750, sim.wheel_accel: 1.0}
  - {N_DIRECTIONS: 18, DRIVE_SPEED: 40, CELL_SIZE: 750, sim.wheel_accel: 2.0}
baseline: {N_DIRECTIONS: 18, CELL_SIZE: 350, DRIVE_SPEED: 40}
worlds: [nhc1]
seeds: 30
faults: thesis
start_jitter:
  position_sd: 0.02     # m
  heading_sd_deg: 2.0
max_time: 3600          # s
batch: 15
