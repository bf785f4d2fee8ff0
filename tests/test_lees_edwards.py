"""The Lees-Edwards geometry: bulk shear in a periodic box, on real LAMMPS runs (seconds each).

* in.le_prepare.lmp reaches nu exactly from the box;
* in.le_shear.lmp's steady velocity profile is linear with the slope gamma_dot;
* a contact straddling the periodic boundary in y, in affine motion, feels the same force
  as an identical interior one (``remap v`` with ``comm_modify vel yes``), and with
  ``remap x`` it would not;
* the analysis: sigma_xy uniform across y, wall loads NaN, the power of the deformation
  balancing the dissipation, and the Lees-Edwards minimum image checked by hand.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import REPO_ROOT, TINY_CONFIG
from lammps_snippets import Disk, Snippet, read_atom_frames, read_local_frames

from analysis.core import rundir
from analysis.core.cells import CellGrid
from analysis.dumps import blocks, dumpformat, readers
from analysis.figures import paper
from analysis.frame import mechanics, stress
from analysis.runpass import per_run
from simulation import config, params, runs
from simulation.lammps_runner import run_lammps

#: Volume fraction of the test packing (dense: contacts everywhere, a clean linear profile).
NU = 0.84


def _le_config() -> dict:
    """The tiny test study in the Lees-Edwards geometry, with 100 disks."""
    raw = yaml.safe_load(TINY_CONFIG.read_text())
    raw.update(study="tiny_le", geometry="lees_edwards")
    raw["system"]["n_flow"] = 100
    raw["output"]["frames"] = 40
    return config.validate(raw)


@pytest.fixture(scope="module")
def le_config() -> dict:
    return _le_config()


@pytest.fixture(scope="module")
def le_packing(le_config, tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("le_prepare") / "packing"
    runs.prepare(le_config, NU, 1, run_dir)
    return run_dir


@pytest.fixture(scope="module")
def le_run(le_config, le_packing, tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("le_shear") / "run"
    runs.shear(le_config, le_packing, run_dir, 1.0, 3.0, 60.0, protocol="steady")
    return run_dir


@pytest.fixture(scope="module")
def le_tables(le_run, le_config):
    return per_run.analyze_run(le_run, le_config["analysis"])


# ---------------------------------------------------------------------------
# configuration
# ---------------------------------------------------------------------------
def test_shipped_study_mirrors_the_quick_study():
    le = config.load_config(REPO_ROOT / "config" / "lees_edwards.yaml")
    quick = config.load_config(REPO_ROOT / "config" / "config.yaml")
    assert le["geometry"] == "lees_edwards" and quick["geometry"] == "walls"
    for key in ("system", "contact", "output", "steady", "sweeps", "ramp", "seeds", "analysis"):
        assert le[key] == quick[key], key


def test_unknown_geometry_is_refused():
    with pytest.raises(config.ConfigError, match=r"^geometry: 'box' is not one of"):
        config.validate({"study": "x", "geometry": "box"})


def test_triclinic_box_bounds_by_hand():
    """LAMMPS writes the bounding box of a tilted box: xlo + min(0, xy) ... xhi + max(0, xy)."""
    for xy in (2.5, -2.5):
        bounds = np.array(
            [[0.0 + min(0.0, xy), 10.0 + max(0.0, xy), xy], [1.0, 9.0, 0.0], [-0.5, 0.5, 0.0]]
        )
        box, tilt = blocks.box_and_tilt(bounds)
        np.testing.assert_array_equal(box, [[0.0, 10.0], [1.0, 9.0], [-0.5, 0.5]])
        assert tilt == xy
    orthogonal = np.array([[0.0, 10.0], [1.0, 9.0], [-0.5, 0.5]])
    box, tilt = blocks.box_and_tilt(orthogonal)
    assert box is orthogonal and tilt == 0.0


# ---------------------------------------------------------------------------
# the packing and the run
# ---------------------------------------------------------------------------
def test_nu_is_exact_from_the_box(le_packing):
    meta = rundir.read_meta(le_packing)
    (frame,) = readers.iter_atom_frames(le_packing / rundir.PACKING_SNAPSHOT)
    assert np.all(frame.type == dumpformat.TYPE_FLOW)  # no walls
    area = float(np.sum(np.pi * frame.radius**2))
    assert frame.L_x == meta["L_x"]
    assert frame.L_y == pytest.approx(meta["L_y"], rel=1e-15)
    assert area / (frame.L_x * frame.L_y) == pytest.approx(NU, rel=1e-13)
    assert meta["nu"] == pytest.approx(NU, rel=1e-13)
    assert meta["H"] == meta["L_y"] and meta["geometry"] == "lees_edwards"


def test_meta_records_the_shear_rate(le_run):
    meta = rundir.read_meta(le_run)
    assert meta["geometry"] == "lees_edwards"
    assert meta["gamma_dot"] == params.shear_rate(meta["v_wall"], meta["L_y"])
    assert meta["gamma_dot"] * meta["L_y"] == pytest.approx(meta["v_wall"], rel=1e-15)
    # the tilt grew at the image speed v_wall = gamma_dot L_y (flipped by L_x when past L_x/2)
    frames = list(readers.iter_atom_frames(le_run / meta["files"]["atoms"]))
    expected = meta["v_wall"] * meta["time"]
    folded = (expected + 0.5 * meta["L_x"]) % meta["L_x"] - 0.5 * meta["L_x"]
    assert frames[-1].tilt == pytest.approx(folded, abs=1e-9)


def test_velocity_profile_is_linear_with_slope_gamma_dot(le_run, le_tables):
    meta = rundir.read_meta(le_run)
    cells_df, _ = le_tables
    an = cells_df[~cells_df["transient"]]
    profile = an.groupby("cell")[["vx_mean", "y_lo", "y_hi"]].mean()
    y = 0.5 * (profile["y_lo"] + profile["y_hi"]).to_numpy()
    slope, offset = np.polyfit(y, profile["vx_mean"].to_numpy(), 1)
    assert slope == pytest.approx(meta["gamma_dot"], rel=0.15)
    residual = profile["vx_mean"].to_numpy() - (slope * y + offset)
    assert np.max(np.abs(residual)) < 0.1 * meta["v_wall"]


def test_shear_stress_is_uniform_across_y(le_tables):
    cells_df, system = le_tables
    an = cells_df[~cells_df["transient"]]
    sigma_xy = an.groupby("cell")["sigma_xy"].mean().to_numpy()
    assert len(sigma_xy) >= 4
    assert np.all(sigma_xy < 0)  # the image above moves towards +x, as the top wall
    assert np.max(np.abs(sigma_xy / sigma_xy.mean() - 1.0)) < 0.1
    row = system.iloc[0]
    assert row["mu_eff"] > 0
    for key in stress.WALL_LOAD_KEYS:
        assert np.isnan(row[key])


def test_power_of_the_deformation_balances_dissipation(le_run, le_tables):
    """P_in = -sigma_xy gamma_dot L_x L_y > 0 and P_in = D + dE/dt within the noise."""
    meta = rundir.read_meta(le_run)
    _, system = le_tables
    row = system.iloc[0]
    assert row["P_in"] > 0
    area = meta["L_x"] * meta["L_y"]
    # the stress's kinetic part is taken about the cell means, P_in's about the affine flow
    assert row["P_in"] == pytest.approx(-row["sigma_xy"] * meta["gamma_dot"] * area, rel=0.05)
    assert abs(row["P_in"] - row["D_rate"] - row["dE_dt"]) < 3.0 * np.hypot(
        row["P_in_err"], row["D_rate_err"]
    )
    assert abs(row["energy_closure"]) < 0.3


def test_continuation_replaces_the_affine_profile(le_config, le_run, tmp_path):
    """A slower rung starts from the faster rung's final state with its own profile."""
    meta = runs.shear(le_config, le_run, tmp_path / "slow", 0.3, 0.5, 5.0, protocol="sweep")
    assert meta["start"] == "ladder"
    assert meta["lammps_variables"]["v_start"] == 1.0
    *_, last = readers.iter_atom_frames(le_run / meta["files"]["atoms"])
    first = next(readers.iter_atom_frames(tmp_path / "slow" / meta["files"]["atoms"]))
    # (the restart of a triclinic box re-wraps positions: equal to the last bit, not bitwise)
    np.testing.assert_allclose(first.y, last.y, rtol=0, atol=1e-12)
    # the old affine profile (v = 1) is replaced by the new one (v = 0.3); the rest is kept
    ramp = (0.3 - 1.0) * (last.y - last.box[1, 0]) / last.L_y
    np.testing.assert_allclose(first.vx - last.vx, ramp, rtol=0, atol=1e-12)
    np.testing.assert_allclose(first.vy, last.vy, rtol=0, atol=1e-12)


