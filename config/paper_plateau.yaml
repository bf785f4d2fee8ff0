# The quasi-static plateau at the paper's size: 2000 disks at nu = 0.86 in the Lees-Edwards
# box, a ladder from v = 1 down to v = 0.01 (I ~ 1e-5, where the 200-disk system levels
# off), three seeds.  Laid over the paper config, a study of its own:
#   snakemake --cores 2 --configfile config/paper.yaml config/paper_plateau.yaml
# Cost model: python -m simulation.cost config/paper.yaml config/paper_plateau.yaml
# (estimated before the run: 443 core-minutes at 1.2e7 atom-steps/s, at least 222 min on
# 2 cores, one seed's ladder 148 min; the v = 0.01 rungs, 36e6 steps each, are 68 % of it;
# it took 416 core-minutes at the measured quiet rate, 1.28e7).  The time step t_c/25 of
# config/sensitivity/dt_coarse.yaml would halve it where it is shown to hold.
# Geometry: bulk shear.  Per unit strain both geometries cost the same (the walls add 5 % of
# frozen disks); measured at nu = 0.86, v = 0.1 on 2000 disks, a walls rung is steady after
# strain 0.06-0.27 and a bulk rung after 0.09 (three seeds, config/paper_bulk.yaml), and
# against I the two fall on one curve, so the bulk, without wall slip and with one shear rate
# across the box, is the cleaner test.  Strain 1 per rung leaves the stationarity test's
# power at about 0.7-0.8 on these slow rungs (0.48-0.56 at strain 2, v = 0.1): the plateau's
# verdict rests on the seed-to-seed scatter more than on the drift test.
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
