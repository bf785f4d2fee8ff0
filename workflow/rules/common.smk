# Helpers shared by the rules: run lists, result paths, parameter look-ups.
# Paths name their parameters: results/<study>/<protocol>/nu~<nu>/v~<v>/seed~<seed>/
from analysis import study

STUDY = config["study"]
RESULTS = f"results/{STUDY}"
SEEDS = config["seeds"]
PLAN = study.plan(config)

wildcard_constraints:
    nu=r"[0-9.]+",
    v=r"[0-9.e+-]+",
    seed=r"[0-9]+",
    protocol="steady|sweep",


def lammps_threads():
    """Cores a LAMMPS run occupies (one per MPI rank)."""
    return config["lammps"]["ranks"]


def all_outputs():
    return [f"{RESULTS}/figures/{name}.{ext}" for name in study.FIGURES for ext in ("png", "pdf")] + [
        f"{RESULTS}/tables/{name}.csv" for name in study.TABLES
    ]
