"""What a referee checks in a figure, as code.

:func:`figure_defects` lists, for every axes of a figure (insets included):

- an x or y axis without a label where the axes shows data (an axis shared with a labelled
  one, as in a column of panels, counts as labelled);
- a legend entry whose artist draws nothing (no finite point), or a key (an entry drawn for
  an encoding, not for one artist) that matches nothing drawn: a coloured key must share
  its colour with a drawn curve or point, a neutral (grey or black) key its marker, or
  without a marker its line style;
- text drawn over text: tick labels of one axis over each other (the minor labels of a short
  log axis), or any two of the figure's tick labels, axis labels, titles, texts and legends
  over each other (an inset's labels on its parent's, a legend on a neighbour's label);
- a legend or an inset drawn over a data point or a curve of its axes, or a legend drawn
  over another panel.

An empty list is a figure without these defects.  The geometry is that of the figure drawn
by the Agg renderer at its own size and dpi.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import Collection
from matplotlib.colors import to_rgba
from matplotlib.container import ErrorbarContainer
from matplotlib.lines import Line2D
from matplotlib.transforms import Bbox

#: Overlaps smaller than this (pixels, on each side) are antialiasing, not overprinting.
TOLERANCE_PX = 1.0


def _all_axes(fig):
    for ax in fig.axes:
        yield ax
        yield from getattr(ax, "child_axes", [])


def _draws(artist) -> bool:
    """Whether a legend entry's artist has a finite point to draw."""
    if isinstance(artist, ErrorbarContainer):
        artist = artist.lines[0]
    if isinstance(artist, Line2D):
        x, y = (np.asarray(a, dtype=float) for a in artist.get_data())
        return bool(np.any(np.isfinite(x) & np.isfinite(y)))
    if isinstance(artist, Collection):
        offsets = np.asarray(artist.get_offsets(), dtype=float)
        return bool(offsets.size and np.isfinite(offsets).all(axis=-1).any())
    return True  # patches, texts: drawn as they are


_NO_MARKER = (None, "None", "", " ", "none")


def _colours(artist) -> list[tuple]:
    if isinstance(artist, Line2D):
        return [to_rgba(artist.get_color())]
    if isinstance(artist, Collection):
        return [tuple(c) for c in (*artist.get_facecolor(), *artist.get_edgecolor())]
    return []


def _drawn_encodings(fig):
    """(colour, marker, line style) of every curve, marker line and scatter with a finite
    point, in every axes of ``fig``."""
    out = []
    for ax in _all_axes(fig):
        for artist in (*ax.lines, *ax.collections):
            if artist.get_visible() and _draws(artist):
                marker = artist.get_marker() if isinstance(artist, Line2D) else "o"
                style = artist.get_linestyle() if isinstance(artist, Line2D) else "None"
                out += [(np.round(c, 6), marker, style) for c in _colours(artist)]
    return out


def _key_matches(handle, drawn) -> bool:
    """Whether a legend entry's artist encodes something drawn (module docstring)."""
    colours = _colours(handle)
    if not colours:
        return True  # patches, texts
    colour = np.round(colours[0], 6)
    if not np.isclose(colour[0], colour[1]) or not np.isclose(colour[1], colour[2]):
        return any(np.allclose(colour[:3], c[:3]) for c, _, _ in drawn)
    if isinstance(handle, Line2D) and handle.get_marker() not in _NO_MARKER:
        return any(m == handle.get_marker() for _, m, _ in drawn)
    if isinstance(handle, Line2D):
        return any(ls == handle.get_linestyle() for _, _, ls in drawn)
    return True


def _labelled_by_a_sibling(ax, which: str) -> bool:
    """Whether an axes sharing this one's x (or y) axis carries the label (the bottom panel
    of a column, the left one of a row)."""
    shared = ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()
    get = "get_xlabel" if which == "x" else "get_ylabel"
    return any(getattr(s, get)().strip() for s in shared.get_siblings(ax) if s is not ax)


def _shrunk(box: Bbox) -> Bbox:
    return Bbox.from_extents(
        box.x0 + TOLERANCE_PX, box.y0 + TOLERANCE_PX, box.x1 - TOLERANCE_PX, box.y1 - TOLERANCE_PX
    )


def _overlap(a: Bbox, b: Bbox) -> bool:
    return _shrunk(a).overlaps(_shrunk(b)) and a.width > 0 and b.width > 0


def _drawn_tick_labels(axis, renderer):
    """(text, box) of the tick labels ``axis`` draws: inside its view, non-empty, visible."""
    scale = axis.get_transform()  # compare in the axis's own scale (log axes in decades)
    lo, hi = sorted(scale.transform(np.asarray(axis.get_view_interval(), dtype=float)))
    span = hi - lo
    out = []
    for locs, ticks in (
        (axis.get_majorticklocs(), axis.get_major_ticks()),
        (axis.get_minorticklocs(), axis.get_minor_ticks()),
    ):
        for loc, tick in zip(scale.transform(np.asarray(locs, dtype=float)), ticks):
            if not lo - 1e-9 * span <= loc <= hi + 1e-9 * span:
                continue
            for label in (tick.label1, tick.label2):
                if label.get_visible() and label.get_text().strip():
                    out.append((label.get_text(), label.get_window_extent(renderer)))
    return out


