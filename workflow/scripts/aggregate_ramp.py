"""Rule aggregate_ramp: y-profiles of E_e and T_k at the configured nu bins (Fig. 1), from the
ramps at the first speed, and every ramp's per-window system values (the crossover)."""

import numpy as np

from analysis.core import tables
from analysis.study import aggregate
from simulation.rulelog import setup_logging
from simulation.study import ramp_speeds

log = setup_logging(snakemake)
ramp = snakemake.config["ramp"]
cells = aggregate.concat_tables(snakemake.input.cells)
if not cells.empty:  # the profiles are those of the first speed's ramps (one per seed)
    cells = cells[np.isclose(cells["v_wall"], ramp_speeds(snakemake.config)[0], rtol=1e-12)]
profiles = aggregate.ramp_profiles(cells, ramp["nu_bins"], ramp["nu_halfwidth"])
tables.write_table(profiles, snakemake.output.profiles)
tables.write_table(aggregate.ramp_timeseries(snakemake.input.cells), snakemake.output.timeseries)
log.info(
    "ramp profiles at nu = %s", sorted(profiles["nu_bin"].unique()) if len(profiles) else "none"
)
