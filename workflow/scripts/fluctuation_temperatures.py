"""Rule fluctuation_temperatures: the Green-Kubo estimate of a response run (its stress
series) and its sub-box number fluctuations (its per-atom dump)."""

from pathlib import Path

from analysis.core import tables
from analysis.core.runmeta import RunMeta
from analysis.stats import green_kubo
from analysis.study import density_fluctuations
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
meta = RunMeta.read(Path(snakemake.input.meta).parent)
gk = green_kubo.run_green_kubo(meta)
density = density_fluctuations.run_number_fluctuations(meta)
tables.write_table(gk, snakemake.output.green_kubo)
tables.write_table(density, snakemake.output.density)
row, limit = gk.iloc[0], density.iloc[-1]
log.info(
    "%s: T_GK=%.4g +- %.2g (plateau %.3g tau, resolved %s), Gamma_inf=%.4g +- %.2g",
    meta.run_dir,
    row["T_GK"],
    row["T_GK_err"],
    row["plateau_time"],
    row["resolved"],
    limit["Gamma"],
    limit["Gamma_err"],
)
