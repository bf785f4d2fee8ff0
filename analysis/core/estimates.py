"""Order-of-magnitude estimates from the paper's introduction."""

from __future__ import annotations

import math

import numpy as np

from .dimension import grain_measure


def elastic_kinetic_ratio(P, E_y, rho, v, C: float = 1.0):
    """Ratio of elastic to kinetic energy per particle, ``R_E = C (P/E_y)^(2/3) (P / (rho v^2))``.

    For spheres of typical speed ``v`` under a contact force ``L = P A``
    (Hertz-Mindlin, elastic energy per contact ``~ L^(5/3)``), Kondic and
    Behringer's estimate.  Any consistent units; SI below.

    Parameters
    ----------
    P : float or array_like
        Pressure [Pa].
    E_y : float or array_like
        Young's modulus [Pa].
    rho : float or array_like
        Bulk (material) density [kg/m^3].
    v : float or array_like
        Typical particle speed [m/s].
    C : float
        O(1) constant depending on the Poisson ratio.

    Returns
    -------
    float or ndarray
        ``R_E`` (dimensionless).  The paper quotes ``0.3 <= R_E <= 4e2`` for
        photoelastic disks (E_y = 5 MPa, P = 160 Pa, rho = 1.2 g/cm^3) over
        ``6e-4 <= v <= 2e-2`` m/s.
    """
    P, E_y, rho, v = (np.asarray(a, dtype=float) for a in (P, E_y, rho, v))
    out = C * (P / E_y) ** (2.0 / 3.0) * (P / (rho * v * v))
    return out if out.ndim else float(out)


def elastic_kinetic_ratio_linear(P, k_n, m, v, d: float = 1.0, C: float = 1.0):
    """The linear-spring (gran/hooke) analogue of :func:`elastic_kinetic_ratio` in 2D.

    A disk of diameter ``d`` under the 2D pressure ``P`` (force per length)
    carries contact forces ``F ~ P d``; a linear spring stores
    ``F^2 / (2 k_n)`` per contact, a disk of mass ``m`` at the typical speed
    ``v`` carries ``m v^2 / 2``, so

    ``R_E = C (P d)^2 / (k_n m v^2) = C (P / k_n) (P d^2 / (m v^2))``.

    Hertz's ``(P/E_y)^(2/3)`` becomes ``P / k_n`` (the typical strain
    ``x/d``; ``k_n`` is the 2D modulus of a linear contact) because the
    spring force is linear in the overlap.

    Parameters
    ----------
    P : float or array_like
        Pressure [m_d / tau^2 in 2D: force per length].
    k_n : float
        Normal spring constant [m_d / tau^2].
    m : float
        Disk mass [m_d].
    v : float or array_like
        Typical speed [d_m / tau] (the wall speed in the tables).
    d : float
        Disk diameter [d_m].
    C : float
        O(1) constant.

    Returns
    -------
    float or ndarray
    """
    P, v = np.asarray(P, dtype=float), np.asarray(v, dtype=float)
    out = C * (P * d) ** 2 / (k_n * m * v * v)
    return out if out.ndim else float(out)


def elastic_kinetic_ratio_of_run(P, rho, v, meta, d: float = 1.0):
    """``R_E`` of a run with its own contact law, for the steady runs' tables.

    Hertz contacts: the paper's :func:`elastic_kinetic_ratio` with the run's Young's modulus,
    in 2D with ``P/(E_y d)`` for the strain ``(P/E_y)`` (a 2D pressure is a force per length);
    linear springs: :func:`elastic_kinetic_ratio_linear`.  ``C = 1`` in both.  In a 3D run
    (``meta.dimension``) the strain is ``P/E_y`` itself and the linear law's contact force
    scale is ``P d^2``: ``R_E = (P d^2)^2 / (k_n m v^2)`` with ``m = rho pi d^3 / 6``.

    Parameters
    ----------
    P : array_like
        Pressure [m_d/tau^2 in 2D, m_d/(d_m tau^2) in 3D].
    rho : array_like
        Areal density of the grains [m_d/d_m^2]; in 3D (``meta.dimension``) their density
        [m_d/d_m^3], the mass of the spheres' ``m`` of the linear law following from it.
    v : float
        Typical speed [d_m/tau] (the wall speed).
    meta : analysis.core.runmeta.RunMeta
        The run (its contact law; ``youngs_modulus`` for Hertz).
    d : float
        Disk diameter [d_m].
    """
    three_d = meta.dimension == 3
    if meta.contact.name == "hertz":
        # a 3D pressure is already a force per area: the strain is P / E_y
        stress = np.asarray(P, dtype=float) if three_d else np.asarray(P, dtype=float) / d
        return elastic_kinetic_ratio(stress, float(meta.raw["youngs_modulus"]), rho, v)
    if three_d:
        mass = rho * grain_measure(0.5 * d, 3)  # a sphere of diameter d
        # the contact force scale is P d^2 in 3D (P d in 2D): P d is passed as the "2D" P
        return elastic_kinetic_ratio_linear(
            np.asarray(P, dtype=float) * d, meta.contact.k_n, mass, v, d
        )
    mass = rho * (np.pi / 4.0 * d * d)  # a disk of diameter d
    return elastic_kinetic_ratio_linear(P, meta.contact.k_n, mass, v, d)


def power_law_fit(x, y) -> dict[str, float]:
    """The least-squares line ``ln y = ln A + b ln x`` over the points where both are positive
    and finite.

    Returns
    -------
    dict
        ``n`` (points used), ``slope_b`` and its standard error ``slope_b_err``,
        ``prefactor_A``, ``x_at_y_eq_1`` (``A^(-1/b)``, where the line crosses y = 1) and
        ``rms_scatter_decades`` (of ``log10 y`` about the line); NaN values with fewer than
        three points.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    out = {"n": int(ok.sum())}
    if ok.sum() < 3:
        keys = ("slope_b", "slope_b_err", "prefactor_A", "x_at_y_eq_1", "rms_scatter_decades")
        return out | dict.fromkeys(keys, math.nan)
    lx, ly = np.log(x[ok]), np.log(y[ok])
    (b, log_a), cov = np.polyfit(lx, ly, 1, cov=True)
    return out | {
        "slope_b": float(b),
        "slope_b_err": float(np.sqrt(cov[0, 0])),
        "prefactor_A": float(np.exp(log_a)),
        "x_at_y_eq_1": float(np.exp(-log_a / b)),
        "rms_scatter_decades": float(np.std(ly - (b * lx + log_a)) / np.log(10)),
    }
