# Helpers shared by the rules: run lists, result paths, parameter look-ups, provenance digests.
# Paths name their parameters: results/<study>/<protocol>/nu~<nu>/v~<v>/seed~<seed>/
import json
from pathlib import Path

from simulation import cost, provenance, study

STUDY = config["study"]
RESULTS = f"results/{STUDY}"
SEEDS = config["seeds"]
PLAN = study.plan(config)
# Job priorities: the work of the longest chain of runs each LAMMPS run starts, so that the
# scheduler runs the critical path first (simulation.cost.job_priorities).
JOB_PRIORITY = cost.job_priorities(config)


def job_priority(run_path):
    """Snakemake priority of the LAMMPS job writing ``run_path`` (its directory under
    RESULTS, as in the rule's output); 0 for a run the plan does not hold (a target asked
    for by hand)."""
    return JOB_PRIORITY.get(run_path, 0.0)


# An edit reruns what it affects (the `params` rerun trigger compares these digests with the
# ones recorded with each job's outputs): a template or a config value a LAMMPS stage is run
# with reruns that stage and everything after it; an edit of an analysis module reruns the
# rules whose script uses it (directly or through other modules), and what depends on their
# outputs, never LAMMPS; an analysis setting reruns every analysis rule.
SCRIPTS_DIR = Path(workflow.basedir) / "workflow" / "scripts"


def analysis_inputs(script):
    """Digest of what the rule script `script` (file name without .py) computes with: the
    analysis modules it uses and the analysis settings (simulation.provenance)."""
    return provenance.analysis_inputs(config, SCRIPTS_DIR / f"{script}.py")


# A run in a geometry other than the study's has it in its protocol's directory
# (sweep-lees_edwards, prepare-walls, ...: simulation.study, "Geometry per protocol").
from analysis.core import rundir
from analysis.runpass import per_run
from analysis.figures.study_figures import STUDY_FIGURES
from analysis.core.cells import LEES_EDWARDS, WALLS

OTHER_GEOMETRY = rf"(-({WALLS}|{LEES_EDWARDS}))?"
directory_geometry = study.directory_geometry


wildcard_constraints:
    nu=r"[0-9.]+",
    v=r"[0-9.e+-]+",
    seed=r"[0-9]+",
    protocol=rf"(steady|sweep){OTHER_GEOMETRY}",
    packing=rf"prepare{OTHER_GEOMETRY}",
    ramp=rf"ramp{OTHER_GEOMETRY}",
    response=rf"response{OTHER_GEOMETRY}",
    f=r"[0-9.e+-]+",


def lammps_threads():
    """Cores a LAMMPS run occupies (one per MPI rank)."""
    return config["lammps"]["ranks"]


def all_outputs():
    return (
        [f"{RESULTS}/figures/{name}.{ext}" for name in STUDY_FIGURES for ext in ("png", "pdf")]
        + [f"{RESULTS}/tables/{name}.csv" for name in study.TABLES]
        + [f"{RESULTS}/config.json"]
        # defined in snapshots.smk (included after this file, before `all` asks for them)
        + snapshot_outputs()
    )
