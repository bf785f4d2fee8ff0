# Robustness variant: friction coefficient mu = 1.0 (baseline 0.5).  Laid over the baseline:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/mu_high.yaml
study: robust_mu_high
seeds: [1, 2, 3]
contact:
  mu: 1.0
