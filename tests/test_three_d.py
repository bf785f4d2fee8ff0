"""3D runs (spheres): readers, mechanics, energies, stress and the one pass, on hand-made data.

No LAMMPS: every frame is built here, and the expected numbers are worked out by hand in the
comments (branch vectors across the periodic z boundary, the slip of spins about x and y,
T_k with I = (2/5) m r^2 about a cell's mean flow, the contact virial with P = trace/3, the
wall load per area L_x L_z, the cell volume, rho_grain = 6/pi).
"""

from __future__ import annotations

import numpy as np
import pytest
from synthetic_runs import dump_frame, walls_meta, write_walls_run

from analysis.core import dimension
from analysis.core.runmeta import RunMeta
from analysis.dumps import dumpformat, readers
from analysis.figures import snapshot
from analysis.frame import budget, contacts, energies, heat, mechanics, stress
from analysis.runpass import per_run, stream

ATOM_HEADER_3D = "id type radius mass x y z vx vy vz omegax omegay omegaz"
ATOM_HEADER_2D = "id type radius mass x y z vx vy vz omegaz"
CONTACT_HEADER_3D = " ".join((*dumpformat.CONTACT_COLUMNS, *dumpformat.CONTACT_COLUMNS_3D))
L_X, L_Z, Y_TOP = 4.0, 3.0, 6.0  # box; the top wall row's centre height (bottom row at 0)
H_GAP = Y_TOP - 1.0  # between the wall rows' inner edges (wall diameter 1)
K_N = 100.0


BOX = f"ITEM: BOX BOUNDS pp ff pp\n0 {L_X}\n-1 {Y_TOP + 1}\n0 {L_Z}\n"


def _frame(kind, step, header, rows, box=BOX):
    return dump_frame(kind, step, header, rows, box)


def _walls():
    """Rows of wall spheres (diameter 1, mass 1) at y = 0 and y = Y_TOP on the x-z grid."""
    rows = []
    for i in range(int(L_X)):
        for k in range(int(L_Z)):
            for kind, y in ((2, 0.0), (3, Y_TOP)):
                rows.append([0, kind, 0.5, 1.0, i + 0.5, y, k + 0.5, 0, 0, 0, 0, 0, 0])
    return rows


def write_run(run_dir, flow_frames, contact_frames, every=10, **meta_changes):
    """A 3D walls run from per-frame flow rows (``id`` column filled there: flow spheres first,
    ids 1, 2, ...; then the walls) and contact rows (ids as in the flow rows)."""
    meta = walls_meta(L_X, H_GAP, K_N, dimension=3, L_z=L_Z, **meta_changes)
    return write_walls_run(
        run_dir,
        flow_frames,
        contact_frames,
        wall_rows=_walls(),
        atom_header=ATOM_HEADER_3D,
        contact_header=CONTACT_HEADER_3D,
        box=BOX,
        meta=meta,
        every=every,
    )


def _atoms(**columns) -> dumpformat.AtomFrame:
    """A 3D AtomFrame of flow spheres (the box of this module) from per-atom columns."""
    n = len(columns["x"])
    base = {"radius": np.full(n, 0.5), "mass": np.ones(n), "type": np.ones(n, dtype=np.int64)}
    base |= {c: np.zeros(n) for c in ("vx", "vy", "vz", "omegax", "omegay", "omegaz", "z")}
    base |= {k: np.asarray(v) for k, v in columns.items()}
    box = np.array([[0.0, L_X], [-1.0, Y_TOP + 1], [0.0, L_Z]])
    return dumpformat.AtomFrame(timestep=0, box=box, id=np.arange(1, n + 1), **base)


def _contact(id1, id2, dist, fn_vec, ft_vec) -> dumpformat.ContactFrame:
    """One contact of a 3D dump: normal and tangential force vectors on ``id1``."""
    fn_vec, ft_vec = np.asarray(fn_vec, dtype=float), np.asarray(ft_vec, dtype=float)
    one = lambda v: np.array([float(v)])  # noqa: E731
    return dumpformat.ContactFrame(
        timestep=0,
        id1=np.array([id1]),
        id2=np.array([id2]),
        dist=one(dist),
        fn=one(np.linalg.norm(fn_vec)),
        ft=one(np.linalg.norm(ft_vec)),
        fnx=one(fn_vec[0]),
        fny=one(fn_vec[1]),
        ftx=one(ft_vec[0]),
        fty=one(ft_vec[1]),
        fnz=one(fn_vec[2]),
        ftz=one(ft_vec[2]),
    )


