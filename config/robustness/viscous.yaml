# Robustness of the paper's results to the contact law and its parameters: the baseline.
# 200 disks in the Lees-Edwards box (L_x = 16 d_m), the paper's viscous tangential force
# (gran/hooke, k_n = 2e5, e_n = 0.5, mu = 0.5, dt = t_c/50), a continuation ladder at
# nu = 0.86 from v = 1 down to v = 0.003 (I ~ 1e-5, where the 2000-disk plateau study ends)
# and the fast end at nu = 0.80, five seeds, strain 2 per rung (windows of 0.25 strain).
# Every variant in this directory is this file with one thing changed (its own study name).
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml
# Power: each rung records whether the stationarity test would find a 20 % drift of U or T_g
# with 80 % probability (power: 0.2); at 200 disks the per-window scatter of U is about 28 %
# (windows of 0.25 strain), so the target needs strains of order 100 per rung and max_strain
# is left at one chunk: the comparisons rest on the five seeds' scatter.
# Cost model: python -m simulation.cost config/robustness/viscous.yaml
study: robust_viscous
geometry: lees_edwards
seeds: [1, 2, 3, 4, 5]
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
ramp:
  enabled: false
sweeps:
  - nu: 0.86
    v_wall: [0.003, 0.01, 0.03, 0.1, 0.3, 1.0]
    start: ladder
    strain: 2.0
    power: 0.2
    max_strain: 2.0
    max_time: 100000.0
    min_time: 5.0
  - nu: 0.80
    v_wall: [0.3, 1.0, 3.0]
    start: ladder
    strain: 2.0
    power: 0.2
    max_strain: 2.0
    max_time: 10000.0
    min_time: 5.0
analysis:
  cell_width: 2.0
  window_frames: 10
  slow_fraction: 0.7
