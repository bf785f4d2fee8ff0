"""Space-time cells: y-strips (optionally x-bins) and windows of frames.

The gap is measured in every frame from the wall disks themselves:
bottom inner edge = mean y of the bottom-wall disks + d_wall/2, top inner
edge = mean y of the top-wall disks - d_wall/2, ``H_frame`` their difference
[d_m].  Strips are defined on the normalised coordinate
``s = (y - bottom_inner) / H_frame`` in [0, 1], so that when the gap shrinks
(``ramp``) the same cells follow the material; their number is
``max(1, round(H_min / cell_width))`` with ``H_min`` the smallest gap of the
run, so no cell is ever narrower than about ``cell_width``.  A particle
belongs to the cell of its centre in each frame; centres slightly outside
[0, 1) (a disk pressed into a wall row) go to the edge strip.

In a 3D run (spheres, periodic in x and z) a strip is a slab of constant y over the whole
``L_x L_z`` cross-section, cut into x-bins alike; z is not binned.

In the Lees-Edwards geometry (bulk shear in a periodic box, no walls) the gap
is the box height: ``s = (y - ylo) / L_y`` (:func:`gap_edges`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .dimension import grain_measure
from .readers import TYPE_BOTTOM, TYPE_FLOW, TYPE_TOP, AtomFrame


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


#: Geometries of a run (``meta["geometry"]``; a run without that key has walls).
WALLS, LEES_EDWARDS = "walls", "lees_edwards"


def gap_edges(atoms: AtomFrame, meta) -> tuple[float, float]:
    """Bottom and top of the sheared layer in this frame [d_m].

    Walls: :func:`wall_edges` (the inner edges of the wall rows).  Lees-Edwards: the box's
    ``ylo`` and ``yhi``, so the gap is the box height ``L_y`` and ``s = (y - ylo) / L_y``.

    Parameters
    ----------
    atoms : AtomFrame
    meta : analysis.runmeta.RunMeta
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


def n_strips(H_min: float, cell_width: float) -> int:
    """Number of y-strips: ``max(1, round(H_min / cell_width))``."""
    if cell_width <= 0:
        raise ValueError(f"cell_width must be > 0, got {cell_width}")
    return max(1, int(round(H_min / cell_width)))


@dataclass(frozen=True)
class CellGrid:
    """Strips in normalised height times bins in x.

    Attributes
    ----------
    n_y : int
        Number of y-strips (cell index ``0`` at the bottom wall).
    n_x : int
        Number of x-bins (1 = whole strips).
    L_x : float
        Periodic length [d_m].

    Notes
    -----
    The flat cell id is ``cell * n_x + x_bin``.
    """

    n_y: int
    n_x: int
    L_x: float

    @property
    def n_cells(self) -> int:
        """Total number of cells ``n_y * n_x``."""
        return self.n_y * self.n_x

    def assign(self, s: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Flat cell id of points at normalised height ``s`` and position ``x``.

        Parameters
        ----------
        s : ndarray
            ``(y - bottom_inner) / H_frame``; values outside [0, 1) are clipped
            into the edge strips.
        x : ndarray
            Position in x [d_m], wrapped periodically.
        """
        iy = np.clip(np.floor(s * self.n_y).astype(np.int64), 0, self.n_y - 1)
        if self.n_x == 1:
            return iy
        ix = np.floor(np.mod(x, self.L_x) / self.L_x * self.n_x).astype(np.int64) % self.n_x
        return iy * self.n_x + ix

    def strip_and_bin(self, flat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Split flat cell ids into ``(cell, x_bin)``."""
        flat = np.asarray(flat)
        return flat // self.n_x, flat % self.n_x

    def y_bounds(self, H: float) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper edges of every strip for gap ``H`` [d_m above the bottom inner edge]."""
        edges = np.linspace(0.0, H, self.n_y + 1)
        return edges[:-1], edges[1:]


def windows(n_frames: int, n_skip: int, window_frames: int) -> list[range]:
    """Consecutive windows of ``window_frames`` frames after ``n_skip`` discarded ones.

    An incomplete trailing window is dropped, so every window has exactly
    ``N_t = window_frames`` frames.

    Raises
    ------
    ValueError
        If not even one complete window remains.
    """
    if window_frames < 1:
        raise ValueError(f"window_frames must be >= 1, got {window_frames}")
    n_win = (n_frames - n_skip) // window_frames
    if n_win < 1:
        raise ValueError(
            f"{n_frames} frames with {n_skip} discarded leave no complete window of "
            f"{window_frames} frames; lower analysis.window_frames or transient_fraction"
        )
    return [
        range(n_skip + k * window_frames, n_skip + (k + 1) * window_frames) for k in range(n_win)
    ]


def n_transient(n_frames: int, fraction: float) -> int:
    """Leading frames discarded as transient: ``floor(fraction * n_frames)``."""
    if not 0.0 <= fraction < 1.0:
        raise ValueError(f"transient_fraction must lie in [0, 1), got {fraction}")
    return int(math.floor(fraction * n_frames))
