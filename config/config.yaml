# Quick default study: 200 disks, every protocol and figure, a few minutes on 2 cores.
# The sweeps are continuation ladders: v = 10 starts from the packing at rest, each slower
# speed continues from the final state of the next faster one. The slowest speed (0.01) sets
# the cost (a run takes strain * H / (v * dt) steps): its run is capped at max_time.
# Keys, units, ranges and defaults: workflow/schemas/config.schema.yaml
# (lengths in mean diameters d_m, masses in mean-disk masses m_d, times in tau;
#  with k_n = 2e+5 the binary contact time is t_c = 0.0051 tau).
study: quick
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
  nu: [0.76, 0.80, 0.83, 0.86]
  v_wall: 1.0
  strain: 4.0
  max_time: 60.0
sweeps:
  - nu: 0.80
    v_wall: [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0]
    start: ladder
    strain: 0.5
    max_time: 400.0
  - nu: 0.86
    v_wall: [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0]
    start: ladder
    strain: 0.5
    max_time: 400.0
ramp:
  nu_start: 0.65
  nu_end: 0.88
  v_wall: 1.0
  time: 80.0
  nu_bins: [0.70, 0.75, 0.80, 0.85]
analysis:
  cell_width: 2.0
  window_frames: 10
  # the quick study's runs are too short for most of them to pass the stationarity test:
  # fit every point (unsteady ones are drawn open); the paper configs fit steady points only
  steady_only: false
