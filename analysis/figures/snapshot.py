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

Periodic images and the slice of a 3D run: :mod:`analysis.figures.snapshot_geometry`
(a contact across the box edge is drawn as two half segments; a 3D snapshot draws the
spheres near the mid-depth plane and the contacts between them, as the whole depth
projected would pile several layers onto each other).

Data: the frames drawn and their per-disk energies come from
:mod:`analysis.runpass.snapshot_data`; the workflow keeps them in each run's one pass,
so a snapshot reads no dump (:func:`saved_snapshot`); :func:`run_snapshot`
streams a run of its own and :func:`analysis.figures.animation.animate_run` streams every window.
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
from ..runpass.snapshot_data import (
    DEFAULT_QUANTITY,
    SnapshotFrame,
    analysed_snapshots,
    load_snapshots,
)
from .snapshot_geometry import (
    SLAB_HALF_WIDTH_DM,
    contact_segments,
    drawn_atoms,
    lees_edwards_images,
    periodic_images,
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
#: ``gid`` of the artists of a panel, for finding them in a drawn figure.
GID_FLOW, GID_WALL, GID_CONTACTS = "flow_disks", "wall_disks", "contacts"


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
