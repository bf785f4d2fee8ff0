"""The statistical inefficiency of a correlated series and the start of its stationary part.

* :func:`statistical_inefficiency` -- ``g`` of one series (Chodera et al. 2007).
* :func:`detect_equilibration` -- start of the stationary part (Chodera 2016).
* :func:`equilibration_strain` -- strain after which a series is stationary.

These are the estimators of ``pymbar.timeseries``, kept here because the equilibration scan
uses the full (``fast=False``) estimator on a few windows; a test checks them against pymbar.
Series are taken in the order given, which must be time order (window index): the
autocorrelation depends on it.

References
----------
.. [1] J. D. Chodera, W. C. Swope, J. W. Pitera, C. Seok and K. A. Dill, "Use of the
   weighted histogram analysis method for the analysis of simulated and parallel
   tempering simulations", J. Chem. Theory Comput. 3, 26 (2007).
.. [2] J. D. Chodera, "A simple method for automated equilibration detection in
   molecular simulations", J. Chem. Theory Comput. 12, 1799 (2016).
"""

from __future__ import annotations

import math

import numpy as np

from .drift_null import MIN_POINTS


def as_1d(x, name: str) -> np.ndarray:
    """``x`` as a 1-D float64 array (ValueError otherwise)."""
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    return arr


def require_finite(x: np.ndarray, name: str) -> None:
    # Dropping NaNs inside a time series would silently change the lags of the
    # autocorrelation, so the index-based functions refuse them instead.
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name} contains NaN or inf; drop those windows first")


def autocorrelation(x: np.ndarray) -> np.ndarray:
    """Normalised fluctuation autocorrelation ``C(t)``, ``t = 0 .. N-1``.

    ``C(t) = sum_i dx_i dx_{i+t} / ((N - t) sigma^2)`` with ``dx = x - mean(x)`` and
    the biased variance ``sigma^2 = mean(dx^2)``, so that ``C(0) = 1`` exactly (the
    normalisation of pymbar).  The caller guarantees ``sigma^2 > 0``.
    """
    n = x.size
    dx = x - x.mean()
    sigma2 = np.mean(dx * dx)
    # np.correlate(.., 'full')[n-1+t] = sum_i dx_i dx_{i+t}: O(N^2) in C, which is
    # plenty for tens to a few thousand windows.
    lagged = np.correlate(dx, dx, mode="full")[n - 1 :]
    return lagged / ((n - np.arange(n)) * sigma2)


def statistical_inefficiency(x, mintime: int = 3) -> float:
    """Statistical inefficiency ``g = 1 + 2 sum_t (1 - t/N) C(t)`` of a time series.

    The estimator of Chodera et al. (2007) [1]_, identical to
    ``pymbar.timeseries.statisticalInefficiency(x, fast=False, mintime=3)``: the
    normalised autocorrelation ``C(t)`` is summed over lags ``t = 1, 2, ...,
    N - 2`` and the sum stops at the first lag ``t > mintime`` with ``C(t) <= 0``
    (beyond that the estimate is dominated by noise).  Lags up to ``mintime`` are
    always included, as in pymbar.  ``N / g`` is the effective number of
    independent samples.

    Parameters
    ----------
    x : array_like, shape (N,)
        Time series in time order (any units; ``g`` is dimensionless).  Must be finite.
    mintime : int, optional
        Lags always summed before the first non-positive ``C(t)`` may stop the sum
        (pymbar's default, 3).  ``mintime=0`` stops at the very first ``C(t) <= 0``.

    Returns
    -------
    float
        ``g >= 1``; ``1.0`` for ``N < 3`` or a constant series.

    Raises
    ------
    ValueError
        If ``x`` is not one-dimensional or contains NaN/inf.
    """
    x = as_1d(x, "x")
    require_finite(x, "x")
    n = x.size
    # Nothing to correlate: too short, or no fluctuation at all (pymbar raises here;
    # for a steady-state test a constant series is simply uncorrelated).
    if n < 3 or np.ptp(x) == 0.0:
        return 1.0
    c = autocorrelation(x)
    lags = np.arange(1, n - 1)  # pymbar's loop: t = 1 .. N-2
    c_lag = c[1 : n - 1]
    stop = np.flatnonzero((c_lag <= 0.0) & (lags > mintime))
    last = stop[0] if stop.size else lags.size  # number of lags that are summed
    g = 1.0 + 2.0 * np.sum((1.0 - lags[:last] / n) * c_lag[:last])
    # A strongly anticorrelated short series can give g < 1; it is clamped (pymbar).
    return float(max(g, 1.0))


