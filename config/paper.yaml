# Paper scale (Kondic & Behringer): ~2000 disks, wall length 50 d_m, radius variability 10%,
# e_n = 0.5, the paper's volume fractions, and a speed sweep as wide as a 2-core machine allows
# in about an hour. Each sweep run starts from a packing at rest; slow runs are capped by
# max_time, so they cover less strain than fast ones (each run's meta.json, the sweep tables
# and docs/reproduction.md say how much).
# Expected time: about an hour with `snakemake --cores 2` on a 2-core machine (measured figure
# in docs/performance.md and docs/reproduction.md).
study: paper
seeds: [1]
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
  nu: [0.78, 0.80, 0.82, 0.86]
  v_wall: 1.0
  strain: 3.0
  max_time: 150.0
sweeps:
  - nu: 0.80
    v_wall: [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 40.0]
    strain: 0.5
    max_time: 1000.0
    min_time: 5.0
  - nu: 0.86
    v_wall: [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 40.0]
    strain: 0.5
    max_time: 1000.0
    min_time: 5.0
ramp:
  nu_start: 0.65
  nu_end: 0.90
  v_wall: 1.0
  time: 200.0
  nu_bins: [0.70, 0.75, 0.80, 0.84, 0.88]
analysis:
  cell_width: 4.0
  window_frames: 10
