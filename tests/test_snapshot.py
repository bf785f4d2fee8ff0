"""Snapshots of a real run: what is drawn is the frame's contacts, forces, radii and energies."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import TINY_CONFIG
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba
from PIL import Image

from analysis.core import rundir
from analysis.core.runmeta import RunMeta
from analysis.dumps import dumpformat, readers
from analysis.figures import animation, snapshot, snapshot_geometry
from analysis.runpass import per_run, snapshot_data
from simulation import study
from simulation.config import load_config


@pytest.fixture(scope="module")
def drawn(sheared_run, tiny_config):
    """The default snapshot of the sheared tiny run: (figure, its two frames), rendered once."""
    snaps = snapshot.analysed_snapshots(sheared_run, tiny_config["analysis"])
    fig = snapshot.snapshot_figure(snaps)
    FigureCanvasAgg(fig).draw()  # lays out the collections in pixels, as a saved file has them
    return fig, snaps


def artists(ax) -> dict:
    return {c.get_gid(): c for c in ax.collections}


def test_the_frames_are_the_first_and_last_analysed(drawn, sheared_run, tiny_config):
    _, snaps = drawn
    meta = rundir.read_meta(sheared_run)
    wins = RunMeta.read(sheared_run).layout(tiny_config["analysis"]).analysed
    assert [s.frame for s in snaps] == [wins[0].start, wins[-1].stop - 1]
    assert wins[0].start > 0  # the transient window is skipped
    for s in snaps:
        assert s.atoms.timestep == s.frame * meta["sample_every"]
        assert s.contacts.timestep == s.atoms.timestep


@pytest.mark.parametrize("quantity", snapshot_data.QUANTITIES)
def test_frames_kept_by_the_one_pass_are_the_frames_drawn(
    drawn, sheared_run, tiny_config, tmp_path, quantity
):
    """The workflow draws a snapshot from the frames its analysis pass saved: the same atoms,
    contacts and per-disk values, to the last digit, as a pass of the snapshot's own."""
    results = per_run.analyze(sheared_run, tiny_config["analysis"])
    paths = per_run.write_results(results, tmp_path)
    saved = snapshot_data.load_snapshots(paths["snapshots"], quantity)
    fresh = snapshot.analysed_snapshots(sheared_run, tiny_config["analysis"], quantity)
    for a, b in zip(saved, fresh):
        assert (a.frame, a.time, a.L_x, a.quantity, a.periodic_y) == (
            b.frame,
            b.time,
            b.L_x,
            b.quantity,
            b.periodic_y,
        )
        np.testing.assert_array_equal(a.value, b.value)
        for name in ("id", "type", "radius", "x", "y", "vx", "omegaz", "box"):
            np.testing.assert_array_equal(getattr(a.atoms, name), getattr(b.atoms, name))
        for name in ("id1", "id2", "dist", "fn", "fnx", "fty"):
            np.testing.assert_array_equal(getattr(a.contacts, name), getattr(b.contacts, name))


def _crossing(snap) -> np.ndarray:
    """Contacts whose partners lie on opposite sides of the periodic boundary."""
    i, j = readers.contact_atom_index(snap.atoms, snap.contacts)
    return np.abs(snap.atoms.x[i] - snap.atoms.x[j]) > 0.5 * snap.L_x


def test_one_segment_per_contact_and_a_second_half_across_the_boundary(drawn):
    fig, snaps = drawn
    n_crossing = 0
    for ax, snap in zip(fig.axes, snaps):
        segments = artists(ax)[snapshot.GID_CONTACTS].get_segments()
        cross = _crossing(snap)
        n_crossing += cross.sum()
        assert len(segments) == snap.contacts.n_contacts + cross.sum()
        # every segment is as long as the centre distance of its contact (the minimum image;
        # a wrong image would be about L_x long), and starts at a partner's centre
        cf, af = snap.contacts, snap.atoms
        i, j = readers.contact_atom_index(af, cf)
        length = np.array([np.hypot(*(s[1] - s[0])) for s in segments])
        np.testing.assert_allclose(length, np.concatenate([cf.dist, cf.dist[cross]]), atol=1e-9)
        starts = np.array([s[0] for s in segments])
        np.testing.assert_array_equal(starts[: cf.n_contacts, 0], af.x[i])
        np.testing.assert_array_equal(starts[cf.n_contacts :, 0], af.x[j[cross]])
    assert n_crossing > 0, "no contact crosses the boundary: the test shows nothing"


