# The paper-scale bulk-shear comparison: laid over config/paper.yaml,
#   snakemake all --cores 2 --configfile config/paper.yaml config/paper_lees_edwards.yaml
# The same 2000 disks, ν and speeds as the walls study (the box height L_y is the walls'
# gap H at each ν, and v = γ̇ L_y), without walls (docs/reproduction.md, "Walls against
# Lees-Edwards"). Kept to what the comparison needs: the steady runs at the four ν, the
# ramp, and one seed of the ν = 0.86 ladder.
study: paper_lees_edwards
geometry: lees_edwards
sweeps:
  - nu: 0.86
    v_wall: [0.1, 0.3, 1.0, 3.0, 10.0, 40.0]
    seeds: [1]
    start: ladder
    strain: 0.5
    max_time: 1000.0
    min_time: 5.0
