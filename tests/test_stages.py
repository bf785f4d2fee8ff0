"""The prepare, shear and ramp stages with the real templates (issue 2, item 4).

The runs come from the session fixtures in conftest.py (tiny study: 60 flow
disks, L_x = 10, d_wall = 1).  Dumps are read here with gzip + numpy only, so
these tests do not depend on the analysis readers.
"""

from __future__ import annotations

import gzip
import math
from pathlib import Path

import numpy as np
import pytest

from analysis.core import rundir
from simulation import config, params, runs, study
from simulation.lammps_runner import template_variables

FLOW, BOTTOM, TOP = 1, 2, 3


def read_dump_gz(path: str | Path) -> list[dict]:
    """Frames of a gzipped ``dump custom``: dicts with step, box and one array per column."""
    with gzip.open(path, "rt") as fh:
        lines = fh.read().splitlines()
    frames, k = [], 0
    while k < len(lines):
        assert lines[k] == "ITEM: TIMESTEP", (path, k)
        step, n = int(lines[k + 1]), int(lines[k + 3])
        box = np.array([[float(v) for v in lines[k + 5 + i].split()[:2]] for i in range(3)])
        cols = lines[k + 8].split()[2:]
        data = np.array([ln.split() for ln in lines[k + 9 : k + 9 + n]], dtype=float)
        frame = {"step": step, "box": box}
        frame.update({c: data[:, i] for i, c in enumerate(cols)})
        frames.append(frame)
        k += 9 + n
    return frames


def measured_nu(frame: dict) -> tuple[float, float]:
    """(nu, H) from one frame: flow-disk area / (L_x H), H = inner gap of the wall rows."""
    t = frame["type"]
    d_wall = 2.0 * frame["radius"][t == BOTTOM].max()
    H = frame["y"][t == TOP].mean() - frame["y"][t == BOTTOM].mean() - d_wall
    L_x = frame["box"][0, 1] - frame["box"][0, 0]
    area = np.sum(np.pi * frame["radius"][t == FLOW] ** 2)
    return area / (L_x * H), H


# ---------------------------------------------------------------------------
# prepare
# ---------------------------------------------------------------------------
def test_prepare_reaches_target_nu(tiny_config, prepared_packing):
    """Measured nu = 0.82 within 0.5% (in fact to round-off: the wall stops on H_target)."""
    meta = rundir.read_meta(prepared_packing)
    (snap,) = read_dump_gz(prepared_packing / meta["files"]["snapshot"])
    t = snap["type"]
    n_flow, n_wall = tiny_config["system"]["n_flow"], meta["n_wall"]
    # no atom lost, none gained
    assert np.sum(t == FLOW) == n_flow == meta["n_flow"] == 60
    assert np.sum(t == BOTTOM) == np.sum(t == TOP) == n_wall == 10
    assert sorted(snap["id"].astype(int)) == list(range(1, n_flow + 2 * n_wall + 1))
    # strictly 2D
    assert np.all(snap["z"] == 0.0) and np.all(snap["vz"] == 0.0)
    nu, H = measured_nu(snap)
    assert nu == pytest.approx(0.82, rel=5e-3)
    assert nu == pytest.approx(meta["nu"], rel=1e-9) and H == pytest.approx(meta["H"], rel=1e-9)
    assert meta["nu_target"] == 0.82
    # every flow disk is inside the gap (wall disks are impenetrable; flow disks
    # may sit in the dips between wall disks, below the wall's inner edge)
    # and the relaxed packing is barely compressed (max overlap ~5e-7 d_m measured)
    x, y, r = snap["x"], snap["y"], snap["radius"]
    L_x = tiny_config["system"]["wall_length"]
    dx = x[:, None] - x[None, :]
    dx -= L_x * np.round(dx / L_x)
    overlap = r[:, None] + r[None, :] - np.hypot(dx, y[:, None] - y[None, :])
    np.fill_diagonal(overlap, -1.0)
    assert overlap[t == FLOW].max() < 1e-4
    flow = t == FLOW
    assert np.all(y[flow] > y[t == BOTTOM][0]) and np.all(y[flow] < y[t == TOP][0])
    assert np.all((x >= 0) & (x < L_x))
    rf = r[flow]
    # disks: diameters 1 +/- 0.1, mass = (4/pi) pi r^2 = 4 r^2; walls of diameter L_x/n_wall
    assert np.all(np.abs(2 * rf - 1.0) <= 0.1 + 1e-12)
    np.testing.assert_allclose(snap["mass"], 4.0 * snap["radius"] ** 2, rtol=1e-12)
    np.testing.assert_allclose(2 * snap["radius"][t != FLOW], L_x / n_wall, rtol=1e-12)
    # the walls are rows of touching disks, the top one exactly above the bottom one
    np.testing.assert_allclose(
        np.sort(snap["x"][t == BOTTOM]), np.sort(snap["x"][t == TOP]), atol=1e-12
    )
    assert np.ptp(snap["y"][t == BOTTOM]) == 0.0 and np.ptp(snap["y"][t == TOP]) == 0.0


