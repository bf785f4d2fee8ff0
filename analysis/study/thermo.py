"""Sweep thermodynamics at one volume fraction: U(T_g) fits, c_v and T_m.

Input: the system rows (:func:`analysis.runpass.summary.system_summary`) of the runs
of one shear-speed sweep at fixed nu.  Two fits give ``c_v = dU/dT_g``:

power law (the paper's Fig. 3)
    ``ln U = ln C + a ln T_g`` by ordinary least squares over the rows with
    ``U >= fit_min_U``; ``c_v = dU/dT_g = a C T_g^(a-1)`` evaluated at each
    row's measured ``T_g`` (the slope of the fitted curve, equal to
    ``a U_fit / T_g``).
slow shear (the paper's Fig. 3b inset)
    ``U = A + B ln v`` and ``T_g = C' + D ln v`` over the slowest
    ``slow_fraction`` of the speeds (at least two); ``c_v = B / D``, one value
    for those rows.

``T_m`` from the model relation ``dU/dT = dU^2 / T^2`` (paper eq. 5):

``"sqrt_ratio"`` (default)
    ``T_m = sqrt(dU2 / c_v)``, the solution of the relation for T.
``"printed"``
    ``T_m = sqrt(dU2) / c_v``, the form printed in the paper (it differs
    from the former unless ``c_v = 1``, and is not dimensionally an energy).

Which energy: the exponent ``a`` and the ln v slopes are those of the paper's
``U = E_kin + <E_e>``.  ``c_v`` for ``T_m`` is the slope of ``U_cv``, the mean of
the energy whose fluctuation ``dU2`` is (the pair chosen by the ``du2`` analysis
setting, see :mod:`analysis.frame.energies`), fitted in the same form.

Steady points: with ``steady_only`` the fits use only the speeds whose runs
all passed the stationarity test (:mod:`analysis.stats.stationarity`).

Seeds: runs at the same speed are averaged; each error is the larger of the
statistical error and the seed-to-seed standard error, and with several seeds
every fit is repeated seed by seed, so ``a``, the ln v slopes and ``T_m`` carry
packing-to-packing scatter as well.

Errors: a fit's parameter covariance is ``s^2 (X^T X)^-1`` with
``s^2 = RSS / (n - 2)`` (NaN for two points); the ``c_v`` error propagates
it with the row's ``T_g`` error, and the ``T_m`` error combines the ``c_v``
and block-average ``dU2`` errors in quadrature, as the paper's Fig. 4 error
bars do ("statistical uncertainty ... as well as ... least square fits").
Energies and temperatures are per particle in ``m_d (d_m/tau)^2``; speeds
in ``d_m/tau``.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..core.settings import DU2_DEFINITIONS, TM_FORMS, AnalysisSettings, resolve
from ..runpass.summary import block_average
from ..stats.fits import fit_log_speed, fit_power_law

#: Columns carried from the system rows into the sweep table (with ``_err``).
SWEEP_QUANTITIES = ("T_k", "T_e", "T_g", "U", "U_cv", "E_kin", "E_e_mean", "dU2")


def model_temperature(dU2, c_v, dU2_err=0.0, c_v_err=0.0, form: str = "sqrt_ratio"):
    """``T_m`` and its error from ``dU^2`` and ``c_v``.

    Parameters
    ----------
    dU2, c_v : array_like
        Energy variance [m_d^2 (d_m/tau)^4] and heat capacity (dimensionless).
    dU2_err, c_v_err : array_like
        Their standard errors, combined in quadrature (taken as independent).
    form : {"sqrt_ratio", "printed"}
        ``sqrt(dU2 / c_v)`` or ``sqrt(dU2) / c_v``.
    """
    dU2, c_v = np.asarray(dU2, dtype=float), np.asarray(c_v, dtype=float)
    r_u = np.nan_to_num(np.asarray(dU2_err, dtype=float) / dU2)
    r_c = np.nan_to_num(np.asarray(c_v_err, dtype=float) / np.abs(c_v))
    with np.errstate(invalid="ignore"):
        if form == "sqrt_ratio":
            tm = np.sqrt(dU2 / c_v)
            rel = 0.5 * np.hypot(r_u, r_c)
        elif form == "printed":
            tm = np.sqrt(dU2) / c_v
            rel = np.hypot(0.5 * r_u, r_c)
        else:
            raise ValueError(f"tm_form must be one of {TM_FORMS}, got {form!r}")
    return tm, np.abs(tm) * rel


def _seed_sem(values) -> float:
    """Standard error of the mean over seeds (NaN for fewer than two finite values): the
    same estimator as the block average over windows."""
    return float(block_average(values)[1])


def _larger(a, b):
    """Elementwise larger of two errors, ignoring a NaN on either side."""
    return np.fmax(np.asarray(a, dtype=float), np.asarray(b, dtype=float))


#: A run's realisation scatter over its block error: the error of a number from one seed is
#: its block error times this, a stated floor.  Measured (``robustness.seed_over_block``,
#: three seeds, 200 disks at nu = 0.86, v = 0.03-1): the seed-to-seed standard deviation is
#: 0.5-1.2 block errors with the viscous law and 1.5-8.7 with a tangential spring (medians
#: 0.83 and 1.8); at the slow end of the 2000-disk plateau mu_eff scatters by 3.7 (docs/
#: reproduction.md, *Robustness*).
SINGLE_SEED_INFLATION = 2.0


def seed_mean(values: pd.Series, errors: pd.Series) -> tuple[float, float, float, float]:
    """Mean of one quantity over the runs (seeds) of a point, and its error.

    Returns ``(mean, error, block_error, seed_error)``: the combined statistical error
    ``sqrt(sum err^2) / n`` (NaN errors count as 0), the seed-to-seed standard error of the
    mean ``std / sqrt(n)`` (NaN for one run), and the error: the larger of the two, or for a
    single run its block error times :data:`SINGLE_SEED_INFLATION`.
    """
    block = math.sqrt((errors.fillna(0.0) ** 2).sum()) / len(values)
    seed = _seed_sem(values)
    if len(values) == 1:
        error = float(SINGLE_SEED_INFLATION * block)
    else:
        error = float(_larger(block, seed))
    return values.mean(), error, block, seed


def _combine_runs(rows: pd.DataFrame) -> pd.DataFrame:
    """One row per speed: means over the runs (seeds) at that speed.

    A quantity's error is the larger of the combined statistical error
    ``sqrt(sum err^2) / n`` (``Q_block_err``) and the seed-to-seed standard error of the
    mean ``std / sqrt(n)`` (``Q_seed_err``), so packing-to-packing scatter is never hidden;
    ``Q_seed_over_block`` is their ratio.  A speed with one run has no seed-to-seed error:
    its error is the block error times :data:`SINGLE_SEED_INFLATION` (``n_runs`` says so).
    ``steady`` is True when every run at that speed passed the stationarity test
    (rows without a ``steady`` column count as steady).
    """
    quantities = [q for q in SWEEP_QUANTITIES if q in rows]

    def agg(g):
        steady = g["steady"].astype(bool) if "steady" in g else pd.Series(True, index=g.index)
        out = {
            "nu": g["nu"].mean(),
            "v_wall": g["v_wall"].iloc[0],
            "n_runs": len(g),
            "n_steady": int(steady.sum()),
            "steady": bool(steady.all()),
        }
        for q in quantities:
            out[q], out[q + "_err"], stat, seed = seed_mean(g[q], g[q + "_err"])
            out[q + "_block_err"] = stat
            out[q + "_seed_err"] = seed
            out[q + "_seed_over_block"] = seed / stat if stat > 0 else math.nan
        return pd.Series(out)

    sw = pd.DataFrame([agg(g) for _, g in rows.groupby("v_wall", sort=True)])
    if "U_cv" not in sw:  # tables without a separate c_v energy: the paper's U serves both
        sw["U_cv"], sw["U_cv_err"] = sw["U"], sw["U_err"]
    return sw


_NAN = float("nan")
_LNV_KEYS = ("A", "B", "B_err", "C_prime", "D", "D_err", "c_v_lnv", "c_v_lnv_err", "v_slow_max")


def _fit_sweep(
    sw: pd.DataFrame, use: np.ndarray, tm_form: str, fit_min_U: float, slow_fraction: float
) -> tuple[dict, dict]:
    """Fits over the rows ``use`` of a combined sweep; (new columns, summary).

    ``a`` is the exponent of the paper's ``U`` (Fig. 3); ``c_v = dU_cv/dT_g`` from
    the same power-law form fitted to ``U_cv``, the mean of the energy whose
    fluctuation is ``dU2``, so that ``T_m`` pairs them consistently.
    """
    n = len(sw)
    cols = {
        c: np.full(n, _NAN)
        for c in (
            "c_v",
            "c_v_err",
            "T_m",
            "T_m_err",
            "c_v_lnv",
            "c_v_lnv_err",
            "T_m_lnv",
            "T_m_lnv_err",
        )
    }
    summary = (
        {
            "a": _NAN,
            "a_err": _NAN,
            "C": _NAN,
            "ln_C_err": _NAN,
            "U_fit_min": _NAN,
            "U_fit_max": _NAN,
            "n_power": 0,
        }
        | dict.fromkeys(_LNV_KEYS, _NAN)
        | {"n_lnv": 0}
    )
    cols["in_power_fit"] = use & (sw["U"] >= fit_min_U).to_numpy() & (sw["U"] > 0).to_numpy()
    cols["in_lnv_fit"] = np.zeros(n, dtype=bool)
    fit = sw[use]
    try:
        pl = fit_power_law(fit["T_g"], fit["U"], fit_min_U)
        pl_cv = fit_power_law(fit["T_g"], fit["U_cv"], fit_min_U)
    except ValueError:
        return cols, summary  # fewer than two usable points: no fit, said by n_power = 0
    T_g, T_g_err = sw["T_g"].to_numpy(), sw["T_g_err"].to_numpy()
    cols["c_v"], cols["c_v_err"] = pl_cv.c_v(T_g, T_g_err)
    cols["T_m"], cols["T_m_err"] = model_temperature(
        sw["dU2"], cols["c_v"], sw["dU2_err"], cols["c_v_err"], tm_form
    )
    summary.update(
        {
            "a": pl.a,
            "a_err": pl.a_err,
            "C": pl.C,
            "ln_C_err": pl.ln_C_err,
            "U_fit_min": pl.U_min,
            "U_fit_max": pl.U_max,
            "n_power": pl.n,
        }
    )
    if len(np.unique(fit["v_wall"])) >= 2:
        lf = fit_log_speed(fit["v_wall"], fit["U"], fit["T_g"], slow_fraction)
        lf_cv = fit_log_speed(fit["v_wall"], fit["U_cv"], fit["T_g"], slow_fraction)
        slow = use & (sw["v_wall"] <= lf.v_max).to_numpy()
        cols["in_lnv_fit"] = slow
        cols["c_v_lnv"][slow], cols["c_v_lnv_err"][slow] = lf_cv.c_v, lf_cv.c_v_err
        cols["T_m_lnv"][slow], cols["T_m_lnv_err"][slow] = model_temperature(
            sw.loc[slow, "dU2"], lf_cv.c_v, sw.loc[slow, "dU2_err"], lf_cv.c_v_err, tm_form
        )
        summary.update(
            {
                "A": lf.U_fit.intercept,
                "B": lf.U_fit.slope,
                "B_err": lf.U_fit.slope_err,
                "C_prime": lf.T_g_fit.intercept,
                "D": lf.T_g_fit.slope,
                "D_err": lf.T_g_fit.slope_err,
                "c_v_lnv": lf_cv.c_v,
                "c_v_lnv_err": lf_cv.c_v_err,
                "v_slow_max": lf.v_max,
                "n_lnv": lf.U_fit.n,
            }
        )
    return cols, summary


def _steady_runs_where_any(rows: pd.DataFrame) -> pd.DataFrame:
    """The steady runs of every speed that has one; all runs of a speed that has none.

    So a speed enters the fits with the mean of its steady runs only (``steady``
    True, ``n_runs`` counting them), and a speed without any steady run stays in
    the table, flagged, with the mean of all its runs.
    """
    if "steady" not in rows:
        return rows
    steady = rows["steady"].astype(bool)
    any_steady = steady.groupby(rows["v_wall"]).transform("any")
    return rows[steady | ~any_steady]


#: Fit results whose error also gets the seed-to-seed scatter of per-seed fits.
_SEED_SPREAD = ("a", "B", "D", "c_v_lnv")


def sweep_table(
    system_rows: pd.DataFrame,
    tm_form: str = "sqrt_ratio",
    fit_min_U: float = 0.0,
    slow_fraction: float = 0.5,
    steady_only: bool = False,
) -> tuple[pd.DataFrame, dict]:
    """c_v and T_m for every speed of a sweep at one nu.

    Parameters
    ----------
    system_rows : DataFrame
        System rows (one per run) with ``nu, v_wall`` and ``Q, Q_err`` for
        :data:`SWEEP_QUANTITIES` (``U_cv`` optional: without it ``U`` serves for
        c_v too); several seeds per speed are averaged; ``steady`` and ``seed``
        are used when present.
    tm_form : {"sqrt_ratio", "printed"}
        Form of ``T_m`` (see the module docstring).
    fit_min_U : float
        Smallest U in the power-law fit [m_d (d_m/tau)^2].
    slow_fraction : float
        Fraction of the slowest fitted speeds in the ln v fits.
    steady_only : bool
        Fit only runs that passed the stationarity test: a speed with at least
        one steady run enters with the mean of its steady runs; a speed with none
        stays in the table (``steady`` False, ``in_power_fit`` False).

    Returns
    -------
    sweep : DataFrame
        One row per ``v_wall``: ``nu, v_wall, n_runs, n_steady, steady``, the
        quantities with ``_err``, ``in_power_fit``, ``c_v, c_v_err, T_m,
        T_m_err`` (power law), ``in_lnv_fit``, ``c_v_lnv, c_v_lnv_err, T_m_lnv,
        T_m_lnv_err`` (ln v fits; NaN outside the slow rows).
    summary : dict
        ``nu, n_speeds, n_seeds, tm_form, steady_only``, power law ``a, a_err,
        C, ln_C_err, U_fit_min, U_fit_max, n_power``; ln v fits ``A, B, B_err,
        C_prime, D, D_err, c_v_lnv, c_v_lnv_err, v_slow_max, n_lnv`` (NaN when
        fewer than two speeds can be fitted).  With several seeds, the same fits
        are made seed by seed: ``a_seed_err`` etc. are the standard errors of the
        mean of the per-seed results, and ``a_err``, ``B_err``, ``D_err`` and
        ``c_v_lnv_err`` are the larger of the fit error and that seed-to-seed
        error; so are the ``c_v_err`` and ``T_m_err`` columns (with
        ``c_v_seed_err``, ``T_m_seed_err``: the spread of the per-seed values).
    """
    if system_rows["nu"].round(6).nunique() != 1:
        raise ValueError(f"sweep_table expects one nu, got {sorted(system_rows['nu'].unique())}")
    if steady_only:
        system_rows = _steady_runs_where_any(system_rows)
    sw = _combine_runs(system_rows)
    sw["nu"] = float(system_rows["nu"].mean())  # one label per sweep, whatever runs each speed kept
    use = sw["steady"].to_numpy(dtype=bool) if steady_only else np.ones(len(sw), dtype=bool)
    cols, summary = _fit_sweep(sw, use, tm_form, fit_min_U, slow_fraction)
    for name, values in cols.items():
        sw[name] = values
    seeds = sorted(system_rows["seed"].unique()) if "seed" in system_rows else []
    summary = {
        "nu": float(sw["nu"].mean()),
        "n_speeds": len(sw),
        "n_seeds": max(1, len(seeds)),
        "tm_form": tm_form,
        "steady_only": bool(steady_only),
    } | summary
    if len(seeds) > 1:
        per_seed, by_speed = [], {"T_m": [], "c_v": []}
        for seed in seeds:
            one = _combine_runs(system_rows[system_rows["seed"] == seed])
            one_use = one["steady"].to_numpy(dtype=bool) if steady_only else np.ones(len(one), bool)
            c, smry = _fit_sweep(one, one_use, tm_form, fit_min_U, slow_fraction)
            per_seed.append(smry)
            for name, values in by_speed.items():
                values.append(pd.Series(c[name], index=one["v_wall"].to_numpy()))
        for key in _SEED_SPREAD:
            summary[f"{key}_seed_err"] = _seed_sem([s[key] for s in per_seed])
            err = "c_v_lnv_err" if key == "c_v_lnv" else f"{key}_err"
            summary[err] = float(_larger(summary[err], summary[f"{key}_seed_err"]))
        for name, values in by_speed.items():  # per speed: the spread of the per-seed values
            table = pd.concat(values, axis=1).reindex(sw["v_wall"].to_numpy())
            sw[f"{name}_seed_err"] = [_seed_sem(row) for row in table.to_numpy()]
            sw[f"{name}_err"] = _larger(sw[f"{name}_err"], sw[f"{name}_seed_err"])
    return sw.reset_index(drop=True), summary


def sweep_from_settings(
    system_rows: pd.DataFrame, settings: AnalysisSettings | dict | None = None
) -> tuple[pd.DataFrame, dict]:
    """:func:`sweep_table` configured from the analysis settings.

    ``tm_form``, ``fit_min_U`` and ``slow_fraction`` are taken from ``settings``.
    """
    cfg = resolve(settings)
    return sweep_table(
        system_rows,
        tm_form=cfg.tm_form,
        fit_min_U=cfg.fit_min_U,
        slow_fraction=cfg.slow_fraction,
        steady_only=cfg.steady_only,
    )


def with_du2(system_rows: pd.DataFrame, du2: str) -> pd.DataFrame:
    """The system rows with ``dU2`` and ``U_cv`` (and errors) taken from definition ``du2``.

    The rows carry every definition (``dU2_<du2>``, ``U_<du2>``); ``dU2`` and ``U_cv`` are
    the configured one, so this re-picks them without re-analysing a run.
    """
    return system_rows.assign(
        dU2=system_rows[f"dU2_{du2}"],
        dU2_err=system_rows[f"dU2_{du2}_err"],
        U_cv=system_rows[f"U_{du2}"],
        U_cv_err=system_rows[f"U_{du2}_err"],
    )


def model_temperature_by_du2(
    system_rows: pd.DataFrame, settings: AnalysisSettings | dict | None = None
) -> pd.DataFrame:
    """``T_m`` of one sweep for every δU² definition, each with its own U for c_v.

    Parameters
    ----------
    system_rows : DataFrame
        System rows of one nu, as for :func:`sweep_table`, with ``dU2_<d>, U_<d>`` (and
        ``_err``) for every ``d`` in :data:`analysis.core.settings.DU2_DEFINITIONS`.
    settings : AnalysisSettings or dict, optional
        As for :func:`sweep_from_settings` (its ``du2`` is ignored: all are computed).

    Returns
    -------
    DataFrame
        One row per ``v_wall``: ``T_m_<d>, T_m_<d>_err`` for each definition ``d``.
    """
    out = None
    for du2 in DU2_DEFINITIONS:
        sw, _ = sweep_from_settings(with_du2(system_rows, du2), settings)
        cols = sw[["v_wall", "T_m", "T_m_err"]].rename(
            columns={"T_m": f"T_m_{du2}", "T_m_err": f"T_m_{du2}_err"}
        )
        out = cols if out is None else out.merge(cols, on="v_wall", validate="one_to_one")
    return out


def fit_summary_frame(summaries) -> pd.DataFrame:
    """Fit summaries (dicts from :func:`sweep_table`, one per nu) as a table."""
    return pd.DataFrame([dict(s) for s in summaries])
