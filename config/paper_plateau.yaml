# The quasi-static plateau at the paper's size: 2000 disks at nu = 0.86 in the Lees-Edwards
# box, a ladder from v = 1 down to v = 0.01 (I ~ 1e-5, where the 200-disk system levels
# off), three seeds.  Laid over the paper config, a study of its own:
#   snakemake --cores 2 --configfile config/paper.yaml config/paper_plateau.yaml
# Cost model: python -m simulation.cost config/paper.yaml config/paper_plateau.yaml
# (the v = 0.01 rungs are most of it; the time step t_c/25 of
# config/sensitivity/dt_coarse.yaml would halve it where it is shown to hold).
study: paper_plateau
geometry: lees_edwards
steady: {nu: [], v_wall: 1.0}
ramp: {enabled: false}
sweeps:
  - nu: 0.86
    v_wall: [0.01, 0.03, 0.1, 0.3, 1.0]
    seeds: [1, 2, 3]
    start: ladder
    strain: 1.0
    max_time: 5000.0
    min_time: 5.0
