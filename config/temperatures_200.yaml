# Every effective temperature at the state points of config/paper_temperatures.yaml, in a
# 200-disk box: bulk shear (Lees-Edwards, L_x = 16 d_m) at nu = 0.80, 0.82, 0.86, three seeds,
# continuation ladders at the shear rates of the 2000-disk study's three faster speeds (v scaled
# by the ratio of the box heights, about 0.31: v = 12, 6, 3 here for 40, 20, 10 there), each
# rung continued without a field and at 0.005, 0.01 and 0.02 P d_m.  Its continuations of
# strain 30 hold about 30 stress correlation times each, enough for a Green-Kubo estimate per
# run; a fourth, slower rung (v = 1.5, as v = 5 there) would cost as much as these three
# together (cost ~ 1/v).
#   snakemake --cores 2 --configfile config/temperatures_200.yaml
# Cost model: python -m simulation.cost config/temperatures_200.yaml
study: temperatures_200
geometry: lees_edwards
seeds: [1, 2, 3]
system:
  n_flow: 200
  wall_length: 16.0
  polydispersity: 0.1
contact:
  k_n: 2.0e+5
  e_n: 0.5
  mu: 0.5
  dt_per_tc: 0.02
output:
  frames: 80
  min_sample_tc: 5.0
steady:
  nu: []
sweeps:
  - nu: 0.80
    v_wall: [3.0, 6.0, 12.0]
    start: ladder
    strain: 2.0
    max_time: 100.0
  - nu: 0.82
    v_wall: [3.0, 6.0, 12.0]
    start: ladder
    strain: 2.0
    max_time: 100.0
  - nu: 0.86
    v_wall: [3.0, 6.0, 12.0]
    start: ladder
    strain: 2.0
    max_time: 100.0
ramp:
  enabled: false
response:
  enabled: true
  source: sweep
  force: [0.0, 0.005, 0.01, 0.02]
  strain: 30.0
  max_time: 5000.0
  max_lag_strain: 2.0
  fit_from_strain: 1.0
  frames: 600
  heavy_fraction: 0.1
  heavy_mass_ratio: 4.0
analysis:
  cell_width: 2.0
  window_frames: 10
  steady_only: false
