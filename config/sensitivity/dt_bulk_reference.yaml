# The reference of config/sensitivity/dt_bulk_coarse.yaml: the same runs at the default time
# step t_c/50.  Overlay on the paper config, a study of its own:
#   snakemake --cores 2 --configfile config/paper.yaml config/sensitivity/dt_bulk_reference.yaml
study: paper_dt_bulk_reference
geometry: lees_edwards
contact: {dt_per_tc: 0.02}
steady: {nu: [], v_wall: 1.0}
ramp: {enabled: false}
sweeps:
  - {nu: 0.80, v_wall: [1.0, 10.0], start: ladder, strain: 2.0, max_time: 200.0, min_time: 5.0}
  - {nu: 0.86, v_wall: [1.0, 10.0], start: ladder, strain: 2.0, max_time: 200.0, min_time: 5.0}
