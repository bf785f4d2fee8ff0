"""The elastic part of a run's contact law: force and stored energy of a compression.

No granular pair style of LAMMPS returns an energy, so the elastic energy is rebuilt from
the compressions ``x = r_i + r_j - dist`` [d_m] of the contact dump and the radii of the
pair.  Two laws (``meta.json``'s ``contact_law``, :mod:`simulation.params`):

:class:`LinearSpring` (``hooke``)
    ``F = k_n x``, energy ``k_n x^2 / 2 = F x / 2`` per contact.
:class:`HertzSpring` (``hertz``)
    ``F = K x^(3/2)`` with ``K = (4/3) E* sqrt(R_eff)``, ``R_eff = r_i r_j / (r_i + r_j)``,
    energy ``(2/5) K x^(5/2) = (2/5) F x`` per contact.  A small fluctuation about a loaded
    compression ``x0`` is harmonic with the stiffness ``dF/dx = (3/2) K x0^(1/2)``.

Linear springs have a tangential spring only with ``tangential: spring`` (gran/hooke/history,
stiffness ``k_t``); the paper's viscous law (gran/hooke) has none.  gran/hooke/history's
tangential force on ``i`` is ``F_t = -(k_t xi + m_eff gamma_t u_t)`` (capped at ``mu F_n`` by
rescaling the stretch ``xi`` so that the same relation holds), ``u_t`` the tangential
velocity of ``i``'s contact point relative to ``j``'s.  The spring's part is then
``-k_t xi = F_t + m_eff gamma_t u_t``, and its energy ``|F_t + m_eff gamma_t u_t|^2 / (2 k_t)``
follows from the dumps (:meth:`LinearSpring.tangential_spring_force`): exactly for a contact
of two owned disks below the cap, since LAMMPS's pair/local evaluates ``F_t`` with the
end-of-step velocities the atom dump holds.  Two cases are off by the dashpot's change over
half a step, ``O(gamma_t dt)`` of its part (below 1 % of it at t_c/50): a contact across a
periodic boundary, whose ghost partner pair/local takes at its half-step velocity, and a
sliding contact, which pair/local caps again with the end-of-step velocities.

The Mindlin tangential spring of Hertz contacts (stiffness ``k_t a``, ``k_t = 8 G*``, contact
radius ``a = sqrt(R_eff x)``) stores about ``|F_t|^2 / (2 k_t a)``: an estimate, because the
dumped tangential force holds the tangential dashpot's part too (pair granular's damping is
not removed here), and because ``k_t a`` changed while the spring was stretched
(:meth:`HertzSpring.tangential_energy`).

Every law gives, per contact, a *pair factor* (the part of the stiffness set by the pair's
radii: none for linear springs, ``K`` for Hertz), so that energies and forces are
functions of ``x`` and that factor only.  Forces in ``m_d d_m/tau^2``, energies in
``m_d (d_m/tau)^2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Protocol

import numpy as np

from . import meta_schema


def hertz_prefactor(e_eff, r_eff):
    """``K`` of the Hertz law ``F = K x^(3/2)``: ``K = (4/3) E* sqrt(R_eff)``
    [m_d/(tau^2 d_m^(1/2))], for a contact modulus ``E*`` and effective radius ``R_eff``."""
    return 4.0 / 3.0 * e_eff * np.sqrt(r_eff)


class ContactLaw(Protocol):
    """What the analysis needs of a contact law (see the module docstring)."""

    #: ``hooke`` or ``hertz`` (``meta.json``'s ``contact_law``).
    name: str

    def pair_factor(self, r_i, r_j) -> np.ndarray | None:
        """Per-contact stiffness factor from the radii [d_m], or None if it is one constant."""

    def force(self, x, pair) -> np.ndarray:
        """Elastic normal force of compressions ``x`` [d_m] with their pair factors."""

    def energy(self, x, pair) -> np.ndarray:
        """Elastic energy stored in each contact."""

    def energy_sums(self, owner, x, pair, n: int) -> np.ndarray:
        """Sum over each owner ``0..n-1`` of the energy of its contacts (``np.bincount``)."""

    def total_energy(self, x, pair) -> float:
        """Energy stored in all the contacts."""

    def lever(self, radius, x) -> np.ndarray:
        """Arm [d_m] at which LAMMPS's pair style applies the tangential force to a disk of
        ``radius`` in a contact of compression ``x``: its torque is ``lever n x F_t``."""

    def tangential_spring_force(self, ft, force_t, slip, m_eff) -> np.ndarray:
        """Magnitude of the spring's part of each contact's tangential force, from the dumped
        magnitude ``ft`` (n,) and vector ``force_t`` (n, D), the contact points' tangential
        relative velocity ``slip`` (n, D) [d_m/tau] and the pair's effective mass ``m_eff``
        (n,) [m_d]."""

    def tangential_energy(self, ft, x, pair) -> np.ndarray:
        """Energy held by each contact's tangential spring, from the spring's force ``ft``
        (:meth:`tangential_spring_force`)."""


@dataclass(frozen=True)
class LinearSpring:
    """``F = k_n x`` (LAMMPS ``gran/hooke``); ``k_n`` [m_d/tau^2].

    ``k_t`` [m_d/tau^2]: the tangential spring of ``gran/hooke/history`` (``meta.json``'s
    ``tangential: spring``); NaN for the viscous tangential force, which stores nothing.
    ``gamma_t`` [1/tau]: the tangential dashpot's rate (``gamma_n / 2``, the pair style's
    NULL), which :meth:`tangential_spring_force` removes from the dumped force.
    """

    k_n: float
    k_t: float = math.nan
    gamma_t: float = 0.0
    name = "hooke"

    def pair_factor(self, r_i, r_j) -> None:
        """Linear springs have one stiffness for every pair."""
        return None

    def force(self, x, pair=None) -> np.ndarray:
        """``k_n x``."""
        return self.k_n * np.asarray(x, dtype=float)

    def energy(self, x, pair=None) -> np.ndarray:
        """``k_n x^2 / 2``."""
        x = np.asarray(x, dtype=float)
        return 0.5 * self.k_n * (x * x)

    def energy_sums(self, owner, x, pair, n: int) -> np.ndarray:
        """``(k_n/2) sum x^2`` per owner (the spring constant outside the sum)."""
        x = np.asarray(x, dtype=float)
        return 0.5 * self.k_n * np.bincount(owner, weights=x * x, minlength=n)

    def total_energy(self, x, pair=None) -> float:
        """``(k_n/2) sum x^2``."""
        x = np.asarray(x, dtype=float)
        return 0.5 * self.k_n * np.sum(x * x)

    def lever(self, radius, x) -> np.ndarray:
        """gran/hooke applies the tangential force at the disk's radius."""
        return np.asarray(radius, dtype=float)

    def tangential_spring_force(self, ft, force_t, slip, m_eff) -> np.ndarray:
        """``|F_t + m_eff gamma_t u_t| = k_t |xi|``: the dumped tangential force less its
        dashpot part (see the module docstring); zero for the viscous law, a dashpot alone."""
        force_t = np.asarray(force_t, dtype=float)
        if not math.isfinite(self.k_t):
            return np.zeros(len(force_t))
        spring = force_t + self.gamma_t * np.asarray(m_eff, dtype=float)[:, None] * slip
        return np.sqrt(np.einsum("ij,ij->i", spring, spring))

    def tangential_energy(self, ft, x, pair=None) -> np.ndarray:
        """``|F_s|^2 / (2 k_t)`` of the spring's force ``F_s`` (:meth:`tangential_spring_force`:
        exact); zero for gran/hooke's viscous force, a dashpot."""
        if not math.isfinite(self.k_t):
            return np.zeros(np.shape(ft))
        ft = np.asarray(ft, dtype=float)
        return ft * ft / (2.0 * self.k_t)


