"""Spheres (``dimension: 3``) through the real templates: the packing, the walls and the dumps.

A tiny 3D study's packing (80 spheres in a 4 x 4 d_m box periodic in x and z) is built by
``in.prepare.lmp`` with ``dimension_3d.lmp`` and sheared by ``in.shear.lmp``; the checks are
those a user can redo by hand: the volume fraction from the dumped radii, the masses from the
density 6/pi, the wall sheets, and contact forces with three components, the normal one along
the minimum-image branch vector.
"""

from __future__ import annotations

import gzip
import math

import numpy as np
import pytest
import yaml
from conftest import TESTS_DIR
from lammps_snippets import energy_budget_closure, read_atom_frames, read_local_frames
from test_stress import _thermo_rows

from analysis.core import rundir
from analysis.core.runmeta import RunMeta
from analysis.dumps import readers
from analysis.dumps.dumpformat import TYPE_BOTTOM, TYPE_FLOW, TYPE_TOP
from analysis.frame import mechanics, stress
from analysis.runpass import per_run
from simulation import config, params, runs

TINY_3D = TESTS_DIR / "configs" / "tiny3d.yaml"
#: The 3D dump columns (dimension_3d.lmp).
ATOM_COLUMNS_3D = "id type radius mass x y z vx vy vz omegax omegay omegaz".split()
CONTACT_COLUMNS_3D = "id1 id2 dist fn ft fnx fny ftx fty fnz ftz".split()


@pytest.fixture(scope="module")
def sphere_run(tmp_path_factory):
    """The tiny 3D study's packing at nu = 0.60, sheared at v = 1 over a strain of 3."""
    cfg = config.load_config(TINY_3D)
    base = tmp_path_factory.mktemp("spheres")
    runs.prepare(cfg, 0.60, 1, base / "packing")
    runs.shear(cfg, base / "packing", base / "run", v_wall=1.0, strain=3.0, max_time=20.0,
               protocol="steady")  # fmt: skip
    return cfg, base / "packing", base / "run"


def _plain(path, tmp_path):
    """A gzipped dump written out as plain text (the snippet readers read plain text)."""
    out = tmp_path / path.name.removesuffix(".gz")
    out.write_bytes(gzip.decompress(path.read_bytes()))
    return out


@pytest.mark.slow
def test_sphere_packing_by_hand(sphere_run, tmp_path):
    """nu = sum (pi/6) d^3 / (L_x L_z H) from the dumped radii; m = d^3 (density 6/pi)."""
    cfg, packing, _ = sphere_run
    meta = rundir.read_meta(packing)
    assert (meta["dimension"], meta["L_z"]) == (3, cfg["system"]["box_depth"])
    ((_, atoms),) = read_atom_frames(_plain(packing / rundir.PACKING_SNAPSHOT, tmp_path))
    assert list(atoms) == ATOM_COLUMNS_3D
    flow = atoms["type"] == TYPE_FLOW
    d = 2.0 * atoms["radius"][flow]
    assert flow.sum() == cfg["system"]["n_flow"]
    assert atoms["mass"][flow] == pytest.approx(d**3, rel=1e-12)
    volume = np.sum(math.pi / 6.0 * d**3)
    assert meta["A_flow"] == pytest.approx(volume, rel=1e-12)
    assert meta["nu"] == pytest.approx(volume / (meta["L_x"] * meta["L_z"] * meta["H"]), rel=1e-12)
    assert meta["nu"] == pytest.approx(0.60, rel=1e-12)
    # every sphere inside the box in z, spread over it (not a single 2D layer)
    z = atoms["z"][flow]
    assert z.min() >= 0.0 and z.max() <= meta["L_z"] and np.ptp(z) > 0.5 * meta["L_z"]


@pytest.mark.slow
def test_sphere_walls_are_square_sheets(sphere_run, tmp_path):
    """Each wall: (L_x/d_wall) x (L_z/d_wall) touching frozen spheres at one height."""
    _, packing, _ = sphere_run
    meta = rundir.read_meta(packing)
    ((_, atoms),) = read_atom_frames(_plain(packing / rundir.PACKING_SNAPSHOT, tmp_path))
    per_edge = (round(meta["L_x"] / meta["d_wall"]), round(meta["L_z"] / meta["d_wall"]))
    for wall_type, y in ((TYPE_BOTTOM, meta["y_bottom"]), (TYPE_TOP, meta["y_top"])):
        wall = atoms["type"] == wall_type
        assert wall.sum() == per_edge[0] * per_edge[1]
        assert atoms["y"][wall] == pytest.approx(y, abs=1e-9)
        sites = {(round(x / meta["d_wall"] - 0.5), round(z / meta["d_wall"] - 0.5))
                 for x, z in zip(atoms["x"][wall], atoms["z"][wall])}  # fmt: skip
        assert sites == {(i, k) for i in range(per_edge[0]) for k in range(per_edge[1])}
        assert 2.0 * atoms["radius"][wall] == pytest.approx(meta["d_wall"])


