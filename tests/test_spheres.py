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
from conftest import TESTS_DIR
from lammps_snippets import read_atom_frames, read_local_frames

from analysis import rundir
from analysis.readers import TYPE_BOTTOM, TYPE_FLOW, TYPE_TOP
from simulation import config, params, runs

TINY_3D = TESTS_DIR / "configs" / "tiny3d.yaml"
#: The 3D dump columns (dimension_3d.lmp).
ATOM_COLUMNS_3D = "id type radius mass x y z vx vy vz omegax omegay omegaz".split()
CONTACT_COLUMNS_3D = "id1 id2 dist fn ft fnx fny ftx fty fnz ftz".split()


@pytest.fixture(scope="module")
def sphere_run(tmp_path_factory):
    """The tiny 3D study's packing at nu = 0.60, sheared at v = 1 over a strain of 0.3."""
    cfg = config.load_config(TINY_3D)
    base = tmp_path_factory.mktemp("spheres")
    runs.prepare(cfg, 0.60, 1, base / "packing")
    runs.shear(cfg, base / "packing", base / "run", v_wall=1.0, strain=0.3, max_time=2.0,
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
