"""Shapes of the fluctuation distributions: tail exponents, flatness and Gamma shape, with errors.

The estimators work on what the one pass keeps of a run
(:class:`analysis.runpass.fluctuations.FluctuationHistograms`): histograms in fixed bins and the
power sums ``n, sum x, sum x^2, sum x^3, sum x^4``, both per *block* of consecutive
analysed windows.  Everything here is plain NumPy on those arrays, so it is tested on
synthetic samples of known shape.

Tail fit
    :func:`tail_fit` fits ``P(x) ~ exp(-c x^alpha)`` to the bins at or above a threshold
    ``x0`` by maximum likelihood: the counts of those bins are multinomial with cell
    probabilities ``int_bin exp(-c x^alpha) dx`` (Gauss-Legendre in each bin), normalised
    over the fitted bins only, so the binning, the threshold and the end of the bins
    (samples past the last edge are left out of the fit, not counted as a tail) bias
    nothing.  ``alpha = 2`` is a Gaussian tail, ``alpha = 1`` an exponential one; with
    ``alpha`` held at 1 the fit gives the decay rate ``beta = c`` of an exponential tail.
Moments
    :func:`flatness` ``<x^4>/<x^2>^2`` about zero (3 for a Gaussian; the velocity
    fluctuations are already about their local mean flow); :func:`gamma_shape`
    ``<x>^2 / var(x)``, the shape ``k`` of the Gamma distribution with the same mean and
    variance (``k = 3/2`` for the equilibrium kinetic energy of a disk with two
    translations and one rotation at one temperature, ``k = 1`` for the translations
    alone).
Errors
    :func:`block_bootstrap`: the blocks are resampled with replacement
    (:data:`N_BOOTSTRAP` times, fixed seed :data:`BOOTSTRAP_SEED`), the statistic is
    recomputed from the summed histograms and sums of each resample (scaled by that
    resample's own rms or mean), and the error is the standard deviation of the
    replicates.  Blocks of consecutive windows keep the correlation between neighbouring
    windows inside a block; with few blocks the error is itself uncertain (reported
    ``n_blocks``), with one block it is NaN.
"""

from __future__ import annotations

import math
import warnings
from typing import Callable

import numpy as np
from scipy import stats

#: Tails are fitted from this many rms (velocities) or means (forces) on.
TAIL_FROM = 1.0
#: Fewest samples in the fitted bins for a tail fit (fewer: NaN).
MIN_TAIL = 20
#: Range of the stretched-exponential exponent the fit searches.
ALPHA_RANGE = (0.2, 4.0)
#: Range of ``ln c`` the fit searches (``x`` in units of the rms or the mean).
LOG_C_RANGE = (-6.0, 6.0)
#: Gauss-Legendre nodes per bin in the binned likelihood.
N_NODES = 4
#: Bootstrap resamples of the blocks, and the seed of their generator (fixed, so the same
#: tables give the same errors).
N_BOOTSTRAP = 200
BOOTSTRAP_SEED = 2003
#: The equilibrium references of the scaled kinetic energy, per dimension: the Gamma shapes
#: (half the number of quadratic degrees of freedom) of all of them and of the translations
#: alone; disks have two translations and one rotation, spheres three and three.
EQUILIBRIUM_GAMMA_SHAPES = {2: (1.5, 1.0), 3: (3.0, 1.5)}
GAMMA_SHAPE_DISK, GAMMA_SHAPE_TRANSLATION = EQUILIBRIUM_GAMMA_SHAPES[2]
#: Tail exponent and flatness of a Gaussian.
GAUSSIAN_ALPHA, GAUSSIAN_FLATNESS = 2.0, 3.0
#: The velocity fluctuation components (names in the tables) and their labels.
VELOCITY_COMPONENTS = {"u": "u'_x", "v": "u'_y"}


#: Names of the entries of :func:`power_sums` (the columns of the per-run moments table).
SUM_COLUMNS = ("n", "s1", "s2", "s3", "s4")


def power_sums(values) -> np.ndarray:
    """``[n, sum x, sum x^2, sum x^3, sum x^4]`` of a batch of values (adds up over batches)."""
    v = np.asarray(values, dtype=float).ravel()
    v2 = v * v
    return np.array([v.size, v.sum(), v2.sum(), (v2 * v).sum(), (v2 * v2).sum()])


def mean(sums) -> float:
    """``<x>`` from :func:`power_sums`."""
    return sums[1] / sums[0] if sums[0] else np.nan


