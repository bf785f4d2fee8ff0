"""Stress tensor per cell, wall loads and the system's contact virial.

Sign and index convention (definitions in docs/analysis.md): compressive
stress is positive, and ``sigma_ab`` is the ``a`` component of the force per
length that the material on the low-``b`` side of a line of normal ``b``
exerts on the material on its high side.  For a cell of area ``A``,

``sigma_ab = (1/A) [ sum_i m_i u'_ia u'_ib + sum_c F_c,a d_c,b l_c ]``

with ``u'`` the velocity about the cell-window mean flow (as in ``T_k``),
``F_c`` the full contact force on ``i`` due to ``j``, ``d_c = r_i - r_j`` and
``l_c`` the fraction of the branch (the segment between the two centres) that
lies inside the cell.  Averaged over a strip, ``sigma_yy`` and ``sigma_xy``
are then exactly the mean normal and shear force per length transmitted
across the horizontal lines of the strip, so in a steady state they are
uniform across the gap and equal the loads on the walls:
``(sigma_xy, sigma_yy) = f_top = -f_bottom``, with ``f`` the force of the flow
on a wall per length of wall.  Under plane shear with the top wall moving
towards +x, ``sigma_xy < 0`` and the effective friction is
``mu_eff = -sigma_xy / sigma_yy > 0``.

With friction the contact part is not symmetric; ``sigma_yx`` is kept.
LAMMPS's ``compute pressure`` writes ``pxy = sum d_x F_y / V``, which is the
``yx`` component here.

3D runs (spheres): the cell's measure is its volume ``V = L_x L_z dy``, the sums run over
3-vectors, and the tensor gains ``sigma_zz`` (:func:`components`; the off-diagonal
components with z are not kept); the pressure is ``P = (sigma_xx + sigma_yy + sigma_zz)/3``
(``(sigma_xx + sigma_yy)/2`` in 2D, :func:`pressure`), the wall loads are forces per wall
area ``L_x L_z``, and the grain density of ``I`` is mass over sphere volume.

The parts of wall-contact branches that lie inside the wall rows (outside
the gap ``0 <= s < 1``) belong to no cell: the cells' contact virials plus
that remainder equal the system's contact virial ``sum_c F_c d_c`` exactly.
"""

from __future__ import annotations

import numpy as np

from ..core.cells import CellGrid
from ..dumps.dumpformat import TYPE_BOTTOM, TYPE_TOP, AtomFrame
from .mechanics import ContactMechanics, force_on_flow

#: Tensor components in table order: ``sigma_<ab>`` sums ``F_a d_b``.
COMPONENTS = ("xx", "yy", "xy", "yx")
#: Components of a 3D run: those of 2D, then ``zz`` (for the pressure, a third of the trace).
COMPONENTS_3D = (*COMPONENTS, "zz")
_AXES = {"x": 0, "y": 1, "z": 2}


def components(dimension: int) -> tuple[str, ...]:
    """:data:`COMPONENTS` (2D) or :data:`COMPONENTS_3D`."""
    return COMPONENTS if dimension == 2 else COMPONENTS_3D


def _crossings(start, delta, lo, hi):
    """Parameters ``t`` in (0, 1) where ``start + t delta`` crosses the integers in [lo, hi].

    Returns a list of arrays (one per crossing rank, padded with 1.0).
    """
    end = start + delta
    k_lo = np.clip(np.ceil(np.minimum(start, end)), lo, hi)
    k_hi = np.clip(np.floor(np.maximum(start, end)), lo, hi)
    count = np.where(delta != 0, np.maximum(k_hi - k_lo + 1, 0), 0).astype(np.int64)
    out = []
    safe = np.where(delta != 0, delta, 1.0)
    for m in range(int(count.max(initial=0))):
        t = ((k_lo + m) - start) / safe
        out.append(np.where(m < count, np.clip(t, 0.0, 1.0), 1.0))
    return out


