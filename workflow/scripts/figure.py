"""Rule figure: draw one of the paper's figures from the aggregate tables."""

import inspect

from analysis.core import tables
from analysis.figures import figure_files
from analysis.figures.study_figures import STUDY_FIGURES
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
name = snakemake.wildcards.name
frames = [tables.read_table(p) for p in snakemake.input.tables]
draw = STUDY_FIGURES[name].draw
# a figure that labels its axes by the geometry (walls or Lees-Edwards), or draws references
# of disks or spheres, is told the study's
options = {"geometry": snakemake.config["geometry"], "dimension": snakemake.config["dimension"]}
kwargs = {k: v for k, v in options.items() if k in inspect.signature(draw).parameters}
fig = draw(*frames, **kwargs)
figure_files.save(fig, snakemake.output.png, snakemake.output.pdf)
log.info("drew %s", name)