def test_prepare_same_seed_same_packing_other_seed_differs(tiny_config, prepared_packing, tmp_path):
    meta = rundir.read_meta(prepared_packing)
    snapshot = meta["files"]["snapshot"]
    runs.prepare(tiny_config, 0.82, 1, tmp_path / "again")
    runs.prepare(tiny_config, 0.82, 2, tmp_path / "seed2")

    def text(run_dir):
        with gzip.open(run_dir / snapshot, "rt") as fh:
            return fh.read()

    assert text(tmp_path / "again") == text(prepared_packing)
    other = read_dump_gz(tmp_path / "seed2" / snapshot)[0]
    first = read_dump_gz(prepared_packing / snapshot)[0]
    flow = first["type"] == FLOW
    assert not np.allclose(other["radius"][flow], first["radius"][flow])
    assert not np.allclose(other["x"][flow], first["x"][flow])
    # ... but the target is still met
    assert measured_nu(other)[0] == pytest.approx(0.82, rel=5e-3)


def test_refused_before_lammps_starts(tiny_config, tmp_path):
    """An impossible nu fails in the parameter model: no LAMMPS log, no meta.json."""
    with pytest.raises(ValueError, match="nu"):
        runs.prepare(tiny_config, 0.95, 1, tmp_path / "bad")
    assert not (tmp_path / "bad" / "log.lammps").exists()
    assert not (tmp_path / "bad" / "meta.json").exists()


# ---------------------------------------------------------------------------
# shear
# ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def shear_frames(sheared_run):
    meta = rundir.read_meta(sheared_run)
    return meta, read_dump_gz(sheared_run / meta["files"]["atoms"])


def test_shear_frames_and_sampling(shear_frames):
    meta, frames = shear_frames
    steps = [f["step"] for f in frames]
    assert steps == list(range(0, meta["n_steps"] + 1, meta["sample_every"]))
    assert len(frames) == meta["n_frames"]
    for f in frames:
        assert len(f["id"]) == meta["n_flow"] + 2 * meta["n_wall"]  # nothing lost
        assert np.all(f["z"] == 0.0) and np.all(f["vz"] == 0.0)


def test_shear_bottom_wall_never_moves(shear_frames, prepared_packing):
    meta, frames = shear_frames
    snap = read_dump_gz(prepared_packing / rundir.read_meta(prepared_packing)["files"]["snapshot"])[
        0
    ]
    bottom = snap["type"] == BOTTOM
    for f in frames:
        assert np.array_equal(f["id"], snap["id"])  # sorted by id
        b = f["type"] == BOTTOM
        assert np.array_equal(f["x"][b], snap["x"][bottom])
        assert np.array_equal(f["y"][b], snap["y"][bottom])
        assert np.all(f["vx"][b] == 0) and np.all(f["vy"][b] == 0) and np.all(f["omegaz"][b] == 0)


