"""Rule aggregate_response: the Einstein-relation temperatures of the response runs (per run,
and per nu, speed and species with the linear-response verdict and the candidate
temperatures; and in the linear regime, ``einstein_linear.csv``)."""

from pathlib import Path

from analysis import effective, einstein_linear, tables
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
runs = effective.response_runs([Path(p).parent for p in snakemake.input.meta])
table = effective.effective_temperatures(runs, tables.read_table(snakemake.input.sweep))
tables.write_table(runs, snakemake.output.runs)
tables.write_table(table, snakemake.output.table)
# the linear regime: D of the field-free continuation, mu of the weak fields
linear = einstein_linear.linear_regime(runs)
tables.write_table(linear, snakemake.output.linear)
for row in table.to_dict("records"):
    log.info(
        "nu=%g v=%g %s: T_E=%.4g (%s), T_k=%.4g T_g=%.4g",
        *(row[q] for q in ("nu", "v_wall", "species", "T_E", "status", "T_k2", "T_g")),
    )