def _axes_name(ax, k: int) -> str:
    """How a problem names the ``k``-th axes of a figure: its title, or its number."""
    return ax.get_title() or f"axes {k}"


def _texts(fig, renderer):
    """(name, owner, box) of every text-like thing of the figure; a legend is one box."""
    out = []
    for k, ax in enumerate(_all_axes(fig)):
        if not ax.get_visible():
            continue
        name = _axes_name(ax, k)
        for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            for text, box in _drawn_tick_labels(axis, renderer):
                out.append((f"{name}: {which} tick label {text!r}", ax, box))
            label = axis.label
            if label.get_visible() and label.get_text().strip():
                out.append((f"{name}: {which} label", ax, label.get_window_extent(renderer)))
        for title in (ax.title, ax._left_title, ax._right_title):
            if title.get_text().strip():
                out.append((f"{name}: title", ax, title.get_window_extent(renderer)))
        for t in ax.texts:
            if t.get_visible() and t.get_text().strip():
                out.append(
                    (f"{name}: text {t.get_text()[:30]!r}", ax, t.get_window_extent(renderer))
                )
        legend = ax.get_legend()
        if legend is not None and legend.get_visible():
            out.append((f"{name}: legend", ax, legend.get_window_extent(renderer)))
    for legend in fig.legends:
        out.append(("figure legend", fig, legend.get_window_extent(renderer)))
    for t in fig.texts:
        if t.get_visible() and t.get_text().strip():
            out.append((f"figure text {t.get_text()[:30]!r}", fig, t.get_window_extent(renderer)))
    return out


def _data_points(ax) -> np.ndarray:
    """Display coordinates of the data of ``ax``: the vertices of its curves and markers, the
    points of its scatters."""
    points = []
    for line in ax.lines:
        # curves in data coordinates; reference lines (axhline, axvline) span the axes
        if line.get_visible() and line.get_transform() == ax.transData:
            xy = np.asarray(line.get_xydata(), dtype=float)
            xy = xy[np.isfinite(xy).all(axis=1)]
            if len(xy):
                points.append(line.get_transform().transform(xy))
    for coll in ax.collections:
        offsets = np.asarray(coll.get_offsets(), dtype=float)
        if coll.get_visible() and offsets.size:
            offsets = offsets[np.isfinite(offsets).all(axis=1)]
            if len(offsets):
                points.append(coll.get_offset_transform().transform(offsets))
    return np.concatenate(points) if points else np.empty((0, 2))


def _covered(points: np.ndarray, box: Bbox) -> int:
    inner = _shrunk(box)
    return int(
        np.sum(
            (points[:, 0] > inner.x0)
            & (points[:, 0] < inner.x1)
            & (points[:, 1] > inner.y0)
            & (points[:, 1] < inner.y1)
        )
    )


def figure_defects(fig) -> list[str]:
    """The labelling, legend and overprinting defects of ``fig`` (module docstring)."""
    problems = []
    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw(renderer)
    axes = list(_all_axes(fig))
    parents = {id(child): [ax] for ax in fig.axes for child in getattr(ax, "child_axes", [])}
    for k, ax in enumerate(axes):
        name = _axes_name(ax, k)
        has_data = bool(ax.lines or ax.collections or ax.containers or ax.patches)
        if not has_data:
            continue
        for which, label in (("x", ax.get_xlabel()), ("y", ax.get_ylabel())):
            if not label.strip() and not _labelled_by_a_sibling(ax, which):
                problems.append(f"{name}: no {which} label")
        handles, labels = ax.get_legend_handles_labels()
        legend = ax.get_legend()
        if legend is not None:
            for handle, label in zip(handles, labels, strict=True):
                if not _draws(handle):
                    problems.append(f"{name}: legend entry {label!r} draws nothing")
        points = _data_points(ax)
        if legend is not None and legend.get_visible():
            box = legend.get_window_extent(renderer)
            if n := _covered(points, box):
                problems.append(f"{name}: the legend covers {n} data point(s)")
            family = [ax, *getattr(ax, "child_axes", []), *parents.get(id(ax), [])]
            for j, other in enumerate(axes):
                if all(other is not f for f in family) and _overlap(
                    box, other.get_window_extent(renderer)
                ):
                    problems.append(
                        f"{name}: the legend lies on {_axes_name(other, j)}"
                    )
        for inset in getattr(ax, "child_axes", []):
            if n := _covered(points, inset.get_window_extent(renderer)):
                problems.append(f"{name}: an inset covers {n} data point(s)")
    drawn = _drawn_encodings(fig)
    legends = [(_axes_name(ax, k), ax.get_legend()) for k, ax in enumerate(axes)]
    for name, legend in [*legends, *(("figure", leg) for leg in fig.legends)]:
        if legend is None:
            continue
        for handle, text in zip(legend.legend_handles, legend.get_texts(), strict=True):
            if not _key_matches(handle, drawn):
                problems.append(f"{name}: legend key {text.get_text()!r} matches nothing drawn")
    for (a, _, box_a), (b, _, box_b) in combinations(_texts(fig, renderer), 2):
        if _overlap(box_a, box_b):
            problems.append(f"{a} overprints {b}")
    return problems