def test_shear_top_wall_moves_at_v(shear_frames):
    """dx between frames = v dt sample_every (mod L_x), dy = 0, v_x = v on every wall disk."""
    meta, frames = shear_frames
    v, L_x = meta["v_wall"], meta["L_x"]
    step_dx = v * meta["dt"] * meta["sample_every"]
    assert step_dx > 0.01  # a real displacement, not round-off
    for prev, cur in zip(frames, frames[1:]):
        top = cur["type"] == TOP
        dx = np.mod(cur["x"][top] - prev["x"][top] - step_dx + 0.5 * L_x, L_x) - 0.5 * L_x
        np.testing.assert_allclose(dx, 0.0, atol=1e-9)
        np.testing.assert_array_equal(cur["y"][top], prev["y"][top])
        np.testing.assert_allclose(cur["vx"][top], v, rtol=1e-14)
    # total: the wall travelled v * time (mod L_x) from the first frame
    top = frames[0]["type"] == TOP
    total = np.mod(frames[-1]["x"][top] - frames[0]["x"][top], L_x)
    np.testing.assert_allclose(total, np.mod(v * meta["time"], L_x), atol=1e-8)
    assert meta["strain"] == pytest.approx(v * meta["time"] / meta["H"], rel=1e-12)


# ---------------------------------------------------------------------------
# ramp
# ---------------------------------------------------------------------------
def test_ramp_reaches_nu_end(tiny_config, ramp_run):
    """nu goes from ramp.nu_start (0.70) to ramp.nu_end (0.86); H falls linearly in time."""
    meta = rundir.read_meta(ramp_run)
    frames = read_dump_gz(ramp_run / meta["files"]["atoms"])
    r = tiny_config["ramp"]
    nu0, H0 = measured_nu(frames[0])
    nu1, H1 = measured_nu(frames[-1])
    assert nu0 == pytest.approx(r["nu_start"], rel=5e-3)
    assert nu1 == pytest.approx(r["nu_end"], rel=1e-9)
    assert meta["nu_end"] == pytest.approx(nu1, rel=1e-9)
    assert meta["time"] == pytest.approx(r["time"], rel=0.01)
    times = np.array([f["step"] for f in frames]) * meta["dt"]
    H = np.array([measured_nu(f)[1] for f in frames])
    np.testing.assert_allclose(H, H0 + meta["vy_wall"] * times, atol=1e-9)
    assert meta["vy_wall"] < 0
    for f in frames:
        assert len(f["id"]) == meta["n_flow"] + 2 * meta["n_wall"]
        b = f["type"] == BOTTOM
        np.testing.assert_array_equal(f["y"][b], frames[0]["y"][b])
        np.testing.assert_array_equal(f["x"][b], frames[0]["x"][b])


# ---------------------------------------------------------------------------
# meta.json and the variables handed to LAMMPS
# ---------------------------------------------------------------------------
COMMON_KEYS = {
    "k_n",
    "gamma_n",
    "gamma_t",
    "mu",
    "e_n",
    "dt",
    "n_flow",
    "L_x",
    "H",
    "nu",
    "seed",
    "lammps_version",
    "files",
}


