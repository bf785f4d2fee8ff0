"""Rule response: continue a run with the colour field of the Einstein relation
(simulation.runs.response)."""

from pathlib import Path

from simulation import runs, study
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run = snakemake.params.run
try:
    meta = runs.response(
        study.run_config(snakemake.config, run.source.geometry),
        run,
        Path(snakemake.input.start).parent,
        Path(snakemake.output.meta).parent,
    )
except Exception as exc:
    log.error("%s", exc)
    raise
log.info(
    "response nu=%g v=%g f=%.4g (%.3g P d_m): %d steps, %d frames, strain %.4g",
    run.nu,
    run.v_wall,
    meta["response"]["force"],
    run.force_per_pressure,
    meta["n_steps"],
    meta["n_frames"],
    meta["strain"],
)
