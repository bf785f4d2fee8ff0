"""Disks and spheres: what differs between a 2D and a 3D run, in one place.

A 2D run shears disks in the x-y plane (``meta.json`` without ``dimension``, or
``"dimension": 2``); a 3D run shears spheres in a box periodic in x and z, y the gradient
direction (``"dimension": 3``).  The grains are uniform bodies: a disk's moment of inertia
about its axis is ``m r^2 / 2``, a sphere's ``(2/5) m r^2``; their measure (area, volume) and
the cells' measure follow here too.  Lengths in ``d_m``, masses in ``m_d``.
"""

from __future__ import annotations

import numpy as np

#: Dimensions the analysis knows.
DIMENSIONS = (2, 3)
#: Moment of inertia of a uniform disk about its axis, ``I = INERTIA_DISK m r^2``.
INERTIA_DISK = 0.5
#: Moment of inertia of a uniform sphere about any axis, ``I = INERTIA_SPHERE m r^2``.
INERTIA_SPHERE = 0.4
#: Volume of a sphere of radius r over r^3.
SPHERE_VOLUME = 4.0 / 3.0 * np.pi


def check(dimension: int) -> int:
    """``dimension`` as an int, if it is 2 or 3.

    Raises
    ------
    ValueError
        For any other value.
    """
    if dimension not in DIMENSIONS:
        raise ValueError(f"dimension must be one of {DIMENSIONS}, got {dimension!r}")
    return int(dimension)


def inertia_factor(dimension: int) -> float:
    """``c`` in ``I = c m r^2`` of the run's grains: :data:`INERTIA_DISK` or
    :data:`INERTIA_SPHERE`."""
    return INERTIA_DISK if check(dimension) == 2 else INERTIA_SPHERE


def grain_measure(radius, dimension: int) -> np.ndarray:
    """Area ``pi r^2`` of disks [d_m^2] or volume ``(4/3) pi r^3`` of spheres [d_m^3]."""
    radius = np.asarray(radius, dtype=float)
    if check(dimension) == 2:
        return np.pi * radius**2
    return SPHERE_VOLUME * radius**3


def require_2d(dimension: int, what: str, reason: str) -> None:
    """Refuse a 3D run in a part of the analysis that is 2D only.

    Parameters
    ----------
    dimension : int
        The run's (``RunMeta.dimension``).
    what : str
        The refusing part, e.g. ``"analysis.stats.einstein"``.
    reason : str
        What is 2D about it, e.g. ``"the colour-field response is implemented for 2D runs
        only"``.

    Raises
    ------
    NotImplementedError
        If ``dimension`` is 3; the message names ``what``, the reason and the dimension.
    """
    if check(dimension) != 2:
        raise NotImplementedError(f"{what}: {reason} (meta dimension = {dimension})")
