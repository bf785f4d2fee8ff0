# Robustness variant: a bidisperse packing, diameters 1 : 1.4 in equal numbers (baseline:
# uniform within +-10 %).  Laid over the baseline:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/bidisperse.yaml
# The paper: "the results are very similar for ... a bidisperse distribution".
study: robust_bidisperse
seeds: [1, 2, 3]
system:
  size_distribution: bidisperse
  bidisperse_ratio: 1.4
