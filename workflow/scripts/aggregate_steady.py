"""Rule aggregate_steady: system rows of the steady runs, their per-window series (Fig. 2) and
their heat-flux profiles."""

from analysis.core import tables
from analysis.study import aggregate
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
tables.write_table(aggregate.concat_tables(snakemake.input.system), snakemake.output.runs)
series = aggregate.steady_timeseries(snakemake.input.cells)
tables.write_table(series, snakemake.output.timeseries)
tables.write_table(aggregate.heat_profiles(snakemake.input.cells), snakemake.output.heat)
log.info("%d steady runs, %d windows", len(snakemake.input.system), len(series))
