"""Rule snapshot: a run's packing and force chains at its first and last analysed frames, from
the frames its analysis pass kept (no dump is read)."""

from pathlib import Path

from analysis.figures import figure_files, snapshot
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run_dir = Path(snakemake.input.meta).parent
quantity = snakemake.wildcards.quantity
fig = snapshot.saved_snapshot(run_dir, quantity)
figure_files.save(fig, snakemake.output.png)
log.info("%s: snapshot coloured by %s energy", run_dir, quantity)