@pytest.mark.slow
def test_sphere_contact_forces_have_three_components(sphere_run, tmp_path):
    """|(ftx, fty, ftz)| = ft; the normal force lies along the branch vector (minimum image in
    x and z), repulsive, of magnitude fn; dist is the branch length; spins about x and y are
    dumped and nonzero once the packing is sheared."""
    _, _, run = sphere_run
    meta = rundir.read_meta(run)
    step, atoms = read_atom_frames(_plain(run / rundir.ATOMS_DUMP, tmp_path))[-1]
    frames = read_local_frames(_plain(run / rundir.CONTACTS_DUMP, tmp_path), CONTACT_COLUMNS_3D)
    rows = frames[-1][1]
    assert frames[-1][0] == step and len(rows) > 50
    c = dict(zip(CONTACT_COLUMNS_3D, rows.T))
    ft = np.column_stack((c["ftx"], c["fty"], c["ftz"]))
    fn = np.column_stack((c["fnx"], c["fny"], c["fnz"]))
    assert np.linalg.norm(ft, axis=1) == pytest.approx(c["ft"], rel=1e-8, abs=1e-12)
    assert np.linalg.norm(fn, axis=1) == pytest.approx(np.abs(c["fn"]), rel=1e-8, abs=1e-12)
    row = {int(i): k for k, i in enumerate(atoms["id"])}
    i = np.array([row[int(a)] for a in c["id1"]])
    j = np.array([row[int(b)] for b in c["id2"]])
    branch = np.column_stack([atoms[a][i] - atoms[a][j] for a in ("x", "y", "z")])
    for axis, length in ((0, meta["L_x"]), (2, meta["L_z"])):
        branch[:, axis] -= length * np.round(branch[:, axis] / length)
    assert np.linalg.norm(branch, axis=1) == pytest.approx(c["dist"], rel=1e-12)
    loaded = c["fn"] > 1e-6 * c["fn"].max()
    n = branch[loaded] / c["dist"][loaded, None]
    # F_n on id1 due to id2 pushes id1 away from id2: along +n
    assert np.einsum("ij,ij->i", fn[loaded], n) == pytest.approx(c["fn"][loaded], rel=1e-7)
    assert np.any(np.abs(branch[:, 2]) > 0.1)  # contacts out of every x-y plane
    flow = atoms["type"] == TYPE_FLOW
    assert np.abs(atoms["omegax"][flow]).max() > 0 and np.abs(atoms["omegay"][flow]).max() > 0
    assert meta["dimension"] == 3 and params.particle_density(3) == pytest.approx(6 / math.pi)


@pytest.fixture(scope="module")
def sphere_tables(sphere_run):
    """``analyze_run`` of :func:`sphere_run`: (cells, system)."""
    cfg, _, run = sphere_run
    return per_run.analyze_run(run, cfg["analysis"])


@pytest.fixture(scope="module")
def hertz_sphere_run(tmp_path_factory):
    """The tiny 3D packing at nu = 0.60 with Hertz-Mindlin contacts, sheared at v = 1 and
    dumped every few steps (for the energy budget)."""
    raw = yaml.safe_load(TINY_3D.read_text())
    raw.update(
        contact={"model": "hertz"},
        output={"frames": 1600, "min_sample_tc": 0.05},
        steady={"nu": [0.60], "v_wall": 1.0, "strain": 0.05, "max_time": 0.5},
    )
    cfg = config.validate(raw)
    base = tmp_path_factory.mktemp("hertz_spheres")
    runs.prepare(cfg, 0.60, 1, base / "packing")
    runs.shear(cfg, base / "packing", base / "run", v_wall=1.0, strain=0.05, max_time=0.5,
               protocol="steady")  # fmt: skip
    return base / "run"


@pytest.mark.slow
def test_sphere_momentum_balance_stress_equals_wall_loads(sphere_tables):
    """sigma_yy and sigma_xy of every slab equal the walls' loads per area L_x L_z (momentum
    balance across the gap), and P = trace/3 of the 3D stress."""
    cells_df, system = sphere_tables
    row = system.iloc[0]
    assert row["f_top_y"] > 0 and row["f_top_x"] < 0
    assert row["f_bottom_y"] == pytest.approx(-row["f_top_y"], rel=0.03)
    strips = cells_df[~cells_df["transient"]].groupby("cell")[["sigma_yy", "sigma_xy"]].mean()
    assert len(strips) >= 3
    np.testing.assert_allclose(strips["sigma_yy"], row["f_top_y"], rtol=0.03)
    # the flow's mean x momentum still changes in this short run of 80 spheres: the two
    # walls' shear loads differ by 10 % (measured), the strips lie between them
    shear_load = 0.5 * (row["f_top_x"] - row["f_bottom_x"])
    np.testing.assert_allclose(strips["sigma_xy"], shear_load, rtol=0.1)
    assert row["P"] == pytest.approx((row["sigma_xx"] + row["sigma_yy"] + row["sigma_zz"]) / 3)
    assert 0.0 < row["mu_eff"] < 0.5 and row["I"] > 0


