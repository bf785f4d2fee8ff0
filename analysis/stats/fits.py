"""Least-squares fits with standard errors: a line, a power law in log-log, and the ln v law
over the slowest speeds (the paper's Fig. 3 and its inset).

A fit's parameter covariance is ``s^2 (X^T X)^-1`` with ``s^2 = RSS / (n - 2)`` (NaN for two
points).  Energies are per particle in ``m_d (d_m/tau)^2``; speeds in ``d_m/tau``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class LinearFit:
    """``y = intercept + slope * x`` by ordinary least squares.

    Attributes
    ----------
    intercept, slope : float
    cov : ndarray, shape (2, 2)
        Covariance of ``(intercept, slope)``; NaN for two points.
    n : int
        Points fitted.
    rss : float
        Residual sum of squares.
    """

    intercept: float
    slope: float
    cov: np.ndarray
    n: int
    rss: float

    @property
    def slope_err(self) -> float:
        """Standard error of the slope."""
        return float(math.sqrt(self.cov[1, 1]))

    @property
    def intercept_err(self) -> float:
        """Standard error of the intercept."""
        return float(math.sqrt(self.cov[0, 0]))


def linear_fit(x, y) -> LinearFit:
    """Ordinary least squares of ``y`` on ``x`` with standard errors.

    Raises
    ------
    ValueError
        With fewer than two points or all ``x`` equal.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size < 2 or np.ptp(x) == 0:
        raise ValueError(f"a line needs at least two distinct x values, got {x.tolist()}")
    X = np.column_stack([np.ones_like(x), x])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    resid = y - X @ coef
    rss = float(resid @ resid)
    s2 = rss / (x.size - 2) if x.size > 2 else np.nan
    cov = s2 * np.linalg.inv(X.T @ X)
    return LinearFit(float(coef[0]), float(coef[1]), cov, int(x.size), rss)


@dataclass
class PowerLawFit:
    """``U = C T_g^a`` fitted in log-log.

    Attributes
    ----------
    a, a_err : float
        Exponent and its standard error.
    C : float
        Prefactor [m_d (d_m/tau)^2]^(1-a).
    ln_C_err : float
        Standard error of ``ln C``.
    cov : ndarray, shape (2, 2)
        Covariance of ``(ln C, a)``.
    U_min, U_max : float
        Range of U fitted.
    n : int
        Rows fitted.
    """

    a: float
    a_err: float
    C: float
    ln_C_err: float
    cov: np.ndarray
    U_min: float
    U_max: float
    n: int

    def U(self, T_g):
        """Fitted ``U`` at ``T_g``."""
        return self.C * np.power(T_g, self.a)

    def c_v(self, T_g, T_g_err=0.0) -> tuple[np.ndarray, np.ndarray]:
        """``dU/dT_g = a C T_g^(a-1)`` and its error (fit covariance and ``T_g`` error).

        ``ln c_v = ln a + ln C + (a - 1) ln T_g``, so its gradient with respect
        to ``(ln C, a)`` is ``(1, 1/a + ln T_g)`` and with respect to ``ln T_g``
        is ``a - 1``.
        """
        T_g = np.asarray(T_g, dtype=float)
        cv = self.a * self.C * np.power(T_g, self.a - 1.0)
        g = np.stack([np.ones_like(T_g), 1.0 / self.a + np.log(T_g)])
        var_fit = np.einsum("i...,ij,j...->...", g, self.cov, g)
        rel_T = np.asarray(T_g_err, dtype=float) / T_g
        rel = np.sqrt(var_fit + ((self.a - 1.0) * np.nan_to_num(rel_T)) ** 2)
        return cv, np.abs(cv) * rel


