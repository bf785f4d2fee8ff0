# The Einstein-relation temperature at the paper's size: bulk shear (Lees-Edwards) of 2000
# disks (L_x = 50 d_m, the box height the walls' gap at each nu), continuation ladders at
# nu = 0.80, 0.82 and 0.86, and every rung continued with a colour field along y at two
# amplitudes f = 0.05 and 0.1 P d_m (the linear-response check) with 10 % heavy tracers of 4x
# the mass (the zeroth-law check).  A study of its own:
#   snakemake --cores 2 --configfile config/paper_einstein.yaml
# Cost model (python -m simulation.cost config/paper_einstein.yaml, 1.2e7 atom-steps/s):
# 88 core-minutes per seed at v = 40, 10, 3, so 264 core-minutes for the three seeds (at
# least 132 min on 2 cores); a v = 1 rung (I ~ 1e-3 at nu = 0.86) would cost about 190
# core-minutes more per seed: the strain a response run needs is fixed (D_y ~ gamma_dot
# d_m^2), so its time grows as 1/v.
# Keys, units, ranges and defaults: workflow/schemas/config.schema.yaml
study: paper_einstein
geometry: lees_edwards
seeds: [1, 2, 3]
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
  nu: [0.86]
  v_wall: 1.0
  strain: 0.5
  max_time: 20.0
sweeps:
  - nu: 0.80
    v_wall: [3.0, 10.0, 40.0]
    start: ladder
    strain: 1.0
    max_time: 100.0
  - nu: 0.82
    v_wall: [3.0, 10.0, 40.0]
    start: ladder
    strain: 1.0
    max_time: 100.0
  - nu: 0.86
    v_wall: [3.0, 10.0, 40.0]
    start: ladder
    strain: 1.0
    max_time: 100.0
ramp:
  enabled: false
response:
  enabled: true
  source: sweep
  force: [0.05, 0.1]
  strain: 30.0
  max_lag_strain: 2.0
  fit_from_strain: 1.0
  frames: 600
  heavy_fraction: 0.1
  heavy_mass_ratio: 4.0
analysis:
  cell_width: 2.0
  window_frames: 10
  steady_only: false
