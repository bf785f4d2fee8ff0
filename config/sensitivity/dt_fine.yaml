# Sensitivity of the paper study to the time step t_c/100 (default t_c/50): steady runs at
# nu = 0.80 and 0.86 (v = 1, strain 1) and a sweep point at v = 1 and 10 (nu = 0.86), at the
# paper scale. Overlay on the paper config:
#   snakemake --cores 2 --configfile config/paper.yaml config/sensitivity/dt_fine.yaml
study: paper_dt_fine
contact: {dt_per_tc: 0.01}
steady: {nu: [0.80, 0.86], v_wall: 1.0, strain: 1.0, max_time: 150.0}
sweeps:
  - {nu: 0.86, v_wall: [1.0, 10.0], strain: 0.5, max_time: 100.0, min_time: 5.0}
ramp: {enabled: false}
