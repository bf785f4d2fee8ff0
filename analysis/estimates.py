"""Order-of-magnitude estimates from the paper's introduction."""

from __future__ import annotations

import numpy as np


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
