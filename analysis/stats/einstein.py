"""Einstein-relation temperature: colour-field response and diffusion along the gradient.

Kondic and Behringer name the Einstein relation as an untried test of their
generalised temperature ("other possible tests of the generalization, as in sheared
foams").  This module turns the displacement blocks of a colour-field run
(:mod:`analysis.stats.displacements`, where the protocol and the units are set out) into
``T_ER = D_y / mu_y``; the kinetic temperatures it is compared with are in
:mod:`analysis.stats.kinetic`, the means over seeds and the linear-response test in
:mod:`analysis.stats.means`.  Everything is numpy in, numpy out.

Response, diffusion, temperature (:func:`einstein_estimate`)
------------------------------------------------------------
``chi(t) = (<dy>_+(t) - <dy>_-(t)) / (2 f)`` over the colour cells of the selection
(all species or one).  In the steady state ``chi = mu t`` at every lag: the drift is
steady.  ``MSD(t)`` is the drift-free MSD of the coloured disks of the selection.  The
long-time slopes give

``MSD ~ 2 D t + c``, ``chi ~ mu t + c'``, ``T_ER = D / mu``,

from unweighted least-squares lines over the same lags ``t_min <= t <= t_max``.  The
second estimator, ``T_slope``, is the least-squares slope of ``MSD`` against ``2 chi``
over those lags; it equals ``D/mu`` wherever both are straight lines.  The colour
response is the colour conductivity.  Its correlations between distinct disks cancel
to ``O(1/N)`` when the colours are split half and half, so ``mu`` is the
self-mobility that goes with the self-diffusion ``D``.

Fit range (:func:`fit_range`).  The MSD is ballistic (``~ t^2``) at short lags, and
caged (flatter than ``t``) in a dense packing.  Only its diffusive tail is fitted.  The
local log-log slope is ``alpha(t) = d ln MSD / d ln t`` (:func:`local_slope`: a
straight line through ``ln MSD`` against ``ln t`` over a factor 4 in ``t`` around each
lag, on the pooled MSD).  ``t_max`` is the largest lag held, or a value given.  ``t_min`` is the
smallest lag from which on *every* ``alpha`` up to ``t_max`` lies within ``slope_tol``
of 1 (default 0.1).  Asking for "from then on" rather than "first time" skips the point
where a ballistic MSD falls through ``alpha = 1`` on its way into a cage.  At least
``min_points`` lags (default 4) must remain, otherwise no estimate is made.  For an
exponential velocity memory ``alpha - 1 ~ tau_v / t``, so the default starts at about
``10 tau_v``.  The max lag of the accumulator caps ``t_max``.  Choose it as a fraction
of the run that leaves every block several origins: ``max_lag <= run / (B n)`` for
``n`` origins per block at the default spacing.  Alternatively a strain range
``gamma_min .. gamma_max`` of the user gives ``t = gamma / gamma_dot``
(:func:`strain_lag_range`).  The range is chosen once, on the pooled data, and kept for
every block.

Errors.  The origins are split into ``B`` consecutive blocks (default 10).  ``D`` and
``mu`` are the means of the blocks' own estimates.  Their errors are the standard error
of that mean, ``s_B / sqrt(B)``.  ``T_ER`` and ``T_slope`` are ratios, and a ratio of two
noisy block estimates is biased.  They are therefore computed from the block-mean
curves, and their errors come from the delete-one-block jackknife, which gives
``s_B / sqrt(B)`` for the linear ``D`` and ``mu``.  Where the mobility is not resolved,
``|mu| < 3 sigma_mu``, ``T_ER`` and ``T_slope`` are NaN and ``mobility_resolved`` is
False.  Independent seeds are combined by :func:`analysis.stats.means.combine_seeds` (mean
over seeds, standard error ``s / sqrt(n_seeds)``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .displacements import COLOURS, DisplacementBlocks

#: Default tolerance on the local log-log slope of the MSD (:func:`fit_range`).
DEFAULT_SLOPE_TOL = 0.1

#: Default ratio of the longest to the shortest lag of a :func:`local_slope` window.
LOCAL_SPAN = 4.0

#: Default fewest lags in a fit range (:func:`fit_range`).
MIN_FIT_POINTS = 4

#: The mobility counts as resolved when ``|mu| >= RESOLVE_SIGMA * sigma_mu``.
RESOLVE_SIGMA = 3.0


def local_slope(lag_time, msd, span: float = LOCAL_SPAN) -> np.ndarray:
    """Local log-log slope ``alpha(t) = d ln MSD / d ln t`` (dimensionless).

    At each lag ``t``, the least-squares slope of ``ln MSD`` against ``ln t`` over the
    lags in ``[t / sqrt(span), t sqrt(span)]`` (cut at the ends of the lags).  A window
    of a factor ``span`` rather than neighbouring lags keeps the noise of the long lags,
    where few independent origins remain, well below the tolerance of :func:`fit_range`.

    Parameters
    ----------
    lag_time : array_like, shape (L,)
        Lags [tau], increasing, > 0.
    msd : array_like, shape (L,)
        Mean-square displacement [d_m^2], > 0.
    span : float, optional
        Ratio of the largest to the smallest lag of each window (default 4).

    Returns
    -------
    ndarray, shape (L,)
        2 for ballistic, 1 for diffusive, below 1 for caged motion; NaN where the
        window holds a single lag.
    """
    log_t = np.log(np.asarray(lag_time, dtype=float))
    with np.errstate(divide="ignore", invalid="ignore"):
        log_m = np.log(np.asarray(msd, dtype=float))
    half = 0.5 * math.log(span)
    alpha = np.full(log_t.shape, np.nan)
    for k, centre in enumerate(log_t):
        w = np.abs(log_t - centre) <= half * (1.0 + 1e-12)
        if w.sum() >= 2:
            alpha[k] = _slope(log_t[w], log_m[w])
    return alpha


def fit_range(
    lag_time,
    msd,
    slope_tol: float = DEFAULT_SLOPE_TOL,
    t_max: float | None = None,
    min_points: int = MIN_FIT_POINTS,
    span: float = LOCAL_SPAN,
) -> tuple[float, float]:
    """The diffusive lags of an MSD: the fit range of :func:`einstein_estimate`.

    ``t_min`` is the smallest lag from which on every local slope
    (:func:`local_slope`) up to ``t_max`` lies within ``slope_tol`` of 1.

    Parameters
    ----------
    lag_time : array_like, shape (L,)
        Lags [tau], increasing.
    msd : array_like, shape (L,)
        Mean-square displacement [d_m^2] (the pooled one).
    slope_tol : float, optional
        Tolerance on ``|alpha - 1|`` (default 0.1).
    t_max : float, optional
        Largest lag fitted [tau] (default: the largest lag).
    min_points : int, optional
        Fewest lags a range must hold (default 4).
    span : float, optional
        Window of :func:`local_slope` (default 4).

    Returns
    -------
    (t_min, t_max) : tuple of float
        Lags [tau] bounding the range (both included), or ``(nan, nan)`` if no range
        of ``min_points`` lags qualifies.
    """
    lag_time = np.asarray(lag_time, dtype=float)
    if t_max is None:
        t_max = float(lag_time[-1])
    alpha = local_slope(lag_time, msd, span)
    inside = lag_time <= t_max
    good = np.abs(alpha - 1.0) <= slope_tol  # NaN compares False
    # walk down from t_max while the slope stays within tolerance
    idx = np.flatnonzero(inside)
    start = None
    for k in idx[::-1]:
        if not good[k]:
            break
        start = k
    if start is None or idx[-1] - start + 1 < min_points:
        return math.nan, math.nan
    return float(lag_time[start]), float(lag_time[idx[-1]])


def strain_lag_range(strain_min: float, strain_max: float, shear_rate: float):
    """A fit range given in strain: ``(gamma_min / gamma_dot, gamma_max / gamma_dot)``.

    Parameters
    ----------
    strain_min, strain_max : float
        Strains accumulated over a lag (dimensionless).
    shear_rate : float
        Shear rate ``gamma_dot`` [1/tau], > 0.

    Returns
    -------
    (t_min, t_max) : tuple of float
        Lags [tau], to pass as ``t_range`` to :func:`einstein_estimate`.
    """
    if not shear_rate > 0:
        raise ValueError(f"shear_rate must be > 0, got {shear_rate}")
    return strain_min / shear_rate, strain_max / shear_rate


def _slope(x, y) -> np.ndarray:
    """Least-squares slope of ``y`` against ``x`` along the last axis (broadcasting)."""
    dx = x - x.mean(axis=-1, keepdims=True)
    dy = y - y.mean(axis=-1, keepdims=True)
    return (dx * dy).sum(axis=-1) / (dx * dx).sum(axis=-1)


def _jackknife(stat, *curves) -> tuple[float, float]:
    """``stat`` of the block-mean curves and its delete-one-block jackknife error.

    ``curves`` are arrays of shape (B, L); ``stat`` maps their block means, each of
    shape (L,), to a float.  Returns ``(value, error)``; the error is NaN for ``B < 2``.
    """
    b = curves[0].shape[0]
    value = float(stat(*(c.mean(axis=0) for c in curves)))
    if b < 2:
        return value, math.nan
    totals = [c.sum(axis=0) for c in curves]
    reps = np.array(
        [stat(*((t - c[k]) / (b - 1) for t, c in zip(totals, curves))) for k in range(b)]
    )
    return value, float(math.sqrt((b - 1) / b * np.sum((reps - reps.mean()) ** 2)))


@dataclass(frozen=True)
class EinsteinEstimate:
    """The Einstein-relation estimators of one selection of disks.

    Attributes
    ----------
    D, D_err : float
        Diffusion coefficient along y and its standard error [d_m^2/tau].
    mu, mu_err : float
        Mobility along y and its standard error [tau/m_d].
    T_ER, T_ER_err : float
        ``D / mu`` and its jackknife error [m_d (d_m/tau)^2]; NaN if not resolved.
    T_slope, T_slope_err : float
        Slope of ``MSD`` against ``2 chi`` and its jackknife error [m_d (d_m/tau)^2].
    t_min, t_max : float
        The shortest and the longest lag fitted [tau] (the range bounds when fewer than two
        lags qualified; NaN if no range did).
    n_fit : int
        Lags in the fit range.
    n_blocks : int
        Blocks of the error analysis.
    mobility_resolved : bool
        ``|mu| >= resolve_sigma * mu_err``.
    flag : str
        Empty if all is well, else why ``T_ER`` is NaN ("no fit range", "too few
        blocks", "mobility not resolved").
    """

    D: float
    D_err: float
    mu: float
    mu_err: float
    T_ER: float
    T_ER_err: float
    T_slope: float
    T_slope_err: float
    t_min: float
    t_max: float
    n_fit: int
    n_blocks: int
    mobility_resolved: bool
    flag: str

    def as_dict(self) -> dict:
        """The fields as a plain dict (a table row)."""
        return asdict(self)


def einstein_estimate(
    blocks: DisplacementBlocks,
    force: float,
    species=None,
    *,
    t_range: tuple[float, float] | None = None,
    slope_tol: float = DEFAULT_SLOPE_TOL,
    t_max: float | None = None,
    min_points: int = MIN_FIT_POINTS,
    span: float = LOCAL_SPAN,
    resolve_sigma: float = RESOLVE_SIGMA,
) -> EinsteinEstimate:
    """``D_y``, ``mu_y``, ``T_ER = D_y/mu_y`` and ``T_slope`` with block errors.

    Parameters
    ----------
    blocks : DisplacementBlocks
        From :meth:`DisplacementAccumulator.results`.
    force : float
        Magnitude ``f`` of the colour force [m_d d_m/tau^2]; 0 for a field-free run, whose
        estimate has ``D`` only (``mu`` and the temperatures NaN, flag ``field-free``).
    species : optional
        Restrict to the coloured disks of this species (default: all coloured disks).
    t_range : (float, float), optional
        Fit range [tau] given by hand (e.g. :func:`strain_lag_range`); default: the rule
        of :func:`fit_range` on the pooled MSD.
    slope_tol, t_max, min_points, span
        Parameters of :func:`fit_range`.
    resolve_sigma : float, optional
        ``T_ER`` is NaN unless ``|mu| >= resolve_sigma * mu_err`` (default 3).

    Returns
    -------
    EinsteinEstimate
    """
    lag = blocks.lag_time
    msd = blocks.msd(species=species)
    field_free = force == 0.0  # a continuation without field: D only
    chi = blocks.chi(force if not field_free else 1.0, species=species)
    if t_range is None:
        pooled = blocks.pooled().msd(species=species)[0]
        t_range = fit_range(lag, pooled, slope_tol, t_max, min_points, span)
    t_min, t_hi = (float(t) for t in t_range)
    sel = (lag >= t_min) & (lag <= t_hi)
    n_fit = int(sel.sum())
    nan = math.nan
    if n_fit < 2:
        return EinsteinEstimate(
            *(nan,) * 8, t_min, t_hi, n_fit, blocks.n_blocks, False, "no fit range"
        )
    t = lag[sel]
    D, D_err = _jackknife(lambda m: _slope(t, m[sel]) / 2.0, msd)
    mu, mu_err = _jackknife(lambda c: _slope(t, c[sel]), chi)
    T_ER, T_ER_err = _jackknife(
        lambda m, c: _slope(t, m[sel]) / (2.0 * _slope(t, c[sel])), msd, chi
    )
    T_slope, T_slope_err = _jackknife(lambda m, c: _slope(2.0 * c[sel], m[sel]), msd, chi)
    flag = ""
    if blocks.n_blocks < 2:
        flag = "too few blocks"
    if field_free:  # no field, no mobility: the unperturbed diffusion alone
        mu = mu_err = nan
        flag = flag or "field-free"
    resolved = bool(abs(mu) >= resolve_sigma * mu_err) if not flag else False
    if not flag and not resolved:
        flag = "mobility not resolved"
    if flag:
        T_ER = T_ER_err = T_slope = T_slope_err = nan
    return EinsteinEstimate(
        D, D_err, mu, mu_err, T_ER, T_ER_err, T_slope, T_slope_err,
        float(t[0]), float(t[-1]), n_fit, blocks.n_blocks, resolved, flag,
    )  # fmt: skip


def einstein_by_species(blocks: DisplacementBlocks, force: float, **kwargs) -> dict:
    """:func:`einstein_estimate` for all coloured disks (key None) and for each species.

    Each species gets its own fit range unless ``t_range`` is given in ``kwargs``
    (the keywords of :func:`einstein_estimate`).

    Returns
    -------
    dict
        ``{None: EinsteinEstimate, species: EinsteinEstimate, ...}``.
    """
    out = {None: einstein_estimate(blocks, force, **kwargs)}
    for s in blocks.species:
        colours = set(blocks.cell_colour[blocks.cell_species == s].tolist())
        if set(COLOURS) <= colours:
            out[s.item() if hasattr(s, "item") else s] = einstein_estimate(
                blocks, force, s, **kwargs
            )
    return out
