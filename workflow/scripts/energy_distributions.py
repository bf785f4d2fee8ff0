"""Rule energy_distributions: per-particle energy histograms.

Histograms of the kinetic and elastic energy of each particle in the steady runs.
"""

from pathlib import Path

from analysis import aggregate, tables
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run_dirs = [Path(p).parent for p in snakemake.input.meta]
hist, moments = aggregate.energy_distribution_table(run_dirs, snakemake.config["analysis"])
tables.write_table(hist, snakemake.output.table)
tables.write_table(moments, snakemake.output.moments)
for _, row in moments.iterrows():
    log.info("nu=%.3f %s: excess kurtosis %.3g", row["nu"], row["quantity"], row["excess_kurtosis"])
