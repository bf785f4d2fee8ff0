# Quick 3D study: 400 polydisperse spheres between two walls of frozen spheres (a 6 x 6
# d_m box periodic in x and z, gap about 9 d_m), every protocol but the Einstein response
# and every figure, a few minutes on 2 cores:
#   snakemake --cores 2 --configfile config/quick3d.yaml
# nu is a volume fraction here. These are the paper's linear springs, whose friction is a
# capped viscous force with no tangential spring: it holds no static load, so the spheres
# jam near the frictionless random close packing, nu = 0.64 (Hertz-Mindlin spheres, whose
# tangential springs do, jam near 0.58: config/study3d.yaml). The steady runs and ladders
# straddle 0.64 as 2D's 0.80-0.86 straddle the disks' 0.82.
# Keys, units, ranges and defaults: workflow/schemas/config.schema.yaml.
study: quick3d
dimension: 3
seeds: [1]
system:
  n_flow: 400
  wall_length: 6.0
  box_depth: 6.0
contact:
  k_n: 2.0e+5
  e_n: 0.5
  mu: 0.5
  dt_per_tc: 0.02
output:
  frames: 80
  min_sample_tc: 5.0
steady:
  nu: [0.58, 0.62, 0.66]
  v_wall: 1.0
  strain: 2.0
  max_time: 30.0
sweeps:
  - nu: 0.60
    v_wall: [0.1, 0.3, 1.0, 3.0, 10.0]
    start: ladder
    strain: 0.5
    max_time: 60.0
    min_time: 1.0  # v = 10 would cover 0.46 tau, too few frames for two windows
  - nu: 0.66
    v_wall: [0.1, 0.3, 1.0, 3.0, 10.0]
    start: ladder
    strain: 0.5
    max_time: 60.0
    min_time: 1.0  # v = 10 would cover 0.46 tau, too few frames for two windows
ramp:
  nu_start: 0.54
  nu_end: 0.68
  v_wall: 1.0
  time: 40.0
  nu_bins: [0.58, 0.62, 0.66]
analysis:
  cell_width: 2.0
  window_frames: 10
  steady_only: false
