# The slow end of the paper's speed sweeps, in a smaller system: 200 disks between walls 16 d_m
# long (gap H = 11.5 d_m at nu = 0.86 against 37 d_m in config/paper.yaml), continuation ladders
# from v = 1 down to v = 0.001 at nu = 0.86 (v* = 2e-6) and down to v = 0.01 at nu = 0.80, three
# seeds. A run costs steps = strain * H / (v * dt), so the v = 0.001 rung (strain 0.4) is
# 4.5e7 steps; each ladder is one chain of runs, the seeds run side by side. At nu = 0.80 each
# rung runs strain 1.5 (below jamming the relaxation after a step down takes longer).
# The speeds v = 0.1, 0.3 and 1 overlap with config/paper.yaml and measure the size effect.
study: paper_slow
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
  frames: 100
  min_sample_tc: 5.0
steady:
  nu: []
sweeps:
  - nu: 0.80
    v_wall: [0.01, 0.03, 0.1, 0.3, 1.0]
    start: ladder
    # below jamming a step down in speed relaxes over more strain than in the jammed state:
    # with strain 0.4 per rung U and T_g still drifted by 30-60 % (docs/reproduction.md)
    strain: 1.5
    max_time: 5000.0
    min_time: 5.0
  - nu: 0.86
    v_wall: [0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0]
    start: ladder
    strain: 0.4
    max_time: 5000.0
    min_time: 5.0
ramp:
  enabled: false
analysis:
  cell_width: 2.0
  window_frames: 10
  # the ln v fits use the slowest 70 % of the steady speeds: the five speeds v <= 0.1 at nu = 0.86
  slow_fraction: 0.7
