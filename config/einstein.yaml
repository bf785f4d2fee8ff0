# Quick Einstein-relation study: which temperature acts as one?  Bulk shear (Lees-Edwards) of
# 200 disks; at each nu a continuation ladder v = 10, 3, 1 (steady states over a decade of
# shear rate), and every rung continued with a colour field along y at two force amplitudes
# (f = 0.05 and 0.1 P d_m, P the rung's measured pressure: the linear-response check), with
# 10 % heavy tracers of 4x the mass (the zeroth-law check).  A few minutes on 2 cores: the
# 200-disk box resolves the mobility only roughly (see docs/reproduction.md for the scale the
# answer needs; config/paper_einstein.yaml).
# Keys, units, ranges and defaults: workflow/schemas/config.schema.yaml
study: einstein
geometry: lees_edwards
seeds: [1]
system:
  n_flow: 200
  wall_length: 16.0
contact:
  k_n: 2.0e+5
  e_n: 0.5
  mu: 0.5
  dt_per_tc: 0.02
output:
  frames: 80
  min_sample_tc: 5.0
steady:
  nu: [0.86]
  v_wall: 1.0
  strain: 2.0
  max_time: 60.0
sweeps:
  - nu: 0.80
    v_wall: [1.0, 3.0, 10.0]
    start: ladder
    strain: 2.0
    max_time: 100.0
  - nu: 0.86
    v_wall: [1.0, 3.0, 10.0]
    start: ladder
    strain: 2.0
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
