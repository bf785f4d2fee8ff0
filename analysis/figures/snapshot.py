"""Snapshots of a run: the packing to scale, its force chains, a per-disk energy in colour.

The picture a photoelastic experiment gives: every disk drawn with its own
radius (wall disks grey), every contact of the frame drawn as a segment between
the two centres whose width is proportional to its normal force ``fn``, and the
flow disks coloured by a per-disk energy on a log scale: one of the two quantities of
:mod:`analysis.runpass.snapshot_data` (:data:`QUANTITIES`), ``kinetic`` (``e_kin'``, the default)
or ``elastic`` (``e_el``; disks without a contact have 0 and are drawn white).  The kinetic
colour is the default because the segments already show the contact forces (``e_el`` of a
disk is about ``sum fn^2 / (2 k_n)``, so an elastic colour would repeat them), while the
kinetic colour shows the other half of the paper's story, where the packing is agitated.

Periodic images: the box is periodic in x, so a contact whose partners lie on
either side of the boundary is drawn with the minimum image, as two half
segments, one from each partner towards the other's image (each clipped at the
box edge), and a disk that overlaps the boundary is drawn at both edges.

3D runs (spheres, periodic in x and z): a snapshot is a slice, the spheres whose centres lie
within :data:`SLAB_HALF_WIDTH_DM` of the mid-depth plane z = L_z/2 (periodic distance),
drawn as circles of their radii at their x, y, and the contacts between two of them as their
projected segments (the whole depth projected would pile several layers onto each other).

Data: the frames drawn and their per-disk energies come from
:mod:`analysis.runpass.snapshot_data`; the workflow keeps them in each run's one pass,
so a snapshot reads no dump (:func:`saved_snapshot`); :func:`run_snapshot`
streams a run of its own and :func:`animate_run` streams every window.
matplotlib's :class:`~matplotlib.collections.EllipseCollection`
and :class:`~matplotlib.collections.LineCollection` draw thousands of disks and
contacts in one call each.  Figures are built with
:class:`matplotlib.figure.Figure`, without pyplot, so importing this module
sets no backend.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from ..core import rundir
from ..core.runmeta import RunMeta
from ..core.settings import AnalysisSettings
from ..dumps import dumpformat, readers
from ..runpass import stream
from ..runpass.snapshot_data import (
    DEFAULT_QUANTITY,
    SnapshotFrame,
    analysed_snapshots,
    check_quantity,
    load_snapshots,
    window_snapshots,
)

#: Colour-bar labels of :data:`QUANTITIES`.
QUANTITY_LABELS = {
    "kinetic": r"fluctuating kinetic energy $e_{kin}'$",
    "elastic": r"elastic energy $e_{el}$",
}
ENERGY_UNIT = r"$m_d (d_m/\tau)^2$"
#: Colour of the wall disks, and of flow disks whose quantity is 0 (log scale: no colour).
WALL_COLOR = "0.6"
ZERO_COLOR = "white"
#: Percentiles of the positive values drawn that span the colour scale (beyond: end colours).
COLOR_PERCENTILES = (1.0, 99.0)
#: Figure defaults: panel width [inches], width of the strongest contact drawn [d_m], colours.
PANEL_WIDTH_IN = 6.0
MAX_WIDTH_DM = 0.4
CMAP = "viridis"
#: 3D runs: half-thickness of the slice about the mid-depth plane that a snapshot draws [d_m].
SLAB_HALF_WIDTH_DM = 0.5
#: ``gid`` of the artists of a panel, for finding them in a drawn figure.
GID_FLOW, GID_WALL, GID_CONTACTS = "flow_disks", "wall_disks", "contacts"


# --------------------------------------------------------------------------
# geometry: periodic images
# --------------------------------------------------------------------------
def drawn_atoms(af: dumpformat.AtomFrame, half_width: float = SLAB_HALF_WIDTH_DM) -> np.ndarray:
    """Which atoms a snapshot draws: all of a 2D frame; of a 3D frame those whose centres lie
    within ``half_width`` [d_m] of the mid-depth plane ``z = (z_lo + z_hi)/2`` (periodic)."""
    if af.dimension == 2:
        return np.ones(af.n_atoms, dtype=bool)
    z_lo, z_hi = (float(b) for b in af.box[2])
    dz = af.z - 0.5 * (z_lo + z_hi)
    dz -= af.L_z * np.round(dz / af.L_z)
    return np.abs(dz) <= half_width


def contact_segments(
    x: np.ndarray,
    y: np.ndarray,
    i: np.ndarray,
    j: np.ndarray,
    L_x: float,
    y_images: tuple[float, float] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Segments between the centres of contacting disks, with the minimum image.

    Segment ``k < n_contacts`` runs from the centre of ``i[k]`` to the image of
    ``j[k]`` nearest to it.  A contact whose partners lie on opposite sides of
    a periodic boundary (``|x_j - x_i| > L_x/2``, or ``|y_j - y_i| > L_y/2`` in the
    Lees-Edwards box) gets a second segment, appended after all the first ones in
    contact order, from the centre of ``j[k]`` to the image of ``i[k]`` nearest to
    it; clipped at the box, the two halves show the contact at both edges.

    Parameters
    ----------
    x, y : ndarray
        Centres of all atoms [d_m], x wrapped into the box.
    i, j : ndarray of int
        Row indices of the partners of each contact.
    L_x : float
        Periodic length [d_m].
    y_images : (float, float), optional
        ``(L_y, tilt)`` of a Lees-Edwards box [d_m]: y is periodic too, and the image
        above the box is shifted by ``tilt`` along x.  None: y is not periodic (walls).

    Returns
    -------
    segments : ndarray, shape (n_segments, 2, 2)
        ``[[x0, y0], [x1, y1]]`` per segment [d_m].
    contact : ndarray of int64, shape (n_segments,)
        The contact each segment draws.
    """
    i, j = np.asarray(i, dtype=np.int64), np.asarray(j, dtype=np.int64)
    raw = x[j] - x[i]
    shift_y = np.zeros(i.size)  # images of j along y: j + shift_y * (tilt, L_y)
    if y_images is not None:
        L_y, tilt = y_images
        shift_y = -np.round((y[j] - y[i]) / L_y)
        raw_x = raw + shift_y * tilt
    else:
        L_y, raw_x = 0.0, raw
    dx = raw_x - L_x * np.round(raw_x / L_x)  # minimum image
    y_j = y[j] + shift_y * L_y
    first = np.stack([np.column_stack([x[i], y[i]]), np.column_stack([x[i] + dx, y_j])], axis=1)
    cross = np.flatnonzero((dx != raw) | (shift_y != 0))
    second = np.stack(
        [
            np.column_stack([x[j[cross]], y[j[cross]]]),
            np.column_stack([x[j[cross]] - dx[cross], y[i[cross]] - shift_y[cross] * L_y]),
        ],
        axis=1,
    ).reshape(-1, 2, 2)
    return np.concatenate([first, second]), np.concatenate([np.arange(i.size), cross])