def test_segment_widths_are_proportional_to_the_normal_force(drawn):
    fig, snaps = drawn
    fn_max = max(s.contacts.fn.max() for s in snaps)
    widths_of_fn_max = []
    for ax, snap in zip(fig.axes, snaps):
        widths = np.asarray(artists(ax)[snapshot.GID_CONTACTS].get_linewidths())
        fn = snap.contacts.fn
        n = fn.size
        pos = fn > 0
        ratio = widths[:n][pos] / fn[pos]
        np.testing.assert_allclose(ratio, ratio[0], rtol=1e-12)
        assert np.all(widths[:n][~pos] == 0)
        # the second halves are as wide as their contacts
        np.testing.assert_array_equal(widths[n:], widths[:n][_crossing(snap)])
        widths_of_fn_max.append(ratio[0] * fn_max)
    # one force scale for both panels, and the strongest contact as wide as announced
    np.testing.assert_allclose(widths_of_fn_max, widths_of_fn_max[0], rtol=1e-12)
    panel_in = fig.axes[0].get_position().width * fig.get_figwidth()
    assert widths_of_fn_max[0] == pytest.approx(
        snapshot.MAX_WIDTH_DM * panel_in * 72 / snaps[0].L_x
    )


def test_a_disk_is_drawn_with_its_radius(drawn):
    fig, snaps = drawn
    for ax, snap in zip(fig.axes, snaps):
        af = snap.atoms
        px_per_dm = ax.transData.transform((1.0, 0.0))[0] - ax.transData.transform((0.0, 0.0))[0]
        py_per_dm = ax.transData.transform((0.0, 1.0))[1] - ax.transData.transform((0.0, 0.0))[1]
        assert px_per_dm == pytest.approx(py_per_dm)  # equal aspect: circles stay circles
        for gid, kind in (
            (snapshot.GID_FLOW, af.type == dumpformat.TYPE_FLOW),
            (snapshot.GID_WALL, af.type != dumpformat.TYPE_FLOW),
        ):
            disks = artists(ax)[gid]
            n = kind.sum()
            # the drawn unit circles in display pixels: each circle's own scaling, then the
            # collection's; a disk of radius r must come out r * (pixels per d_m) wide
            to_pixels = disks.get_transform().get_matrix()[0, 0]
            radius_px = disks.get_transforms()[:n, 0, 0] * to_pixels
            np.testing.assert_allclose(radius_px / px_per_dm, af.radius[kind], rtol=1e-9)
            offsets = disks.get_offsets()[:n]
            np.testing.assert_array_equal(offsets[:, 0], af.x[kind])
            np.testing.assert_array_equal(offsets[:, 1], af.y[kind])
            # a disk overlapping the boundary is also drawn at the other edge
            x, r = af.x[kind], af.radius[kind]
            x_lo = af.box[0, 0]
            n_images = np.sum(x - r < x_lo) + np.sum(x + r > x_lo + snap.L_x)
            assert len(disks.get_offsets()) == n + n_images


def _hand_kinetic(window, cfg, meta, frame, atom_id):
    """e_kin' of one disk, from its cell's mass-weighted mean velocity over the window."""
    n_y = max(1, round(meta["H"] / cfg["cell_width"]))
    d_wall = meta["d_wall"]

    def strip(af, k):
        bottom = af.y[af.type == dumpformat.TYPE_BOTTOM].mean() + d_wall / 2
        top = af.y[af.type == dumpformat.TYPE_TOP].mean() - d_wall / 2
        return min(max(int(np.floor((af.y[k] - bottom) / (top - bottom) * n_y)), 0), n_y - 1)

    af = window[frame]
    k = int(np.flatnonzero(af.id == atom_id)[0])
    mine = strip(af, k)
    m, vx, vy, w, md2 = [], [], [], [], []
    for other in window.values():
        for q in np.flatnonzero(other.type == dumpformat.TYPE_FLOW):
            if strip(other, q) == mine:
                m.append(other.mass[q])
                vx.append(other.vx[q])
                vy.append(other.vy[q])
                w.append(other.omegaz[q])
                md2.append(other.mass[q] * (2 * other.radius[q]) ** 2)
    m, vx, vy, w, md2 = map(np.array, (m, vx, vy, w, md2))
    VX, VY, W = (m @ vx) / m.sum(), (m @ vy) / m.sum(), (md2 @ w) / md2.sum()
    return (
        0.5 * af.mass[k] * ((af.vx[k] - VX) ** 2 + (af.vy[k] - VY) ** 2)
        + 0.25 * af.mass[k] * af.radius[k] ** 2 * (af.omegaz[k] - W) ** 2
    )


