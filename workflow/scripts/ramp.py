"""Rule ramp: shear while compressing from nu_start to nu_end (simulation.runs.ramp)."""

from pathlib import Path

from simulation import runs, study
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run_dir = Path(snakemake.output.meta).parent
packing_dir = Path(snakemake.input.packing).parent
try:
    cfg = study.run_config(snakemake.config, snakemake.params.run.geometry)
    meta = runs.ramp(cfg, packing_dir, run_dir, snakemake.params.run.v_wall)
except Exception as exc:
    log.error("%s", exc)
    raise
log.info(
    "ramp nu %.4f -> %.4f at v=%g: %d steps, strain %.4g",
    meta["nu"],
    meta["nu_end"],
    meta["v_wall"],
    meta["n_steps"],
    meta["strain"],
)
