"""Rule shear: shear one packing at constant wall speed (simulation.runs.shear)."""

from pathlib import Path

from simulation import runs, study
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run = snakemake.params.run
run_dir = Path(snakemake.output.meta).parent
start_dir = Path(snakemake.input.start).parent
try:
    meta = runs.shear(
        study.run_config(snakemake.config, run.geometry),
        start_dir,
        run_dir,
        run.v_wall,
        run.strain,
        run.max_time,
        protocol=run.protocol,
        min_time=run.min_time,
        power=run.power,
        max_strain=run.max_strain,
    )
except Exception as exc:
    log.error("%s", exc)
    raise
power = meta.get("power")
if power:
    log.info(
        "power target %g: detectable drift %s after strain %s; %s",
        power["target"],
        ", ".join(f"{c['detectable_drift']:.3g}" for c in power["chunks"]),
        ", ".join(f"{c['strain']:.3g}" for c in power["chunks"]),
        "met" if power["met"] else f"not met at the cap, strain {power['max_strain']:g}",
    )
log.info(
    "%s nu=%g v=%g: %d steps, %d frames, strain %.4g%s",
    run.protocol,
    run.nu,
    run.v_wall,
    meta["n_steps"],
    meta["n_frames"],
    meta["strain"],
    " (capped by max_time)" if meta["capped_by_time"] else "",
)