def rms(sums) -> float:
    """``sqrt(<x^2>)`` from :func:`power_sums`."""
    return math.sqrt(sums[2] / sums[0]) if sums[0] else np.nan


def flatness(sums) -> float:
    """``<x^4> / <x^2>^2`` about zero from :func:`power_sums` (3 for a centred Gaussian)."""
    n, s2, s4 = sums[0], sums[2], sums[4]
    return (s4 / n) / (s2 / n) ** 2 if n and s2 > 0 else np.nan


def gamma_shape(sums) -> float:
    """``<x>^2 / var(x)`` from :func:`power_sums`: the shape of the moment-matched Gamma."""
    n = sums[0]
    if not n:
        return np.nan
    m = sums[1] / n
    var = sums[2] / n - m * m
    return m * m / var if var > 0 else np.nan


def gamma_pdf(x, shape: float) -> np.ndarray:
    """Gamma density of unit mean and shape ``k``: ``k^k x^(k-1) exp(-k x) / Gamma(k)``."""
    return stats.gamma.pdf(np.asarray(x, dtype=float), shape, scale=1.0 / shape)


def gaussian_pdf(x) -> np.ndarray:
    """Unit Gaussian density."""
    return stats.norm.pdf(np.asarray(x, dtype=float))


def fold(edges, counts) -> tuple[np.ndarray, np.ndarray]:
    """A histogram in bins symmetric about 0 as one of ``|x|``.

    Parameters
    ----------
    edges : array_like, shape (2 m + 1,)
        Edges symmetric about 0 (``edges[k] = -edges[-1 - k]``).
    counts : array_like, shape (..., 2 m)

    Returns
    -------
    edges : ndarray, shape (m + 1,)
        ``0 .. edges[-1]``.
    counts : ndarray, shape (..., m)
        Counts of ``|x|``.
    """
    edges, counts = np.asarray(edges, dtype=float), np.asarray(counts)
    m = (len(edges) - 1) // 2
    if len(edges) != 2 * m + 1 or not np.allclose(edges, -edges[::-1], atol=1e-12 * edges[-1]):
        raise ValueError("fold needs an even number of bins symmetric about 0")
    return edges[m:], counts[..., m:] + counts[..., :m][..., ::-1]


def _logsumexp(a: np.ndarray) -> np.ndarray:
    """``ln sum exp(a)`` over the last axis of a finite array (a row of -inf gives NaN, where
    scipy gives -inf: the bins' integrals here are finite, their widths positive).

    The fits' inner loop: numpy alone, two passes (scipy's general ``logsumexp``, with its
    masks for infinities and its array-API dispatch, took three quarters of a fit's time).
    """
    top = a.max(axis=-1, keepdims=True)
    return np.log(np.exp(a - top).sum(axis=-1)) + top[..., 0]


def _log_bins(alpha, log_c, log_x, log_w) -> np.ndarray:
    """``ln int_bin exp(-c x^alpha) dx`` for parameters of shape (...,) -> (..., bins)."""
    z = np.exp(log_c[..., None, None] + alpha[..., None, None] * log_x)  # (..., bins, nodes)
    return _logsumexp(log_w - z)


def _log_likelihood(log_bin, n) -> np.ndarray:
    """Multinomial log-likelihood of counts ``n`` (R, bins) under ``log_bin`` (R, P, bins)."""
    return np.einsum("rpb,rb->rp", log_bin, n) - n.sum(axis=1)[:, None] * _logsumexp(log_bin)


#: The search: a coarse grid over :data:`ALPHA_RANGE` x :data:`LOG_C_RANGE` with these
#: steps, then grids of :data:`STENCIL` points per parameter around the best point, their
#: span shrunk by :data:`SHRINK` each time, :data:`REFINEMENTS` times.
COARSE_STEPS = (0.1, 0.25)
STENCIL, SHRINK, REFINEMENTS = 5, 0.6, 15


