# Paper scale: ~2000 disks, wall length 50 d_m, the paper's volume fractions and a speed sweep
# as wide as a 2-core machine allows in about two hours. Slow runs are capped by max_time,
# so they cover less strain than fast ones; each run's meta.json and the tables say how much.
study: paper
seeds: [1]
system:
  n_flow: 2000
  wall_length: 50.0
  polydispersity: 0.1
contact:
  k_n: 2.0e+5
  e_n: 0.5
  mu: 0.5
  dt_per_tc: 0.02
output:
  frames: 100
  min_sample_tc: 5.0
steady:
  nu: [0.76, 0.80, 0.82, 0.86]
  v_wall: 1.0
  strain: 2.0
  max_time: 40.0
sweeps:
  - nu: 0.80
    v_wall: [0.001, 0.01, 0.1, 1.0, 10.0, 40.0]
    strain: 1.0
    max_time: 20.0
  - nu: 0.86
    v_wall: [0.001, 0.01, 0.1, 1.0, 10.0, 40.0]
    strain: 1.0
    max_time: 20.0
ramp:
  nu_start: 0.65
  nu_end: 0.90
  v_wall: 1.0
  time: 100.0
  nu_bins: [0.70, 0.75, 0.80, 0.85, 0.88]
analysis:
  cell_width: 4.0
  window_frames: 10
