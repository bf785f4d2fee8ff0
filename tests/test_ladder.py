"""Continuation ladders: a slower run continues from the final state of a faster one.

Real LAMMPS runs on the tiny packing of conftest.py.  The rung must start
exactly where its predecessor ended (same disks, same wall positions, no jump
of the moving wall: the drive is redefined, not restored with the old run's
time origin), then move the wall at its own speed.
"""

from __future__ import annotations

import numpy as np
import pytest

from analysis.core import rundir
from analysis.dumps import dumpformat, readers
from simulation import runs, study
from simulation.config import validate


@pytest.fixture(scope="module")
def ladder(tiny_config, sheared_run, tmp_path_factory):
    """A rung at v = 0.3 continuing from the v = 1 run of conftest.py."""
    run_dir = tmp_path_factory.mktemp("ladder") / "v0.3"
    runs.shear(
        tiny_config, sheared_run, run_dir, v_wall=0.3, strain=0.1, max_time=1.0, protocol="sweep"
    )
    return sheared_run, run_dir


def _frames(run_dir):
    return list(readers.iter_atom_frames(run_dir / rundir.ATOMS_DUMP))


def test_rung_meta_names_its_predecessor(ladder, prepared_packing):
    previous, rung = ladder
    prev_meta, meta = rundir.read_meta(previous), rundir.read_meta(rung)
    assert prev_meta["start"] == "rest" and prev_meta["predecessor"] is None
    assert meta["start"] == "ladder"
    assert meta["predecessor"] == str(previous)
    assert meta["packing"] == str(prepared_packing)
    assert meta["strain_before"] == pytest.approx(prev_meta["strain"])
    assert meta["H"] == prev_meta["H"] and meta["nu"] == prev_meta["nu"]
    assert (rung / rundir.FINAL_RESTART).exists()


def test_rung_starts_where_the_predecessor_ended(ladder):
    previous, rung = ladder
    last, first = _frames(previous)[-1], _frames(rung)[0]
    assert first.timestep == 0
    np.testing.assert_array_equal(first.id, last.id)
    for col in ("x", "y", "vx", "vy", "omegaz"):
        flow = first.type == dumpformat.TYPE_FLOW
        np.testing.assert_array_equal(getattr(first, col)[flow], getattr(last, col)[flow])
    top = first.type == dumpformat.TYPE_TOP
    np.testing.assert_array_equal(first.x[top], last.x[top])  # no jump of the moving wall


def test_rung_moves_the_wall_at_its_own_speed(ladder):
    _, rung = ladder
    meta = rundir.read_meta(rung)
    f0, f1 = _frames(rung)[:2]
    top = f0.type == dumpformat.TYPE_TOP
    dx = np.mod(f1.x[top] - f0.x[top] + 0.5 * f0.L_x, f0.L_x) - 0.5 * f0.L_x
    expected = 0.3 * (f1.timestep - f0.timestep) * meta["dt"]
    np.testing.assert_allclose(dx, expected, rtol=1e-9)
    np.testing.assert_allclose(f1.y[top], f0.y[top], atol=0)


def test_plan_chains_a_ladder_fastest_first(tiny_config):
    cfg = validate(
        {
            **tiny_config,
            "seeds": [1, 2],
            "sweeps": [{**tiny_config["sweeps"][0], "start": "ladder"}],
        }
    )
    sweep = study.plan(cfg).sweeps
    for seed in (1, 2):
        chain = [r for r in sweep if r.seed == seed]
        speeds = [r.v_wall for r in chain]
        assert speeds == sorted(speeds, reverse=True)
        assert chain[0].previous is None and chain[0].start_path == study.packing_path(
            chain[0].nu, seed
        )
        for faster, slower in zip(chain, chain[1:]):
            assert slower.previous == faster and slower.start_path == faster.path
    rest = study.plan(validate({**cfg, "sweeps": [{**cfg["sweeps"][0], "start": "rest"}]}))
    assert all(r.previous is None for r in rest.sweeps)
