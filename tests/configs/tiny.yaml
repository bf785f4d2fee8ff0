# Seconds-scale study for the tests: every protocol, tiny system, short runs.
study: tiny
seeds: [1]
system:
  n_flow: 60
  wall_length: 10.0
output:
  frames: 12
  min_sample_tc: 2.0
  checkpoints: 2
steady:
  nu: [0.80, 0.86]
  v_wall: 1.0
  strain: 0.3
  max_time: 2.0
sweeps:
  - nu: 0.86
    v_wall: [0.1, 1.0, 10.0]
    start: ladder
    strain: 0.3
    max_time: 2.0
ramp:
  nu_start: 0.70
  nu_end: 0.86
  # two speeds: a ramp per speed (the second over a third of the time), the crossover of each
  v_wall: [1.0, 3.0]
  time: 2.0
  nu_bins: [0.75, 0.80, 0.85]
  nu_halfwidth: 0.02
analysis:
  cell_width: 1.5
  window_frames: 3
  # runs of 4 windows are too short for the stationarity test to pass: fit every point
  # (the test itself is checked in tests/test_stationarity.py and on real runs)
  steady_only: false
