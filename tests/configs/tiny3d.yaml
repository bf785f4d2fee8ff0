# Seconds-scale 3D study for the tests: the tiny study's protocols with 80 spheres in a
# 4 x 4 d_m box periodic in x and z (gap about 4.6 d_m at nu = 0.58).
study: tiny3d
dimension: 3
seeds: [1]
system:
  n_flow: 80
  wall_length: 4.0
  box_depth: 4.0
output:
  frames: 12
  min_sample_tc: 2.0
  checkpoints: 2
steady:
  nu: [0.54, 0.60]
  v_wall: 1.0
  strain: 0.3
  max_time: 2.0
sweeps:
  - nu: 0.60
    v_wall: [0.1, 1.0, 10.0]
    start: ladder
    strain: 0.3
    max_time: 2.0
ramp:
  nu_start: 0.50
  nu_end: 0.62
  v_wall: 1.0
  time: 2.0
  nu_bins: [0.54, 0.58]
  nu_halfwidth: 0.02
analysis:
  cell_width: 1.5
  window_frames: 3
  steady_only: false