def test_kinetic_colour_is_the_fluctuation_about_the_cell_mean_flow(
    drawn, sheared_run, tiny_config
):
    fig, snaps = drawn
    meta = rundir.read_meta(sheared_run)
    cfg = {**tiny_config["analysis"]}
    wins = RunMeta.read(sheared_run).layout(cfg).analysed
    frames = {f: af for f, (af, _) in enumerate(readers.iter_run_frames(sheared_run))}
    for ax, snap, win in zip(fig.axes, snaps, (wins[0], wins[-1])):
        window = {f: frames[f] for f in win}
        flow = np.flatnonzero(snap.atoms.type == dumpformat.TYPE_FLOW)
        # the fastest disk and one of the slowest, each by hand
        speed = np.hypot(snap.atoms.vx[flow], snap.atoms.vy[flow])
        for k in (flow[np.argmax(speed)], flow[np.argmin(speed)]):
            expected = _hand_kinetic(window, cfg, meta, snap.frame, snap.atoms.id[k])
            assert snap.value[k] == pytest.approx(expected, rel=1e-9)
            # and that is the number the disk is coloured by
            colours = artists(ax)[snapshot.GID_FLOW].get_array()
            assert colours[np.searchsorted(flow, k)] == pytest.approx(expected, rel=1e-9)
        assert np.all(np.isnan(snap.value[snap.atoms.type != dumpformat.TYPE_FLOW]))


def test_elastic_colour_is_the_sum_over_the_disks_contacts(sheared_run, tiny_config):
    meta = rundir.read_meta(sheared_run)
    snaps = snapshot.analysed_snapshots(sheared_run, tiny_config["analysis"], "elastic")
    fig = snapshot.snapshot_figure(snaps)
    FigureCanvasAgg(fig).draw()
    for ax, snap in zip(fig.axes, snaps):
        af, cf = snap.atoms, snap.contacts
        flow = np.flatnonzero(af.type == dumpformat.TYPE_FLOW)
        partners = np.concatenate([cf.id1, cf.id2])
        counts = np.array([np.sum(partners == af.id[k]) for k in flow])
        k = flow[np.argmax(counts)]
        rows = (cf.id1 == af.id[k]) | (cf.id2 == af.id[k])
        radius = dict(zip(af.id, af.radius))
        x = np.array(
            [
                radius[a] + radius[b] - d
                for a, b, d in zip(cf.id1[rows], cf.id2[rows], cf.dist[rows])
            ]
        )
        expected = 0.5 * meta["k_n"] * np.sum(x**2)
        assert rows.sum() >= 2
        assert snap.value[k] == pytest.approx(expected, rel=1e-12)
        disks = artists(ax)[snapshot.GID_FLOW]
        assert disks.get_array()[np.searchsorted(flow, k)] == pytest.approx(expected, rel=1e-12)
        faces = disks.get_facecolors()
        np.testing.assert_allclose(
            faces[np.searchsorted(flow, k)], disks.cmap(disks.norm(expected)), atol=1e-12
        )
        # a disk without contacts has 0: no colour on a log scale, drawn white
        lonely = flow[counts == 0]
        assert lonely.size, "every disk touches another: the test shows nothing"
        assert snap.value[lonely[0]] == 0
        np.testing.assert_allclose(
            faces[np.searchsorted(flow, lonely[0])], to_rgba(snapshot.ZERO_COLOR)
        )


