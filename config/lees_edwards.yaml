# The quick default study (config/config.yaml) in the Lees-Edwards geometry: bulk shear in a
# box periodic in x and y, no walls.  The same 200 disks, L_x = 16 and nu; the box height L_y
# is the gap H the walls would have at that nu, and every speed v_wall is the wall-equivalent
# speed gamma_dot * L_y, so each run has the shear rate of its walls counterpart.  In the ramp
# the box height shrinks as the walls' gap does (fix deform y vel).
# Keys, units, ranges and defaults: workflow/schemas/config.schema.yaml
study: lees_edwards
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
  # as in the quick study: its runs are too short for most of them to pass the stationarity
  # test, so every point is fitted (unsteady ones are drawn open)
  steady_only: false
