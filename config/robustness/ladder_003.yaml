# Overlay on a robustness study: its ladders at nu = 0.86 down to v = 0.03 and at nu = 0.80, three
# seeds (a third of the cost of the ladder to v = 0.01, whose v = 0.01 rungs are two thirds of
# it).  Laid last:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/mu_low.yaml \
#       config/robustness/ladder_003.yaml
seeds: [1, 2, 3]
sweeps:
  - nu: 0.86
    v_wall: [0.03, 0.1, 0.3, 1.0]
    start: ladder
    strain: 2.0
    power: 0.2
    max_strain: 2.0
    max_time: 100000.0
    min_time: 5.0
  - nu: 0.80
    v_wall: [0.3, 1.0, 3.0]
    start: ladder
    strain: 2.0
    power: 0.2
    max_strain: 2.0
    max_time: 10000.0
    min_time: 5.0