def test_contact_segments_across_the_boundary():
    x = np.array([0.2, 9.9, 5.0, 5.8])
    y = np.array([1.0, 1.3, 2.0, 2.0])
    segments, contact = snapshot_geometry.contact_segments(x, y, [0, 2], [1, 3], L_x=10.0)
    np.testing.assert_array_equal(contact, [0, 1, 0])
    np.testing.assert_allclose(segments[0], [[0.2, 1.0], [-0.1, 1.3]])
    np.testing.assert_allclose(segments[1], [[5.0, 2.0], [5.8, 2.0]])
    np.testing.assert_allclose(segments[2], [[9.9, 1.3], [10.2, 1.0]])


def test_contact_segments_across_the_lees_edwards_boundary():
    """Disk 1 touches the image of disk 0 above the box (y + L_y, x + tilt)."""
    x = np.array([2.0, 3.9, 5.0, 5.8])
    y = np.array([0.3, 7.6, 4.0, 4.0])
    L_y, tilt = 8.0, 1.5
    segments, contact = snapshot_geometry.contact_segments(
        x, y, [0, 2], [1, 3], L_x=10.0, y_images=(L_y, tilt)
    )
    np.testing.assert_array_equal(contact, [0, 1, 0])
    # from disk 0 to the image of disk 1 below the box: (3.9 - tilt, 7.6 - L_y)
    np.testing.assert_allclose(segments[0], [[2.0, 0.3], [2.4, -0.4]])
    np.testing.assert_allclose(segments[1], [[5.0, 4.0], [5.8, 4.0]])
    # from disk 1 to the image of disk 0 above the box: (2.0 + tilt, 0.3 + L_y)
    np.testing.assert_allclose(segments[2], [[3.9, 7.6], [3.5, 8.3]])
    # the walls' segments are the same without the y images
    walls, _ = snapshot_geometry.contact_segments(x, y, [2], [3], L_x=10.0)
    np.testing.assert_array_equal(walls[0], segments[1])


def test_lees_edwards_images_across_both_boundaries():
    """A disk at the bottom is also drawn above the top, shifted by the tilt and wrapped in x;
    one in the corner also at the other x edge."""
    x = np.array([5.0, 0.2, 5.0])
    y = np.array([0.3, 7.8, 4.0])
    radius = np.full(3, 0.5)
    index, x_drawn, y_drawn = snapshot_geometry.lees_edwards_images(
        x, y, radius, x_lo=0.0, L_x=10.0, y_lo=0.0, L_y=8.0, tilt=6.0
    )
    drawn = sorted(
        zip(index.tolist(), np.round(x_drawn, 9).tolist(), np.round(y_drawn, 9).tolist())
    )
    assert drawn == sorted(
        [
            (0, 5.0, 0.3),
            (1, 0.2, 7.8),
            (2, 5.0, 4.0),
            (0, 1.0, 8.3),  # 5 + 6 wrapped into [0, 10)
            (1, 4.2, -0.2),  # 0.2 - 6 wrapped
            (1, 10.2, 7.8),  # the corner disk at the right x edge too
        ]
    )


def test_an_unknown_quantity_is_refused(sheared_run):
    with pytest.raises(ValueError, match="quantity must be one of"):
        snapshot.analysed_snapshots(sheared_run, quantity="potential")


def test_animation_has_every_frame_of_the_complete_windows(sheared_run, tiny_config, tmp_path):
    cfg = tiny_config["analysis"]
    path = tmp_path / "run.gif"
    n = animation.animate_run(sheared_run, path, cfg, dpi=40)
    assert n == sum(len(w) for w in RunMeta.read(sheared_run).layout(cfg).windows)
    with Image.open(path) as gif:
        assert gif.n_frames == n
    assert not list(tmp_path.glob(".*"))  # no temporary file left


def test_the_workflow_draws_a_snapshot_of_every_steady_run(tiny_study):
    cfg = load_config(TINY_CONFIG)
    folder = tiny_study / "results" / cfg["study"] / "figures" / "snapshots"
    expected = {
        f"{r.path.replace('/', '_')}_snapshot_{snapshot_data.DEFAULT_QUANTITY}.png"
        for r in study.plan(cfg).steady
    }
    assert expected and expected <= {p.name for p in folder.iterdir()}
    for name in expected:
        with Image.open(folder / name) as png:
            assert png.format == "PNG"
            width, height = png.size
            assert width > 1.5 * height  # two panels side by side
