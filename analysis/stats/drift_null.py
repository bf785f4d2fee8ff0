"""The null distribution of the drift test: critical values and power for short correlated series.

The drift test (:func:`analysis.stats.stationarity.drift_test`) fits a line to ``n`` per-window
values against strain and compares ``t = slope / se`` with a critical value.  Successive
windows of a shear run are correlated and their noise is skewed (per-particle energies are
Gamma distributed), and with ``n = 6-24`` windows neither the correlation nor the noise
can be estimated well from the run itself: an error inflated by the statistical inefficiency
of a few residuals is biased low, and such a test calls steady runs drifting in 6-28 % of
cases where a 3-sigma test should in 0.27 %.

So the reference distribution of ``t`` is not taken from the run but stated as a model and
computed once per ``n`` by Monte Carlo: stationary AR(1) noise ``x_i = phi x_(i-1) + e_i``
with the **largest** lag-1 correlation the test is calibrated for, ``phi = max_correlation``,
and the less favourable of Gaussian and centred exponential (Gamma, shape 1) innovations.
The size of a test with a fixed critical value grows with ``phi`` (the calibration benchmark,
``benchmarks/calibrate_drift.py``, shows it), so the test keeps its nominal false-positive rate
for every correlation up to the bound and is conservative below it.  Above the bound it is not
calibrated; a run's estimated lag-1 correlation (``window_correlation`` in system.csv) tells a
reader where that may be, and longer windows (``analysis.window_frames``) lower it.

The power is computed under the same model: the drift found with probability ``power``
(80 % by convention) at the test's level, in units of the median standard error of the
OLS slope, so that ``power_factor * (standard error of the run)`` is the detectable drift.

Same ``n``, ``max_correlation``, ``alpha`` and ``power``: same numbers (a fixed seed), cached
per process.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy import signal, stats

#: Monte Carlo series per (n, noise) behind each calibration: the 0.27 % tail holds about
#: 270 of them, so a critical value carries a Monte Carlo error of about 5 %.
N_SERIES = 100_000
#: Series simulated at once (memory: N_CHUNK * n floats).
N_CHUNK = 20_000
#: Steps of AR(1) burn-in before a series starts (phi^50 < 0.01 for phi <= 0.9).
BURN_IN = 50
#: Longest series calibrated by Monte Carlo; beyond it the large-n limit is used
#: (:func:`_asymptotic`).
MAX_MC_POINTS = 200
#: Fewest points of a line with a standard error (n - 2 >= 1 degrees of freedom).
MIN_POINTS = 3
#: Innovation distributions of the null model; the less favourable one sets each number.
NOISES = ("gaussian", "gamma")
#: Fixed seed of the Monte Carlo: the calibration is part of the method, not a random draw.
SEED = 20070101


@dataclass(frozen=True)
class DriftCalibration:
    """Critical value and power of the drift test for one number of points.

    Attributes
    ----------
    n : int
        Points (windows) of the line.
    max_correlation : float
        Lag-1 correlation of the null model (the bound the test is calibrated for).
    alpha : float
        Two-sided false-positive rate at the bound.
    critical_t : float
        ``|slope / se|`` above which a drift is significant (``se`` the OLS standard error).
    power : float
        Probability with which a drift of ``power_factor * se`` is detected.
    power_factor : float
        Detectable drift (found with probability ``power``) in units of the OLS standard
        error ``se`` of the run.
    """

    n: int
    max_correlation: float
    alpha: float
    critical_t: float
    power: float
    power_factor: float


def ar1_noise(n: int, phi: float, size: int, noise: str, rng: np.random.Generator) -> np.ndarray:
    """``size`` stationary AR(1) series of length ``n``, unit-variance innovations.

    Parameters
    ----------
    n, size : int
        Length and number of series.
    phi : float
        Lag-1 correlation, in [0, 1).
    noise : {"gaussian", "gamma"}
        Innovations: standard normal, or exponential (Gamma, shape 1) minus its mean 1
        (skewness 2, the per-particle kinetic energy of a 2D disk).
    rng : numpy.random.Generator

    Returns
    -------
    ndarray, shape (size, n)
    """
    if noise == "gaussian":
        e = rng.standard_normal((size, n + BURN_IN))
    elif noise == "gamma":
        e = rng.standard_exponential((size, n + BURN_IN)) - 1.0
    else:
        raise ValueError(f"noise must be one of {NOISES}, got {noise!r}")
    # x_i = phi x_(i-1) + e_i along each row, started at x_0 = e_0 (the burn-in forgets it)
    return signal.lfilter([1.0], [1.0, -phi], e, axis=1)[:, BURN_IN:]


def ols_slope_and_error(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """OLS slope of each row against ``0 .. n-1`` and its standard error ``sqrt(s^2 / S_xx)``.

    ``t = slope / se`` does not depend on the origin or unit of the regressor, so equally
    spaced window-centre strains give the same ``t`` as the indices.
    """
    n = values.shape[-1]
    dx = np.arange(n, dtype=float) - (n - 1) / 2.0
    sxx = float(dx @ dx)
    centred = values - values.mean(axis=-1, keepdims=True)
    slope = centred @ dx / sxx
    resid = centred - slope[..., None] * dx
    se = np.sqrt(np.sum(resid * resid, axis=-1) / (n - 2) / sxx)
    return slope, se


def _null_sample(n: int, phi: float, noise: str) -> tuple[np.ndarray, np.ndarray]:
    """Slopes and standard errors of :data:`N_SERIES` null series (slope in units of its
    true standard deviation)."""
    rng = np.random.default_rng([SEED, n, int(round(phi * 1e6)), NOISES.index(noise)])
    slopes, ses = [], []
    for start in range(0, N_SERIES, N_CHUNK):
        s, e = ols_slope_and_error(ar1_noise(n, phi, min(N_CHUNK, N_SERIES - start), noise, rng))
        slopes.append(s)
        ses.append(e)
    slope, se = np.concatenate(slopes), np.concatenate(ses)
    return slope, se


def _detectable(slope: np.ndarray, se: np.ndarray, critical: float, power: float) -> float:
    """Smallest true slope ``d`` with ``P(|slope + d| / se > critical) >= power``, over
    ``median(se)``: bisection (the rejection rate grows with ``d``)."""
    def rate(d: float) -> float:
        return float(np.mean(np.abs(slope + d) > critical * se))

    lo, hi = 0.0, float(np.std(slope))
    while rate(hi) < power:
        lo, hi = hi, 2.0 * hi
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if rate(mid) < power else (lo, mid)
    return hi / float(np.median(se))


def _asymptotic(n: int, phi: float, alpha: float, power: float) -> DriftCalibration:
    """Large-n limit: the OLS slope's variance is ``(1 + phi) / (1 - phi)`` times the
    independent one, and ``se`` converges, so ``t`` is Gaussian with that variance."""
    inflation = math.sqrt((1.0 + phi) / (1.0 - phi))
    z_alpha = stats.norm.isf(alpha / 2.0)
    critical = z_alpha * inflation
    return DriftCalibration(
        n, phi, alpha, critical, power, (z_alpha + stats.norm.ppf(power)) * inflation
    )


@lru_cache(maxsize=None)
def calibration(
    n: int, max_correlation: float, alpha: float, power: float = 0.8
) -> DriftCalibration:
    """Critical value and power factor of the drift test on ``n`` points.

    Parameters
    ----------
    n : int
        Points of the line, >= 3.
    max_correlation : float
        Largest lag-1 correlation of the windows the test is calibrated for, in [0, 0.99].
    alpha : float
        Two-sided false-positive rate at that correlation, in (0, 1).
    power : float, optional
        Detection probability of the reported detectable drift, in (alpha, 1).

    Returns
    -------
    DriftCalibration
        The larger critical value and power factor of the Gaussian and Gamma null models.

    Raises
    ------
    ValueError
        For ``n < 3`` or an argument out of range.
    """
    if n < MIN_POINTS:
        raise ValueError(f"a drift test needs at least {MIN_POINTS} points, got {n}")
    if not 0.0 <= max_correlation <= 0.99:
        raise ValueError(f"max_correlation must lie in [0, 0.99], got {max_correlation}")
    if not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must lie in (0, 1), got {alpha}")
    if not alpha < power < 1.0:
        raise ValueError(f"power must lie in (alpha, 1), got {power}")
    if n > MAX_MC_POINTS:
        return _asymptotic(n, max_correlation, alpha, power)
    samples = [_null_sample(n, max_correlation, noise) for noise in NOISES]
    critical = max(float(np.quantile(np.abs(s) / e, 1.0 - alpha)) for s, e in samples)
    factor = max(_detectable(s, e, critical, power) for s, e in samples)
    return DriftCalibration(n, max_correlation, alpha, critical, power, factor)


def alpha_of_sigma(sigma: float) -> float:
    """Two-sided false-positive rate of a ``sigma``-standard-error Gaussian test
    (0.0027 at 3)."""
    return float(2.0 * stats.norm.sf(sigma))
