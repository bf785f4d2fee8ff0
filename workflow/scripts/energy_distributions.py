"""Rule energy_distributions: the steady runs' per-particle energy histograms and moments,
gathered from their analysis passes; and the scaled distributions of the velocity
fluctuations, energies and contact forces of every steady and sweep run, with their shapes."""

from pathlib import Path

from analysis.core import tables
from analysis.study import distributions
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run_dirs = [Path(p).parent for p in snakemake.input.meta]
hist, moments = distributions.energy_distribution_table(run_dirs)
tables.write_table(hist, snakemake.output.table)
tables.write_table(moments, snakemake.output.moments)
for _, row in moments.iterrows():
    log.info("nu=%.3f %s: excess kurtosis %.3g", row["nu"], row["quantity"], row["excess_kurtosis"])
shape_dirs = [Path(p).parent for p in snakemake.input.shape_meta]
dist = distributions.distribution_tables(shape_dirs)
for name in distributions.DISTRIBUTION_TABLES:
    tables.write_table(dist[name], snakemake.output[name])
for _, row in dist["shapes"].iterrows():
    log.info(
        "%s nu=%.3f v=%g: alpha_u %.3g +- %.2g, flatness_u %.3g +- %.2g, beta_f %.3g +- %.2g",
        *(row.get(k) for k in ("protocol", "nu", "v_wall", "alpha_u", "alpha_u_err")),
        *(row.get(k) for k in ("flatness_u", "flatness_u_err", "beta_f", "beta_f_err")),
    )
