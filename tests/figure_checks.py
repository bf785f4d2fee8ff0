"""What a referee checks in a figure, as code: labelled axes, legends whose entries are drawn.

:func:`figure_defects` lists, for every axes of a figure (insets included), an x or y axis
without a label where the axes shows data (an axis shared with a labelled one, as in a column
of panels, counts as labelled), and a legend entry whose artist draws nothing (no finite
point); an empty list is a figure without these defects.
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import Collection
from matplotlib.container import ErrorbarContainer
from matplotlib.lines import Line2D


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


def _labelled_by_a_sibling(ax, which: str) -> bool:
    """Whether an axes sharing this one's x (or y) axis carries the label (the bottom panel
    of a column, the left one of a row)."""
    shared = ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()
    get = "get_xlabel" if which == "x" else "get_ylabel"
    return any(getattr(s, get)().strip() for s in shared.get_siblings(ax) if s is not ax)


def figure_defects(fig) -> list[str]:
    """The labelling and legend defects of ``fig`` (module docstring)."""
    problems = []
    for k, ax in enumerate(_all_axes(fig)):
        name = ax.get_title() or f"axes {k}"
        has_data = bool(ax.lines or ax.collections or ax.containers or ax.patches)
        if not has_data:
            continue
        for which, label in (("x", ax.get_xlabel()), ("y", ax.get_ylabel())):
            if not label.strip() and not _labelled_by_a_sibling(ax, which):
                problems.append(f"{name}: no {which} label")
        handles, labels = ax.get_legend_handles_labels()
        if ax.get_legend() is not None:
            for handle, label in zip(handles, labels, strict=True):
                if not _draws(handle):
                    problems.append(f"{name}: legend entry {label!r} draws nothing")
    return problems
