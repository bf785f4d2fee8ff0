"""The two test tiers: what runs LAMMPS or Snakemake is marked ``slow``, the rest runs in seconds.

tests/conftest.py marks ``slow`` every test that requests a fixture of ``LAMMPS_FIXTURES`` and
fails any test not marked ``slow`` that starts LAMMPS, Snakemake or an MPI/SLURM launcher.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import LAMMPS_FIXTURES, TESTS_DIR, starts_slow_program

#: What a fixture calls to run LAMMPS or Snakemake (``runs.<name>`` or a function of that name).
RUNS_CALLS = {"prepare", "shear", "ramp", "response"}
RUNNERS = {"run_lammps", "run_snakemake"}


@pytest.mark.parametrize(
    "args",
    [
        ["/opt/lammps/bin/lmp", "-in", "in.shear.lmp"],
        ["mpirun", "-np", "2", "lmp", "-in", "in.shear.lmp"],
        [sys.executable, "-m", "snakemake", "-n", "--cores", "2"],
        "srun -n 2 lmp_mpi -in in.shear.lmp",
        Path("/usr/bin/lmp_serial"),
        ["sbatch", "job.sh"],
    ],
)
def test_lammps_snakemake_and_launchers_are_slow_programs(args):
    assert starts_slow_program(args)


@pytest.mark.parametrize(
    "args",
    [
        ["ruff", "check", "."],
        [sys.executable, "-c", "import snakemake, lammps"],
        ["which", "sacct"],
        "false",
    ],
)
def test_other_programs_are_not(args):
    assert not starts_slow_program(args)


def test_a_test_outside_the_slow_tier_cannot_start_lammps():
    # refused before anything starts (the name exists nowhere)
    with pytest.raises(pytest.fail.Exception, match="not marked slow"):
        subprocess.Popen(["lmp_no_such_build", "-h"])


@pytest.mark.slow
def test_a_slow_test_can():
    with pytest.raises(FileNotFoundError):
        subprocess.Popen(["lmp_no_such_build", "-h"])


def _calls_lammps(func: ast.FunctionDef, aliases: set[str]) -> bool:
    for node in ast.walk(func):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        if isinstance(f, ast.Name) and f.id in aliases:
            return True
        if isinstance(f, ast.Attribute) and (
            f.attr in RUNNERS
            or (isinstance(f.value, ast.Name) and f.value.id == "runs" and f.attr in RUNS_CALLS)
        ):
            return True
    return False


def _is_fixture(func: ast.FunctionDef) -> bool:
    for dec in func.decorator_list:
        target = dec.func if isinstance(dec, ast.Call) else dec
        if ast.unparse(target) in ("pytest.fixture", "fixture"):
            return True
    return False


def _slow_as_a_whole(tree: ast.Module) -> bool:
    return any(
        isinstance(node, ast.Assign)
        and any(isinstance(t, ast.Name) and t.id == "pytestmark" for t in node.targets)
        and "mark.slow" in ast.unparse(node.value)
        for node in tree.body
    )


def test_lammps_fixtures_are_the_fixtures_that_run_lammps():
    """Every fixture that runs LAMMPS or Snakemake is listed (or its module is slow as a whole),
    and every listed name is such a fixture."""
    running, unlisted = set(), []
    for path in sorted(TESTS_DIR.glob("*.py")):
        tree = ast.parse(path.read_text())
        aliases = set(RUNNERS)
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                aliases |= {a.asname or a.name for a in node.names if a.name in RUNNERS}
        whole = _slow_as_a_whole(tree)
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and _is_fixture(node):
                if _calls_lammps(node, aliases):
                    running.add(node.name)
                    if node.name not in LAMMPS_FIXTURES and not whole:
                        unlisted.append(f"{path.name}::{node.name}")
    assert not unlisted, f"add to LAMMPS_FIXTURES in tests/conftest.py: {unlisted}"
    assert LAMMPS_FIXTURES <= running, sorted(LAMMPS_FIXTURES - running)