def fit_power_law(T_g, U, U_min: float = 0.0) -> PowerLawFit:
    """Least-squares ``ln U = ln C + a ln T_g`` over points with ``U >= U_min``.

    Parameters
    ----------
    T_g, U : array_like
        System values of the sweep (positive).
    U_min : float
        Smallest U included (the paper fits ``U > 1`` at nu = 0.86).

    Raises
    ------
    ValueError
        If fewer than two positive points remain.
    """
    T_g, U = np.asarray(T_g, dtype=float), np.asarray(U, dtype=float)
    use = (U >= U_min) & (U > 0) & (T_g > 0) & np.isfinite(U) & np.isfinite(T_g)
    if use.sum() < 2:
        raise ValueError(
            f"power-law fit: {int(use.sum())} point(s) with U >= fit_min_U={U_min}; need 2"
        )
    f = linear_fit(np.log(T_g[use]), np.log(U[use]))
    return PowerLawFit(
        a=f.slope,
        a_err=f.slope_err,
        C=math.exp(f.intercept),
        ln_C_err=f.intercept_err,
        cov=f.cov,
        U_min=float(U[use].min()),
        U_max=float(U[use].max()),
        n=f.n,
    )


@dataclass
class LogSpeedFit:
    """``U = A + B ln v`` and ``T_g = C' + D ln v`` over the slowest speeds.

    Attributes
    ----------
    U_fit, T_g_fit : LinearFit
        The two fits (``slope`` = B and D).
    v_max : float
        Fastest speed included [d_m/tau].
    """

    U_fit: LinearFit
    T_g_fit: LinearFit
    v_max: float

    @property
    def c_v(self) -> float:
        """``B / D``."""
        return self.U_fit.slope / self.T_g_fit.slope

    @property
    def c_v_err(self) -> float:
        """Error of ``B/D`` from the two slope errors in quadrature."""
        return abs(self.c_v) * math.hypot(
            self.U_fit.slope_err / self.U_fit.slope, self.T_g_fit.slope_err / self.T_g_fit.slope
        )


def slow_speeds(v, slow_fraction: float) -> np.ndarray:
    """Mask of the slowest ``max(2, ceil(slow_fraction * n_speeds))`` distinct speeds."""
    v = np.asarray(v, dtype=float)
    speeds = np.unique(v)
    n = min(len(speeds), max(2, math.ceil(slow_fraction * len(speeds))))
    return v <= speeds[n - 1]


def fit_log_speed(v, U, T_g, slow_fraction: float = 0.5) -> LogSpeedFit:
    """Fit ``U`` and ``T_g`` linear in ``ln v`` over the slowest speeds."""
    v, U, T_g = (np.asarray(a, dtype=float) for a in (v, U, T_g))
    use = slow_speeds(v, slow_fraction)
    lv = np.log(v[use])
    return LogSpeedFit(linear_fit(lv, U[use]), linear_fit(lv, T_g[use]), float(v[use].max()))


def weighted_linear_fit(x, y, y_err) -> LinearFit:
    """Weighted least squares of ``y`` on ``x`` (weights ``1 / y_err^2``).

    The covariance is ``(X^T W X)^-1``, scaled by the reduced chi-square where that exceeds 1
    (scatter beyond the stated errors widens the errors; less than they allow does not narrow
    them).  ``rss`` is the chi-square.

    Raises
    ------
    ValueError
        With fewer than two points, all ``x`` equal, or an error that is not positive.
    """
    x, y, e = (np.asarray(a, dtype=float) for a in (x, y, y_err))
    if x.size < 2 or np.ptp(x) == 0:
        raise ValueError(f"a line needs at least two distinct x values, got {x.tolist()}")
    if not np.all(e > 0):
        raise ValueError(f"weighted fit: every error must be > 0, got {e.tolist()}")
    X = np.column_stack([np.ones_like(x), x])
    w = 1.0 / e**2
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    coef = cov @ (X.T @ (w * y))
    chi2 = float(np.sum(w * (y - X @ coef) ** 2))
    if x.size > 2:
        cov = cov * max(1.0, chi2 / (x.size - 2))
    return LinearFit(float(coef[0]), float(coef[1]), cov, int(x.size), chi2)
