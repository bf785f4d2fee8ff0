"""Is ``U = A + B ln v`` a law of slow shearing, or does U level off?  One model comparison.

The paper states that at high nu and slow shearing U and T_g grow linearly in ln v.  The
alternative a plateau suggests is a line that levels off: ``y = a + b ln(max(v, v_b))``,
linear in ln v above a break speed ``v_b`` and flat below it (the rate-independent,
quasi-static level).  Both are fitted by weighted least squares to the per-speed seed means
``y`` with their errors (the larger of the seed-to-seed and the block error,
:mod:`analysis.study.thermo`), so chi^2 is -2 ln L of Gaussian errors:

* the single line's own goodness of fit (``p_line``, chi^2 with n - 2 dof);
* the likelihood ratio ``LR = chi^2_line - chi^2_broken`` of the nested pair: with ``v_b``
  fitted, LR is not chi^2 with 1 dof under the line (the break is not identified there), so
  its p-value comes from a parametric bootstrap: data drawn from the fitted single line
  with the measured errors, both models refitted (:data:`N_BOOTSTRAP`, fixed seed);
* AIC and BIC differences (broken minus line; negative favours the broken line);
* the slopes of two segments on **disjoint** speeds (the slower and the faster half).

References
----------
.. [1] H. Akaike, IEEE Trans. Autom. Control 19, 716 (1974); G. Schwarz, Ann. Stat. 6, 461
   (1978).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

#: Parametric-bootstrap samples of the likelihood ratio, and their seed.
N_BOOTSTRAP = 4000
BOOTSTRAP_SEED = 20030101
#: Fewest speeds for a comparison (the broken line has 3 parameters; one dof left).
MIN_SPEEDS = 4


@dataclass(frozen=True)
class WeightedLine:
    """``y = intercept + slope * x`` by weighted least squares (weights ``1/err^2``).

    Attributes
    ----------
    intercept, slope : float
    slope_err : float
        From the errors alone (the covariance is not rescaled by chi^2).
    chi2 : float
        ``sum ((y - fit) / err)^2``.
    n : int
    """

    intercept: float
    slope: float
    slope_err: float
    chi2: float
    n: int


def weighted_line(x, y, err) -> WeightedLine:
    """:class:`WeightedLine` of ``y`` on ``x`` (``numpy.polyfit`` with ``w = 1/err``,
    unscaled covariance)."""
    x, y, err = (np.asarray(a, dtype=float) for a in (x, y, err))
    if x.size < 2 or np.ptp(x) == 0:
        raise ValueError(f"a line needs at least two distinct x values, got {x.tolist()}")
    if x.size == 2:  # polyfit's covariance needs more points than parameters
        slope = (y[1] - y[0]) / (x[1] - x[0])
        return WeightedLine(
            float(y[0] - slope * x[0]),
            float(slope),
            float(np.hypot(*err) / abs(x[1] - x[0])),
            0.0,
            2,
        )
    (slope, intercept), cov = np.polyfit(x, y, 1, w=1.0 / err, cov="unscaled")
    chi2 = float(np.sum(((y - (intercept + slope * x)) / err) ** 2))
    return WeightedLine(float(intercept), float(slope), float(math.sqrt(cov[0, 0])), chi2, x.size)


#: Break points of the grid search (then refined for the data, not for the bootstrap).
N_GRID = 201


def _grid_chi2(grid, lnv, y, err) -> np.ndarray:
    """chi^2 of the weighted line in ``max(ln v, g)`` for every break ``g`` of ``grid``:
    the closed-form weighted least squares of all of them at once, shape (len(grid),)."""
    x = np.maximum(lnv[None, :], grid[:, None])
    w = 1.0 / np.square(err)
    sw, sx, sy = w.sum(), x @ w, (w * y).sum()
    sxx, sxy = (x * x) @ w, x @ (w * y)
    det = sw * sxx - sx * sx
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = (sw * sxy - sx * sy) / det
        intercept = (sy - slope * sx) / sw
    resid = y[None, :] - intercept[:, None] - slope[:, None] * x
    chi2 = (resid * resid) @ w
    return np.where(det > 1e-12 * sw * sxx, chi2, np.inf)


def _break_grid(lnv: np.ndarray) -> np.ndarray:
    """Breaks from the slowest speed to the second fastest (two points above the break)."""
    return np.linspace(float(lnv.min()), float(np.sort(lnv)[-2]), N_GRID)


def broken_line(lnv, y, err) -> tuple[float, WeightedLine]:
    """Best ``ln v_b`` of the line in ``max(ln v, ln v_b)`` and its fit: the grid
    (:func:`_grid_chi2`), then a bounded minimisation between the best point's neighbours."""
    lnv, y, err = (np.asarray(a, dtype=float) for a in (lnv, y, err))
    grid = _break_grid(lnv)
    chi = _grid_chi2(grid, lnv, y, err)
    k = int(np.argmin(chi))

    def chi2_at(g: float) -> float:
        return float(_grid_chi2(np.array([g]), lnv, y, err)[0])

    a, b = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
    res = optimize.minimize_scalar(chi2_at, bounds=(a, b), method="bounded")
    best = float(res.x) if res.fun < chi[k] else float(grid[k])
    return best, weighted_line(np.maximum(lnv, best), y, err)


