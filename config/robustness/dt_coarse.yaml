# Robustness variant: time step t_c/25 (baseline t_c/50): every run costs half.  Laid over the
# baseline:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/dt_coarse.yaml
study: robust_dt_coarse
seeds: [1, 2, 3]
contact:
  dt_per_tc: 0.04