# ---------------------------------------------------------------------------
# readers and meta
# ---------------------------------------------------------------------------
def test_reader_takes_the_3d_columns_by_name(tmp_path):
    rows = [[2, 1, 0.5, 1.0, 1.0, 2.0, 2.5, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
            [1, 1, 0.4, 0.5, 3.0, 2.0, 0.5, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6]]  # fmt: skip
    path = tmp_path / "atoms.dump"
    path.write_text(_frame("ATOMS", 0, ATOM_HEADER_3D, rows))
    (af,) = readers.iter_atom_frames(path)
    assert af.dimension == 3 and af.L_z == L_Z
    np.testing.assert_array_equal(af.id, [1, 2])  # sorted by id
    np.testing.assert_array_equal(af.z, [0.5, 2.5])
    np.testing.assert_array_equal(af.vz, [1.3, 0.3])
    np.testing.assert_array_equal(af.omegax, [1.4, 0.4])
    np.testing.assert_array_equal(af.omegay, [1.5, 0.5])
    np.testing.assert_array_equal(af.omegaz, [1.6, 0.6])
    cpath = tmp_path / "contacts.dump"
    cpath.write_text(_frame("ENTRIES", 0, CONTACT_HEADER_3D, [[1, 2, 0.9, 1, 2, 3, 4, 5, 6, 7, 8]]))
    (cf,) = readers.iter_contact_frames(cpath)
    assert cf.dimension == 3
    assert (cf.fnz[0], cf.ftz[0], cf.force_z[0]) == (7.0, 8.0, 15.0)


def test_2d_dump_has_no_3d_columns_even_with_z_and_vz(tmp_path):
    path = tmp_path / "atoms.dump"
    path.write_text(_frame("ATOMS", 0, ATOM_HEADER_2D, [[1, 1, 0.5, 1.0, 1, 2, 0, 3, 4, 0, 5]]))
    (af,) = readers.iter_atom_frames(path)
    assert af.dimension == 2 and af.z is None and af.vz is None and af.omegax is None


def test_3d_dump_without_omegay_is_refused(tmp_path):
    path = tmp_path / "atoms.dump"
    header = ATOM_HEADER_3D.replace(" omegay", "")
    path.write_text(_frame("ATOMS", 0, header, [[1, 1, 0.5, 1.0, 1, 2, 0, 3, 4, 0, 5, 6]]))
    with pytest.raises(dumpformat.DumpError, match=r"3D dump .*lacks the column\(s\) \['omegay'\]"):
        list(readers.iter_atom_frames(path))


def test_mdanalysis_backend_reads_3d_dumps_alike(tmp_path):
    pytest.importorskip("MDAnalysis")
    rng = np.random.default_rng(3)
    frames = []
    for step in (0, 10):
        rows = [[i + 1, 1, 0.5, 1.0, *rng.uniform(0.1, 2.9, 3), *rng.normal(size=6)]
                for i in range(5)]  # fmt: skip
        frames.append(_frame("ATOMS", step, ATOM_HEADER_3D, rows))
    path = tmp_path / "atoms.dump"
    path.write_text("".join(frames))
    for a, b in zip(readers.iter_atom_frames(path), readers.iter_atom_frames(path, "mdanalysis")):
        for name in ("x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_meta_dimension_defaults_to_2(tmp_path):
    run = write_run(tmp_path / "run", [[[0, 1, 0.5, 1.0, 1, 3, 1, 0, 0, 0, 0, 0, 0]]], [[]])
    meta = RunMeta.read(run)
    assert meta.dimension == 3 and meta.L_z == L_Z and meta.cross_section == L_X * L_Z
    raw = dict(meta.raw)
    del raw["dimension"], raw["L_z"]
    meta_2d = RunMeta.from_dict(raw, run)
    assert meta_2d.dimension == 2 and np.isnan(meta_2d.L_z) and meta_2d.cross_section == L_X
    with pytest.raises(ValueError, match="dimension must be one of"):
        RunMeta.from_dict(raw | {"dimension": 4}, run)


# ---------------------------------------------------------------------------
# contact mechanics
# ---------------------------------------------------------------------------
def test_branch_across_z_and_slip_of_spins_about_x_and_y():
    # i at z = 0.2, j at z = 2.9: the minimum image in z (L_z = 3) puts j at z = -0.1, so
    # d = r_i - r_j = (0, 0, 0.3), n = (0, 0, 1); radii 0.25: x = 0.5 - 0.3 = 0.2
    atoms = _atoms(
        x=[2.0, 2.0], y=[3.0, 3.0], z=[0.2, 2.9], radius=[0.25, 0.25],
        vx=[1.0, 0.0], vy=[0.0, 0.5], vz=[0.0, -2.0],
        omegax=[2.0, 0.0], omegay=[0.0, 3.0],
    )  # fmt: skip
    cf = _contact(1, 2, 0.3, fn_vec=[0, 0, 5.0], ft_vec=[1.0, 0, 0])
    mech = mechanics.contact_mechanics(atoms, cf, K_N)
    np.testing.assert_allclose(mech.d, [[0.0, 0.0, 0.3]], atol=1e-15)
    assert mech.x[0] == pytest.approx(0.2)
    # dv = (1, -0.5, 2); v_n = dv . n = 2 (separating)
    assert mech.v_n[0] == pytest.approx(2.0)
    # (a_i w_i + a_j w_j) x n = ((0.5, 0.75, 0)) x (0, 0, 1) = (0.75, -0.5, 0)
    # du = dv - that = (0.25, 0, 2)
    np.testing.assert_allclose(mech.du, [[0.25, 0.0, 2.0]], atol=1e-14)
    np.testing.assert_array_equal(mech.force, [[1.0, 0.0, 5.0]])
    # dashpot: (k_n x - fn) v_n = (20 - 5) 2 = 30; friction: -F_t . du = -0.25
    assert mech.power_normal[0] == pytest.approx(30.0)
    assert mech.power_friction[0] == pytest.approx(-0.25)


def test_planar_3d_motion_gives_the_2d_mechanics():
    rng = np.random.default_rng(5)
    x, y = np.array([1.0, 1.8, 3.7]), np.array([2.0, 2.5, 2.2])
    vx, vy, wz = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)
    a3 = _atoms(x=x, y=y, z=np.full(3, 1.5), vx=vx, vy=vy, omegaz=wz)
    a2 = dumpformat.AtomFrame(
        0, a3.box, a3.id, a3.type, a3.radius, a3.mass, x, y, vx, vy, wz
    )  # the same disks without the 3D columns
    d01 = np.hypot(x[0] - x[1], y[0] - y[1])
    d20 = np.hypot(x[2] - x[0] - L_X, y[2] - y[0])  # across the periodic x boundary
    c3 = dumpformat.ContactFrame(
        0, np.array([1, 3]), np.array([2, 1]), np.array([d01, d20]), np.array([1.0, 2.0]),
        np.array([0.5, 0.1]), np.array([0.3, -1.0]), np.array([0.2, 0.4]),
        np.array([0.1, 0.2]), np.array([-0.4, 0.3]), np.zeros(2), np.zeros(2),
    )  # fmt: skip
    names = ("timestep", "id1", "id2", "dist", "fn", "ft", "fnx", "fny", "ftx", "fty")
    c2 = dumpformat.ContactFrame(*(getattr(c3, f) for f in names))
    m3, m2 = mechanics.contact_mechanics(a3, c3, K_N), mechanics.contact_mechanics(a2, c2, K_N)
    np.testing.assert_allclose(m3.d[:, :2], m2.d, atol=1e-14)
    np.testing.assert_allclose(m3.du[:, :2], m2.du, atol=1e-14)
    np.testing.assert_array_equal(m3.du[:, 2], 0.0)
    for name in ("x", "v_n", "power_normal", "power_friction"):
        np.testing.assert_allclose(getattr(m3, name), getattr(m2, name), atol=1e-13)


def test_recomputed_contacts_use_the_z_image():
    atoms = _atoms(x=[2.0, 2.0], y=[3.0, 3.0], z=[0.2, 2.9], radius=[0.25, 0.25])
    id1, id2, x = contacts.recompute_contacts(atoms, L_X)
    assert (id1.tolist(), id2.tolist()) == ([1], [2]) and x[0] == pytest.approx(0.2)


# ---------------------------------------------------------------------------
# energies
# ---------------------------------------------------------------------------
def test_T_k_of_two_spheres_about_their_cell_mean_flow():
    # masses 1 and 2, radii 1/2: I = (2/5) m r^2 = 0.1 and 0.2; inertia weights m d^2 = 1, 2
    mass, radius = np.array([1.0, 2.0]), np.array([0.5, 0.5])
    vx, vy, vz = np.array([1.0, 1.0]), np.zeros(2), np.array([3.0, 0.0])
    wx, wy, wz = np.array([2.0, -1.0]), np.zeros(2), np.zeros(2)
    stats = energies.cell_window_stats(
        np.zeros(2, dtype=int), mass, radius, vx, vy, wz, np.zeros(0, dtype=int), np.zeros(0),
        n_frames=1, n_cells=1, law=K_N, beta=dimension.INERTIA_SPHERE,
        vz=vz, omegax=wx, omegay=wy,
    )  # fmt: skip
    # mean vz = (3 + 0)/3 = 1: w' = (2, -1); translation (1*4 + 2*1)/2 = 3
    # mean omega_x = (1*2 + 2*(-1))/3 = 0: rotation (0.1*4 + 0.2*1)/2 = 0.3
    # per particle: (3 + 0.3) / 2
    assert stats["T_k"][0] == pytest.approx(1.65, rel=1e-14)
    assert stats["E_kin_comoving"][0] == pytest.approx(1.65, rel=1e-14)
    # lab frame: (1*(1 + 9) + 2*1)/2 + 0.3 = 6.3 over 2 spheres
    assert stats["E_kin"][0] == pytest.approx(3.15, rel=1e-14)
    e = energies.kinetic_energy(mass, radius, vx, vy, wz, vz=vz, omegax=wx, omegay=wy)
    np.testing.assert_allclose(e, [5.0 + 0.2, 1.0 + 0.1])


def test_partial_3d_samples_are_refused():
    with pytest.raises(ValueError, match="vz, omegax and omegay together"):
        energies.kinetic_energy(1.0, 0.5, 1.0, 0.0, 0.0, vz=1.0)


# ---------------------------------------------------------------------------
# stress
# ---------------------------------------------------------------------------
def test_contact_virial_and_pressure_of_a_3d_contact():
    # d = (0.3, -0.4, 0.2) (j across z: 0.1 - 2.9 + 3), F = (1, 2, -3) on i
    atoms = _atoms(x=[2.3, 2.0], y=[3.0, 3.4], z=[0.1, 2.9], radius=[0.3, 0.3])
    dist = np.sqrt(0.29)
    cf = _contact(1, 2, dist, fn_vec=[0.5, 1.0, -2.0], ft_vec=[0.5, 1.0, -1.0])
    mech = mechanics.contact_mechanics(atoms, cf, K_N)
    w = stress.contact_virial(mech)
    assert stress.components(3) == ("xx", "yy", "xy", "yx", "zz")
    # sum F_a d_b: xx 0.3, yy -0.8, xy F_x d_y = -0.4, yx F_y d_x = 0.6, zz -0.6
    np.testing.assert_allclose(w, [0.3, -0.8, -0.4, 0.6, -0.6], atol=1e-14)
    assert stress.pressure(1.0, 2.0, 6.0) == pytest.approx(3.0)  # a third of the trace
    assert stress.pressure(1.0, 2.0) == pytest.approx(1.5)  # 2D: half of it


def test_wall_load_is_per_wall_area():
    # a flow sphere (id 1) touches a top-wall sphere (id 2); force on the flow sphere F
    types = np.array([1, dumpformat.TYPE_TOP])
    atoms = _atoms(x=[2.0, 2.0], y=[4.9, 5.8], z=[1.0, 1.0], type=types)
    cf = _contact(1, 2, 0.9, fn_vec=[0.0, -2.0, 0.0], ft_vec=[0.5, 0.0, 0.3])
    loads = stress.wall_loads(atoms, mechanics.contact_mechanics(atoms, cf, K_N))
    # the flow pushes the wall with -F, over the wall's area L_x L_z = 12
    assert loads["f_top_x"] == pytest.approx(-0.5 / (L_X * L_Z))
    assert loads["f_top_y"] == pytest.approx(2.0 / (L_X * L_Z))
    assert loads["f_bottom_x"] == 0.0


def test_grain_measures_and_density():
    assert dimension.grain_measure(0.5, 3) == pytest.approx(np.pi / 6)
    # a sphere of diameter 1 has mass 1, so its material has density 6/pi
    assert 1.0 / dimension.grain_measure(0.5, 3) == pytest.approx(6 / np.pi)
    assert dimension.inertia_factor(2) == 0.5 and dimension.inertia_factor(3) == 0.4


# ---------------------------------------------------------------------------
# the one pass on a hand-made 3D run
# ---------------------------------------------------------------------------
def _pair_run(tmp_path, n_frames=2):
    """Two touching flow spheres across the periodic z boundary, in mid-gap; both frames alike.

    Sphere 1 at (2.3, 3.0, 0.1), sphere 2 at (2.0, 3.4, 2.9): d = (0.3, -0.4, 0.2).
    """
    flow = [
        [0, 1, 0.3, 1.0, 2.3, 3.0, 0.1, 1.0, 0.0, 0.5, 0.0, 0.0, 0.0],
        [0, 1, 0.3, 1.0, 2.0, 3.4, 2.9, 0.0, 0.0, -0.5, 1.0, 0.0, 0.0],
    ]
    dist = np.sqrt(0.29)
    contact = [[1, 2, dist, 1.0, 1.0, 0.5, 1.0, 0.5, 1.0, -2.0, -1.0]]
    return write_run(tmp_path / "pair", [flow] * n_frames, [contact] * n_frames)


def test_one_pass_over_a_3d_run(tmp_path):
    run = _pair_run(tmp_path)
    settings = {"cell_width": 100.0, "window_frames": 2, "transient_fraction": 0.0}
    layout = RunMeta.read(run).layout(settings)
    assert layout.beta == dimension.INERTIA_SPHERE
    (window,) = list(stream.iter_windows(layout))
    volume = L_X * L_Z * H_GAP
    assert window.frames[0].cell_area == pytest.approx(volume)
    results = per_run.analyze(run, settings)
    cells, system = results["cells"], results["system"].iloc[0]
    row = cells.iloc[0]
    # solid fraction: two spheres of radius 0.3 in the gap's volume
    assert row["nu"] == pytest.approx(2 * 4 / 3 * np.pi * 0.3**3 / volume)
    # rho_grain = mass / sphere volume
    assert row["rho_grain"] == pytest.approx(1.0 / (4 / 3 * np.pi * 0.3**3))
    # kinetic: mean flow (0.5, 0, 0) of the pair: u' = +-0.5 along x, +-0.5 along z
    # contact (F = (1, 2, -3), d = (0.3, -0.4, 0.2)): xx 0.3, yy -0.8, zz -0.6
    assert row["sigma_xx"] == pytest.approx((0.5 + 0.3) / volume)
    assert row["sigma_yy"] == pytest.approx(-0.8 / volume)
    assert row["sigma_zz"] == pytest.approx((0.5 - 0.6) / volume)
    assert row["P"] == pytest.approx((0.8 - 0.8 - 0.1) / 3 / volume)
    assert row["W_zz"] == pytest.approx(-0.6)
    # T_k: u' = (+-0.5, 0, +-0.5), spins about x 0 and 1 (mean 1/2): I = 0.4 * 0.09
    e_rot = 0.5 * 0.4 * 0.09 * 0.25
    assert row["T_k"] == pytest.approx(0.5 * 0.5 + e_rot)
    assert row["E_kin_comoving"] == pytest.approx(row["T_k"])
    assert system["rho_grain"] == pytest.approx(row["rho_grain"])
    assert system["P"] == pytest.approx(row["P"])
    # the energy budget: no walls touched, so no power in; the friction's power is -F_t . du
    assert system["P_in"] == 0.0 and np.isfinite(system["D_rate"])
    assert np.isfinite(row["q_y"]) and np.isfinite(row["q_y_coll"])
    paths = per_run.write_results(results)
    fig = snapshot.saved_snapshot(run)  # spheres drawn as their x-y projections
    assert fig.axes and paths["snapshots"].exists()


def test_spheres_of_unit_diameter_have_density_6_over_pi(tmp_path):
    rng = np.random.default_rng(11)
    frames = []
    for _ in range(4):
        pos = rng.uniform([0, 1.5, 0], [L_X, Y_TOP - 1.5, L_Z], size=(3, 3))
        frames.append([[0, 1, 0.5, 1.0, *p, *rng.normal(size=6)] for p in pos])
    run = write_run(tmp_path / "gas", frames, [[] for _ in frames])
    cells, system = per_run.analyze_run(
        run, {"cell_width": 100.0, "window_frames": 2, "transient_fraction": 0.0}
    )
    assert system["rho_grain"].iloc[0] == pytest.approx(6 / np.pi)
    np.testing.assert_allclose(cells["E_kin_comoving"], cells["T_k"], rtol=1e-12)


def test_2d_only_parts_refuse_a_3d_run(tmp_path):
    from analysis.runpass.tracers import TracerResponse

    run = _pair_run(tmp_path, n_frames=1)
    layout = RunMeta.read(run).layout({"window_frames": 1, "transient_fraction": 0.0})
    only_2d = r"analysis.stats.einstein: .*2D runs only.*= 3\)"
    with pytest.raises(NotImplementedError, match=only_2d):
        TracerResponse(layout)
    with pytest.raises(ValueError, match="analysis.beta = 0.3 is a 2D setting"):
        RunMeta.read(run).layout({"beta": 0.3}).beta


def test_lees_edwards_3d_branch_across_y_and_z(tmp_path):
    # box 4 x 6 x 3 with tilt 0.5; i near the top, j near the bottom and across z:
    # dy = 5.8 -> the image one box down: dy = -0.2, dx = 0.4 - 0.5 = -0.1; dz = -2.8 + 3 = 0.2
    tilt, L_y = 0.5, 6.0
    box = f"ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 {L_X + tilt} {tilt}\n0 {L_y} 0\n0 {L_Z} 0\n"
    rows = [
        [1, 1, 0.2, 1.0, 1.0, 5.9, 0.1, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0],
        [2, 1, 0.2, 1.0, 0.6, 0.1, 2.9, -0.1, 0.0, 0.0, 0.0, 0.0, 0.0],
    ]
    contact = [[1, 2, 0.3, 1.0, 0.0, -1 / 3, -2 / 3, 0.0, 0.0, 2 / 3, 0.0]]
    meta = {
        "protocol": "steady", "geometry": "lees_edwards", "dimension": 3, "L_z": L_Z,
        "k_n": K_N, "L_x": L_X, "H": L_y, "nu": 0.1, "v_wall": 0.0, "dt": 0.01,
        "strain": 0.0, "seed": 1,
    }  # fmt: skip
    # no walls in the Lees-Edwards box; two frames 10 steps apart
    run = write_walls_run(
        tmp_path / "le",
        [rows, rows],
        [contact, contact],
        wall_rows=[],
        atom_header=ATOM_HEADER_3D,
        contact_header=CONTACT_HEADER_3D,
        box=box,
        meta=meta,
    )
    af, cf = next(readers.iter_run_frames(RunMeta.read(run)))
    images = mechanics.forces_images(af, cf, 0.0, 0.0, 0.01)
    mech = mechanics.contact_mechanics(af, cf, K_N, images)
    np.testing.assert_allclose(mech.d, [[-0.1, -0.2, 0.2]], atol=1e-12)
    assert mech.x[0] == pytest.approx(0.1)
    cells, system = per_run.analyze_run(
        run, {"cell_width": 100.0, "window_frames": 2, "transient_fraction": 0.0}
    )
    volume = L_X * L_Z * L_y
    # F = n = d / 0.3 (fn = 1): the contact virial's zz is F_z d_z = (2/3) 0.2
    assert cells["W_zz"].iloc[0] == pytest.approx(2 / 3 * 0.2)
    # kinetic: mean vx 0, u'_x = +-0.1: sum m u'^2 = 0.02 along x
    assert cells["sigma_xx"].iloc[0] == pytest.approx((0.02 + 1 / 3 * 0.1) / volume)
    assert np.isnan(system["f_top_x"].iloc[0])  # no walls


def test_collisional_heat_flux_of_spins_about_x(tmp_path):
    # i (id 1) sits on j (id 2): d = (0, 0.9, 0), n = (0, 1, 0); i moves along z, j spins about x
    flow = [
        [0, 1, 0.5, 1.0, 2.0, 3.5, 1.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0, 1, 0.5, 1.0, 2.0, 2.6, 1.5, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0],
    ]
    # force on i: normal (0, 3, 0), tangential (0, 0, 2)
    contact = [[1, 2, 0.9, 3.0, 2.0, 0.0, 3.0, 0.0, 0.0, 0.0, 2.0]]
    run = write_run(tmp_path / "stack", [flow], [contact])
    layout = RunMeta.read(run).layout(
        {"cell_width": 100.0, "window_frames": 1, "transient_fraction": 0.0}
    )
    (window,) = list(stream.iter_windows(layout))
    q = heat.window_fluxes(window, K_N)
    # one strip: V = (0, 0, 0.5), mean spin (1, 0, 0); lever 0.5
    # u'_i = (0, 0, 0.5) - 0.5 (-1, 0, 0) x n = (0, 0, 0.5) + (0, 0, 0.5) = (0, 0, 1)
    # u'_j = (0, 0, -0.5) + 0.5 (1, 0, 0) x n = (0, 0, -0.5) + (0, 0, 0.5) = 0
    # F . (u'_i + u'_j)/2 = 2 * 1/2 = 1, times d_y = 0.9, over the cell volume
    volume = L_X * L_Z * H_GAP
    assert q["q_y_coll"][0] == pytest.approx(0.9 / volume, rel=1e-12)
    assert q["q_y_kin"][0] == pytest.approx(0.0, abs=1e-15)  # nothing moves along y


def test_wall_power_and_energy_of_a_3d_frame():
    # a flow sphere (id 1) touches the top wall's sphere (id 2), which moves at (1, 0, 0.5)
    atoms = _atoms(
        x=[2.0, 2.0], y=[4.9, 5.8], z=[1.0, 1.0], type=np.array([1, dumpformat.TYPE_TOP]),
        vx=[0.0, 1.0], vz=[2.0, 0.5], omegay=[3.0, 0.0],
    )  # fmt: skip
    cf = _contact(1, 2, 0.9, fn_vec=[0.0, -2.0, 0.0], ft_vec=[0.5, 0.0, 0.3])
    mech = mechanics.contact_mechanics(atoms, cf, K_N)
    values = budget.frame_budget(atoms, mech, K_N)
    # F . u_wall = 0.5 * 1 + 0.3 * 0.5
    assert values["P_in"] == pytest.approx(0.65) and values["P_in_top"] == pytest.approx(0.65)
    # the flow sphere: m v^2/2 = 2, I w^2/2 = 0.5 * 0.1 * 9 = 0.45; the spring: k_n x^2/2 = 0.5
    assert values["E_total"] == pytest.approx(2.0 + 0.45 + 0.5)


def test_elastic_kinetic_ratio_of_a_3d_run(tmp_path):
    from analysis.core import estimates

    meta = RunMeta.read(_pair_run(tmp_path, n_frames=1))
    # linear springs: (P d^2)^2 / (k_n m v^2), m = rho pi d^3 / 6 = 1 for rho = 6/pi
    r_e = estimates.elastic_kinetic_ratio_of_run(2.0, 6 / np.pi, 0.5, meta)
    assert r_e == pytest.approx(4.0 / (K_N * 1.0 * 0.25))


def test_a_3d_snapshot_draws_the_mid_depth_slice():
    """The spheres within SLAB_HALF_WIDTH_DM of z = L_z/2, the periodic distance counted (a
    sphere at z = 0.1 is 2.9 from the middle of a box 6 deep); every atom of a 2D frame."""
    from analysis.figures import snapshot_geometry

    z = np.array([3.0, 3.5, 2.4, 0.1, 5.9])
    af = _atoms(x=np.arange(5.0), y=np.ones(5), z=z)
    af.box[2] = (0.0, 6.0)
    assert snapshot_geometry.drawn_atoms(af).tolist() == [True, True, False, False, False]
    assert snapshot_geometry.drawn_atoms(af, half_width=3.0).all()