def detect_equilibration(x, mintime: int = 3) -> tuple[int, float, float]:
    """Start of the stationary part of a series by maximising the effective sample size.

    Chodera (2016) [2]_: for every candidate start ``t0 = 0 .. N-3`` compute
    ``g(t0) = statistical_inefficiency(x[t0:])`` and ``n_eff(t0) = (N - t0) /
    g(t0)``; the equilibrated part begins at the ``t0`` maximising ``n_eff`` (the
    first such ``t0`` on ties).  Discarding the transient lowers ``g`` more than it
    lowers ``N - t0``, until only stationary data remain.

    Same convention as ``pymbar.timeseries.detect_equilibration`` (``x[t0:]`` is
    the stationary part), with two deliberate differences: ``g`` uses the full
    (``fast=False``) estimator, and ``n_eff = (N - t0) / g`` rather than pymbar's
    ``(N - t0 + 1) / g``.  The last candidate is ``N - 3`` so that every tail has
    the 3 points :func:`statistical_inefficiency` needs.  A constant tail has
    ``g = 1`` (pymbar instead gives it ``n_eff = 1``).

    Parameters
    ----------
    x : array_like, shape (N,)
        Time series in time order, finite.
    mintime : int, optional
        Passed to :func:`statistical_inefficiency`.

    Returns
    -------
    t0 : int
        Index of the first stationary point.
    g : float
        Statistical inefficiency of ``x[t0:]``.
    n_eff : float
        ``(N - t0) / g``, effective number of independent samples in ``x[t0:]``.
        For ``N < 3`` the result is ``(0, 1.0, N)``.

    Raises
    ------
    ValueError
        If ``x`` is not one-dimensional or contains NaN/inf.
    """
    x = as_1d(x, "x")
    require_finite(x, "x")
    n = x.size
    if n < 3:
        return 0, 1.0, float(n)
    starts = np.arange(n - 2)  # t0 = 0 .. N-3
    g = np.array([statistical_inefficiency(x[t0:], mintime=mintime) for t0 in starts])
    n_eff = (n - starts) / g
    best = int(np.argmax(n_eff))  # argmax returns the first maximum on ties
    return best, float(g[best]), float(n_eff[best])


def finite_points(position, values, errors):
    """Arrays restricted to the entries where every given array is finite."""
    x = as_1d(position, "position")
    y = as_1d(values, "values")
    arrays = [x, y]
    if errors is not None:
        arrays.append(np.abs(as_1d(errors, "errors")))
    if any(a.size != x.size for a in arrays):
        raise ValueError(
            f"position, values (and errors) differ in length: {[a.size for a in arrays]}"
        )
    keep = np.logical_and.reduce([np.isfinite(a) for a in arrays])
    out = [a[keep] for a in arrays]
    return out[0], out[1], (out[2] if errors is not None else None)


def equilibration_strain(strain, values) -> float:
    """Strain after which ``values`` is stationary: ``strain[t0]`` of :func:`detect_equilibration`.

    Parameters
    ----------
    strain : array_like, shape (N,)
        Window-centre strain (dimensionless), in time order.
    values : array_like, shape (N,)
        Per-window values of one quantity, e.g. ``U`` [m_d (d_m/tau)^2].

    Returns
    -------
    float
        Strain at the first window of the stationary part; NaN when fewer than 3
        windows have finite strain and value (non-finite ones are dropped first,
        so ``t0`` indexes the remaining windows).
    """
    x, y, _ = finite_points(strain, values, None)
    if x.size < MIN_POINTS:
        return math.nan
    t0, _, _ = detect_equilibration(y)
    return float(x[t0])