def tail_fit(edges, counts, x0: float = TAIL_FROM, alpha: float | None = None) -> dict:
    """Maximum-likelihood fit of ``P(x) ~ exp(-c x^alpha)`` to the bins at or above ``x0``.

    Parameters
    ----------
    edges : array_like, shape (n_bins + 1,)
        Increasing bin edges, ``x >= 0`` (fold a symmetric histogram first, :func:`fold`).
    counts : array_like, shape (n_bins,) or (n_sets, n_bins)
        Samples per bin, of one histogram or of several in the same bins (fitted each).
    x0 : float
        Bins whose lower edge is below ``x0`` are left out.
    alpha : float, optional
        Hold the exponent (1: exponential tail, ``c`` its decay rate); fitted if None.

    Returns
    -------
    dict
        ``alpha``, ``c``, ``n_tail`` (samples in the fitted bins), scalars for one
        histogram, arrays for several; NaN parameters where fewer than :data:`MIN_TAIL`
        samples or fewer than two occupied bins are left (three for a free exponent), or
        where the best exponent sits at an end of :data:`ALPHA_RANGE`.
    """
    edges = np.asarray(edges, dtype=float)
    single = np.ndim(counts) == 1
    counts = np.atleast_2d(np.asarray(counts, dtype=float))
    keep = edges[:-1] >= x0 * (1 - 1e-9)  # the scaled edges carry round-off
    lo, hi, n = edges[:-1][keep], edges[1:][keep], counts[:, keep]
    n_tail = n.sum(axis=1)
    free = alpha is None
    ok = (n_tail >= MIN_TAIL) & (np.count_nonzero(n, axis=1) >= (3 if free else 2))
    best = np.full((len(n), 2), np.nan)
    if ok.any():
        best[ok] = _maximise(lo, hi, n[ok], alpha)
    a_lo, a_hi = ALPHA_RANGE
    if free:  # a maximum at an end of the range is no fit
        best[~((best[:, 0] > a_lo) & (best[:, 0] < a_hi))] = np.nan
    out = {"alpha": best[:, 0], "c": np.exp(best[:, 1]), "n_tail": n_tail.astype(np.int64)}
    return {k: v[0].item() for k, v in out.items()} if single else out


def _maximise(lo, hi, n, alpha) -> np.ndarray:
    """``(alpha, ln c)`` of the largest likelihood of each row of ``n``: shape (R, 2)."""
    nodes, weights = np.polynomial.legendre.leggauss(N_NODES)
    half = 0.5 * (hi - lo)[:, None]
    log_x = np.log(0.5 * (hi + lo)[:, None] + half * nodes)
    log_w = np.log(half * weights)
    free = alpha is None
    a_lo, a_hi = ALPHA_RANGE if free else (alpha, alpha)
    c_lo, c_hi = LOG_C_RANGE
    a_step, c_step = COARSE_STEPS if free else (0.0, COARSE_STEPS[1])
    a_grid = np.arange(a_lo, a_hi + a_step / 2, a_step) if free else np.array([alpha])
    c_grid = np.arange(c_lo, c_hi + c_step / 2, c_step)
    grid = np.stack(np.meshgrid(a_grid, c_grid, indexing="ij"), -1).reshape(-1, 2)
    # the coarse grid is shared by every histogram: one table of bin integrals
    log_bin = _log_bins(grid[:, 0], grid[:, 1], log_x, log_w)
    ll = n @ log_bin.T - n.sum(axis=1)[:, None] * _logsumexp(log_bin)
    centre = grid[np.argmax(ll, axis=1)]  # (R, 2)
    offsets = np.linspace(-1.0, 1.0, STENCIL)
    stencil = np.stack(np.meshgrid(offsets if free else [0.0], offsets, indexing="ij"), -1)
    stencil = stencil.reshape(-1, 2)
    span = np.array([2 * a_step, 2 * c_step])
    for _ in range(REFINEMENTS):
        pts = centre[:, None, :] + stencil * span  # (R, P, 2)
        pts[..., 0] = np.clip(pts[..., 0], a_lo, a_hi)
        ll = _log_likelihood(_log_bins(pts[..., 0], pts[..., 1], log_x, log_w), n)
        centre = pts[np.arange(len(n)), np.argmax(ll, axis=1)]
        span = span * SHRINK
    return centre


def resample_weights(n_blocks: int, n_boot: int = N_BOOTSTRAP, seed: int = BOOTSTRAP_SEED):
    """How often each block is drawn in each bootstrap resample: shape (n_boot, n_blocks)."""
    rng = np.random.default_rng(seed)
    return rng.multinomial(n_blocks, np.full(n_blocks, 1.0 / n_blocks), size=n_boot).astype(float)