# ---------------------------------------------------------------------------
# LAMMPS: a contact across the boundary in y feels what an interior one feels
# ---------------------------------------------------------------------------
GAMMA_DOT = 0.01  # [1/tau] in a 10 x 10 box: image speed 0.1 d_m/tau
BOX = (-5.0, 5.0, -5.0, 5.0)


def _affine_pairs() -> list[Disk]:
    """Two identical overlapping pairs in affine motion vx = gamma_dot (y - ylo).

    Pair 1 (atoms 1, 2) in the middle of the box; pair 2 (atoms 3, 4) straddles the
    boundary in y: atom 3 just above ylo, atom 4 just below yhi, whose image below the box
    is atom 3's partner, placed as atom 1 is to atom 2.
    """
    ylo, yhi = BOX[2], BOX[3]
    half_dy, dx = 0.49, 0.17  # centre distance 0.9949: a compression of 5e-3

    def disk(x, y):
        return Disk(x, y, vx=GAMMA_DOT * (y - ylo), omega=-0.5 * GAMMA_DOT)

    return [
        disk(0.0, -half_dy),
        disk(dx, half_dy),
        disk(-3.0 - dx, yhi - half_dy),  # its image at y - L_y is the lower disk of pair 2
        disk(-3.0, ylo + half_dy),
    ]


