# Overlay on a robustness study: the crossover nu_c (where the elastic energy overtakes the
# kinetic temperature) from ramps at two shear speeds, three seeds each: the box shrinks from
# nu = 0.70 to 0.88 while it is sheared at v = 1 over 80 tau, and at v = 0.3 over 80/0.3 tau
# (simulation.study.ramp_time: the same strain per unit of nu at both speeds).  Laid last, in
# the run directory of the variant's ladders (which it does not rerun):
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/mu_low.yaml \
#       config/robustness/ladder_003.yaml config/robustness/ramps.yaml
# The ramp_timeseries table gives each ramp's nu_c; the report's crossover block compares
# them with the baseline's (analysis.study.robustness.compare_crossover).
# Cost: about 3.5 core-minutes per seed for the baseline's stiffness (a v = 1 ramp of 8e5
# steps and a v = 0.3 ramp of 2.7e6 at 1.6e4 steps/s), 11 for the three seeds.
ramp:
  enabled: true
  nu_start: 0.70
  nu_end: 0.88
  v_wall: [1.0, 0.3]
  time: 80.0
  nu_bins: [0.75, 0.80, 0.85]
