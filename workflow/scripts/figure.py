"""Rule figure: draw one of the paper's figures from the aggregate tables."""

from analysis import figures, tables
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
name = snakemake.wildcards.name
frames = [tables.read_table(p) for p in snakemake.input.tables]
fig = getattr(figures, name)(*frames)
figures.save(fig, snakemake.output.png, snakemake.output.pdf)
log.info("drew %s", name)
