"""Is the analysed part of a shear run a steady state, and how much strain does it need?

A run is analysed in consecutive time windows; each window gives one value per
system quantity (``U``, ``T_g``, ``E_e``, ``T_k``: positive energies in
``m_d (d_m/tau)^2``) and the strain at the window centre (dimensionless).
Successive windows are correlated (the windows are short compared with the
slowest relaxation of a dense packing), and a run has only 6-24 of them.

* :func:`drift_test` -- OLS slope of a quantity against strain, its ``t`` against a
  critical value calibrated for correlated, skewed windows (:mod:`analysis.stats.drift_null`),
  the relative drift over the analysed span and the drift found with 80 % probability.
* :func:`stationarity` -- the drift test for several quantities and a verdict.

The statistical inefficiency and the equilibration scan are in
:mod:`analysis.stats.equilibration`.

Series are taken in the order given, which must be time order (window index):
the autocorrelation depends on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import drift_null
from .equilibration import as_1d, autocorrelation, finite_points

#: Default quantities tested by :func:`stationarity`.
DEFAULT_QUANTITIES = ("U", "T_g", "E_e", "T_k")

#: Quantities whose detectable drift is the run's power (``detectable_drift``): the
#: paper's fits (U against T_g, c_v and T_m) use these two; E_e and T_k keep their own.
POWER_QUANTITIES = ("U", "T_g")

#: Fewest points for which a slope *and* its error are defined (n - 2 >= 1 dof).
MIN_POINTS = drift_null.MIN_POINTS

#: Significance of the drift test in Gaussian standard errors: its false-positive rate is
#: that of a two-sided 3-sigma test, 0.27 % (:data:`DEFAULT_ALPHA`).
DEFAULT_SIGMA = 3.0
#: Two-sided false-positive rate of the drift test, at the correlation bound.
DEFAULT_ALPHA = drift_null.alpha_of_sigma(DEFAULT_SIGMA)
#: Largest lag-1 correlation of successive windows the drift test is calibrated for: the
#: measured window series of the project's steady runs lie below it (docs/analysis.md,
#: *Calibration of the drift test*).
DEFAULT_MAX_CORRELATION = 0.5
#: Probability with which the reported detectable drift is found (the usual 80 %).
DEFAULT_POWER = 0.8


@dataclass(frozen=True)
class DriftResult:
    """Linear drift of a quantity against position (see :func:`drift_test`).

    Attributes
    ----------
    slope : float
        OLS slope ``d values / d position`` [units of values per unit position;
        energy per unit strain when position is strain].
    slope_err : float
        OLS standard error of ``slope`` (``sqrt(s^2 / S_xx)``, or the larger,
        error-propagated one when ``errors`` are given); the correlation of the windows
        is in the critical value, not in this error.
    t : float
        ``slope / slope_err``; ``0.0`` for a constant series, ``+-inf`` for an exact
        non-constant line.
    critical_t : float
        ``|t|`` above which the drift is significant at the test's level
        (:func:`analysis.stats.drift_null.calibration`).
    drift : float
        Relative drift over the span, ``slope * (max(position) - min(position)) /
        mean(values)`` (dimensionless; 0.3 = the quantity changes by 30 % of its
        mean across the analysed part).
    drift_err : float
        ``slope_err * span / |mean(values)|``.
    detectable : float
        Relative drift over the span that the test finds with the calibration's power
        (80 % by default): ``power_factor * drift_err``.
    correlation : float
        Lag-1 autocorrelation of the residuals, in input order (a diagnostic: from a few
        windows it is biased low; the test does not use it).
    n : int
        Number of finite points used.
    """

    slope: float
    slope_err: float
    t: float
    critical_t: float
    drift: float
    drift_err: float
    detectable: float
    correlation: float
    n: int

    @classmethod
    def undefined(cls, n: int) -> DriftResult:
        """All-NaN result for too few (or degenerate) points."""
        nan = math.nan
        return cls(nan, nan, nan, nan, nan, nan, nan, nan, int(n))

    def significant(self) -> bool:
        """True when ``|t|`` exceeds the critical value (False when undefined)."""
        return bool(abs(self.t) >= self.critical_t)


def _ratio(num: float, den: float) -> float:
    """``num / den`` with 0/0 -> 0 (no drift, no noise) and x/0 -> +-inf."""
    if den > 0.0:
        return num / den
    return 0.0 if num == 0.0 else math.copysign(math.inf, num)


def drift_test(
    position,
    values,
    errors=None,
    max_correlation: float = DEFAULT_MAX_CORRELATION,
    alpha: float = DEFAULT_ALPHA,
    power: float = DEFAULT_POWER,
) -> DriftResult:
    """Ordinary least-squares drift of ``values`` against ``position``, calibrated for
    correlated, skewed windows.

    Fits ``values = a + slope * position`` by OLS and forms ``t = slope / se`` with the
    OLS standard error ``se = sqrt(s^2 / S_xx)`` (``s^2`` = residual sum of squares /
    (n - 2), ``S_xx = sum (x - mean x)^2``).  Successive windows of a run are correlated,
    which spreads ``t`` far beyond a Student distribution; with 6-24 windows that
    correlation cannot be estimated from the run (an error inflated by the statistical
    inefficiency of a few residuals is biased low and flagged steady runs in 6-28 % of
    cases at "3 sigma").  So the critical value of ``|t|`` is that of a stated null model,
    stationary AR(1) windows with lag-1 correlation ``max_correlation`` and Gaussian or
    skewed (Gamma) noise, whichever is less favourable, at false-positive rate ``alpha``
    (:func:`analysis.stats.drift_null.calibration`; its calibration is in
    ``benchmarks/calibrate_drift.py``).  The test keeps that rate for any correlation up
    to the bound and is conservative below it.

    Parameters
    ----------
    position : array_like, shape (N,)
        Regressor, e.g. the strain at the window centres (dimensionless).  In time
        order, equally spaced for the calibration to hold exactly.
    values : array_like, shape (N,)
        Per-window values, e.g. ``U`` [m_d (d_m/tau)^2].
    errors : array_like, shape (N,), optional
        Standard errors of ``values`` (same units).  When given, the slope variance
        propagated from them, ``sum_i w_i^2 err_i^2`` with ``w_i = (x_i - mean x) /
        S_xx``, is used if it exceeds ``s^2 / S_xx`` (a conservative choice outside the
        calibration).  The slope itself stays unweighted OLS.
    max_correlation : float, optional
        Largest lag-1 correlation of the windows the test is calibrated for.
    alpha : float, optional
        Two-sided false-positive rate at that correlation.
    power : float, optional
        Detection probability of ``detectable``.

    Returns
    -------
    DriftResult
        Slope, its error, ``t``, the critical value, relative drift over the span, its
        error and the detectable drift, the residuals' lag-1 correlation and the number of
        points.  All NaN (with ``n`` set) when fewer than 3 finite points remain or the
        positions do not vary.

    Notes
    -----
    Entries where ``position``, ``values`` or ``errors`` is NaN or inf are ignored;
    the remaining points keep their order.  ``drift`` is NaN when ``mean(values) == 0``.
    """
    x, y, err = finite_points(position, values, errors)
    n = x.size
    if n < MIN_POINTS or np.ptp(x) == 0.0:
        return DriftResult.undefined(n)
    cal = drift_null.calibration(n, max_correlation, alpha, power)

    span = float(np.ptp(x))
    mean_y = float(np.mean(y))
    if np.ptp(y) == 0.0:
        # Exactly constant: zero slope and zero error; computed, the ratio would be
        # round-off over round-off.
        rel = 0.0 if mean_y != 0.0 else math.nan
        return DriftResult(0.0, 0.0, 0.0, cal.critical_t, rel, rel, rel, 0.0, n)

    dx = x - x.mean()
    sxx = float(np.sum(dx * dx))
    slope = float(np.sum(dx * (y - mean_y)) / sxx)
    residuals = y - (mean_y + slope * dx)
    var = float(np.sum(residuals * residuals)) / (n - 2) / sxx
    if err is not None:
        var = max(var, float(np.sum((dx / sxx) ** 2 * err * err)))
    slope_err = math.sqrt(var)

    drift = slope * span / mean_y if mean_y != 0.0 else math.nan
    drift_err = slope_err * span / abs(mean_y) if mean_y != 0.0 else math.nan
    return DriftResult(
        slope=slope,
        slope_err=slope_err,
        t=_ratio(slope, slope_err),
        critical_t=cal.critical_t,
        drift=drift,
        drift_err=drift_err,
        detectable=cal.power_factor * drift_err,
        correlation=lag1_correlation(residuals),
        n=n,
    )


def lag1_correlation(x) -> float:
    """Lag-1 autocorrelation ``C(1)`` of a series (:func:`autocorrelation`'s normalisation);
    NaN for fewer than 3 points or a constant series."""
    x = as_1d(x, "x")
    if x.size < 3 or np.ptp(x) == 0.0:
        return math.nan
    return float(autocorrelation(x)[1])


def _column(series, name: str) -> np.ndarray:
    """One column of a DataFrame or dict of arrays, as float64 (KeyError if absent)."""
    try:
        col = series[name]
    except KeyError:
        raise KeyError(f"stationarity: no column {name!r} in the series") from None
    return as_1d(col, name)


def stationarity(
    series,
    quantities=DEFAULT_QUANTITIES,
    position: str = "strain",
    sigma: float = DEFAULT_SIGMA,
    tolerance: float = 0.0,
    max_correlation: float = DEFAULT_MAX_CORRELATION,
    power: float = DEFAULT_POWER,
) -> dict:
    """Drift test of several quantities against strain, and a steady-state verdict.

    Each quantity gets :func:`drift_test` against ``series[position]`` at the false-positive
    rate of a two-sided ``sigma``-standard-error Gaussian test (0.27 % at 3), calibrated for
    windows correlated up to ``max_correlation``.  The part of the run given is called
    steady when no quantity drifts *relevantly*: for every quantity whose ``t`` is defined
    (not NaN), either the drift is not significant, ``|t| < critical_t``, or it is
    significant but small, ``|drift| <= tolerance`` (relative change over the analysed
    span); at least one quantity must be tested on at least 3 windows.  The second branch
    matters for long, precise runs, where a drift of a few per cent is significant but
    changes no conclusion drawn from a sweep over decades; ``tolerance = 0`` gives the
    pure significance test.

    Parameters
    ----------
    series : pandas.DataFrame or dict of array_like
        One row per window, in time order, e.g. :func:`analysis.runpass.summary.system_timeseries`.
        Must contain ``position`` and every name in ``quantities``.
    quantities : sequence of str, optional
        Columns to test (energies in m_d (d_m/tau)^2).
    position : str, optional
        Regressor column, by default the window-centre strain (dimensionless).
    sigma : float, optional
        Level of the test as a Gaussian number of standard errors, > 0.
    tolerance : float, optional
        Relative drift over the span accepted even when significant, >= 0.
    max_correlation : float, optional
        Correlation bound of the calibration (:func:`drift_test`).
    power : float, optional
        Detection probability of the detectable drifts.

    Returns
    -------
    dict
        ``steady`` (bool), ``n_windows_tested`` (int, the most windows any quantity's
        test used), ``drift_critical_t`` (the critical ``|t|`` on that many windows),
        ``window_correlation`` (lag-1 autocorrelation of U's residuals, a diagnostic), and
        for each quantity ``q``: ``drift_{q}`` (relative drift over the analysed span),
        ``drift_{q}_err`` and ``drift_{q}_t`` (floats, NaN when the test is undefined),
        ``drift_{q}_detectable`` (the power: the relative drift the test finds with
        probability ``power``), and ``detectable_drift``, the largest of those over the
        tested :data:`POWER_QUANTITIES` (a drift that size in U or T_g would be missed in
        at most 1 - ``power`` of runs; NaN when neither is tested).

    Raises
    ------
    KeyError
        If a column is missing.
    ValueError
        If ``sigma <= 0`` or ``tolerance < 0``.
    """
    if not sigma > 0:
        raise ValueError(f"sigma must be > 0, got {sigma}")
    if not tolerance >= 0:
        raise ValueError(f"tolerance must be >= 0, got {tolerance}")
    x = _column(series, position)
    alpha = drift_null.alpha_of_sigma(sigma)
    results = {
        q: drift_test(x, _column(series, q), None, max_correlation, alpha, power)
        for q in quantities
    }

    tested = [r for r in results.values() if not math.isnan(r.t)]
    n_tested = max((r.n for r in results.values()), default=0)
    # "False otherwise": nothing testable (too few windows) is not evidence of a steady state
    steady = (
        n_tested >= MIN_POINTS
        and bool(tested)
        and all(not r.significant() or abs(r.drift) <= tolerance for r in tested)
    )

    out: dict = {"steady": bool(steady), "n_windows_tested": int(n_tested)}
    out["drift_critical_t"] = (
        drift_null.calibration(n_tested, max_correlation, alpha, power).critical_t
        if n_tested >= MIN_POINTS
        else math.nan
    )
    first = results[quantities[0]] if quantities else DriftResult.undefined(0)
    out["window_correlation"] = float(first.correlation)
    for q, r in results.items():
        out[f"drift_{q}"] = float(r.drift)
        out[f"drift_{q}_err"] = float(r.drift_err)
        out[f"drift_{q}_t"] = float(r.t)
        out[f"drift_{q}_detectable"] = float(r.detectable)
    detectable = [
        r.detectable
        for q, r in results.items()
        if q in POWER_QUANTITIES and not math.isnan(r.detectable)
    ]
    out["detectable_drift"] = float(max(detectable)) if detectable else math.nan
    return out