def periodic_images(
    x: np.ndarray, radius: np.ndarray, x_lo: float, L_x: float
) -> tuple[np.ndarray, np.ndarray]:
    """The disks as drawn: every disk, then the images of those that overlap the periodic
    boundary, at the other edge.

    Parameters
    ----------
    x, radius : ndarray
        Centres (wrapped into ``[x_lo, x_lo + L_x)``) and radii [d_m].
    x_lo, L_x : float
        Lower x bound of the box and its length [d_m].

    Returns
    -------
    index : ndarray of int64, shape (n_drawn,)
        The disk each drawn circle is.
    x_drawn : ndarray, shape (n_drawn,)
        The x at which it is drawn [d_m].
    """
    left = np.flatnonzero(x - radius < x_lo)  # also seen at the right edge
    right = np.flatnonzero(x + radius > x_lo + L_x)  # also seen at the left edge
    index = np.concatenate([np.arange(x.size), left, right])
    return index, np.concatenate([x, x[left] + L_x, x[right] - L_x])


def lees_edwards_images(
    x: np.ndarray,
    y: np.ndarray,
    radius: np.ndarray,
    x_lo: float,
    L_x: float,
    y_lo: float,
    L_y: float,
    tilt: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The disks as drawn in a Lees-Edwards box: every disk, then the images across y of those
    that overlap the bottom or the top (shifted by ``tilt`` along x), then the images across x
    of all of these (:func:`periodic_images`).

    Parameters
    ----------
    x, y, radius : ndarray
        Centres (x wrapped into ``[x_lo, x_lo + L_x)``) and radii [d_m].
    x_lo, L_x, y_lo, L_y : float
        Lower bounds and edges of the box [d_m].
    tilt : float
        The box tilt ``xy`` [d_m]: the image above the box is shifted by it along x.

    Returns
    -------
    index : ndarray of int64, shape (n_drawn,)
        The disk each drawn circle is.
    x_drawn, y_drawn : ndarray, shape (n_drawn,)
        Where it is drawn [d_m].
    """
    below = np.flatnonzero(y - radius < y_lo)  # also seen above the top
    above = np.flatnonzero(y + radius > y_lo + L_y)  # also seen below the bottom
    x_images = np.concatenate([x[below] + tilt, x[above] - tilt])
    x_images = x_lo + np.mod(x_images - x_lo, L_x)  # back into the box (the disks are)
    index = np.concatenate([np.arange(x.size), below, above])
    xs = np.concatenate([x, x_images])
    ys = np.concatenate([y, y[below] + L_y, y[above] - L_y])
    sub, x_drawn = periodic_images(xs, radius[index], x_lo, L_x)
    return index[sub], x_drawn, ys[sub]


# --------------------------------------------------------------------------
# drawing
# --------------------------------------------------------------------------
def color_norm(snaps: list[SnapshotFrame]) -> LogNorm:
    """Log colour scale over the positive values of the frames drawn
    (:data:`COLOR_PERCENTILES`, so that a few extreme disks do not flatten the rest)."""
    values = np.concatenate([s.value[np.isfinite(s.value) & (s.value > 0)] for s in snaps])
    if values.size == 0:
        return LogNorm(1.0, 10.0)
    lo, hi = np.percentile(values, COLOR_PERCENTILES)
    return LogNorm(lo, hi) if hi > lo else LogNorm(lo / 10.0, lo * 10.0)


def largest_normal_force(snaps: list[SnapshotFrame]) -> float:
    """The largest normal force of the frames drawn [m_d d_m / tau^2] (1 with no contacts)."""
    fn = np.concatenate([s.contacts.fn for s in snaps])
    return float(fn.max()) if fn.size and fn.max() > 0 else 1.0


def draw_snapshot(
    ax, snap: SnapshotFrame, norm, cmap, fn_max: float, max_width_pt: float
) -> dict[str, object]:
    """Draw one frame into ``ax`` (data units: d_m, equal aspect).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    snap : SnapshotFrame
    norm : matplotlib.colors.Normalize
        Colour scale of the quantity.
    cmap : matplotlib.colors.Colormap
    fn_max : float
        Normal force drawn ``max_width_pt`` wide [m_d d_m / tau^2]; a contact
        of force ``fn`` is ``max_width_pt * fn / fn_max`` wide (0 for ``fn <= 0``).
    max_width_pt : float
        Width of a contact of force ``fn_max`` [points].

    Returns
    -------
    dict
        The collections drawn, by :data:`GID_FLOW`, :data:`GID_WALL`, :data:`GID_CONTACTS`.
        Disks are drawn in atom order, then their periodic images
        (:func:`periodic_images`, or :func:`lees_edwards_images` in the Lees-Edwards box);
        segments as :func:`contact_segments` orders them.
    """
    af, cf = snap.atoms, snap.contacts
    x_lo = float(af.box[0, 0])
    drawn = {}
    shown = drawn_atoms(af)
    for gid, kind in (
        (GID_FLOW, shown & (af.type == dumpformat.TYPE_FLOW)),
        (GID_WALL, shown & (af.type != dumpformat.TYPE_FLOW)),
    ):
        rows = np.flatnonzero(kind)
        if snap.periodic_y:
            y_lo = float(af.box[1, 0])
            index, x_drawn, y_drawn = lees_edwards_images(
                af.x[rows], af.y[rows], af.radius[rows], x_lo, snap.L_x, y_lo, af.L_y, af.tilt
            )
        else:
            index, x_drawn = periodic_images(af.x[rows], af.radius[rows], x_lo, snap.L_x)
            y_drawn = af.y[rows[index]]
        k = rows[index]
        disks = EllipseCollection(
            2.0 * af.radius[k],
            2.0 * af.radius[k],
            np.zeros(k.size),
            units="xy",  # widths in data units: each disk is drawn to scale
            offsets=np.column_stack([x_drawn, y_drawn]),
            offset_transform=ax.transData,
            edgecolors="0.2",
            linewidths=0.2,
            gid=gid,
        )
        if gid == GID_FLOW:
            disks.set_array(snap.value[k])  # 0 is masked by the log scale: ZERO_COLOR
            disks.set_cmap(cmap)
            disks.set_norm(norm)
        else:
            disks.set_facecolor(WALL_COLOR)
        ax.add_collection(disks)
        drawn[gid] = disks
    i, j = readers.contact_atom_index(af, cf)
    both = np.flatnonzero(shown[i] & shown[j])  # every contact of a 2D frame
    y_images = (af.L_y, af.tilt) if snap.periodic_y else None
    segments, contact = contact_segments(af.x, af.y, i[both], j[both], snap.L_x, y_images)
    widths = max_width_pt * np.clip(cf.fn[both][contact], 0.0, None) / fn_max
    chains = LineCollection(
        segments, linewidths=widths, colors="k", capstyle="round", zorder=3, gid=GID_CONTACTS
    )
    ax.add_collection(chains)
    drawn[GID_CONTACTS] = chains
    ax.set_xlim(x_lo, x_lo + snap.L_x)
    ax.set_aspect("equal")
    return drawn


def chain_width_pt(max_width_dm: float, panel_width_in: float, L_x: float) -> float:
    """Width in points of a length ``max_width_dm`` [d_m] in a panel ``panel_width_in`` inches
    wide that spans ``L_x`` [d_m]."""
    return max_width_dm * panel_width_in * 72.0 / L_x


def snapshot_figure(
    snaps: list[SnapshotFrame],
    titles: list[str] | None = None,
    suptitle: str | None = None,
    panel_width_in: float = PANEL_WIDTH_IN,
    max_width_dm: float = MAX_WIDTH_DM,
    cmap: str = CMAP,
    norm=None,
    fn_max: float | None = None,
) -> Figure:
    """Panels of frames side by side, on one colour scale and one force scale.

    Parameters
    ----------
    snaps : list of SnapshotFrame
        One panel each, all of the same quantity.
    titles : list of str, optional
        One per panel.
    suptitle : str, optional
    panel_width_in : float
        Width of a panel [inches]; its height follows from the packing (equal aspect).
    max_width_dm : float
        Width of a contact of force ``fn_max`` [d_m].
    cmap : str
        Colour map of the quantity.
    norm : matplotlib.colors.Normalize, optional
        Colour scale (default: :func:`color_norm` of ``snaps``).
    fn_max : float, optional
        Normal force drawn ``max_width_dm`` wide [m_d d_m / tau^2] (default:
        :func:`largest_normal_force` of ``snaps``).

    Returns
    -------
    matplotlib.figure.Figure
        Axes: the panels, then the colour bar.
    """
    L_x = snaps[0].L_x
    if snaps[0].periodic_y:  # the periodic box: its images fill the edges
        y_lo = min(float(s.atoms.box[1, 0]) for s in snaps)
        y_hi = max(float(s.atoms.box[1, 1]) for s in snaps)
    else:  # between walls: the packing, wall disks included
        y_lo = min(float(np.min(s.atoms.y - s.atoms.radius)) for s in snaps)
        y_hi = max(float(np.max(s.atoms.y + s.atoms.radius)) for s in snaps)
    panel_h = panel_width_in * (y_hi - y_lo) / L_x
    # a fixed layout (inches), so that the points per d_m, and with them the chain widths, are
    # known before drawing
    gap, left, right, bottom, top, bar = 0.3, 0.6, 1.4, 0.8, 0.8, 0.15
    width = left + len(snaps) * panel_width_in + (len(snaps) - 1) * gap + right
    height = bottom + panel_h + top
    fig = Figure(figsize=(width, height))
    norm = color_norm(snaps) if norm is None else norm
    cmap_obj = colormaps[cmap].with_extremes(bad=ZERO_COLOR)
    fn_max = largest_normal_force(snaps) if fn_max is None else fn_max
    max_width_pt = chain_width_pt(max_width_dm, panel_width_in, L_x)
    for k, snap in enumerate(snaps):
        x0 = left + k * (panel_width_in + gap)
        ax = fig.add_axes((x0 / width, bottom / height, panel_width_in / width, panel_h / height))
        draw_snapshot(ax, snap, norm, cmap_obj, fn_max, max_width_pt)
        ax.set_ylim(y_lo, y_hi)
        ax.set_xlabel(r"$x$ [$d_m$]")
        if k == 0:
            ax.set_ylabel(r"$y$ [$d_m$]")
        else:
            ax.tick_params(labelleft=False)
        if titles:
            ax.set_title(titles[k], fontsize=9)
    cax = fig.add_axes(
        ((width - right + 0.2) / width, bottom / height, bar / width, panel_h / height)
    )
    cbar = fig.colorbar(ScalarMappable(norm, cmap_obj), cax=cax, extend="both")
    cbar.set_label(f"{QUANTITY_LABELS[snaps[0].quantity]} [{ENERGY_UNIT}]", fontsize=8)
    note = (
        f"contact width proportional to its normal force $f_n$ ({max_width_dm:g} $d_m$ at "
        f"$f_n$ = {fn_max:.3g} $m_d d_m/\\tau^2$)"
    )
    if not snaps[0].periodic_y:
        note += "; grey: wall disks"
    if snaps[0].quantity == "elastic":
        note += "; white: no contact"
    fig.text(left / width, 0.1 / height, note, fontsize=7)
    if suptitle:
        fig.suptitle(suptitle, y=1.0 - 0.2 / height, fontsize=10)
    return fig


def run_title(meta: RunMeta) -> str:
    """A run's parameters as a figure title."""
    grains = (
        "disks"
        if meta.dimension == 2
        else (f"spheres (the slice |z - L_z/2| ≤ {SLAB_HALF_WIDTH_DM:g} $d_m$)")
    )
    return (
        f"{meta.protocol} run: ν = {meta.nu:.3g}, v = {meta.v_wall:g} "
        f"$d_m/\\tau$, seed {meta.seed}, {meta.n_flow} {grains}"
    )


def frames_figure(snaps: list[SnapshotFrame], meta: RunMeta, **figure_options) -> Figure:
    """The snapshot figure of a run's first and last analysed frames, side by side.

    Parameters
    ----------
    snaps : list of SnapshotFrame
        ``[first, last]`` (:func:`analysis.runpass.snapshot_data.load_snapshots`).
    meta : RunMeta
        The run (the title).
    **figure_options
        Passed to :func:`snapshot_figure` (``panel_width_in``, ``max_width_dm``, ``cmap``).
    """
    titles = [
        f"{which} analysed frame ({s.frame}), t = {s.time:.4g} $\\tau$"
        for which, s in zip(("first", "last"), snaps)
    ]
    return snapshot_figure(snaps, titles, run_title(meta), **figure_options)


def saved_snapshot(
    run_dir: str | Path, quantity: str = DEFAULT_QUANTITY, **figure_options
) -> Figure:
    """The snapshot figure of an analysed run, from the frames its one pass kept
    (:data:`analysis.core.rundir.SNAPSHOT_DATA`): no dump is read."""
    run_dir = Path(run_dir)
    snaps = load_snapshots(run_dir / rundir.SNAPSHOT_DATA, quantity)
    return frames_figure(snaps, RunMeta.read(run_dir), **figure_options)


def run_snapshot(
    run_dir: str | Path,
    settings: AnalysisSettings | dict | None = None,
    quantity: str = DEFAULT_QUANTITY,
    **figure_options,
) -> Figure:
    """The snapshot figure of a run, from a pass of its own over the dumps.

    Parameters
    ----------
    run_dir : path
        A finished run.
    settings : AnalysisSettings or dict, optional
        Used: ``window_frames``, ``transient_fraction`` (which frames are
        analysed), ``cell_width``, ``x_bins`` (the cells of the local mean flow).
    quantity : str
        Colour quantity, one of :data:`QUANTITIES`.
    **figure_options
        Passed to :func:`snapshot_figure` (``panel_width_in``, ``max_width_dm``, ``cmap``).
    """
    snaps = analysed_snapshots(run_dir, settings, quantity)
    return frames_figure(snaps, RunMeta.read(run_dir), **figure_options)


# --------------------------------------------------------------------------
# animation (on request only)
# --------------------------------------------------------------------------
def animate_run(
    run_dir: str | Path,
    path: str | Path,
    settings: AnalysisSettings | dict | None = None,
    quantity: str = DEFAULT_QUANTITY,
    fps: float = 5.0,
    dpi: int = 100,
    panel_width_in: float = PANEL_WIDTH_IN,
    max_width_dm: float = MAX_WIDTH_DM,
    cmap: str = CMAP,
) -> int:
    """Write an animated GIF of every frame of the complete windows of a run.

    The transient windows are included (the start of shearing is worth seeing).
    The colour and force scales are those of the first window, so that the
    frames are comparable; one window is held at a time.  Written with
    matplotlib's Pillow writer (no external encoder needed) to a temporary
    file that is renamed over ``path`` once complete.

    Parameters
    ----------
    run_dir, settings, quantity
        As in :func:`run_snapshot`.
    path : path
        The ``.gif`` to write.
    fps : float
        Frames per second.
    dpi : int
        Resolution [dots per inch].
    panel_width_in, max_width_dm, cmap
        As in :func:`snapshot_figure`.

    Returns
    -------
    int
        Number of frames written.
    """
    from matplotlib.animation import PillowWriter

    check_quantity(quantity)
    meta = RunMeta.read(run_dir)
    layout = meta.layout(settings)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.gif")
    writer, fig, n = PillowWriter(fps=fps), None, 0
    try:
        for window in stream.iter_windows(layout, include_transient=True):
            snaps = window_snapshots(window, quantity)
            for snap in snaps:
                title = f"frame {snap.frame}, t = {snap.time:.4g} $\\tau$"
                if fig is None:  # the first window fixes the layout and both scales
                    norm, fn_max = color_norm(snaps), largest_normal_force(snaps)
                    fig = snapshot_figure(
                        [snap],
                        [title],
                        run_title(meta),
                        panel_width_in,
                        max_width_dm,
                        cmap,
                        norm,
                        fn_max,
                    )
                    ax = fig.axes[0]
                    cmap_obj = next(c.cmap for c in ax.collections if c.get_gid() == GID_FLOW)
                    max_width_pt = chain_width_pt(max_width_dm, panel_width_in, snap.L_x)
                    writer.setup(fig, tmp, dpi=dpi)
                else:  # redraw the panel in place: the writer grabs this figure
                    for coll in list(ax.collections):
                        coll.remove()
                    draw_snapshot(ax, snap, norm, cmap_obj, fn_max, max_width_pt)
                    ax.set_title(title, fontsize=9)
                writer.grab_frame()
                n += 1
        if fig is not None:
            writer.finish()
            tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)
    return n
