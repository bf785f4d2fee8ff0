# Robustness variant: friction coefficient mu = 0.1 (baseline 0.5).  Laid over the baseline:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/mu_low.yaml
study: robust_mu_low
seeds: [1, 2, 3]
contact:
  mu: 0.1
