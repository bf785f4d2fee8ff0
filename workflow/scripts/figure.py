"""Rule figure: draw one of the paper's figures from the aggregate tables."""

from analysis import figures, tables
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)  # noqa: F821 (injected by Snakemake)
name = snakemake.wildcards.name  # noqa: F821
frames = [tables.read_table(p) for p in snakemake.input.tables]  # noqa: F821
fig = getattr(figures, name)(*frames)
figures.save(fig, snakemake.output.png, snakemake.output.pdf)  # noqa: F821
log.info("drew %s", name)