@dataclass(frozen=True)
class HertzSpring:
    """``F = K x^(3/2)``, ``K = (4/3) E* sqrt(R_eff)`` (LAMMPS ``hertz/material``).

    Attributes
    ----------
    e_eff : float
        Contact modulus ``E* = E / (2 (1 - nu^2))`` of two bodies of the disks' material
        [m_d/(tau^2 d_m)]; the frozen wall disks are of the same material.
    g_eff : float
        Shear modulus of the contact ``G* = E / (4 (2 - nu) (1 + nu))`` [m_d/(tau^2 d_m)]
        (the Mindlin stiffness is ``8 G* a``); NaN if unknown.
    """

    e_eff: float
    g_eff: float = math.nan
    name = "hertz"

    def pair_factor(self, r_i, r_j) -> np.ndarray:
        """``K = (4/3) E* sqrt(r_i r_j / (r_i + r_j))`` of each pair."""
        r_i, r_j = np.asarray(r_i, dtype=float), np.asarray(r_j, dtype=float)
        return hertz_prefactor(self.e_eff, r_i * r_j / (r_i + r_j))

    def force(self, x, pair) -> np.ndarray:
        """``K x^(3/2)``."""
        x = np.asarray(x, dtype=float)
        return pair * x * np.sqrt(x)

    def energy(self, x, pair) -> np.ndarray:
        """``(2/5) K x^(5/2)``.

        Raises
        ------
        ValueError
            Without the pair factors (``pair`` None): a Hertz energy depends on the radii.
        """
        if pair is None:
            raise ValueError("Hertz energies need each contact's pair factor K (pair_factor)")
        x = np.asarray(x, dtype=float)
        return 0.4 * pair * x * x * np.sqrt(x)

    def energy_sums(self, owner, x, pair, n: int) -> np.ndarray:
        """``(2/5) sum K x^(5/2)`` per owner."""
        return np.bincount(owner, weights=self.energy(x, pair), minlength=n)

    def total_energy(self, x, pair) -> float:
        """``(2/5) sum K x^(5/2)``."""
        return np.sum(self.energy(x, pair))

    def lever(self, radius, x) -> np.ndarray:
        """pair granular applies it at the centre of the overlap, ``r - x/2``."""
        return np.asarray(radius, dtype=float) - 0.5 * np.asarray(x, dtype=float)

    def tangential_spring_force(self, ft, force_t, slip, m_eff) -> np.ndarray:
        """``ft``: the dumped tangential force whole, dashpot part included (an estimate of
        the Mindlin spring's force, see the module docstring)."""
        return np.asarray(ft, dtype=float)

    def tangential_energy(self, ft, x, pair) -> np.ndarray:
        """``|F_t|^2 / (2 k_t a)`` with ``k_t = 8 G*`` and ``a = sqrt(R_eff x)`` (``sqrt(R_eff)``
        from the pair factor ``K``): an estimate (see the module docstring)."""
        ft, x = np.asarray(ft, dtype=float), np.asarray(x, dtype=float)
        a = 3.0 * pair / (4.0 * self.e_eff) * np.sqrt(np.maximum(x, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(a > 0, ft * ft / (16.0 * self.g_eff * a), 0.0)


def from_meta(meta: Mapping) -> ContactLaw:
    """The law of a run's ``meta.json`` (``contact_law``; runs recorded before the key
    existed are linear springs).

    Raises
    ------
    ValueError
        If the law is unknown, or its constants are missing or not positive.
    """
    law = str(meta_schema.default("contact_law", meta))
    if law == "hooke":
        k_n = float(meta["k_n"])
        if not k_n > 0:
            raise ValueError(f"k_n must be > 0, got {k_n}")
        if meta_schema.default("tangential", meta) != "spring":
            return LinearSpring(k_n)
        k_t, gamma_t = float(meta["k_t"]), float(meta["gamma_t"])
        if not (k_t > 0 and math.isfinite(k_t)):
            raise ValueError(f"k_t must be > 0, got {k_t}")
        if not (gamma_t >= 0 and math.isfinite(gamma_t)):
            raise ValueError(f"gamma_t must be >= 0, got {gamma_t}")
        return LinearSpring(k_n, k_t, gamma_t)
    if law == "hertz":
        e_eff = float(meta["E_eff"])
        if not (e_eff > 0 and math.isfinite(e_eff)):
            raise ValueError(f"E_eff must be > 0, got {e_eff}")
        return HertzSpring(e_eff, float(meta_schema.default("G_eff", meta)))
    raise ValueError(f"contact_law must be hooke or hertz, got {law!r}")


def as_law(law) -> ContactLaw:
    """``law`` itself, or :class:`LinearSpring` of it if it is a number (a ``k_n``
    [m_d/tau^2]): the energies of linear springs can be asked for with their constant."""
    if isinstance(law, (int, float, np.floating)):
        return LinearSpring(float(law))
    return law
