"""Space-time cells: y-strips (optionally x-bins) and windows of frames.

The gap is measured in every frame (:mod:`analysis.frame.gap`), ``H_frame`` [d_m].  Strips are
defined on the normalised coordinate
``s = (y - bottom_inner) / H_frame`` in [0, 1], so that when the gap shrinks
(``ramp``) the same cells follow the material; their number is
``max(1, round(H_min / cell_width))`` with ``H_min`` the smallest gap of the
run, so no cell is ever narrower than about ``cell_width``.  A particle
belongs to the cell of its centre in each frame; centres slightly outside
[0, 1) (a disk pressed into a wall row) go to the edge strip.

In a 3D run (spheres, periodic in x and z) a strip is a slab of constant y over the whole
``L_x L_z`` cross-section, cut into x-bins alike; z is not binned.

In the Lees-Edwards geometry (bulk shear in a periodic box, no walls) the gap
is the box height: ``s = (y - ylo) / L_y``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Geometries of a run (``meta["geometry"]``; a run without that key has walls).
WALLS, LEES_EDWARDS = "walls", "lees_edwards"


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
