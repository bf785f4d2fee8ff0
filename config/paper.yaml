# Paper scale (Kondic & Behringer): ~2000 disks, wall length 50 d_m, radius variability 10%,
# e_n = 0.5, the paper's volume fractions. The speed sweeps are continuation ladders (the
# fastest speed starts from rest, each slower one continues from the next faster one's final
# state) with three seeds, from v = 40 down to v = 0.1. The slow end of the sweeps (down to
# v = 0.001 at nu = 0.86) runs in a smaller system, config/paper_slow.yaml, because the cost of
# a run is steps = strain * H / (v * dt): at v = 0.001 a strain of 0.4 across the 2000-disk gap
# (H = 37 d_m) would take 1.5e8 steps, about 7 hours on one core.
# The overlap speeds v = 0.1 ... 1 of the two studies measure the size effect
# (docs/reproduction.md).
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
    v_wall: [0.1, 0.3, 1.0, 3.0, 10.0, 40.0]
    seeds: [1, 2, 3]
    start: ladder
    # below jamming a step down in speed relaxes over more strain: with 0.5 per rung U still
    # drifted by 30-85 % over the analysed part (docs/reproduction.md)
    strain: 1.5
    max_time: 1000.0
    min_time: 5.0
  - nu: 0.86
    v_wall: [0.1, 0.3, 1.0, 3.0, 10.0, 40.0]
    seeds: [1, 2, 3]
    start: ladder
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
