# Overlay on a friction law's robustness study: the same law with 2000 disks (L_x = 50 d_m,
# the paper's size), the ladder v = 3, 1 at nu = 0.86, three seeds: at the shear rates of the
# 200-disk ladder's v = 1 and 0.33 (the box is 3x higher), so inside its range of I, where
# the robustness comparison at equal I (analysis.study.robustness.compare_at_equal_I) tells
# whether 200 disks give the 2000-disk values.  A study of its own, named on the command line:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/spring.yaml \
#       config/robustness/size_2000.yaml --config study=robust_spring_2000
# (the viscous law: without the middle file, study=robust_viscous_2000).
# Cost: python -m simulation.cost config/robustness/viscous.yaml config/robustness/size_2000.yaml
system:
  n_flow: 2000
  wall_length: 50.0
seeds: [1, 2, 3]
sweeps:
  - nu: 0.86
    v_wall: [1.0, 3.0]
    start: ladder
    strain: 2.0
    power: 0.2
    max_strain: 2.0
    max_time: 100000.0
    min_time: 5.0
