"""Rule aggregate_ramp: y-profiles of E_e and T_k at the configured nu bins (Fig. 1)."""

from analysis.core import tables
from analysis.study import aggregate
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
ramp = snakemake.config["ramp"]
cells = aggregate.concat_tables(snakemake.input.cells)
profiles = aggregate.ramp_profiles(cells, ramp["nu_bins"], ramp["nu_halfwidth"])
tables.write_table(profiles, snakemake.output.profiles)
log.info(
    "ramp profiles at nu = %s", sorted(profiles["nu_bin"].unique()) if len(profiles) else "none"
)
