"""Runs continued to a power target: real LAMMPS chunks on the tiny packing of conftest.py.

A run with ``power`` and ``max_strain`` is sheared in chunks of its strain, each continuing
from the last one's final state, until the drift test on everything so far would find the
target drift with 80 % probability, or the cap.  Checked: an unreachable target runs to the
cap (two chunks, one dump with every frame once, at the chunk's spacing), a loose one stops
after the first check, the meta and system row record it, and the same seed gives the same
bytes.
"""

from __future__ import annotations

import numpy as np
import pytest

from analysis.core import rundir
from analysis.dumps import blocks
from analysis.runpass import per_run
from simulation import runs
from simulation.config import ConfigError, validate

pytestmark = pytest.mark.slow

CHUNK = {"v_wall": 1.0, "strain": 0.3, "max_time": 2.0, "protocol": "sweep"}


def shear(cfg, packing, run_dir, **extra):
    runs.shear(cfg, packing, run_dir, **CHUNK, **extra)
    return rundir.read_meta(run_dir)


@pytest.fixture(scope="module")
def capped(tiny_config, prepared_packing, tmp_path_factory):
    """Target 1e-4 (never met by 60 disks) with a cap of two chunks."""
    run_dir = tmp_path_factory.mktemp("power") / "capped"
    return run_dir, shear(tiny_config, prepared_packing, run_dir, power=1e-4, max_strain=0.6)


def test_unreachable_target_runs_to_the_cap(capped, tiny_config, prepared_packing, tmp_path):
    run_dir, meta = capped
    one = shear(tiny_config, prepared_packing, tmp_path / "one")
    assert meta["power"]["met"] is False
    assert len(meta["power"]["chunks"]) == 2
    assert meta["n_steps"] == 2 * one["n_steps"]
    assert meta["n_frames"] == 2 * (one["n_frames"] - 1) + 1
    assert meta["strain"] == pytest.approx(2 * one["strain"])
    assert meta["resumed_at_steps"] == [one["n_steps"]]
    # the first chunk is the run without a target, to the bit (same start, same steps)
    steps = [s for s, _ in blocks.iter_complete_frames(run_dir / rundir.ATOMS_DUMP)]
    assert steps == list(range(0, meta["n_steps"] + 1, meta["sample_every"]))
    first = [t for s, t in blocks.iter_complete_frames(run_dir / rundir.ATOMS_DUMP)]
    alone = [t for s, t in blocks.iter_complete_frames(tmp_path / "one" / rundir.ATOMS_DUMP)]
    assert first[: len(alone)] == alone
    # no scratch left behind
    assert not list(run_dir.glob("*.part*.dump")) and not list(run_dir.glob("checkpoint.*"))


def test_checks_record_the_power_of_everything_so_far(capped, tiny_config):
    run_dir, meta = capped
    checks = meta["power"]["chunks"]
    assert [c["strain"] for c in checks] == pytest.approx([0.5 * meta["strain"], meta["strain"]])
    assert checks[1]["n_windows"] > checks[0]["n_windows"]
    # the last check is the analysis of the finished run
    _, system = per_run.analyze_run(run_dir, tiny_config["analysis"])
    row = system.iloc[0]
    assert row["detectable_drift"] == pytest.approx(checks[-1]["detectable_drift"])
    assert row["power_target"] == 1e-4 and not row["power_met"] and row["power_chunks"] == 2


def test_loose_target_stops_after_one_chunk(tiny_config, prepared_packing, tmp_path):
    # 3 analysed windows of 60 disks detect only drifts of hundreds of per cent: a target
    # of 1e6 is met at the first check
    meta = shear(tiny_config, prepared_packing, tmp_path / "loose", power=1e6, max_strain=3.0)
    assert meta["power"]["met"] is True and len(meta["power"]["chunks"]) == 1
    alone = shear(tiny_config, prepared_packing, tmp_path / "alone")
    assert meta["strain"] == pytest.approx(alone["strain"])


def test_same_seed_same_bits(capped, tiny_config, prepared_packing, tmp_path):
    run_dir, _ = capped
    shear(tiny_config, prepared_packing, tmp_path / "again", power=1e-4, max_strain=0.6)
    for name in (rundir.ATOMS_DUMP, rundir.CONTACTS_DUMP):
        assert (tmp_path / "again" / name).read_bytes() == (run_dir / name).read_bytes()
    final = np.fromfile(run_dir / rundir.FINAL_RESTART, dtype=np.uint8)
    assert final.size > 0


def test_target_and_cap_come_together(tiny_config):
    raw = {"study": "x", "sweeps": [{"nu": 0.86, "v_wall": [0.1, 1.0], "power": 0.2}]}
    with pytest.raises(ConfigError, match=r"sweeps\.0\.max_strain: needed with sweeps\.0\.power"):
        validate(raw, check_templates=False)
    raw["sweeps"][0].update(max_strain=1.0, strain=2.0)
    with pytest.raises(ConfigError, match=r"sweeps\.0\.max_strain: must be >= sweeps\.0\.strain"):
        validate(raw, check_templates=False)
    raw = {"study": "x", "steady": {"max_strain": 8.0}}
    with pytest.raises(ConfigError, match=r"steady\.power: needed with steady\.max_strain"):
        validate(raw, check_templates=False)
