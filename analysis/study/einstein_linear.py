"""The Einstein-relation temperature in its linear regime: D field-free, mu from weak fields.

The Einstein relation pairs the *unperturbed* diffusion coefficient with the mobility of the
linear response, ``T_ER = D_0 / mu``.  A field strong enough to resolve the mobility in one
run also raises D (the two colours driven through each other spread along the field: at
nu = 0.86, v = 1 on 200 disks D_y doubles at 0.05-0.1 P d_m while the mobility stays
linear), so a temperature from one amplitude's own D is biased high, and a check of the
mobility alone does not see it.  Here, per volume fraction, speed and selection of disks:

* ``D_0``: the field-free continuation's D (seed mean, :func:`analysis.stats.means.combine_seeds`);
* ``mu``: the weighted mean of the seed-mean mobilities of the amplitudes at or below
  ``f_max`` (default :data:`F_MAX`, 0.02 P d_m), with its error;
* the linear-response criterion on **both**: the mobilities of the amplitudes agree with one
  value (``chi2_mu`` on n - 1 dof, ``p_mu``) and their D agree with ``D_0`` (``chi2_D`` on n
  dof, ``p_D``), over at least :data:`MIN_AMPLITUDES` amplitudes; ``linear`` when both
  p-values are at least :data:`analysis.stats.verdicts.REJECT`;
* ``T_ER = D_0 / mu`` and ``T_ER / (P d_m^2)`` with the field-free run's own pressure (a
  steady state's, not the source rung's).

Input: :func:`analysis.study.effective.response_runs`.  Units: D [d_m^2/tau], mu [tau/m_d],
temperatures [m_d (d_m/tau)^2], P [m_d/tau^2].
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import stats

from ..stats import means, verdicts
from .effective import seed_mean

#: Largest amplitude (in units of P d_m) counted as a weak field.
F_MAX = 0.02
#: Fewest weak amplitudes for the linear-response criterion.
MIN_AMPLITUDES = 3


def linear_regime(runs: pd.DataFrame, f_max: float = F_MAX) -> pd.DataFrame:
    """One row per nu, speed and species: ``D_0``, ``mu``, the criterion and ``T_ER``.

    Parameters
    ----------
    runs : DataFrame
        Per-run estimates (:func:`analysis.study.effective.response_runs`) with
        ``force_per_pressure`` 0 (the field-free continuation) and weak amplitudes.
    f_max : float
        Largest amplitude used [P d_m].

    Returns
    -------
    DataFrame
        ``nu, v_wall, species, n_seeds, amplitudes`` (the weak ones used), ``D_0, D_0_err``,
        ``mu, mu_err``, ``chi2_mu, p_mu, chi2_D, p_D``, ``status`` (``linear``,
        ``nonlinear mu``, ``nonlinear D``, ``too few amplitudes``, ``no field-free run``),
        ``T_ER, T_ER_err`` (NaN unless ``linear``), ``P, P_err`` (of the field-free runs) and
        ``T_ER_over_P`` with its error, the candidate temperatures ``T_k, T_g`` of the
        field-free runs.
    """
    if runs.empty:
        return pd.DataFrame()
    out = []
    keys = [runs["nu"].round(6), runs["v_wall"], runs["species"]]
    for (nu, v, species), grp in runs.groupby(keys, sort=True):
        free = grp[grp["force_per_pressure"] == 0.0]
        weak = grp[
            (grp["force_per_pressure"] > 0) & (grp["force_per_pressure"] <= f_max * (1 + 1e-9))
        ]
        amplitudes = sorted(weak["force_per_pressure"].unique())
        row = {"nu": nu, "v_wall": v, "species": species, "amplitudes": len(amplitudes)}
        row["n_seeds"] = int(free["seed"].nunique()) if not free.empty else 0
        nan = math.nan
        row |= dict.fromkeys(
            ("D_0", "D_0_err", "mu", "mu_err", "chi2_mu", "p_mu", "chi2_D", "p_D"), nan
        )
        if free.empty:
            row["status"] = "no field-free run"
        else:
            row["D_0"], row["D_0_err"] = seed_mean(free, "D")
            for q in ("P", "T_k", "T_g"):
                mean, err = means.combine_seeds(free[q])
                row[q], row[f"{q}_err"] = mean, err
        if amplitudes:
            mus = np.array(
                [seed_mean(weak[weak["force_per_pressure"] == f], "mu") for f in amplitudes]
            )
            Ds = np.array(
                [seed_mean(weak[weak["force_per_pressure"] == f], "D") for f in amplitudes]
            )
            w = 1.0 / mus[:, 1] ** 2
            row["mu"] = float(np.sum(w * mus[:, 0]) / np.sum(w))
            row["mu_err"] = float(1.0 / math.sqrt(np.sum(w)))
            row["chi2_mu"] = float(np.sum(w * (mus[:, 0] - row["mu"]) ** 2))
            row["p_mu"] = (
                float(stats.chi2.sf(row["chi2_mu"], len(amplitudes) - 1))
                if len(amplitudes) > 1
                else nan
            )
            if not free.empty:
                z = (Ds[:, 0] - row["D_0"]) / np.hypot(Ds[:, 1], row["D_0_err"])
                row["chi2_D"] = float(np.sum(z * z))
                row["p_D"] = float(stats.chi2.sf(row["chi2_D"], len(amplitudes)))
        if "status" not in row:
            if len(amplitudes) < MIN_AMPLITUDES:
                row["status"] = "too few amplitudes"
            elif row["p_mu"] < verdicts.REJECT:
                row["status"] = "nonlinear mu"
            elif row["p_D"] < verdicts.REJECT:
                row["status"] = "nonlinear D"
            else:
                row["status"] = "linear"
        linear = row["status"] == "linear"
        T = row["D_0"] / row["mu"] if linear and row["mu"] else nan
        T_err = (
            abs(T) * math.hypot(row["D_0_err"] / row["D_0"], row["mu_err"] / row["mu"])
            if linear
            else nan
        )
        row["T_ER"], row["T_ER_err"] = T, T_err
        P = row.get("P", nan)
        row["T_ER_over_P"] = T / P if P else nan
        row["T_ER_over_P_err"] = (
            abs(row["T_ER_over_P"]) * math.hypot(T_err / T, row["P_err"] / P)
            if linear and P
            else nan
        )
        out.append(row)
    return pd.DataFrame(out)
