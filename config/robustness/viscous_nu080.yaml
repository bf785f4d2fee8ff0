# The robustness baseline's fast end alone: the viscous law's ladder v = 3, 1, 0.3 at
# nu = 0.80, three seeds (the variants' nu = 0.80 rungs are compared with it).  An overlay:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/viscous_nu080.yaml
study: robust_viscous_nu080
seeds: [1, 2, 3]
sweeps:
  - nu: 0.80
    v_wall: [0.3, 1.0, 3.0]
    start: ladder
    strain: 2.0
    power: 0.2
    max_strain: 2.0
    max_time: 10000.0
    min_time: 5.0
