"""Rule energy_distributions: the steady runs' per-particle energy histograms and moments,
gathered from their analysis passes."""

from pathlib import Path

from analysis import distributions, tables
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run_dirs = [Path(p).parent for p in snakemake.input.meta]
hist, moments = distributions.energy_distribution_table(run_dirs)
tables.write_table(hist, snakemake.output.table)
tables.write_table(moments, snakemake.output.moments)
for _, row in moments.iterrows():
    log.info("nu=%.3f %s: excess kurtosis %.3g", row["nu"], row["quantity"], row["excess_kurtosis"])
