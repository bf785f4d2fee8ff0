# Overlay on a robustness study: the crossover nu_c (where the elastic energy overtakes the
# kinetic temperature) from ramps at two shear speeds, three seeds each: the box shrinks from
# nu = 0.70 to 0.88 while it is sheared at v = 1 over 80 tau, and at v = 0.3 over 80/0.3 tau
# (simulation.study.ramp_time: the same strain per unit of nu at both speeds).  No ladders:
# laid last over a variant, it makes a study of the variant's ramps alone, named on the
# command line (<variant>_ramps):
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/mu_low.yaml \
#       config/robustness/ramps.yaml --config study=robust_mu_low_ramps
# The ramp_timeseries table gives each ramp's nu_c; the report's crossover block compares
# them with the baseline's (robust_viscous_ramps; analysis.study.robustness.compare_crossover).
# Cost: about 3.5 core-minutes per seed for the baseline's stiffness (a v = 1 ramp of 8e5
# steps and a v = 0.3 ramp of 2.7e6 at 1.6e4 steps/s), 11 for the three seeds.
seeds: [1, 2, 3]
# 200 frames, 20 windows of 10: a window spans 0.009 in nu, finer than the 0.01 of a detail
output:
  frames: 200
sweeps: []
ramp:
  enabled: true
  nu_start: 0.70
  nu_end: 0.88
  v_wall: [1.0, 0.3]
  time: 80.0
  nu_bins: [0.75, 0.80, 0.85]
