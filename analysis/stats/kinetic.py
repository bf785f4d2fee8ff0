"""Kinetic temperatures of the tracer species of a colour-field run.

Kinetic temperatures (:func:`kinetic_temperature_y`, :func:`translational_temperature`)
---------------------------------------------------------------------------------------
Along y, ``T_ER`` compares with ``T_k,s = <m (v_y - <v_y>)^2>`` over species ``s``.
The 2D translational temperature is ``(1/2) <m (u'^2 + v'^2)>``.  Both take fluctuating
velocities, e.g. from :func:`group_fluctuations` (minus the mean of the disk's colour
and species cell, which removes the colour drift ``c mu f``), or, for x in a shear,
from the co-moving velocities of :mod:`analysis.frame.energies`.  For a Langevin bath at
temperature ``T`` both are ``T``.
"""

from __future__ import annotations

import numpy as np


def group_fluctuations(velocity, mass, groups) -> np.ndarray:
    """Velocities minus the mass-weighted mean velocity of their group [d_m/tau].

    Parameters
    ----------
    velocity : array_like, shape (n,)
        One velocity component per sample [d_m/tau].
    mass : array_like, shape (n,)
        [m_d].
    groups : array_like, shape (n,)
        Group label per sample, e.g. the (colour, species) cell, so that a colour
        drift is removed; add the frame to remove each frame's own mean.

    Returns
    -------
    ndarray, shape (n,)
    """
    velocity = np.asarray(velocity, dtype=float)
    mass = np.asarray(mass, dtype=float)
    _, g = np.unique(np.asarray(groups), return_inverse=True)
    g = g.ravel()
    mean = np.bincount(g, mass * velocity) / np.bincount(g, mass)
    return velocity - mean[g]


def _per_species(values, species):
    if species is None:
        return float(np.mean(values))
    species = np.asarray(species)
    return {
        (s.item() if hasattr(s, "item") else s): float(np.mean(values[species == s]))
        for s in np.unique(species)
    }


def kinetic_temperature_y(mass, v_prime, species=None):
    """Kinetic temperature along y, ``T_k = <m v'^2>`` [m_d (d_m/tau)^2].

    Parameters
    ----------
    mass : array_like, shape (n,)
        [m_d].
    v_prime : array_like, shape (n,)
        Fluctuating y velocity ``v_y - <v_y>`` [d_m/tau] (:func:`group_fluctuations`).
    species : array_like, shape (n,), optional
        Species label per sample.

    Returns
    -------
    float or dict
        The mean over all samples, or ``{species: T_k,s}``.
    """
    mass = np.asarray(mass, dtype=float)
    v = np.asarray(v_prime, dtype=float)
    return _per_species(mass * v * v, species)


def translational_temperature(mass, u_prime, v_prime, species=None):
    """2D translational temperature ``(1/2) <m (u'^2 + v'^2)>`` [m_d (d_m/tau)^2].

    Parameters
    ----------
    mass : array_like, shape (n,)
        [m_d].
    u_prime, v_prime : array_like, shape (n,)
        Fluctuating x and y velocities [d_m/tau].
    species : array_like, shape (n,), optional
        Species label per sample.

    Returns
    -------
    float or dict
        The mean over all samples, or ``{species: T,s}``.
    """
    mass = np.asarray(mass, dtype=float)
    u = np.asarray(u_prime, dtype=float)
    v = np.asarray(v_prime, dtype=float)
    return _per_species(0.5 * mass * (u * u + v * v), species)
