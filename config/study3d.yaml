# The 3D study: 1000 Hertz-Mindlin spheres between two walls of frozen spheres (an 8 x 8 d_m
# box periodic in x and z, gap about 14 d_m at nu = 0.60), volume fractions around and above
# frictional jamming (near 0.58 at mu = 0.5), continuation ladders v = 3 ... 0.1 at
# nu = 0.56 and 0.62, two seeds.  Laid over the quick 3D config, a study of its own:
#   snakemake --cores 2 --configfile config/quick3d.yaml config/study3d.yaml
# Young's modulus 1e7 m_d/(tau^2 d_m), as in config/hertz.yaml (the Hertz disks): the time
# step is t_c/50 of the mean pair at the fastest wall, v = 3.
# Cost model: python -m simulation.cost config/quick3d.yaml config/study3d.yaml (it assumes
# the 2D linear-spring rate; 3D Hertz spheres run at about a fifth of it, so multiply by ~5).
study: study3d
seeds: [1, 2]
system:
  n_flow: 1000
  wall_length: 8.0
  box_depth: 8.0
contact:
  model: hertz
  youngs_modulus: 1.0e+7
  poisson: 0.3
  e_n: 0.5
  mu: 0.5
steady:
  nu: [0.54, 0.57, 0.60, 0.63]
  v_wall: 1.0
  strain: 2.0
  max_time: 60.0
sweeps:
  - nu: 0.56
    v_wall: [0.1, 0.3, 1.0, 3.0]
    start: ladder
    strain: 1.0
    max_time: 300.0
  - nu: 0.62
    v_wall: [0.1, 0.3, 1.0, 3.0]
    start: ladder
    strain: 1.0
    max_time: 300.0
ramp:
  nu_start: 0.50
  nu_end: 0.64
  v_wall: 1.0
  time: 40.0
  nu_bins: [0.54, 0.58, 0.62]