def branch_cell_fractions(
    s_j: np.ndarray,
    ds: np.ndarray,
    x_j: np.ndarray,
    dx: np.ndarray,
    grid: CellGrid,
    tilt: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split every branch between the cells it passes through.

    The branch of contact ``c`` runs from ``(s_j, x_j)`` to
    ``(s_j + ds, x_j + dx)``, in normalised height ``s`` (0 at the bottom
    wall's inner edge, 1 at the top's) and unwrapped x [d_m].  It is cut at
    every strip boundary ``s = k / n_y`` (``0 <= k <= n_y``) and, with x-bins,
    at every bin boundary; each piece goes to the cell of its midpoint.

    Parameters
    ----------
    s_j, ds : ndarray, shape (n,)
        Start and extent of the branches in ``s``.
    x_j, dx : ndarray, shape (n,)
        Start and extent in x [d_m] (``dx`` the minimum image).
    grid : CellGrid
    tilt : float, optional
        Lees-Edwards geometry: the box tilt ``xy`` [d_m].  ``s`` is then periodic: a
        piece beyond ``s = 1`` (or below 0) goes to the cell it wraps into, shifted along
        x by the tilt.  None (walls): pieces outside the gap belong to no cell.

    Returns
    -------
    contact, cell, fraction : ndarray
        One entry per piece inside the gap: contact index, flat cell id and the
        fraction of the branch's length in that cell.  Per contact the fractions
        sum to 1 minus the part outside the gap (to 1 with a tilt).
    """
    n = len(s_j)
    cuts = [np.zeros(n), np.ones(n)]
    s_range = (0, grid.n_y) if tilt is None else (-np.inf, np.inf)
    cuts += _crossings(s_j * grid.n_y, ds * grid.n_y, *s_range)
    if grid.n_x > 1:
        width = grid.L_x / grid.n_x
        cuts += _crossings(x_j / width, dx / width, -np.inf, np.inf)
    t = np.sort(np.column_stack(cuts), axis=1)
    length = np.diff(t, axis=1)
    mid = 0.5 * (t[:, 1:] + t[:, :-1])
    s_mid = s_j[:, None] + mid * ds[:, None]
    x_mid = x_j[:, None] + mid * dx[:, None]
    if tilt is None:
        inside = (length > 0) & (s_mid >= 0.0) & (s_mid < 1.0)
    else:  # periodic in y: wrap each piece into the box
        wraps = np.floor(s_mid)
        s_mid, x_mid = s_mid - wraps, x_mid - wraps * tilt
        inside = length > 0
    contact = np.broadcast_to(np.arange(n)[:, None], length.shape)[inside]
    return contact, grid.assign(s_mid[inside], x_mid[inside]), length[inside]


def contact_virial(mech: ContactMechanics) -> np.ndarray:
    """The system's contact virial ``sum_c F_c,a d_c,b`` for :data:`COMPONENTS`.

    Returns
    -------
    ndarray, shape (4,) (5 in 3D, :func:`components`)
        [m_d d_m^2 / tau^2]; ``[yx]`` equals LAMMPS's ``pxy * vol`` (virial only).
    """
    return np.array(
        [mech.force[:, _AXES[a]] @ mech.d[:, _AXES[b]] for a, b in components(mech.dimension)]
    )


def cell_contact_virial(
    mech: ContactMechanics, s: np.ndarray, x: np.ndarray, grid: CellGrid
) -> np.ndarray:
    """Per cell, ``sum_c F_c,a d_c,b l_c`` over the branch pieces inside it.

    Parameters
    ----------
    mech : ContactMechanics
    s : ndarray, shape (n_atoms,)
        Normalised height of every atom in the frame.
    x : ndarray, shape (n_atoms,)
        x of every atom (wrapped) [d_m].
    grid : CellGrid

    Returns
    -------
    ndarray, shape (n_cells, 4)
        Columns in :data:`COMPONENTS` order [m_d d_m^2 / tau^2].
    """
    return virial_of_pieces(mech, branch_pieces(mech, s, x, grid), grid.n_cells)


def branch_pieces(
    mech: ContactMechanics,
    s: np.ndarray,
    x: np.ndarray,
    grid: CellGrid,
    lees_edwards: tuple[float, float] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`branch_cell_fractions` of a frame's contacts from the atoms' ``s`` and ``x``.

    ``lees_edwards = (L_y, tilt)`` of the frame in the Lees-Edwards geometry: each branch
    then runs from ``j`` along the minimum-image ``mech.d``, possibly across the periodic
    boundary in y.  None for the walls.
    """
    if lees_edwards is not None:
        L_y, tilt = lees_edwards
        return branch_cell_fractions(
            s[mech.j], mech.d[:, 1] / L_y, x[mech.j], mech.d[:, 0], grid, tilt
        )
    ds = s[mech.i] - s[mech.j]
    return branch_cell_fractions(s[mech.j], ds, x[mech.j], mech.d[:, 0], grid)


def virial_of_pieces(mech: ContactMechanics, pieces, n_cells: int) -> np.ndarray:
    """Per cell, ``sum_c F_c,a d_c,b l_c`` from :func:`branch_pieces` (shape (n_cells, 4), in 3D
    (n_cells, 5): :func:`components`)."""
    contact, cell, frac = pieces
    comps = components(mech.dimension)
    out = np.empty((n_cells, len(comps)))
    for k, (a, b) in enumerate(comps):
        fd = mech.force[:, _AXES[a]] * mech.d[:, _AXES[b]]
        out[:, k] = np.bincount(cell, weights=fd[contact] * frac, minlength=n_cells)
    return out


def kinetic_stress_sums(cell, mass, u, v, n_cells: int, w=None) -> np.ndarray:
    """Per cell, ``sum m u'_a u'_b`` over samples for :data:`COMPONENTS`.

    Parameters
    ----------
    cell : ndarray of int
        Cell of each sample.
    mass, u, v : ndarray
        Mass [m_d] and velocity about the cell's mean flow [d_m/tau].
    n_cells : int
    w : ndarray, optional
        3D runs: the z velocity about the cell's mean flow [d_m/tau]; the result then has
        the columns of :data:`COMPONENTS_3D`.

    Returns
    -------
    ndarray, shape (n_cells, 4) (5 in 3D)
        [m_d d_m^2 / tau^2] (the kinetic part is symmetric: ``xy == yx``).
    """
    comps = {"x": u, "y": v, "z": w}
    return np.column_stack(
        [
            np.bincount(cell, weights=mass * comps[a] * comps[b], minlength=n_cells)
            for a, b in components(2 if w is None else 3)
        ]
    )


#: Keys of :func:`wall_loads`: force of the flow on each wall per length [m_d / tau^2]
#: (per area in 3D [m_d / (d_m tau^2)]).
WALL_LOAD_KEYS = ("f_top_x", "f_top_y", "f_bottom_x", "f_bottom_y")


def no_wall_loads() -> dict[str, float]:
    """:data:`WALL_LOAD_KEYS` as NaN, for a geometry without walls (Lees-Edwards)."""
    return dict.fromkeys(WALL_LOAD_KEYS, np.nan)


def wall_loads(atoms: AtomFrame, mech: ContactMechanics) -> dict[str, float]:
    """Force of the flow disks on each wall per length of wall (per area ``L_x L_z`` in 3D).

    Returns
    -------
    dict
        :data:`WALL_LOAD_KEYS` [m_d d_m / tau^2 per d_m, per d_m^2 in 3D].  In a steady
        state ``(f_top_x, f_top_y) = (sigma_xy, sigma_yy) = -(f_bottom_x, f_bottom_y)``.
        The z components of a 3D run are not kept.
    """
    _, wall_row, force = force_on_flow(mech)
    wall_type = atoms.type[wall_row]
    wall_measure = atoms.L_x if mech.dimension == 2 else atoms.L_x * atoms.L_z
    out = {}
    for name, t in (("top", TYPE_TOP), ("bottom", TYPE_BOTTOM)):
        on_wall = -force[wall_type == t].sum(axis=0) / wall_measure
        out[f"f_{name}_x"], out[f"f_{name}_y"] = float(on_wall[0]), float(on_wall[1])
    return out


def pressure(sigma_xx, sigma_yy, sigma_zz=None):
    """Pressure, a mean of the normal stresses (compressive positive).

    2D: the in-plane ``P = (sigma_xx + sigma_yy) / 2`` [m_d / tau^2] (2D stress units).
    3D (``sigma_zz`` given): ``P = (sigma_xx + sigma_yy + sigma_zz) / 3`` [m_d / (d_m tau^2)].
    """
    if sigma_zz is None:
        return 0.5 * (np.asarray(sigma_xx, dtype=float) + np.asarray(sigma_yy, dtype=float))
    trace = (
        np.asarray(sigma_xx, dtype=float)
        + np.asarray(sigma_yy, dtype=float)
        + np.asarray(sigma_zz, dtype=float)
    )
    return trace / 3.0


def effective_friction(sigma_xy, sigma_yy):
    """``mu_eff = -sigma_xy / sigma_yy``: positive for the top wall moving towards +x.

    NaN where ``sigma_yy`` is not positive (no compressive load to rest on).
    """
    sigma_xy, sigma_yy = np.asarray(sigma_xy, dtype=float), np.asarray(sigma_yy, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(sigma_yy > 0, -sigma_xy / sigma_yy, np.nan)


def inertial_number(gamma_dot, P, rho_grain, d: float = 1.0):
    """``I = |gamma_dot| d / sqrt(P / rho_grain)`` (GDR MiDi), NaN where ``P <= 0``.

    Parameters
    ----------
    gamma_dot : float or ndarray
        Shear rate [1/tau].
    P : float or ndarray
        Pressure [m_d / tau^2].
    rho_grain : float or ndarray
        Areal density of the disks' material, mass over disk area [m_d / d_m^2]; in 3D
        mass over sphere volume [m_d / d_m^3].
    d : float
        Grain diameter [d_m]; the mean diameter, 1 in these units.
    """
    gamma_dot, P = np.asarray(gamma_dot, dtype=float), np.asarray(P, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(P > 0, np.abs(gamma_dot) * d / np.sqrt(P / rho_grain), np.nan)
