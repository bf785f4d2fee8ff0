"""LAMMPS under MPI: a shear rule on 2 ranks, and 2 ranks giving the serial run's statistics.

MPI changes the order of force summation and of neighbours, so a 2-rank run is the serial run
only up to round-off; a sheared packing is chaotic and amplifies round-off (measured here: the
dumped velocities are bitwise equal for the first ~10 of 400 frames, differ by 1e-17 at frame 15,
1e-4 at frame 20 and O(1) after ~50). After that the 2-rank run is another trajectory of the same
steady state, so its system means are compared with the serial ones within their statistical
errors, not bitwise.

The tests need an MPI launcher: the PyPI ``mpich`` that ``lammps[mpi]`` installs puts ``mpirun``
beside the venv's python. Without it they are skipped.
"""

from __future__ import annotations

import copy
import json
import re
import sys

import numpy as np
import pytest
import yaml
from conftest import TINY_CONFIG, run_snakemake

from analysis.dumps import readers
from analysis.runpass import per_run
from simulation import runs
from simulation.lammps_runner import resolve_executable

LAUNCHER = "mpirun -np {ranks}"


def _mpirun() -> str | None:
    try:
        return resolve_executable("mpirun")
    except FileNotFoundError:
        return None


pytestmark = pytest.mark.skipif(
    _mpirun() is None,
    reason=f"no mpirun on PATH or beside {sys.executable}: install the project "
    "(lammps[mpi] brings the PyPI mpich with mpirun) or an MPI library to run the MPI tests",
)


def _mpi_config(cfg: dict, ranks: int) -> dict:
    out = copy.deepcopy(cfg)
    out["lammps"]["ranks"] = ranks
    out["lammps"]["launcher"] = LAUNCHER
    return out


@pytest.mark.slow
def test_shear_rule_runs_on_two_ranks(tmp_path):
    """Snakemake's shear rule with lammps.ranks: 2 runs LAMMPS on 2 MPI ranks (--cores 2)."""
    overlay = tmp_path / "mpi.yaml"
    overlay.write_text(yaml.safe_dump({"lammps": {"ranks": 2, "launcher": LAUNCHER}}))
    run = "results/tiny/steady/nu~0.8/v~1/seed~1"
    run_snakemake(
        tmp_path,
        f"{run}/system.csv",
        "--cores",
        "2",
        "--configfile",
        str(TINY_CONFIG),
        str(overlay),
    )
    log = (tmp_path / run / "log.lammps").read_text()
    assert "with 2 MPI tasks" in log, log[-2000:]
    assert "on 2 procs" in log
    meta = json.loads((tmp_path / run / "meta.json").read_text())
    assert meta["ranks"] == 2
    # the packing is prepared serially (one rank), whatever lammps.ranks says
    prep_log = (tmp_path / "results/tiny/prepare/nu~0.8/seed~1/log.lammps").read_text()
    assert "with 1 MPI tasks" in prep_log


# A dense-fluid state point of the tiny system whose windows decorrelate quickly; at nu = 0.80 the
# 60-disk packing jams and unjams intermittently, so 30 windows do not sample it well enough for
# a statistical comparison at this size.
NU = 0.74
V_WALL = 1.0
MAX_TIME = 100.0  # tau; 9.8e5 steps, 3 s serial, 8-17 s on 2 ranks of a busy 2-core machine
FRAMES = 400
WINDOW_FRAMES = 10  # 40 windows, 30 analysed after the 25 % transient
#: Allowed |mean_mpi - mean_serial| in units of the combined block-average error
#: sqrt(err_serial^2 + err_mpi^2). The block errors treat the 30 windows as independent; windows
#: 1000 contact times long are only roughly so, so the errors are underestimates and 2 sigma would
#: fail by chance too often. 4 sigma still catches a broken parallel run (lost atoms or contacts
#: across sub-domains change n_c and E_e by many sigma). Measured: |diff|/err <= 1.8 for T_k,
#: 0.9 for E_e and T_e, 0.2 for n_c.
TOLERANCE_SIGMA = 4.0
COMPARED = ("T_k", "E_e", "T_e", "n_c")