def _boundary_run(tmp_path, remap: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Setup-frame contact rows of the two pairs and the pairs' relative velocities per step."""
    snippet = Snippet(
        _affine_pairs(),
        k_n=2.0e5,
        gamma_n=270.63357418621854,
        mu=0.5,
        dt=1.0173523192585526e-4,
        n_steps=10,
        box=BOX,
        every=1,
        triclinic=True,
        extra=[f"fix shear all deform 1 xy erate {GAMMA_DOT!r} remap {remap} flip yes"],
    )
    run_dir = snippet.run(tmp_path / remap)
    _, rows = read_local_frames(run_dir / "contacts.dump")[0]
    by_pair = {frozenset(r[:2].astype(int)): r for r in rows}
    image_speed = GAMMA_DOT * (BOX[3] - BOX[2])
    dv_interior, dv_boundary = [], []
    for _, f in read_atom_frames(run_dir / "atoms.dump"):
        vx, vy = f["vx"], f["vy"]
        dv_interior.append((vx[1] - vx[0], vy[1] - vy[0]))
        # atom 3's image below the box moves at its vx minus the image speed
        dv_boundary.append((vx[3] - (vx[2] - image_speed), vy[3] - vy[2]))
    setup = np.array([by_pair[frozenset((1, 2))], by_pair[frozenset((3, 4))]])
    return setup, np.array(dv_interior), np.array(dv_boundary)


@pytest.mark.slow
def test_boundary_contact_feels_the_interior_force(tmp_path):
    """With remap v the boundary pair moves as the interior one; with remap x it does not.

    The setup frame's forces (dist, fn, |ft|: columns 2, 3, 6 of
    lammps_snippets.CONTACT_COLUMNS) are equal; the relative velocities stay equal to
    1e-3 over the steps.  They are not bitwise equal: fix deform moves the box at the end
    of a step, so a step's forces see the images where the previous step's tilt put them
    (``gamma_dot L_y dt`` along x against the affine place).  The dumped forces of later
    frames are no test here: compute pair/local evaluates a ghost atom with the half-step
    velocity of its last communication, an owned one with its full-step velocity.
    """
    setup, interior, boundary = _boundary_run(tmp_path, "v")
    for col in (2, 3, 6):
        assert setup[1, col] == pytest.approx(setup[0, col], rel=1e-9)
    assert setup[0, 3] > 0 and setup[0, 6] > 0
    assert np.max(np.abs(interior[-1] - interior[0])) > 0.1  # the pair is pushed apart
    np.testing.assert_allclose(boundary, interior, rtol=0, atol=1e-3 * np.abs(interior).max())
    # remap x: the ghost image misses the velocity shift gamma_dot L_y, the friction is wrong
    setup_x, interior_x, boundary_x = _boundary_run(tmp_path, "x")
    assert abs(setup_x[1, 6] / setup_x[0, 6] - 1.0) > 0.5
    assert np.max(np.abs(boundary_x - interior_x)) > 1e-3 * np.abs(interior_x).max()


def test_branches_match_the_dumped_distances(le_run):
    """The Lees-Edwards image (with the tilt the forces saw) gives LAMMPS's own dist."""
    meta = rundir.read_meta(le_run)
    n_across = 0
    for af, cf in readers.iter_run_frames(le_run):
        images = mechanics.forces_images(af, cf, meta["v_wall"], meta["vy_wall"], meta["dt"])
        mech = mechanics.contact_mechanics(af, cf, 1.0, images)
        np.testing.assert_allclose(np.hypot(*mech.d.T), cf.dist, rtol=0, atol=1e-12)
        n_across += int(np.sum(np.abs(af.y[mech.i] - af.y[mech.j]) > 0.5 * af.L_y))
    assert n_across > 100


# ---------------------------------------------------------------------------
# the analysis' Lees-Edwards image, by hand
# ---------------------------------------------------------------------------
def _frame(x, y, vx, tilt, L=(10.0, 8.0)) -> dumpformat.AtomFrame:
    n = len(x)
    return dumpformat.AtomFrame(
        timestep=0,
        box=np.array([[0.0, L[0]], [0.0, L[1]], [-0.5, 0.5]]),
        id=np.arange(1, n + 1),
        type=np.ones(n, dtype=np.int64),
        radius=np.full(n, 0.5),
        mass=np.ones(n),
        x=np.asarray(x, float),
        y=np.asarray(y, float),
        vx=np.asarray(vx, float),
        vy=np.zeros(n),
        omegaz=np.zeros(n),
        tilt=tilt,
    )


def _contact(id1, id2) -> dumpformat.ContactFrame:
    one = np.array([1.0])
    return dumpformat.ContactFrame(
        0, np.array([id1]), np.array([id2]), one, one, 0 * one, one, 2 * one, 0 * one, 0 * one
    )


def test_lees_edwards_minimum_image_by_hand():
    # atom 1 just above ylo at x = 1.0; atom 2 just below yhi at x = 9.7, tilt 3.0:
    # atom 2's image below the box sits at (9.7 - 3.0, 7.8 - 8.0) = (6.7, -0.2) ... too far;
    # its nearest image in x is then at 6.7 - 10 = -3.3.  With atom 2 at x = 4.1 instead,
    # the image is at (1.1, -0.2): d = r_1 - image = (-0.1, 0.3).
    af = _frame(x=[1.0, 4.1], y=[0.1, 7.8], vx=[0.2, 1.9], tilt=3.0)
    images = mechanics.LeesEdwardsImages(af.L_y, af.tilt, u_x=2.0)
    mech = mechanics.contact_mechanics(af, _contact(1, 2), 1.0, images)
    np.testing.assert_allclose(mech.d[0], [-0.1, 0.3], atol=1e-12)
    # the image moves at vx - 2.0 = -0.1: relative velocity 0.2 - (-0.1) = 0.3 along x
    n = np.array([-0.1, 0.3]) / np.hypot(0.1, 0.3)
    assert mech.v_n[0] == pytest.approx(0.3 * n[0], abs=1e-12)
    np.testing.assert_allclose(mech.du[0], [0.3, 0.0], atol=1e-12)
    # seen from atom 2 the image is atom 1's, one box up: the opposite branch
    mech21 = mechanics.contact_mechanics(af, _contact(2, 1), 1.0, images)
    np.testing.assert_allclose(mech21.d[0], [0.1, -0.3], atol=1e-12)
    assert mech21.v_n[0] == pytest.approx(mech.v_n[0], abs=1e-12)
    # walls (no image speed): y is not periodic, the branch spans the box
    walls = mechanics.contact_mechanics(af, _contact(1, 2), law=1.0)
    assert walls.d[0, 1] == pytest.approx(-7.7)


def test_branch_across_the_boundary_is_split_between_edge_strips():
    af = _frame(x=[1.0, 4.1], y=[0.1, 7.8], vx=[0.0, 0.0], tilt=3.0)
    images = mechanics.LeesEdwardsImages(af.L_y, af.tilt, u_x=0.0)
    mech = mechanics.contact_mechanics(af, _contact(1, 2), 1.0, images)
    grid = CellGrid(4, 1, 10.0)
    s = af.y / af.L_y
    contact, cell, frac = stress.branch_pieces(mech, s, af.x, grid, lees_edwards=(8.0, 3.0))
    # the branch runs from the image at y = -0.2 (top strip) to y = 0.1 (bottom strip)
    assert sorted(cell.tolist()) == [0, 3]
    assert frac.sum() == pytest.approx(1.0)
    assert frac[cell == 0][0] == pytest.approx(0.1 / 0.3)


# ---------------------------------------------------------------------------
# resuming from a checkpoint: fix deform continues, the statistics too
# ---------------------------------------------------------------------------
def _peculiar_kinetic_energy(frame: dumpformat.AtomFrame, gamma_dot: float) -> float:
    """Kinetic energy of translation about the affine flow gamma_dot (y - ylo) [m_d d_m^2/tau^2]."""
    c_x = frame.vx - gamma_dot * (frame.y - frame.box[1, 0])
    return float(0.5 * np.sum(frame.mass * (c_x**2 + frame.vy**2)))


def test_resume_from_a_checkpoint_continues_the_shear(le_config, le_packing, tmp_path):
    """A run resumed from its mid-run checkpoint against the same run uninterrupted.

    A restart holds no forces, and with fix deform they are recomputed after the box
    changed, so the resumed run is a continuation in distribution, not bitwise: the box
    tilt continues exactly, the state at the checkpoint is read back, and the kinetic
    energy about the affine flow agrees within statistics afterwards.
    """
    start_meta = rundir.read_meta(le_packing)
    start_file = runs.start_restart(start_meta, le_packing)
    spec = runs.ShearSpec(
        "steady", 1.0, 3.0, 60.0, template=config.template_name(le_config, "shear")
    )
    variables, length, _ = runs.shear_variables(le_config, spec, start_meta, start_file)
    every = variables["sample_every"]
    at = every * (length.n_frames // 4)
    template = config.template_dir(le_config) / spec.template
    variables.update(
        checkpoint_every=at, resume_file="none", atoms_dump="ref.atoms", contacts_dump="ref.c"
    )
    run_lammps(template, variables, tmp_path)
    variables.update(
        checkpoint_every=0,
        resume_file=variables["checkpoint_file"].replace("*", str(at)),
        atoms_dump="res.atoms",
        contacts_dump="res.c",
    )
    run_lammps(template, variables, tmp_path)
    ref = [f for f in readers.iter_atom_frames(tmp_path / "ref.atoms") if f.timestep >= at]
    res = list(readers.iter_atom_frames(tmp_path / "res.atoms"))
    assert [f.timestep for f in res] == [f.timestep for f in ref]
    np.testing.assert_allclose([f.tilt for f in res], [f.tilt for f in ref], rtol=0, atol=1e-12)
    np.testing.assert_allclose(res[0].y, ref[0].y, rtol=0, atol=1e-12)
    np.testing.assert_allclose(res[0].vx, ref[0].vx, rtol=0, atol=1e-12)
    assert np.max(np.abs(res[1].y - ref[1].y)) < 1e-3
    gamma_dot = params.shear_rate(1.0, start_meta["L_y"])
    e_ref, e_res = (
        np.array([_peculiar_kinetic_energy(f, gamma_dot) for f in frames[1:]])
        for frames in (ref, res)
    )
    sigma = np.hypot(e_ref.std(ddof=1), e_res.std(ddof=1)) / np.sqrt(len(e_ref) / 5.0)
    assert abs(e_res.mean() - e_ref.mean()) < 4.0 * sigma


# ---------------------------------------------------------------------------
# the ramp: the box height shrinks while the box is sheared
# ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def le_ramp(le_config, tmp_path_factory):
    base = tmp_path_factory.mktemp("le_ramp")
    runs.prepare(le_config, le_config["ramp"]["nu_start"], 1, base / "packing")
    runs.ramp(le_config, base / "packing", base / "run")
    return base / "run"


def test_ramp_reaches_nu_end(le_config, le_ramp):
    meta = rundir.read_meta(le_ramp)
    assert meta["geometry"] == "lees_edwards" and meta["vy_wall"] < 0
    assert meta["nu_end"] == pytest.approx(le_config["ramp"]["nu_end"], rel=1e-9)
    *_, last = readers.iter_atom_frames(le_ramp / meta["files"]["atoms"])
    assert last.L_y == pytest.approx(meta["H_end"], rel=1e-12)
    # the tilt grew at v_wall while the height shrank at vy_wall
    folded = (meta["v_wall"] * meta["time"] + 0.5 * last.L_x) % last.L_x - 0.5 * last.L_x
    assert last.tilt == pytest.approx(folded, abs=1e-9)


def test_ramp_branches_and_budget(le_ramp, le_config):
    """The images of the shrinking box give LAMMPS's dist; the compression's work is in P_in."""
    meta = rundir.read_meta(le_ramp)
    for af, cf in readers.iter_run_frames(le_ramp):
        images = mechanics.forces_images(af, cf, meta["v_wall"], meta["vy_wall"], meta["dt"])
        mech = mechanics.contact_mechanics(af, cf, 1.0, images)
        np.testing.assert_allclose(np.hypot(*mech.d.T), cf.dist, rtol=0, atol=1e-12)
    cells_df, system = per_run.analyze_run(le_ramp, le_config["analysis"])
    assert cells_df["nu"].iloc[-1] > cells_df["nu"].iloc[0]
    row = system.iloc[0]
    assert row["P_in"] > 0
    assert abs(row["P_in"] - row["D_rate"] - row["dE_dt"]) < 3.0 * np.hypot(
        row["P_in_err"], row["D_rate_err"]
    )


@pytest.mark.parametrize(
    ("geometry", "where"), [("walls", "the shearing wall"), ("lees_edwards", "the top of the box")]
)
def test_fig1_names_what_y_is_measured_from(geometry, where):
    profiles = pd.DataFrame(
        {"nu_bin": 0.8, "y_from_top": [1.0, 2.0], "E_e": 1.0, "T_k": 2.0, "v_wall": 1.0}
    )
    fig = paper.fig1_profiles(profiles, geometry)
    assert {ax.get_xlabel() for ax in fig.axes} == {rf"distance from {where} $y$ [$d_m$]"}
