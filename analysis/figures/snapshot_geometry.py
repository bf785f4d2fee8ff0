"""Where a snapshot draws its disks and contacts: the slice of a 3D run, the periodic images
across the box edges, the Lees-Edwards images of the sheared box.

The box is periodic in x, so a contact whose partners lie on either side of the boundary is
drawn with the minimum image, as two half segments, one from each partner towards the
other's image (each clipped at the box edge), and a disk that overlaps the boundary is drawn
at both edges.  3D runs (spheres, periodic in x and z): a snapshot is a slice, the spheres
whose centres lie within :data:`SLAB_HALF_WIDTH_DM` of the mid-depth plane z = L_z/2.
"""

from __future__ import annotations

import numpy as np

from ..dumps import dumpformat

#: 3D runs: half-thickness of the slice about the mid-depth plane that a snapshot draws [d_m].
SLAB_HALF_WIDTH_DM = 0.5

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
