"""The mean flow of each cell and the velocities about it: what the kinetic temperature
``T_k`` and the fluctuation energies are measured in (the frame co-moving with the cell).

The mean velocity of a cell is mass-weighted (its centre-of-mass velocity), the mean spin
weighted by the inertia ``m d^2``; an empty cell's means are 0.  The 3D components (``vz``,
``omegax``, ``omegay`` of spheres) have functions of their own beside the 2D ones.
Velocities in d_m/tau, spins in 1/tau.
"""

from __future__ import annotations

import numpy as np


def _weighted_mean(cell, n_cells, weight, value):
    """Per cell: the ``weight``-weighted mean of ``value`` (0 for zero weight)."""
    sw = np.bincount(cell, weights=weight, minlength=n_cells)
    swv = np.bincount(cell, weights=weight * value, minlength=n_cells)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(sw > 0, swv / sw, 0.0)


def _deviation(cell, n_cells, weight, value):
    """Per sample: ``value`` minus the ``weight``-weighted mean of its cell (0 for zero weight)."""
    return value - _weighted_mean(cell, n_cells, weight, value)[cell]


def cell_mean_flow(
    cell, mass, radius, vx, vy, omegaz, *, n_cells: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The mean flow of every cell that :func:`comoving_velocities` subtracts.

    Returns
    -------
    Vx, Vy : ndarray, shape (n_cells,)
        Mass-weighted mean velocity [d_m/tau] (0 in empty cells).
    Omega : ndarray, shape (n_cells,)
        Mean spin weighted by the inertia ``m d^2`` [1/tau].
    """
    cell = np.asarray(cell, dtype=np.int64)
    mass = np.asarray(mass, dtype=float)
    inert = mass * np.square(2.0 * np.asarray(radius, dtype=float))  # m d^2
    return (
        _weighted_mean(cell, n_cells, mass, np.asarray(vx, dtype=float)),
        _weighted_mean(cell, n_cells, mass, np.asarray(vy, dtype=float)),
        _weighted_mean(cell, n_cells, inert, np.asarray(omegaz, dtype=float)),
    )


def cell_mean_flow_3d(
    cell, mass, radius, vz, omegax, omegay, *, n_cells: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The 3D components of :func:`cell_mean_flow`: the mass-weighted mean ``vz`` [d_m/tau] and
    the inertia-weighted (``m d^2``) mean spins about x and y [1/tau] of every cell (0 in
    empty cells).  Parameters as in :func:`comoving_velocities` (``vz``, ``omegax``,
    ``omegay`` per sample)."""
    cell = np.asarray(cell, dtype=np.int64)
    mass = np.asarray(mass, dtype=float)
    inert = mass * np.square(2.0 * np.asarray(radius, dtype=float))  # m d^2
    return (
        _weighted_mean(cell, n_cells, mass, np.asarray(vz, dtype=float)),
        _weighted_mean(cell, n_cells, inert, np.asarray(omegax, dtype=float)),
        _weighted_mean(cell, n_cells, inert, np.asarray(omegay, dtype=float)),
    )


def comoving_velocities_3d(
    cell, mass, radius, vz, omegax, omegay, *, n_cells: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The 3D components of :func:`comoving_velocities`: ``vz``, ``omegax`` and ``omegay``
    about their cell's means of :func:`cell_mean_flow_3d` [d_m/tau], [1/tau]."""
    cell = np.asarray(cell, dtype=np.int64)
    means = cell_mean_flow_3d(cell, mass, radius, vz, omegax, omegay, n_cells=n_cells)
    return tuple(
        np.asarray(value, dtype=float) - mean[cell]
        for value, mean in zip((vz, omegax, omegay), means)
    )


def weighted_deviation_sq(cell, n_cells, weight, value):
    """Per cell: ``sum w (value - mean_w)^2`` with the w-weighted cell mean (two passes)."""
    dev = _deviation(cell, n_cells, weight, value)
    return np.bincount(cell, weights=weight * dev * dev, minlength=n_cells)


def comoving_velocities(
    cell, mass, radius, vx, vy, omegaz, *, n_cells: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Velocities and spins relative to the cell-window mean, as in ``T_k``.

    Parameters
    ----------
    cell : ndarray of int, shape (n_samples,)
        Cell of each sample, in ``[0, n_cells)``.
    mass, radius : ndarray, shape (n_samples,)
        [m_d], [d_m].
    vx, vy : ndarray, shape (n_samples,)
        Velocity [d_m/tau].
    omegaz : ndarray, shape (n_samples,)
        Angular velocity [1/tau].
    n_cells : int
        Number of cells.

    Returns
    -------
    u, v : ndarray, shape (n_samples,)
        ``vx``, ``vy`` minus the cell's mass-weighted (centre-of-mass) mean [d_m/tau].
    w : ndarray, shape (n_samples,)
        ``omegaz`` minus the cell's mean weighted by the inertia ``m d^2`` [1/tau].
    """
    cell = np.asarray(cell, dtype=np.int64)
    Vx, Vy, Omega = cell_mean_flow(cell, mass, radius, vx, vy, omegaz, n_cells=n_cells)
    return (
        np.asarray(vx, dtype=float) - Vx[cell],
        np.asarray(vy, dtype=float) - Vy[cell],
        np.asarray(omegaz, dtype=float) - Omega[cell],
    )
