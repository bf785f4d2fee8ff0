"""Rule animate: an animated GIF of every frame of a run (drawn only on request)."""

from pathlib import Path

from analysis.figures import animation
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run_dir = Path(snakemake.input.meta).parent
quantity = snakemake.wildcards.quantity
n = animation.animate_run(run_dir, snakemake.output.gif, snakemake.config["analysis"], quantity)
log.info("%s: %d frames coloured by %s energy", run_dir, n, quantity)
