"""Rule prepare: build and compress one packing (simulation.runs.prepare)."""

from pathlib import Path

from simulation import runs
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
w = snakemake.wildcards
run_dir = Path(snakemake.output.meta).parent
try:
    meta = runs.prepare(snakemake.config, float(w.nu), int(w.seed), run_dir)
except Exception as exc:
    log.error("%s", exc)
    raise
log.info(
    "packing nu=%.6f H=%.6f d_m, %d flow disks, LAMMPS %s",
    meta["nu"],
    meta["H"],
    meta["n_flow"],
    meta["lammps_version"],
)
