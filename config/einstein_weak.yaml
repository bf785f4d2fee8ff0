# The Einstein relation in its linear regime at one state point: bulk shear (Lees-Edwards) of
# 200 disks at nu = 0.86, v = 1 (three seeds), each steady run continued four times, without
# a field (the unperturbed D) and with colour fields of 0.005, 0.01 and 0.02 P d_m (P the
# steady run's measured pressure), 10 % heavy tracers of 4x the mass, strain 120 per
# continuation (2400 frames, time origins every 2 strain).
#   snakemake --cores 2 --configfile config/einstein_weak.yaml
# einstein_linear.csv: D from the field-free run, mu from the three weak fields, the linear
# response checked on both (docs/analysis.md, *The linear regime*); green_kubo.csv and
# density_fluctuations.csv: the Green-Kubo and density temperatures of the same runs, and
# temperature_comparison.csv all of them side by side.
# Cost: python -m simulation.cost config/einstein_weak.yaml (most of it the twelve
# continuations).
study: einstein_weak
geometry: lees_edwards
seeds: [1, 2, 3]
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
# ladders at the neighbouring volume fractions (v = 3 then 1), only for the pressure slope
# dP/dnu of the density temperature at v = 1 (no response runs: those continue the steady runs)
sweeps:
  - nu: 0.84
    v_wall: [3.0, 1.0]
    strain: 2.0
    max_time: 60.0
  - nu: 0.88
    v_wall: [3.0, 1.0]
    strain: 2.0
    max_time: 60.0
ramp:
  enabled: false
response:
  enabled: true
  source: steady
  force: [0.0, 0.005, 0.01, 0.02]
  strain: 120.0
  max_time: 5000.0
  max_lag_strain: 2.0
  fit_from_strain: 1.0
  frames: 2400
  heavy_fraction: 0.1
  heavy_mass_ratio: 4.0
analysis:
  cell_width: 2.0
  window_frames: 10
  steady_only: false
