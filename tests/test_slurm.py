"""The workflow on a real SLURM cluster.

It runs through snakemake-executor-plugin-slurm and the slurm profile.

Needs a running cluster on this machine (``sinfo`` answers with a usable node) and the plugin
(``pip install -e ".[slurm]"``). ``sudo .ci/slurm/start.sh`` starts a one-node cluster on localhost
from Debian packages; ``.ci/run`` does it when it runs as root. Without one these tests are skipped
and every other test still runs.

The tiny study run through SLURM must give the same tables as the local run (the ``tiny_study``
fixture): serial LAMMPS is deterministic, so equal means identical. A broken LAMMPS template must
make its SLURM job fail and Snakemake report it, not wait forever.
"""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import subprocess
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml
from conftest import REPO_ROOT, TINY_CONFIG, snakemake_command

from analysis.core import tables
from simulation import study
from simulation.config import load_config

PROFILE = REPO_ROOT / "workflow" / "profiles" / "slurm"
#: A hung status loop shows up as a timeout rather than a stuck CI job.
TIMEOUT_S = 600
HOW_TO_ENABLE = (
    "start a one-node cluster on localhost with `sudo .ci/slurm/start.sh` "
    "(Debian/Ubuntu, needs root and apt) and install the plugin with "
    "`pip install -e '.[slurm]'`"
)


def _cluster_problem() -> str | None:
    """Why the SLURM tests cannot run here, or None."""
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        return "snakemake-executor-plugin-slurm is not installed"
    for tool in ("sinfo", "sbatch", "squeue", "scontrol"):
        if shutil.which(tool) is None:
            return f"no `{tool}` on PATH (no SLURM client)"
    try:
        proc = subprocess.run(
            ["sinfo", "-h", "-o", "%t"], capture_output=True, text=True, timeout=10
        )
    except subprocess.TimeoutExpired:
        return "`sinfo` did not answer within 10 s (no slurmctld running?)"
    if proc.returncode != 0:
        return f"`sinfo` failed: {proc.stderr.strip()[:200]} (no slurmctld running?)"
    states = proc.stdout.split()
    if not any(s.rstrip("*~#$@").startswith(("idle", "mix", "alloc")) for s in states):
        return f"no usable SLURM node (sinfo states: {states or 'none'})"
    return None


_PROBLEM = _cluster_problem()
pytestmark = [
    pytest.mark.skipif(
        _PROBLEM is not None,
        reason=f"no SLURM cluster: {_PROBLEM}; to run these tests, {HOW_TO_ENABLE}",
    ),
    pytest.mark.slow,
]


def _accounting_enabled() -> bool:
    out = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True).stdout
    for line in out.splitlines():
        if line.startswith("AccountingStorageType"):
            return "accounting_storage/none" not in line
    return False


def _slurm_args() -> list[str]:
    """Executor options for this test cluster (a real cluster needs only the profile)."""
    args = [
        "--profile",
        str(PROFILE),
        # the first status check, and the interval after a check that found a job finished:
        # 2 s on this one-node test cluster, whose jobs take seconds (the plugin adds 10 s per
        # check that finds none finished, up to 180 s)
        "--slurm-init-seconds-before-status-checks",
        "2",
        "--slurm-no-account",
    ]
    if not _accounting_enabled():
        # no slurmdbd: sacct cannot see the jobs; squeue does for MinJobAge (300 s) after they end
        args += ["--slurm-status-command", "squeue"]
    return args


