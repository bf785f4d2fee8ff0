"""The sheared layer of one frame: where its gap is, and how much of it the flow fills.

The gap is measured in every frame from the wall disks themselves: bottom inner edge = mean
y of the bottom-wall disks + d_wall/2, top inner edge = mean y of the top-wall disks -
d_wall/2 (:func:`wall_edges`); in the Lees-Edwards geometry (bulk shear in a periodic box,
no walls) it is the box height (:func:`gap_edges`).  The space-time cells on that gap are
:mod:`analysis.core.cells`.
"""

from __future__ import annotations

import numpy as np

from ..core.dimension import grain_measure
from ..dumps.dumpformat import TYPE_BOTTOM, TYPE_FLOW, TYPE_TOP, AtomFrame


def wall_edges(atoms: AtomFrame, d_wall: float) -> tuple[float, float]:
    """Inner edges of the bottom and top wall rows in this frame [d_m].

    Returns
    -------
    bottom_inner, top_inner : float
        ``mean y(type 2) + d_wall/2`` and ``mean y(type 3) - d_wall/2``.
    """
    bottom = atoms.y[atoms.type == TYPE_BOTTOM]
    top = atoms.y[atoms.type == TYPE_TOP]
    if bottom.size == 0 or top.size == 0:
        raise ValueError(
            f"timestep {atoms.timestep}: no wall disks of type {TYPE_BOTTOM} or {TYPE_TOP}"
        )
    return float(bottom.mean() + 0.5 * d_wall), float(top.mean() - 0.5 * d_wall)


def gap_edges(atoms: AtomFrame, meta) -> tuple[float, float]:
    """Bottom and top of the sheared layer in this frame [d_m].

    Walls: :func:`wall_edges` (the inner edges of the wall rows).  Lees-Edwards: the box's
    ``ylo`` and ``yhi``, so the gap is the box height ``L_y`` and ``s = (y - ylo) / L_y``.

    Parameters
    ----------
    atoms : AtomFrame
    meta : analysis.core.runmeta.RunMeta
        The run (``is_lees_edwards``, ``d_wall``).
    """
    if meta.is_lees_edwards:
        return float(atoms.box[1, 0]), float(atoms.box[1, 1])
    return wall_edges(atoms, meta.d_wall)


def flow_area(atoms: AtomFrame) -> float:
    """Sum of flow-disk areas ``pi r^2`` [d_m^2]."""
    r = atoms.radius[atoms.type == TYPE_FLOW]
    return float(np.pi * np.sum(r * r))


def flow_volume(atoms: AtomFrame) -> float:
    """Sum of flow-sphere volumes ``(4/3) pi r^3`` of a 3D frame [d_m^3]."""
    return float(np.sum(grain_measure(atoms.radius[atoms.type == TYPE_FLOW], 3)))
