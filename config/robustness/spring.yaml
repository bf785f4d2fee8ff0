# Robustness variant: a tangential spring (static friction).  Laid over the baseline:
#   snakemake --cores 2 --configfile config/robustness/viscous.yaml config/robustness/spring.yaml
# contact.tangential: spring is gran/hooke/history with k_t = 2/7 k_n and the baseline's
# damping gamma_t = gamma_n/2 and cap mu F_n: a contact loaded tangentially below mu F_n holds,
# where the viscous force of the baseline vanishes with the sliding speed.
study: robust_spring
contact:
  tangential: spring
