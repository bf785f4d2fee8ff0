"""Rule analyze: per-run tables (cells x windows; system row) from the dumps and meta.json."""

from pathlib import Path

from analysis import tables
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run_dir = Path(snakemake.input.meta).parent
cells, system = tables.analyze_run(run_dir, snakemake.config["analysis"])
tables.write_table(cells, snakemake.output.cells)
tables.write_table(system, snakemake.output.system)
row = system.iloc[0]
log.info(
    "%s: %d windows; T_k=%.4g T_e=%.4g E_e=%.4g U=%.4g",
    run_dir,
    row["n_windows"],
    row["T_k"],
    row["T_e"],
    row["E_e"],
    row["U"],
)
