# Stage 5b: snapshots of the packing and its force chains (analysis.figures.snapshot).
# The default study draws one per steady run (part of `all`); any run of the plan can be drawn
# in either colour quantity, and animated, by asking for the file:
#   snakemake --cores 2 results/<study>/figures/snapshots/<run>_snapshot_elastic.png
#   snakemake --cores 2 results/<study>/figures/snapshots/<run>_animation_kinetic.gif
# where <run> is the run's path with / replaced by _, e.g. steady_nu~0.86_v~1_seed~1.
import re

from analysis.runpass import snapshot_data as _snapshot

#: File-name stem of every run of the plan -> its run directory (relative to RESULTS).
SNAPSHOT_RUNS = {r.path.replace("/", "_"): r.path for r in PLAN.steady + PLAN.sweeps + PLAN.ramps}
SNAPSHOT_DIR = f"{RESULTS}/figures/snapshots"


def snapshot_outputs():
    """The snapshots `all` draws: every steady run, in the default colour quantity."""
    return [
        f"{SNAPSHOT_DIR}/{r.path.replace('/', '_')}_snapshot_{_snapshot.DEFAULT_QUANTITY}.png"
        for r in PLAN.steady
    ]


def snapshot_run_files(wildcards):
    """meta.json and the frames the analysis pass kept of the run a snapshot file names."""
    run = f"{RESULTS}/{SNAPSHOT_RUNS[wildcards.run_name]}"
    return {"meta": f"{run}/{rundir.META}", "frames": f"{run}/{rundir.SNAPSHOT_DATA}"}


def animation_run_files(wildcards):
    """meta.json and the two dumps of the run an animation file names (every frame is drawn)."""
    run = f"{RESULTS}/{SNAPSHOT_RUNS[wildcards.run_name]}"
    return {
        "meta": f"{run}/meta.json",
        "atoms": f"{run}/atoms.dump.gz",
        "contacts": f"{run}/contacts.dump.gz",
    }


#: Constraints of the rules' wildcards; (?!) matches nothing (a study without runs).
SNAPSHOT_WILDCARDS = {
    "run_name": "|".join(re.escape(n) for n in SNAPSHOT_RUNS) or "(?!)",
    "quantity": "|".join(_snapshot.QUANTITIES),
}


rule snapshot:
    input:
        unpack(snapshot_run_files),
    output:
        png=report(
            f"{SNAPSHOT_DIR}/{{run_name}}_snapshot_{{quantity}}.png",
            caption="../report/snapshot.rst",
            category="Snapshots",
        ),
    wildcard_constraints:
        **SNAPSHOT_WILDCARDS,
    params:
        inputs=analysis_inputs("snapshot"),
    log:
        f"{RESULTS}/logs/snapshots/{{run_name}}_{{quantity}}.log",
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    script:
        "../scripts/snapshot.py"


rule animate:
    """An animated GIF of every frame of a run (not part of `all`: ask for the file)."""
    input:
        unpack(animation_run_files),
    output:
        gif=f"{SNAPSHOT_DIR}/{{run_name}}_animation_{{quantity}}.gif",
    wildcard_constraints:
        **SNAPSHOT_WILDCARDS,
    params:
        inputs=analysis_inputs("animate"),
    log:
        f"{RESULTS}/logs/snapshots/{{run_name}}_animation_{{quantity}}.log",
    threads: 1
    resources:
        runtime=60,
        mem_mb=2000,
    script:
        "../scripts/animate.py"
