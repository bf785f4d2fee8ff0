"""Rule ramp: shear while compressing from nu_start to nu_end (simulation.runs.ramp)."""

from pathlib import Path

from simulation.rulelog import setup_logging
from simulation import runs

log = setup_logging(snakemake)  # noqa: F821 (injected by Snakemake)
run_dir = Path(snakemake.output.meta).parent  # noqa: F821
packing_dir = Path(snakemake.input.packing).parent  # noqa: F821
try:
    meta = runs.ramp(snakemake.config, packing_dir, run_dir)  # noqa: F821
except Exception as exc:
    log.error("%s", exc)
    raise
log.info("ramp nu %.4f -> %.4f at v=%g: %d steps, strain %.4g", meta["nu"], meta["nu_end"],
         meta["v_wall"], meta["n_steps"], meta["strain"])
