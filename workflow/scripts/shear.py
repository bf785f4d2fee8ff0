"""Rule shear: shear one packing at constant wall speed (simulation.runs.shear)."""

from pathlib import Path

from simulation.rulelog import setup_logging
from simulation import runs

log = setup_logging(snakemake)  # noqa: F821 (injected by Snakemake)
run = snakemake.params.run  # noqa: F821
run_dir = Path(snakemake.output.meta).parent  # noqa: F821
start_dir = Path(snakemake.input.start).parent  # noqa: F821
try:
    meta = runs.shear(snakemake.config, start_dir, run_dir, run.v_wall, run.strain,  # noqa: F821
                      run.max_time, protocol=run.protocol, min_time=run.min_time)
except Exception as exc:
    log.error("%s", exc)
    raise
log.info("%s nu=%g v=%g: %d steps, %d frames, strain %.4g%s", run.protocol, run.nu, run.v_wall,
         meta["n_steps"], meta["n_frames"], meta["strain"],
         " (capped by max_time)" if meta["capped_by_time"] else "")
