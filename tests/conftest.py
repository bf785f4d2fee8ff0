"""Shared fixtures (configs, real tiny LAMMPS runs reused across tests) and the two test tiers.

A test that runs LAMMPS or Snakemake is marked ``slow``; ``pytest -m "not slow"`` runs the rest
in seconds. A test not marked ``slow`` that starts LAMMPS or Snakemake fails.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from simulation import config, runs

TESTS_DIR = Path(__file__).resolve().parent
REPO_ROOT = TESTS_DIR.parent
TINY_CONFIG = TESTS_DIR / "configs" / "tiny.yaml"

#: The fixtures that run LAMMPS or Snakemake. A test that requests one, directly or through
#: another fixture, is marked ``slow`` at collection (:func:`pytest_collection_modifyitems`);
#: a new fixture that runs either belongs here (tests/test_tiers.py checks), unless its module
#: is marked slow as a whole (``pytestmark = pytest.mark.slow``).
LAMMPS_FIXTURES = frozenset(
    {
        # this file
        "prepared_packing",
        "sheared_run",
        "mechanics_run",
        "ramp_run",
        "tiny_study",
        # one test module each
        "ladder",  # test_ladder.py
        "le_packing",  # test_lees_edwards.py
        "le_run",  # test_lees_edwards.py
        "le_ramp",  # test_lees_edwards.py
        "serial_and_mpi",  # test_mpi.py
        "dense_run",  # test_stress.py
        "hertz_run",  # test_hertz.py
        "sphere_run",  # test_spheres.py
        "hertz_sphere_run",  # test_spheres.py
        "le_sphere_run",  # test_spheres.py
        "response_source",  # test_response.py
        "response_run",  # test_response.py
    }
)
#: Programs a test not marked ``slow`` may not start (``lmp_serial``, ``lmp_mpi``... count as lmp).
SLOW_PROGRAMS = frozenset({"lmp", "snakemake", "mpirun", "mpiexec", "srun", "sbatch"})


@pytest.hookimpl(tryfirst=True)  # before -m "not slow" deselects
def pytest_collection_modifyitems(items):
    """Mark ``slow`` every test that requests a fixture of :data:`LAMMPS_FIXTURES`.

    A test parametrized with the name of one (for ``request.getfixturevalue``) requests it too.
    """
    for item in items:
        params = getattr(getattr(item, "callspec", None), "params", {}).values()
        names = {*getattr(item, "fixturenames", ()), *(p for p in params if isinstance(p, str))}
        if LAMMPS_FIXTURES.intersection(names):
            item.add_marker(pytest.mark.slow)
    _group_by_file_and_shared_fixture(items)


#: Session fixtures of minutes of LAMMPS and Snakemake work.  A session fixture is made once
#: per xdist worker: the files that request one are grouped on one worker so it is made once.
SHARED_SESSION_FIXTURES = ("tiny_study",)


def _group_by_file_and_shared_fixture(items) -> None:
    """Give every test the xdist group its worker is chosen by (``--dist loadgroup``).

    A test file is a group (its module fixtures are made once, as with ``--dist loadfile``),
    unless a test of it requests a fixture of :data:`SHARED_SESSION_FIXTURES`: then the file
    joins that fixture's group, with every other file that requests it.
    """
    files: dict[str, list] = {}
    for item in items:
        files.setdefault(item.nodeid.split("::")[0], []).append(item)
    for path, file_items in files.items():
        requested = {name for item in file_items for name in getattr(item, "fixturenames", ())}
        shared = [f for f in SHARED_SESSION_FIXTURES if f in requested]
        group = shared[0] if shared else path
        for item in file_items:
            item.add_marker(pytest.mark.xdist_group(group))


def starts_slow_program(args) -> bool:
    """Whether a :class:`subprocess.Popen` command line starts LAMMPS, Snakemake or a launcher."""
    if isinstance(args, (str, bytes)):
        args = os.fsdecode(args).split()  # a shell command line
    elif isinstance(args, os.PathLike):
        args = [args]
    names = [os.path.basename(os.fsdecode(a)) for a in args]
    return any(n in SLOW_PROGRAMS or n.startswith("lmp_") for n in names)


_popen_init = subprocess.Popen.__init__


@pytest.hookimpl(wrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """Outside the ``slow`` tier, starting LAMMPS or Snakemake fails the test (setup included)."""
    if item.get_closest_marker("slow") is not None:
        return (yield)

    def guarded(self, args, *rest, **kwargs):
        if starts_slow_program(args):
            pytest.fail(
                f"{item.nodeid} starts {args!r} but is not marked slow: mark it "
                "@pytest.mark.slow, or add its fixture to LAMMPS_FIXTURES in tests/conftest.py",
                pytrace=False,
            )
        _popen_init(self, args, *rest, **kwargs)

    subprocess.Popen.__init__ = guarded
    try:
        return (yield)
    finally:
        subprocess.Popen.__init__ = _popen_init


@pytest.fixture(scope="session")
def default_config() -> dict:
    """The quick default study's config, validated, defaults filled."""
    return config.load_config(REPO_ROOT / "config" / "config.yaml")


