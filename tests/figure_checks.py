"""What a referee checks in a figure, as code: labelled axes, legends whose entries are drawn.

:func:`figure_defects` lists, for every axes of a figure (insets included), an x or y axis
without a label where the axes shows data, and a legend entry whose artist draws nothing (no
finite point); an empty list is a figure without these defects.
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


def figure_defects(fig) -> list[str]:
    """The labelling and legend defects of ``fig`` (module docstring)."""
    problems = []
    for k, ax in enumerate(_all_axes(fig)):
        name = ax.get_title() or f"axes {k}"
        has_data = bool(ax.lines or ax.collections or ax.containers or ax.patches)
        if not has_data:
            continue
        for which, label in (("x", ax.get_xlabel()), ("y", ax.get_ylabel())):
            if not label.strip():
                problems.append(f"{name}: no {which} label")
        handles, labels = ax.get_legend_handles_labels()
        if ax.get_legend() is not None:
            for handle, label in zip(handles, labels, strict=True):
                if not _draws(handle):
                    problems.append(f"{name}: legend entry {label!r} draws nothing")
    return problems
