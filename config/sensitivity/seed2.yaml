# Sensitivity of the paper study to the seed: the sweep endpoints with a second packing.
# Overlay on the paper config:
#   snakemake --cores 2 --configfile config/paper.yaml config/sensitivity/seed2.yaml
study: paper_seed2
seeds: [2]
steady: {nu: [0.86]}
sweeps:
  - {nu: 0.80, v_wall: [0.01, 40.0], strain: 0.5, max_time: 1000.0, min_time: 5.0}
  - {nu: 0.86, v_wall: [0.01, 40.0], strain: 0.5, max_time: 1000.0, min_time: 5.0}
ramp: {enabled: false}
