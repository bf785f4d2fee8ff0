"""Rule energy_distributions: per-particle kinetic and elastic energy histograms of the steady runs."""

from pathlib import Path

from analysis import aggregate, tables
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)  # noqa: F821 (injected by Snakemake)
run_dirs = [Path(p).parent for p in snakemake.input.meta]  # noqa: F821
hist, moments = aggregate.energy_distribution_table(run_dirs, snakemake.config["analysis"])  # noqa: F821
tables.write_table(hist, snakemake.output.table)  # noqa: F821
tables.write_table(moments, snakemake.output.moments)  # noqa: F821
for _, row in moments.iterrows():
    log.info("nu=%.3f %s: excess kurtosis %.3g", row["nu"], row["quantity"], row["excess_kurtosis"])