def run_on_slurm(workdir: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """This project's Snakefile through the SLURM executor in ``workdir``.

    The venv's tools are put on PATH.
    """
    cmd, env = snakemake_command(workdir, *_slurm_args(), *args)
    t0 = time.monotonic()
    try:
        proc = subprocess.run(
            cmd, cwd=REPO_ROOT, capture_output=True, text=True, env=env, timeout=TIMEOUT_S
        )
    except subprocess.TimeoutExpired as exc:
        subprocess.run(["scancel", "--name", "snakemake"], capture_output=True)
        raise AssertionError(
            f"snakemake on SLURM did not finish in {TIMEOUT_S} s (hung?):\n"
            f"{(exc.stdout or b'')[-4000:]!r}"
        ) from None
    proc.elapsed = time.monotonic() - t0
    if check and proc.returncode != 0:
        raise AssertionError(
            f"snakemake on SLURM failed ({' '.join(args)}):\n"
            f"{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}"
        )
    return proc


def _tables(workdir: Path) -> dict[str, Path]:
    results = workdir / "results" / load_config(TINY_CONFIG)["study"]
    paths = {f"tables/{name}.csv": results / "tables" / f"{name}.csv" for name in study.TABLES}
    for run_table in sorted(results.glob("*/*/*/seed~*/*.csv")):
        paths[str(run_table.relative_to(results))] = run_table
    return paths


@pytest.fixture(scope="module")
def slurm_study(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess]:
    """The tiny study's tables made by SLURM jobs.

    Figures are left out: they add time, no check.
    """
    workdir = tmp_path_factory.mktemp("slurm_study")
    results = f"results/{load_config(TINY_CONFIG)['study']}"
    targets = [f"{results}/tables/{name}.csv" for name in study.TABLES]
    proc = run_on_slurm(workdir, *targets, "--configfile", str(TINY_CONFIG))
    return workdir, proc


def test_tiny_study_on_slurm_gives_the_local_tables(slurm_study, tiny_study):
    workdir, _ = slurm_study
    on_slurm, local = _tables(workdir), _tables(tiny_study)
    assert set(on_slurm) == set(local)
    assert len(on_slurm) > len(study.TABLES)  # run tables too
    for name, path in on_slurm.items():
        # read_table: the tables of a disabled stage (no response runs) are empty files
        a, b = tables.read_table(path), tables.read_table(local[name])
        pd.testing.assert_frame_equal(a, b, check_exact=True, obj=name)


def test_every_job_went_through_sbatch(slurm_study):
    """The plugin submitted the jobs (nothing ran locally): one sbatch per job."""
    workdir, proc = slurm_study
    log = proc.stdout + proc.stderr
    n_jobs = log.count("has been submitted with SLURM jobid")
    assert n_jobs >= 10, log[-3000:]


def test_two_rank_shear_job_runs_under_srun(tmp_path):
    """lammps.ranks: 2 with launcher `srun -n {ranks}`.

    One sbatch job with 2 tasks, LAMMPS on 2 ranks.
    """
    overlay = tmp_path / "mpi.yaml"
    overlay.write_text(yaml.safe_dump({"lammps": {"ranks": 2, "launcher": "srun -n {ranks}"}}))
    run = "results/tiny/steady/nu~0.8/v~1/seed~1"
    proc = run_on_slurm(
        tmp_path,
        f"{run}/meta.json",
        "--retries",
        "0",
        "--configfile",
        str(TINY_CONFIG),
        str(overlay),
    )
    log = (tmp_path / run / "log.lammps").read_text()
    assert "with 2 MPI tasks" in log, log[-2000:]
    assert json.loads((tmp_path / run / "meta.json").read_text())["ranks"] == 2
    out = proc.stdout + proc.stderr
    assert "mpi=srun -n 2" in out
    # the allocation: 2 tasks of 1 CPU each (profile cpus_per_task: 1), not 2 x threads CPUs
    ids = re.findall(r"submitted with SLURM jobid (\d+) \(log: \S*rule_shear", out)
    assert len(ids) == 1, out[-3000:]
    job = subprocess.run(["scontrol", "show", "job", ids[0]], capture_output=True, text=True).stdout
    if job:  # finished jobs stay visible for MinJobAge seconds
        assert "NumTasks=2" in job and "CPUs/Task=1" in job, job


def test_failing_job_is_reported_failed(tmp_path):
    """A template LAMMPS rejects: the SLURM job fails.

    Snakemake says which rule and why, and exits != 0.
    """
    templates = tmp_path / "templates"
    shutil.copytree(REPO_ROOT / "lammps_inputs", templates)
    shear = templates / "in.shear.lmp"
    # an unknown fix style straight after the variable block:
    # LAMMPS stops with an ERROR line at once
    lines = shear.read_text().splitlines()
    last_var = max(i for i, ln in enumerate(lines) if ln.lstrip().startswith("variable"))
    lines.insert(last_var + 1, "fix broken all no_such_fix_style")
    shear.write_text("\n".join(lines) + "\n")
    overlay = tmp_path / "broken.yaml"
    overlay.write_text(yaml.safe_dump({"lammps": {"templates": str(templates)}}))
    run = "results/tiny/steady/nu~0.8/v~1/seed~1"
    proc = run_on_slurm(
        tmp_path,
        f"{run}/meta.json",
        "--retries",
        "0",
        "--configfile",
        str(TINY_CONFIG),
        str(overlay),
        check=False,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out[-3000:]
    assert "Error in rule shear" in out, out[-3000:]
    assert "FAILED" in out
    # LAMMPS's own error line reaches the user through the rule log
    rule_log = tmp_path / "results/tiny/logs/steady/nu~0.8_v~1_seed~1.log"
    assert "LAMMPS failed" in rule_log.read_text() and "ERROR" in rule_log.read_text()
    assert not (tmp_path / run / "meta.json").exists()
    # the packing before it was made normally
    assert (tmp_path / "results/tiny/prepare/nu~0.8/seed~1/meta.json").exists()