def _spread(reps: np.ndarray) -> np.ndarray:
    """Standard deviation over the resamples (axis 0) of the finite replicates (NaN with fewer
    than two, or none apart)."""
    finite = np.isfinite(reps).sum(axis=0)
    with warnings.catch_warnings():  # a statistic NaN in every resample: NaN, as said
        warnings.simplefilter("ignore", RuntimeWarning)
        spread = np.nanstd(reps, axis=0, ddof=1)
    # no spread at all (e.g. a fit that works in one combination of few blocks only) is no error
    return np.where((finite >= 2) & (spread > 0), spread, np.nan)


def block_bootstrap(
    statistic: Callable[..., np.ndarray], *per_block: np.ndarray, **resampling
) -> tuple[np.ndarray, np.ndarray]:
    """A statistic of blocked data, and its error from resampling the blocks.

    Parameters
    ----------
    statistic : callable
        ``statistic(*totals)`` -> value or array of values, ``totals`` the per-block
        arrays summed over (resampled) blocks.
    *per_block : ndarray, shape (n_blocks, ...)
        Additive per-block data (histogram counts, :func:`power_sums`).
    **resampling
        ``n_boot``, ``seed`` of :func:`resample_weights`.

    Returns
    -------
    value : ndarray
        The statistic of all blocks.
    error : ndarray
        Standard deviation of the statistic over the resamples (NaN with fewer than two
        blocks; resamples where the statistic is NaN are left out).
    """
    value = np.asarray(statistic(*(b.sum(axis=0) for b in per_block)), dtype=float)
    n_blocks = len(per_block[0])
    if n_blocks < 2:
        return value, np.full_like(value, np.nan)
    reps = np.array(
        [
            statistic(*(np.tensordot(w, b, axes=1) for b in per_block))
            for w in resample_weights(n_blocks, **resampling)
        ],
        dtype=float,
    )
    return value, _spread(reps)


def tail_bootstrap(
    edges, hists, sums, symmetric: bool, alpha: float | None = None, **resampling
) -> dict:
    """Tail fit of a run's scaled histogram, with its block-bootstrap error.

    The histogram is scaled by the run's rms (``symmetric``: velocities, then folded
    about 0) or mean (forces) and fitted from :data:`TAIL_FROM` on (:func:`tail_fit`).
    Every resample is fitted in the same scaled bins (the run's scale, so one table of
    bin integrals serves them all); its ``c`` is then put in the units of its own scale,
    ``c (scale_resample / scale_run)^alpha``, the exponent being scale free.

    Parameters
    ----------
    edges : array_like, shape (n_bins + 1,)
        Bin edges of the raw quantity.
    hists : ndarray, shape (n_blocks, n_bins)
        Counts per block.
    sums : ndarray, shape (n_blocks, 5)
        :func:`power_sums` per block.
    symmetric : bool
        Velocities (rms, folded) or forces (mean).
    alpha : float, optional
        Held exponent (1: exponential tail); fitted if None.
    **resampling
        ``n_boot``, ``seed`` of :func:`resample_weights`.

    Returns
    -------
    dict
        ``alpha, alpha_err, c, c_err, n_tail`` (errors NaN with fewer than two blocks).
    """
    hists, sums = np.asarray(hists, dtype=float), np.asarray(sums, dtype=float)
    scale_of = rms if symmetric else mean
    total = sums.sum(axis=0)
    scale = scale_of(total)
    nan = {"alpha": np.nan, "alpha_err": np.nan, "c": np.nan, "c_err": np.nan, "n_tail": 0}
    if not np.isfinite(scale) or scale <= 0:
        return nan
    weights = resample_weights(len(hists), **resampling) if len(hists) >= 2 else np.zeros((0, 1))
    counts = np.vstack([hists.sum(axis=0), weights @ hists])
    e = np.asarray(edges, dtype=float) / scale
    if symmetric:
        e, counts = fold(e, counts)
    fit = tail_fit(e, counts, alpha=alpha)
    a = fit["alpha"] if alpha is None else np.full(len(counts), float(alpha))
    ratio = np.array([1.0] + [scale_of(s) / scale for s in weights @ sums])
    c = fit["c"] * ratio**a
    return {
        "alpha": float(a[0]) if alpha is None else np.nan,
        "alpha_err": _spread(a[1:]).item() if alpha is None and len(a) > 2 else np.nan,
        "c": float(c[0]),
        "c_err": _spread(c[1:]).item() if len(c) > 2 else np.nan,
        "n_tail": int(fit["n_tail"][0]),
    }
