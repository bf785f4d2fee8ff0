"""Rule snapshot: a run's packing and force chains at its first and last analysed frames."""

from pathlib import Path

from analysis import figures, rundir, snapshot
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run_dir = Path(snakemake.input.meta).parent
meta = rundir.read_meta(run_dir)
quantity = snakemake.wildcards.quantity
fig = snapshot.run_snapshot(run_dir, snakemake.config["analysis"], quantity, meta)
figures.save(fig, snakemake.output.png)
log.info("%s: snapshot coloured by %s energy", run_dir, quantity)