def test_meta_json_records_the_run(tiny_config, prepared_packing, sheared_run, ramp_run):
    model = params.ContactModel.from_config(tiny_config["contact"])
    for run_dir, extra in (
        (prepared_packing, {"nu_target"}),
        (sheared_run, {"v_wall", "sample_every", "n_steps", "strain"}),
        (ramp_run, {"v_wall", "sample_every", "nu_end", "vy_wall"}),
    ):
        meta = rundir.read_meta(run_dir)
        missing = (COMMON_KEYS | extra) - set(meta)
        assert not missing, f"{run_dir}: meta.json lacks {missing}"
        assert meta["k_n"] == model.k_n and meta["e_n"] == model.e_n and meta["mu"] == model.mu
        assert meta["gamma_n"] == model.gamma_n and meta["gamma_t"] == 0.5 * model.gamma_n
        assert meta["dt"] == model.dt
        assert meta["n_flow"] == 60 and meta["L_x"] == 10.0 and meta["seed"] == 1
        assert "22 Jul 2025" in meta["lammps_version"]
        for name in meta["files"].values():
            assert (Path(run_dir) / name).is_file(), name
    shear_meta = rundir.read_meta(sheared_run)
    assert {"atoms", "contacts"} <= set(shear_meta["files"])
    assert shear_meta["H"] == rundir.read_meta(prepared_packing)["H"]
    assert shear_meta["v_wall"] == 1.0
    assert shear_meta["v_star"] == pytest.approx(1.0 / math.sqrt(2.0e5), rel=1e-12)


def test_prepare_passes_exactly_the_template_variables(tiny_config):
    variables, _, _ = runs.prepare_variables(tiny_config, 0.82, 1)
    declared = template_variables(
        config.template_dir(tiny_config) / "in.prepare.lmp", {"contact_law": "hooke"}
    )
    # the viscous law leaves the spring's variables at their defaults (digests unchanged)
    assert set(variables) == set(declared) - set(params.SPRING_VARIABLES)
    spring = config.validate(
        {**tiny_config, "contact": {**tiny_config["contact"], "tangential": "spring"}}
    )
    assert set(runs.prepare_variables(spring, 0.82, 1)[0]) == set(declared)


@pytest.mark.parametrize(
    "fixture, template", [("sheared_run", "in.shear.lmp"), ("ramp_run", "in.ramp.lmp")]
)
def test_shear_and_ramp_pass_exactly_the_template_variables(
    request, tiny_config, fixture, template
):
    meta = rundir.read_meta(request.getfixturevalue(fixture))
    declared = template_variables(
        config.template_dir(tiny_config) / template, {"contact_law": meta["contact_law"]}
    )
    assert set(meta["lammps_variables"]) == set(declared) - set(params.SPRING_VARIABLES)


def test_lammps_used_the_passed_contact_law(tiny_config, sheared_run):
    """The log echoes the pair_style and timestep with the passed values (17 digits)."""
    meta = rundir.read_meta(sheared_run)
    log = (sheared_run / meta["files"]["log"]).read_text()
    # the law is chosen by an if (viscous or spring): LAMMPS echoes the command it ran
    executed = (
        f"pair_style gran/hooke {meta['k_n']!r} NULL {meta['gamma_n']!r} NULL {meta['mu']!r} 1"
    )
    assert executed in log.splitlines()
    assert f"timestep       {meta['dt']!r}" in log


def test_a_ramp_per_speed_and_seed_each_shearing_the_same_strain_per_nu(tiny_config):
    cfg = {**tiny_config, "ramp": {**tiny_config["ramp"], "v_wall": [1.0, 0.25]}}
    plan = study.plan(cfg)
    speeds = [(r.v_wall, r.seed) for r in plan.ramps]
    assert speeds == [(1.0, s) for s in cfg["seeds"]] + [(0.25, s) for s in cfg["seeds"]]
    slow = plan.find_ramp("ramp", "0.25", str(cfg["seeds"][0]))
    assert slow.path.split("/")[2] == "v~0.25"
    # the slower ramp lasts 4x longer: the same strain while nu rises
    assert study.ramp_time(cfg, 0.25) == pytest.approx(4.0 * cfg["ramp"]["time"])
    assert study.ramp_time(tiny_config, 1.0) == cfg["ramp"]["time"]
    with pytest.raises(KeyError, match="v=3"):
        plan.find_ramp("ramp", "3", "1")
