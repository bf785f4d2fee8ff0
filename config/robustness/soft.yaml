# Robustness variant: k_n x 0.1 (2e4).  Laid over the baseline:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/soft.yaml
# The time step is t_c/50 of the softer spring, 3.2x longer, so a run at a given wall speed
# costs 1/3.2; but the pressure falls about as k_n, so at a given inertial number the wall is
# 3x slower and the cost the same.  In the rigid (quasi-static) limit the results in units
# of P d_m^2 and against I do not depend on k_n.  The stiffness number k_n/(P d_m) of each run is in the robustness table.
study: robust_soft
seeds: [1, 2, 3]
contact:
  k_n: 2.0e+4
