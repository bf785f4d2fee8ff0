# Hertz-Mindlin disks: the quick study (config/config.yaml) with Hertz normal forces and
# Mindlin tangential springs instead of linear springs, to test the paper's own estimate
# R_E = C (P/E_y)^(2/3) P/(rho v^2) of when elastic energy dominates (derived for Hertz
# contacts).  Laid over the quick config, a study of its own:
#   snakemake --cores 2 --configfile config/config.yaml config/hertz.yaml
# Young's modulus 1e7 m_d/(tau^2 d_m) (contact modulus E* = 5.5e6): the elastic contact time
# of the mean pair at the study's fastest wall (v = 10) is t_c = 0.00364 tau, dt = t_c/50.
# Cost model: python -m simulation.cost config/config.yaml config/hertz.yaml
study: hertz
contact:
  model: hertz
  youngs_modulus: 1.0e+7
  poisson: 0.3
  e_n: 0.5
  mu: 0.5
