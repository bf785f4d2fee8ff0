"""Rule prepare: build and compress one packing (simulation.runs.prepare)."""

from pathlib import Path

from simulation.rulelog import setup_logging
from simulation import runs

log = setup_logging(snakemake)  # noqa: F821 (injected by Snakemake)
w = snakemake.wildcards  # noqa: F821
run_dir = Path(snakemake.output.meta).parent  # noqa: F821
try:
    meta = runs.prepare(snakemake.config, float(w.nu), int(w.seed), run_dir)  # noqa: F821
except Exception as exc:
    log.error("%s", exc)
    raise
log.info("packing nu=%.6f H=%.6f d_m, %d flow disks, LAMMPS %s", meta["nu"], meta["H"],
         meta["n_flow"], meta["lammps_version"])