def _virials(run):
    """Per thermo frame: the analysis's contact virial (xx, yy, yx) and LAMMPS's compute
    pressure (virial part, pxx pyy pxy, the last = sum d_x F_y: our yx) x volume."""
    meta = RunMeta.read(run)
    thermo = _thermo_rows(run / "log.lammps")
    mine, lammps = [], []
    for af, cf in readers.iter_run_frames(meta):
        if af.timestep in thermo:
            row = thermo[af.timestep]
            images = None  # walls; the Lees-Edwards box: the images its forces saw
            if meta.is_lees_edwards:
                images = mechanics.forces_images(af, cf, meta.v_wall, meta.vy_wall, meta.dt)
            mech = mechanics.contact_mechanics(af, cf, meta.contact, images)
            w = dict(zip(stress.COMPONENTS_3D, stress.contact_virial(mech)))
            mine.append([w["xx"], w["yy"], w["yx"]])
            lammps.append([row["Volume"] * row[f"c_cvirial[{k}]"] for k in (1, 2, 4)])
    return np.asarray(mine), np.asarray(lammps)


@pytest.mark.slow
def test_sphere_contact_virial_equals_lammps_compute_pressure(sphere_run, tmp_path):
    """The 3D contact virial sum d_a F_b (branch images in x and z, 3-vector forces) against
    LAMMPS's compute pressure: to the output's precision for elastic, frictionless contacts
    (e_n = 1: gran/hooke then has no damping and no tangential force), and to 1e-3 with
    damping, whose dumped value for a contact with a ghost atom (most contacts of a 4 x 4 box
    cross x or z) uses that atom's half-step velocity (docs/physics.md; measured 1.4e-3 at
    worst in 3D)."""
    cfg, packing, run = sphere_run
    raw = yaml.safe_load(TINY_3D.read_text())
    raw["contact"] = {"e_n": 1.0}
    elastic = config.validate(raw)
    runs.shear(elastic, packing, tmp_path / "elastic", v_wall=1.0, strain=0.3, max_time=2.0,
               protocol="steady")  # fmt: skip
    for path, rtol in ((tmp_path / "elastic", 1e-8), (run, 2e-3)):
        mine, lammps = _virials(path)
        assert len(mine) >= 10
        np.testing.assert_allclose(mine, lammps, rtol=0, atol=rtol * np.abs(lammps).max())


@pytest.mark.slow
def test_hertz_sphere_energy_budget_closes(hertz_sphere_run):
    """dE = int (P_in - D) dt over a densely dumped 3D Hertz-Mindlin run, with E the spheres'
    kinetic energy (I = (2/5) m r^2, three spin components) plus (2/5) K x^(5/2) per contact
    and D the normal and frictional dissipation with the slip (a_i w_i + a_j w_j) x n: every
    3D piece of the analysis against what LAMMPS integrates."""
    closure, dissipated = energy_budget_closure(RunMeta.read(hertz_sphere_run))
    assert dissipated > 0
    assert abs(closure) < 1e-3, closure  # measured -4.8e-5


@pytest.fixture(scope="module")
def le_sphere_run(tmp_path_factory):
    """The tiny 3D packing in the Lees-Edwards box at nu = 0.60 with elastic, frictionless
    linear springs (e_n = 1), sheared at v = 1 over a strain of 0.3."""
    raw = yaml.safe_load(TINY_3D.read_text())
    raw.update(geometry="lees_edwards", contact={"e_n": 1.0})
    cfg = config.validate(raw)
    base = tmp_path_factory.mktemp("le_spheres")
    runs.prepare(cfg, 0.60, 1, base / "packing")
    runs.shear(cfg, base / "packing", base / "run", v_wall=1.0, strain=0.3, max_time=2.0,
               protocol="steady")  # fmt: skip
    return base / "packing", base / "run"


@pytest.mark.slow
def test_sphere_lees_edwards_box_and_virial(le_sphere_run, tmp_path):
    """Spheres in the periodic box: nu = sum (pi/6) d^3 / (L_x L_y L_z) exactly, the box
    tilted by the shear, and the 3D contact virial with the Lees-Edwards images in y and the
    minimum images in x and z equal to LAMMPS's compute pressure to the dump's precision."""
    packing, run = le_sphere_run
    meta = rundir.read_meta(packing)
    ((_, atoms),) = read_atom_frames(_plain(packing / rundir.PACKING_SNAPSHOT, tmp_path))
    volume = np.sum(math.pi / 6.0 * (2.0 * atoms["radius"]) ** 3)
    assert meta["dimension"] == 3 and meta["n_wall"] == 0
    assert volume / (meta["L_x"] * meta["L_y"] * meta["L_z"]) == pytest.approx(0.60, rel=1e-12)
    frames = list(readers.iter_run_frames(RunMeta.read(run)))
    assert frames[-1][0].tilt > 0.2 * meta["L_y"]  # sheared by about the strain 0.3
    mine, lammps = _virials(run)
    assert len(mine) >= 10
    # 1e-7: the thermo output's digits (measured 3.5e-8)
    np.testing.assert_allclose(mine, lammps, rtol=0, atol=1e-7 * np.abs(lammps).max())
