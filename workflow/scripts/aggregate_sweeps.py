"""Rule aggregate_sweeps: speed sweeps -> U(T_g) fits, c_v and T_m per speed (Figs. 3, 4)."""

from analysis.core import tables
from analysis.study import aggregate
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
rows, sweep, fits = aggregate.sweeps(snakemake.input.system, snakemake.config["analysis"])
tables.write_table(rows, snakemake.output.runs)
tables.write_table(sweep, snakemake.output.sweep)
tables.write_table(fits, snakemake.output.fits)
for _, fit in fits.iterrows():
    log.info(
        "nu=%.3f: U ~ T_g^a, a = %.3f +/- %.3f over %d speeds",
        fit["nu"],
        fit["a"],
        fit["a_err"],
        fit["n_power"],
    )
