"""Rule aggregate_response: the Einstein-relation temperatures of the response runs (per run,
and per nu, speed and species with the linear-response verdict and the candidate
temperatures; and in the linear regime, ``einstein_linear.csv``)."""

from pathlib import Path

from analysis.core import tables
from analysis.core.runmeta import RunMeta
from analysis.stats import green_kubo
from analysis.study import effective, einstein_linear, temperature_comparison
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
        "nu=%g v=%g %s: T_ER=%.4g (%s), T_k=%.4g T_g=%.4g",
        *(row[q] for q in ("nu", "v_wall", "species", "T_ER", "status", "T_k2", "T_g")),
    )
# the other members at the same state points: Green-Kubo, density, beside T_k, T_g, T_m, T_ER
per_run_gk = tables.concat_tables(snakemake.input.green_kubo)
density = tables.concat_tables(snakemake.input.density)
tables.write_table(per_run_gk, snakemake.output.green_kubo)
tables.write_table(density, snakemake.output.density)
# T_GK of each state pooled over its runs (one run is a block)
metas = [RunMeta.read(Path(p).parent) for p in snakemake.input.meta]
states = green_kubo.state_green_kubo(metas)
tables.write_table(states, snakemake.output.green_kubo_states)
comparison = temperature_comparison.compare(
    runs,
    linear,
    per_run_gk,
    density,
    tables.read_table(snakemake.input.sweep),
    tables.read_table(snakemake.input.sweep_runs),
    states,
)
tables.write_table(comparison, snakemake.output.comparison)
for row in comparison.to_dict("records"):
    log.info(
        "nu=%g v=%g: in P d^2: T_k=%.3g T_g=%.3g T_ER=%.3g T_GK=%.3g T_rho=%.3g",
        *(row[q] for q in ("nu", "v_wall", "T_k_over_P", "T_g_over_P", "T_ER_all_over_P")),
        row["T_GK_over_P"],
        row["T_rho_over_P"],
    )