@pytest.fixture(scope="module")
def serial_and_mpi(tiny_config, tmp_path_factory):
    base = tmp_path_factory.mktemp("mpi_vs_serial")
    cfg = copy.deepcopy(tiny_config)
    cfg["output"]["frames"] = FRAMES
    cfg["analysis"]["window_frames"] = WINDOW_FRAMES
    runs.prepare(cfg, NU, 1, base / "packing")
    out = {}
    for ranks in (1, 2):
        c = _mpi_config(cfg, ranks)
        runs.shear(
            c,
            base / "packing",
            base / f"ranks{ranks}",
            v_wall=V_WALL,
            strain=50.0,
            max_time=MAX_TIME,
            protocol="steady",
        )
        _, system = per_run.analyze_run(base / f"ranks{ranks}", c["analysis"])
        out[ranks] = (base / f"ranks{ranks}", system.iloc[0])
    return out


@pytest.mark.slow
def test_two_ranks_really_run_in_parallel(serial_and_mpi):
    log = (serial_and_mpi[2][0] / "log.lammps").read_text()
    assert "with 2 MPI tasks" in log
    assert "with 1 MPI tasks" in (serial_and_mpi[1][0] / "log.lammps").read_text()


def _atoms_per_rank(log: str) -> tuple[float, float]:
    """(max, min) atoms per rank of the last run in a LAMMPS log."""
    mx, mn = re.findall(r"^Nlocal:\s+\S+ ave\s+(\S+) max\s+(\S+) min", log, re.MULTILINE)[-1]
    return float(mx), float(mn)


@pytest.mark.slow
def test_two_ranks_share_the_disks(serial_and_mpi):
    """The template cuts the box along x, so each rank holds about half the atoms.

    The restart keeps the tall box of the start of the compression, where LAMMPS's default
    grid would cut along y above the packing and leave one rank nearly every disk.
    """
    log = (serial_and_mpi[2][0] / "log.lammps").read_text()
    assert "2 by 1 by 1 MPI processor grid" in log
    most, fewest = _atoms_per_rank(log)
    assert most <= 1.3 * fewest, (most, fewest)


@pytest.mark.slow
def test_the_ramp_on_two_ranks_stays_balanced(tiny_config, tmp_path):
    """x slabs hold equal shares while the top wall closes the gap (the ramp)."""
    cfg = _mpi_config(tiny_config, 2)
    runs.prepare(cfg, cfg["ramp"]["nu_start"], 1, tmp_path / "packing")
    runs.ramp(cfg, tmp_path / "packing", tmp_path / "ramp")
    log = (tmp_path / "ramp" / "log.lammps").read_text()
    assert "with 2 MPI tasks" in log
    most, fewest = _atoms_per_rank(log)
    assert most <= 1.3 * fewest, (most, fewest)


@pytest.mark.slow
def test_two_ranks_start_on_the_serial_trajectory(serial_and_mpi):
    """Same equations, same start: the first frames agree to round-off before chaos takes over."""
    a = readers.iter_atom_frames(serial_and_mpi[1][0] / "atoms.dump.gz")
    b = readers.iter_atom_frames(serial_and_mpi[2][0] / "atoms.dump.gz")
    for i, (fa, fb) in zip(range(8), zip(a, b)):
        assert fa.timestep == fb.timestep
        np.testing.assert_array_equal(fa.id, fb.id)
        for col in ("x", "y", "vx", "vy"):
            np.testing.assert_allclose(
                getattr(fb, col), getattr(fa, col), rtol=0, atol=1e-9, err_msg=f"frame {i} ({col})"
            )


@pytest.mark.slow
@pytest.mark.parametrize("quantity", COMPARED)
def test_two_ranks_give_the_serial_statistics(serial_and_mpi, quantity):
    serial, mpi = serial_and_mpi[1][1], serial_and_mpi[2][1]
    assert serial["n_windows"] == mpi["n_windows"] >= 20
    err = float(np.hypot(serial[quantity + "_err"], mpi[quantity + "_err"]))
    diff = float(mpi[quantity] - serial[quantity])
    assert np.isfinite(err) and err > 0
    assert abs(diff) <= TOLERANCE_SIGMA * err, (
        f"{quantity}: serial {serial[quantity]:.5g} +- {serial[quantity + '_err']:.2g}, "
        f"2 ranks {mpi[quantity]:.5g} +- {mpi[quantity + '_err']:.2g}: "
        f"|diff| = {abs(diff) / err:.2f} sigma > {TOLERANCE_SIGMA}"
    )
