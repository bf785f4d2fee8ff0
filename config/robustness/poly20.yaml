# Robustness variant: diameters uniform within +-20 % (baseline +-10 %).  Laid over the
# baseline:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/poly20.yaml
# The paper: "the results are very similar for different ranges of particle sizes".
study: robust_poly20
seeds: [1, 2, 3]
system:
  polydispersity: 0.2
