# Quick default study: small system, every protocol, minutes on 2 cores.
# Keys, units, ranges and defaults: workflow/schemas/config.schema.yaml
study: quick
seeds: [1]
system:
  n_flow: 300
  wall_length: 20.0
contact:
  k_n: 2.0e+5
  e_n: 0.5
  mu: 0.5
  dt_per_tc: 0.02
output:
  frames: 60
  min_sample_tc: 5.0
steady:
  nu: [0.76, 0.80, 0.83, 0.86]
  v_wall: 1.0
  strain: 2.0
  max_time: 40.0
sweeps:
  - nu: 0.80
    v_wall: [0.01, 0.1, 1.0, 10.0]
    strain: 1.0
    max_time: 10.0
  - nu: 0.86
    v_wall: [0.01, 0.1, 1.0, 10.0]
    strain: 1.0
    max_time: 10.0
ramp:
  nu_start: 0.65
  nu_end: 0.88
  v_wall: 1.0
  time: 40.0
analysis:
  cell_width: 2.0
  window_frames: 10
