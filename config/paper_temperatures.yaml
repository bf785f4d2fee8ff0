# Every effective temperature at the same state points, at the paper's size: the study of
# config/paper_einstein.yaml (2000 disks in bulk shear, ladders at nu = 0.80, 0.82, 0.86, three
# seeds) with four speeds per ladder and the weak-field protocol of config/einstein_weak.yaml:
# each rung continued without a field (D, the Green-Kubo and density temperatures) and at
# 0.005, 0.01 and 0.02 P d_m (the mobility in its linear regime).  An overlay:
#   snakemake --cores 2 --configfile config/paper_einstein.yaml config/paper_temperatures.yaml
# The mobility's relative error goes as 1/sqrt(tracers x strain): 2000 disks over strain 10 per
# continuation resolve it about as well as 200 disks over strain 100 (config/einstein_weak.yaml
# runs 120), for a third of the cost of strain 30, which would not fit one working session.
# The slowest rung is v = 5, not 3: a continuation's cost goes as 1/v, and at v = 3 the
# slowest rungs alone would cost more than the three faster ones together.
# 200 frames per continuation keep 20 per unit strain, the lag grid the Einstein fit needs.
# Cost model: python -m simulation.cost config/paper_einstein.yaml config/paper_temperatures.yaml
study: paper_temperatures
sweeps:
  - nu: 0.80
    v_wall: [5.0, 10.0, 20.0, 40.0]
    start: ladder
    strain: 1.0
    max_time: 100.0
  - nu: 0.82
    v_wall: [5.0, 10.0, 20.0, 40.0]
    start: ladder
    strain: 1.0
    max_time: 100.0
  - nu: 0.86
    v_wall: [5.0, 10.0, 20.0, 40.0]
    start: ladder
    strain: 1.0
    max_time: 100.0
response:
  enabled: true
  source: sweep
  force: [0.0, 0.005, 0.01, 0.02]
  strain: 10.0
  max_lag_strain: 2.0
  fit_from_strain: 1.0
  frames: 200
  heavy_fraction: 0.1
  heavy_mass_ratio: 4.0
