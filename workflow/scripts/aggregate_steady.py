"""Rule aggregate_steady: system rows of the steady runs and their per-window series (Fig. 2)."""

from analysis import aggregate, tables
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
tables.write_table(aggregate.concat_tables(snakemake.input.system), snakemake.output.runs)
series = aggregate.steady_timeseries(snakemake.input.cells)
tables.write_table(series, snakemake.output.timeseries)
log.info("%d steady runs, %d windows", len(snakemake.input.system), len(series))
