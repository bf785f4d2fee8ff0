# Robustness variant: k_n x 10 (2e6).  Laid over the baseline:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/stiff.yaml
# The time step shrinks as k_n^(-1/2): every run costs 3.2x the baseline's.
study: robust_stiff
seeds: [1, 2, 3]
contact:
  k_n: 2.0e+6
