# The time step t_c/25 against t_c/50 (config/sensitivity/dt_bulk_reference.yaml) in bulk
# shear at the paper's size, where the long slow rungs of config/paper_plateau.yaml would use
# it: Lees-Edwards ladders v = 10 -> 1 at nu = 0.80 and 0.86, strain 2 per rung, one seed.
# Overlay on the paper config, a study of its own:
#   snakemake --cores 2 --configfile config/paper.yaml config/sensitivity/dt_bulk_coarse.yaml
# Compare run by run (ratio and z of T_k, T_e, T_g, E_e, P, mu_eff):
#   python -m simulation.reproduce results/paper_dt_bulk_coarse --compare results/paper_dt_bulk_reference
study: paper_dt_bulk_coarse
geometry: lees_edwards
contact: {dt_per_tc: 0.04}
steady: {nu: [], v_wall: 1.0}
ramp: {enabled: false}
sweeps:
  - {nu: 0.80, v_wall: [1.0, 10.0], start: ladder, strain: 2.0, max_time: 200.0, min_time: 5.0}
  - {nu: 0.86, v_wall: [1.0, 10.0], start: ladder, strain: 2.0, max_time: 200.0, min_time: 5.0}