@pytest.fixture(scope="session")
def tiny_config() -> dict:
    """The seconds-scale test study (60 disks, L_x = 10)."""
    return config.load_config(TINY_CONFIG)


@pytest.fixture(scope="session")
def prepared_packing(tiny_config, tmp_path_factory) -> Path:
    """A real packing from in.prepare.lmp at nu = 0.82, seed 1."""
    run_dir = tmp_path_factory.mktemp("prepare") / "nu0.82"
    runs.prepare(tiny_config, 0.82, 1, run_dir)
    return run_dir


@pytest.fixture(scope="session")
def sheared_run(tiny_config, prepared_packing, tmp_path_factory) -> Path:
    """A real shear run from in.shear.lmp on :func:`prepared_packing` at v = 1."""
    run_dir = tmp_path_factory.mktemp("shear") / "v1"
    runs.shear(
        tiny_config,
        prepared_packing,
        run_dir,
        v_wall=1.0,
        strain=0.5,
        max_time=2.0,
        protocol="steady",
    )
    return run_dir


@pytest.fixture(scope="session")
def mechanics_run(default_config, tmp_path_factory) -> Path:
    """The quick study's packing at nu = 0.86, sheared at v = 1 over a strain of 1 (seconds)."""
    base = tmp_path_factory.mktemp("mechanics")
    runs.prepare(default_config, 0.86, 1, base / "packing")
    runs.shear(
        default_config,
        base / "packing",
        base / "run",
        v_wall=1.0,
        strain=1.0,
        max_time=50.0,
        protocol="steady",
    )
    return base / "run"


@pytest.fixture(scope="session")
def mechanics_tables(mechanics_run, default_config):
    """``analyze_run`` of :func:`mechanics_run`: (cells, system)."""
    from analysis.runpass import per_run

    return per_run.analyze_run(mechanics_run, default_config["analysis"])


@pytest.fixture(scope="session")
def ramp_run(tiny_config, tmp_path_factory) -> Path:
    """A real ramp run from in.ramp.lmp: packing at ramp.nu_start, sheared up to ramp.nu_end."""
    base = tmp_path_factory.mktemp("ramp")
    runs.prepare(tiny_config, tiny_config["ramp"]["nu_start"], 1, base / "packing")
    runs.ramp(tiny_config, base / "packing", base / "run")
    return base / "run"


#: What Snakemake printed for the tiny study, kept in its working directory.
TINY_STUDY_OUTPUT = "snakemake_output.txt"


def snakemake_command(workdir: Path, *args: str, repo: Path = REPO_ROOT) -> tuple[list[str], dict]:
    """The command line and environment of the Snakefile of ``repo`` (this project, or a copy
    of it) run in ``workdir`` (results go there), with the venv's tools on PATH: the one place
    the tests build it."""
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "--snakefile",
        str(repo / "Snakefile"),
        "--directory",
        str(workdir),
        *args,
    ]
    return cmd, env


def run_snakemake(workdir: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """Run this project's Snakefile in ``workdir`` (results go there), the command of
    :func:`snakemake_command`."""
    cmd, env = snakemake_command(workdir, *args)
    proc = subprocess.run(
        cmd,
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        env=env,
    )
    if check and proc.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed:\n{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}"
        )
    return proc


@pytest.fixture(scope="session")
def tiny_study(tmp_path_factory) -> Path:
    """The tiny config run end to end by Snakemake (--cores 2) in a scratch working directory."""
    workdir = tmp_path_factory.mktemp("tiny_study")
    proc = run_snakemake(workdir, "--cores", "2", "--configfile", str(TINY_CONFIG))
    (workdir / TINY_STUDY_OUTPUT).write_text(proc.stdout + proc.stderr)
    return workdir
