"""Rule analyze: every per-run result (tables, distributions, profile, snapshot frames) from one
pass over the run's dumps."""

from pathlib import Path

from analysis.runpass import per_run
from simulation.rulelog import setup_logging

log = setup_logging(snakemake)
run_dir = Path(snakemake.input.meta).parent
results = per_run.analyze(run_dir, snakemake.config["analysis"])
per_run.write_results(results)
row = results["system"].iloc[0]
log.info(
    "%s: %d windows; T_k=%.4g T_e=%.4g E_e=%.4g U=%.4g",
    run_dir,
    row["n_windows"],
    row["T_k"],
    row["T_e"],
    row["E_e"],
    row["U"],
)
