"""Means with errors: over independent seeds, over the blocks of a time series, and the
agreement of two independent estimates (the linear-response test of the Einstein relation).

Linear response (:func:`linear_response`).  ``T_ER`` is only defined in linear
response, where ``mu`` does not depend on ``f``.  Two independent runs at ``f`` and
``2f`` give ``z = (mu_2 - mu_1) / sqrt(err_1^2 + err_2^2)``.  They agree when
``|z| <= sigma`` (default 2); otherwise a table writes "nonlinear" rather than a
``T_ER``.
The check is on ``mu`` alone.  ``D_y`` along the field can grow with ``f`` while ``mu``
is still linear: collisions between disks driven in opposite directions spread them
along the field.  Compare ``D`` at ``f`` and ``2f`` too before quoting ``T_ER`` at the
percent level.
"""

from __future__ import annotations

import math

import numpy as np

#: Default number of blocks of a series (of time origins, of frames) for the errors.
DEFAULT_BLOCKS = 10

#: Default agreement threshold of :func:`linear_response` [standard errors].
LINEAR_SIGMA = 2.0


def combine_seeds(values, errors=None) -> tuple[float, float]:
    """Mean over independent seeds and its standard error.

    Parameters
    ----------
    values : array_like, shape (n,)
        One estimate per seed (any units); NaNs (unresolved seeds) are left out.
    errors : array_like, shape (n,), optional
        Their own (block) errors: a single seed's error, and the floor of the error of
        several.

    Returns
    -------
    (mean, error) : tuple of float
        Mean over the seeds and ``s / sqrt(n)`` with the sample standard deviation
        ``s`` (``ddof = 1``), or, where larger, the error the seeds' own errors give the
        mean, ``sqrt(sum err_i^2) / n``: with two or three seeds ``s`` is itself uncertain
        by 50-70 % and can come out far below the scatter each run shows; NaN if no seed
        is finite.
    """
    values = np.asarray(values, dtype=float)
    ok = np.isfinite(values)
    n = int(ok.sum())
    if n == 0:
        return math.nan, math.nan
    mean = float(values[ok].mean())
    own = None if errors is None else np.asarray(errors, dtype=float)[ok]
    if n == 1:
        return mean, math.nan if own is None else float(own[0])
    err = float(values[ok].std(ddof=1) / math.sqrt(n))
    if own is not None and np.all(np.isfinite(own)):
        err = max(err, float(np.sqrt(np.sum(own**2)) / n))
    return mean, err


def linear_response(mu_1, err_1, mu_2, err_2, sigma: float = LINEAR_SIGMA) -> tuple[bool, float]:
    """Do the mobilities at ``f`` and ``2f`` agree (linear response)?

    Parameters
    ----------
    mu_1, err_1 : float
        Mobility at ``f`` and its standard error [tau/m_d].
    mu_2, err_2 : float
        Mobility at ``2f`` and its standard error [tau/m_d] (an independent run).
    sigma : float, optional
        Largest ``|z|`` that still agrees (default 2).

    Returns
    -------
    (agrees, z) : tuple of (bool, float)
        ``z = (mu_2 - mu_1) / sqrt(err_1^2 + err_2^2)``; ``agrees`` is ``|z| <= sigma``
        (False if ``z`` is NaN).
    """
    err = math.hypot(float(err_1), float(err_2))
    z = (float(mu_2) - float(mu_1)) / err if err > 0 else math.nan
    return bool(abs(z) <= sigma), z


def block_mean(x, n_blocks: int = DEFAULT_BLOCKS) -> tuple[float, float]:
    """Mean of a time series and its error from ``n_blocks`` consecutive blocks.

    Parameters
    ----------
    x : array_like, shape (n,)
        Values in time order (e.g. a per-frame ``T_k``; any units).
    n_blocks : int, optional
        Blocks (default 10); each should be longer than the correlation time.

    Returns
    -------
    (mean, error) : tuple of float
        The mean of the block means and their standard error ``s_B / sqrt(B)``.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < n_blocks or n_blocks < 2:
        raise ValueError(f"need a 1-D series of at least n_blocks >= 2 values, got {x.shape}")
    means = np.array([b.mean() for b in np.array_split(x, n_blocks)])
    return float(means.mean()), float(means.std(ddof=1) / math.sqrt(n_blocks))
