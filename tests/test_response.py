"""The Einstein-relation response protocol with real LAMMPS runs: the colour field, the heavy
tracers, the dump columns, and the pass that turns them into T_ER (tiny Lees-Edwards box)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import TINY_CONFIG

from analysis.core import rundir
from analysis.core.runmeta import RunMeta
from analysis.dumps import readers
from analysis.runpass import per_run, tracers
from simulation import config, runs, study

pytestmark = pytest.mark.slow

NU = 0.84
FORCE = 0.05


def _config(**response) -> dict:
    raw = yaml.safe_load(TINY_CONFIG.read_text())
    raw.update(study="tiny_response", geometry="lees_edwards")
    raw["system"]["n_flow"] = 100
    raw["output"]["frames"] = 40
    raw["steady"]["nu"] = [NU]
    raw["response"] = {
        "enabled": True,
        "source": "steady",
        "force": [FORCE, 2 * FORCE],
        "strain": 3.0,
        "max_lag_strain": 0.4,
        "fit_from_strain": 0.2,
        "frames": 120,
        **response,
    }
    return config.validate(raw)


@pytest.fixture(scope="module")
def response_config() -> dict:
    return _config()


@pytest.fixture(scope="module")
def response_source(response_config, tmp_path_factory):
    """A steady Lees-Edwards run, analysed (its system.csv holds the pressure)."""
    base = tmp_path_factory.mktemp("response")
    runs.prepare(response_config, NU, 1, base / "packing")
    runs.shear(response_config, base / "packing", base / "run", 1.0, 1.0, 60.0, "steady")
    per_run.write_results(per_run.analyze(base / "run", response_config["analysis"]))
    return base / "run"


@pytest.fixture(scope="module")
def response_run(response_config, response_source):
    run = study.plan(response_config).responses[0]
    run_dir = response_source.parent / "response"
    runs.response(response_config, run, response_source, run_dir)
    return run_dir


def test_plan_has_one_response_run_per_source_and_force(response_config):
    plan = study.plan(response_config)
    assert [r.path for r in plan.responses] == [
        f"response/nu~{NU:g}/v~1/f~{FORCE:g}/seed~1",
        f"response/nu~{NU:g}/v~1/f~{2 * FORCE:g}/seed~1",
    ]
    assert all(r.source == plan.steady[0] for r in plan.responses)


def test_force_is_the_stated_fraction_of_the_source_pressure(response_run, response_source):
    meta = rundir.read_meta(response_run)
    pressure = pd.read_csv(response_source / rundir.SYSTEM_TABLE)["P"].iloc[0]
    assert meta["response"]["force"] == pytest.approx(FORCE * pressure, rel=1e-12)
    assert meta["lammps_variables"]["colour_force"] == meta["response"]["force"]
    assert meta["protocol"] == "response" and meta["start"] == "ladder"


def test_colours_balance_and_heavy_tracers_have_the_stated_mass(response_run, response_config):
    frames = list(readers.iter_run_frames(response_run))
    first, last = frames[0][0], frames[-1][0]
    assert first.colour is not None and first.iy is not None
    assert set(np.unique(first.colour)) == {-1, 1}
    n_plus, n_minus = np.sum(first.colour == 1), np.sum(first.colour == -1)
    assert n_plus == n_minus == first.n_atoms // 2  # odd and even ids
    np.testing.assert_array_equal(first.colour, last.colour)
    rs = response_config["response"]
    species = tracers.species_of(first.mass, first.radius, rs["heavy_mass_ratio"])
    heavy = species == tracers.HEAVY
    assert 0 < heavy.sum() < 0.3 * first.n_atoms  # about heavy_fraction = 0.1 of 100
    density = first.mass / (np.pi * first.radius**2)
    np.testing.assert_allclose(density[heavy] / density[~heavy].mean(), rs["heavy_mass_ratio"])
    np.testing.assert_allclose(np.ptp(density[~heavy]), 0.0, atol=1e-12)


def test_net_force_is_zero_so_the_packing_does_not_drift(response_run):
    """With +f on N+ disks and -f N+/N- on N- disks the y momentum of the flow stays at its
    start value: its change over the run is round-off, a million times below the f t one
    unbalanced disk would inject, while the two colours drift apart."""
    meta = rundir.read_meta(response_run)
    one_disk = meta["response"]["force"] * meta["time"]  # [m_d d_m/tau]
    momentum, drift = [], []
    for atoms, _ in readers.iter_run_frames(response_run):
        momentum.append(np.sum(atoms.mass * atoms.vy))
        plus = atoms.colour == 1
        drift.append(np.mean(atoms.vy[plus]) - np.mean(atoms.vy[~plus]))
    assert np.max(np.abs(np.array(momentum) - momentum[0])) < 1e-6 * one_disk
    assert np.mean(drift) > 0  # the + colour moves along +y relative to the - colour


def test_unwrapped_heights_are_continuous(response_run):
    """y + iy L_y never jumps by a box height between frames (the image flags are right)."""
    prev = None
    for atoms, _ in readers.iter_run_frames(response_run):
        y = atoms.y + atoms.iy * atoms.L_y
        if prev is not None:
            assert np.max(np.abs(y - prev)) < 0.5 * atoms.L_y
        prev = y


def test_the_pass_gives_einstein_estimates_per_species(response_run, response_config):
    results = per_run.analyze(response_run, response_config["analysis"])
    table = results["einstein"].set_index("species")
    assert set(table.index) == {tracers.ALL, tracers.LIGHT, tracers.HEAVY}
    assert (table["n_disks"][[tracers.LIGHT, tracers.HEAVY]].sum()) == table["n_disks"][tracers.ALL]
    # the diffusion coefficient is resolved (the MSD grows) even where the mobility is not
    assert table.loc[tracers.ALL, "D"] > 0 or table.loc[tracers.ALL, "flag"] == "no fit range"
    assert (table["T_ky"] > 0).all() and (table["T_k2"] > 0).all()
    # the fit runs from fit_from_strain up to and including the longest lag (max_lag_strain)
    meta = RunMeta.read(response_run)
    assert table["t_max"].to_numpy() == pytest.approx(table["max_lag"].to_numpy(), rel=1e-9)
    assert (table["t_max"] * meta.v_wall / meta.H).to_numpy() == pytest.approx(
        meta.response.max_lag_strain, rel=0.02
    )
    # the system values of the run are those of an ordinary shear run
    assert results["system"].iloc[0]["P"] > 0
    paths = per_run.write_results(results, response_run.parent / "out")
    assert paths["einstein"].name == rundir.EINSTEIN_TABLE


def test_without_the_response_block_the_plan_has_no_response_run(response_config):
    """(The Lees-Edwards shear then passes colour_field = 0: tests/test_template_defaults.py;
    its dumps are unchanged: docs/analysis.md.)"""
    cfg = _config(enabled=False)
    assert study.plan(cfg).responses == ()


def test_the_run_meta_reads_the_response(response_run):
    meta = RunMeta.read(response_run)
    assert meta.protocol == "response"
    assert meta.response.force_per_pressure == FORCE
    # one schema: the record the simulation wrote is the record read back, key for key
    written = rundir.read_meta(response_run)["response"]
    assert meta.response.to_dict() == written
    assert meta.response.stress_every > 0


def test_the_run_writes_its_stress_series(response_run, response_config):
    """One row per contact time over the whole run, the mean stress of the series that of the
    analysis pass (the contact virial and the kinetic part), and a Green-Kubo estimate."""
    from analysis.stats import green_kubo

    meta = RunMeta.read(response_run)
    variables = meta.raw["lammps_variables"]
    assert meta.stress_file == rundir.STRESS_SERIES
    assert variables["stress_every"] == 10 * variables["stress_sample_every"]
    assert variables["stress_every"] * meta.dt == pytest.approx(meta.raw["t_c"], rel=0.05)
    # checkpoints on a row boundary (a resume continues the series without a gap)
    assert response_config["output"]["checkpoints"] > 0
    assert variables["checkpoint_every"] > 0
    assert variables["checkpoint_every"] % variables["stress_every"] == 0
    assert variables["checkpoint_every"] % meta.sample_every == 0
    series = green_kubo.read_stress_series(response_run / meta.stress_file)
    assert series["step"].iloc[0] == variables["stress_every"]
    assert len(series) == meta.raw["n_steps"] // variables["stress_every"]
    system = per_run.analyze(response_run, response_config["analysis"])["system"].iloc[0]
    pressure = 0.5 * (series["P_xx"] + series["P_yy"]).mean()
    assert abs(pressure - system["P"]) < 3 * system["P_err"]
    assert abs(series["P_xy"].mean() - system["sigma_xy"]) < 3 * system["sigma_xy_err"]
    row = green_kubo.run_green_kubo(meta).iloc[0]
    assert row["eta"] > 0 and np.isfinite(row["T_GK"])
