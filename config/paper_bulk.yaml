# Bulk shear at the paper's size, both volume fractions, three seeds: the Lees-Edwards box
# (no walls; box height = the walls' gap at each nu, v = gamma_dot L_y, so a rung has the
# gamma_dot of the walls' rung at the same v) with the ladders of config/paper.yaml, every
# rung sheared over strain 2.  Laid over the paper config, a study of its own:
#   snakemake --cores 2 --configfile config/paper.yaml config/paper_bulk.yaml
# Strain per rung, measured: 2000-disk Lees-Edwards rungs of strain 1 (config/paper_einstein.yaml,
# 7 analysed windows over strain 0.69) detect a drift of U or T_g of 13-24 % at 3 sigma
# (detectable_drift); the error falls as 1/sqrt(windows), so strain 2 brings it to about
# 10-17 %, under the 20 % the fits ask for.
# Cost model (python -m simulation.cost on the two files laid over each other, 1.2e7
# atom-steps/s): 36 rungs, see the workflow's own estimate when it starts.
study: paper_bulk
geometry: lees_edwards
steady: {nu: [], v_wall: 1.0}
ramp: {enabled: false}
sweeps:
  - nu: 0.80
    v_wall: [0.1, 0.3, 1.0, 3.0, 10.0, 40.0]
    seeds: [1, 2, 3]
    start: ladder
    strain: 2.0
    max_time: 2000.0
    min_time: 5.0
  - nu: 0.86
    v_wall: [0.1, 0.3, 1.0, 3.0, 10.0, 40.0]
    seeds: [1, 2, 3]
    start: ladder
    strain: 2.0
    max_time: 2000.0
    min_time: 5.0
