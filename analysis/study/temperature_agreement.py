"""Which effective temperatures agree, where, and how each scales with I and P.

From a study's ``temperature_comparison.csv`` (:mod:`analysis.study.temperature_comparison`):

* :func:`agreement`: per state point and member, the ratio to the Green-Kubo temperature
  (:data:`REFERENCE`: a response of the stress, measured at every state without a field, the
  temperature Ono et al. compare the others with) and the verdict of the report's rule
  (:func:`analysis.stats.verdicts.ratio_verdict`) on "the two agree": a ratio within a
  factor :data:`AGREE` either way against one of at least :data:`DIFFER`;
* :func:`scaling`: per volume fraction and member, the exponents of ``T/(P d_m^2)`` against
  the inertial number and of ``T`` against the pressure, by weighted least squares in
  log-log over the state points (``T ∝ P d_m^2`` is an exponent 1 against P; a member in
  units of P d_m^2 that does not depend on I has exponent 0 against I).

A member that is missing or not positive at a point (not measured, outside its linear
regime, lost in its error) is left out of both.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..stats import verdicts
from ..stats.fits import weighted_linear_fit

#: The temperature the others are compared with.
REFERENCE = "T_GK"
#: The members compared with it, in the order of the report's columns.
COMPARED = ("T_k", "T_g", "T_m", "T_ER_all", "T_ER_light", "T_ER_heavy", "T_rho")
#: Members whose scaling :func:`scaling` fits (the reference included).
SCALED = (*COMPARED, REFERENCE)
#: Two temperatures agree within this factor either way (the claim) ...
AGREE = 1.25
#: ... and differ if they are at least this factor apart (the alternative).
DIFFER = 2.0
#: Points a scaling exponent needs.
MIN_POINTS = 3


def _positive(row: pd.Series, member: str) -> bool:
    value, err = row.get(member, math.nan), row.get(f"{member}_err", math.nan)
    return bool(np.isfinite(value) and value > 0 and np.isfinite(err) and err > 0)


def agreement(table: pd.DataFrame) -> pd.DataFrame:
    """Per state point (``nu``, ``v_wall``) and member of :data:`COMPARED`: ``ratio`` =
    member / :data:`REFERENCE` with ``ratio_err`` (the two errors in quadrature, relative)
    and the ``verdict`` on their agreement (module docstring).

    Parameters
    ----------
    table : DataFrame
        ``temperature_comparison.csv``.
    """
    rows = []
    for _, r in table.iterrows():
        if not _positive(r, REFERENCE):
            continue
        ref, ref_err = r[REFERENCE], r[f"{REFERENCE}_err"]
        for member in COMPARED:
            if not _positive(r, member):
                continue
            ratio = r[member] / ref
            ratio_err = ratio * math.hypot(r[f"{member}_err"] / r[member], ref_err / ref)
            rows.append(
                {
                    "nu": r["nu"],
                    "v_wall": r["v_wall"],
                    "I": r["I"],
                    "member": member,
                    "ratio": ratio,
                    "ratio_err": ratio_err,
                    "verdict": verdicts.ratio_verdict(ratio, ratio_err, AGREE, DIFFER),
                }
            )
    return pd.DataFrame(rows, columns=["nu", "v_wall", "I", "member", "ratio", "ratio_err",
                                       "verdict"])  # fmt: skip


def _exponent(x, y, y_err) -> tuple[float, float]:
    """Slope and its error of ln y against ln x, weighted by the relative errors of y."""
    fit = weighted_linear_fit(np.log(x), np.log(y), np.asarray(y_err) / np.asarray(y))
    return fit.slope, fit.slope_err


def scaling(table: pd.DataFrame) -> pd.DataFrame:
    """Per volume fraction and member of :data:`SCALED` with at least :data:`MIN_POINTS`
    positive points: the exponent of ``T/(P d_m^2)`` against I (``exp_I``, ``exp_I_err``)
    and of ``T`` against P (``exp_P``, ``exp_P_err``; the pressure's own error is left
    out, it is a few per cent), the points used and the range of I."""
    rows = []
    for nu, grp in table.groupby("nu"):
        for member in SCALED:
            use = grp[[_positive(r, member) for _, r in grp.iterrows()]]
            if len(use) < MIN_POINTS or np.ptp(np.log(use["I"])) == 0:
                continue
            exp_i, exp_i_err = _exponent(
                use["I"], use[f"{member}_over_P"], use[f"{member}_over_P_err"]
            )
            exp_p, exp_p_err = _exponent(use["P"], use[member], use[f"{member}_err"])
            rows.append(
                {
                    "nu": nu,
                    "member": member,
                    "points": len(use),
                    "I_min": float(use["I"].min()),
                    "I_max": float(use["I"].max()),
                    "exp_I": exp_i,
                    "exp_I_err": exp_i_err,
                    "exp_P": exp_p,
                    "exp_P_err": exp_p_err,
                }
            )
    return pd.DataFrame(rows)
