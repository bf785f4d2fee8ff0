# Robustness variant: Hertz-Mindlin contacts (pair_style granular, hertz/material with a
# mindlin tangential spring), Young's modulus 1e7, Poisson 0.3, the baseline's e_n and mu.
# Laid over the baseline:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/hertz.yaml
# About twice the baseline's cost (simulation.cost.RELATIVE_RATE: 0.52 of its rate).
study: robust_hertz
contact:
  model: hertz
  youngs_modulus: 1.0e+7
  poisson: 0.3