def compare(v, y, err, n_boot: int = N_BOOTSTRAP, seed: int = BOOTSTRAP_SEED) -> dict:
    """The single ln v line against a line that levels off, on per-speed means.

    Parameters
    ----------
    v : array_like
        Speeds [d_m/tau], distinct, > 0.
    y, err : array_like
        Means (e.g. U or T_g) and their errors (seed scatter included), err > 0.
    n_boot : int
        Parametric-bootstrap samples for the likelihood ratio's p-value.

    Returns
    -------
    dict
        ``speeds``; the line's ``slope, slope_err, chi2_line, dof_line, p_line``; the broken
        line's ``v_break`` (NaN when the best break is the slowest speed: no flat part),
        ``slope_above_break, slope_above_break_err, chi2_broken, p_broken`` (n - 3 dof);
        ``lr`` and its bootstrap ``p_lr``; ``delta_aic, delta_bic`` (broken minus line);
        the disjoint segments' ``slow_slope, slow_slope_err, fast_slope, fast_slope_err``
        (slower and faster half of the speeds; the middle speed, for an odd number, in
        neither) and ``segments_sigma`` (their difference in standard errors).

    Raises
    ------
    ValueError
        With fewer than :data:`MIN_SPEEDS` speeds or a non-positive error.
    """
    v, y, err = (np.asarray(a, dtype=float) for a in (v, y, err))
    order = np.argsort(v)
    v, y, err = v[order], y[order], err[order]
    if v.size < MIN_SPEEDS:
        raise ValueError(f"a model comparison needs at least {MIN_SPEEDS} speeds, got {v.size}")
    if not np.all(err > 0):
        raise ValueError(f"errors must be > 0, got {err.tolist()}")
    lnv = np.log(v)
    n = v.size
    line = weighted_line(lnv, y, err)
    log_break, broken = broken_line(lnv, y, err)
    lr = max(line.chi2 - broken.chi2, 0.0)

    rng = np.random.default_rng(seed)
    fitted = line.intercept + line.slope * lnv
    grid = _break_grid(lnv)
    boot = np.empty(n_boot)
    for i in range(n_boot):  # the grid's best break (the refinement changes chi^2 by < 1e-3)
        y_star = fitted + err * rng.standard_normal(n)
        boot[i] = weighted_line(lnv, y_star, err).chi2 - _grid_chi2(grid, lnv, y_star, err).min()
    p_lr = (1.0 + np.count_nonzero(boot >= lr - 1e-12)) / (n_boot + 1.0)

    half = n // 2
    slow = weighted_line(lnv[:half], y[:half], err[:half])
    fast = weighted_line(lnv[n - half :], y[n - half :], err[n - half :])
    return {
        "speeds": n,
        "v_min": float(v[0]),
        "v_max": float(v[-1]),
        "slope": line.slope,
        "slope_err": line.slope_err,
        "chi2_line": line.chi2,
        "dof_line": n - 2,
        "p_line": float(stats.chi2.sf(line.chi2, n - 2)),
        "v_break": float(math.exp(log_break)) if log_break > lnv[0] + 1e-9 else math.nan,
        "slope_above_break": broken.slope,
        "slope_above_break_err": broken.slope_err,
        "chi2_broken": broken.chi2,
        "p_broken": float(stats.chi2.sf(broken.chi2, n - 3)),
        "lr": lr,
        "p_lr": float(p_lr),
        "delta_aic": broken.chi2 + 2 * 3 - (line.chi2 + 2 * 2),
        "delta_bic": broken.chi2 + 3 * math.log(n) - (line.chi2 + 2 * math.log(n)),
        "slow_speeds": f"{v[0]:g}-{v[half - 1]:g}",
        "slow_slope": slow.slope,
        "slow_slope_err": slow.slope_err,
        "fast_speeds": f"{v[n - half]:g}-{v[-1]:g}",
        "fast_slope": fast.slope,
        "fast_slope_err": fast.slope_err,
        "segments_sigma": (fast.slope - slow.slope) / math.hypot(slow.slope_err, fast.slope_err),
    }
