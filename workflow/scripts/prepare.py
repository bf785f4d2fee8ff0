"""Rule prepare: build and compress one packing (simulation.runs.prepare)."""

from pathlib import Path

from simulation import runs, study
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
w = snakemake.wildcards
run_dir = Path(snakemake.output.meta).parent
try:
    # the config of the packing's geometry: the study's, or the one its directory names
    cfg = study.run_config(snakemake.config, study.directory_geometry(w.packing))
    meta = runs.prepare(cfg, float(w.nu), int(w.seed), run_dir)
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
