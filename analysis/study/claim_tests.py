"""The claims tested beyond a single table: two studies compared (the size effect, the same
runs under two codes), the ln v model comparison at the slow end, and the shapes of the
distributions against the Gaussian and the exponential.

Each function takes the study tables (:class:`analysis.study.studytables.StudyTables`) and
returns a table with a verdict column where the claim has one (the report's rule,
:mod:`analysis.stats.verdicts`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from ..stats import lnv_model, shapes, verdicts
from .studytables import NU_DECIMALS, StudyTables, nominal_nu


def overlap(
    study: StudyTables, other: StudyTables, quantities=("T_k", "T_g", "U", "E_e")
) -> pd.DataFrame:
    """Size effect: seed-mean sweep values of two studies at the speeds and nu they share,
    as ratios ``study / other``."""
    a, b = study.sweep, other.sweep
    if a.empty or b.empty:
        return pd.DataFrame()
    key = [nominal_nu(a), a["v_wall"]]
    merged = a.assign(nu=key[0]).merge(
        b.assign(nu=nominal_nu(b)), on=["nu", "v_wall"], suffixes=("", "_other")
    )
    out = merged[["nu", "v_wall"]].copy()
    for q in quantities:
        if q in merged and f"{q}_other" in merged:
            out[f"{q} ratio"] = merged[q] / merged[f"{q}_other"]
    return out


#: Quantities :func:`run_agreement` compares.
AGREEMENT_QUANTITIES = ("T_k", "T_e", "T_g", "E_e", "P", "mu_eff")


def run_agreement(
    study: StudyTables, other: StudyTables, quantities=AGREEMENT_QUANTITIES
) -> pd.DataFrame:
    """Two studies run by run (the sweep runs at the same nu, speed and seed, e.g. the same
    runs at two time steps): the ratio ``study / other`` of each quantity and the
    difference in standard errors, ``z = (a - b) / sqrt(a_err^2 + b_err^2)`` (block errors
    of each run); ``|z| < 2`` is agreement within errors."""
    a, b = study.sweep_runs, other.sweep_runs
    if a.empty or b.empty:
        return pd.DataFrame()
    key = ["nu", "v_wall", "seed"]
    merged = a.assign(nu=nominal_nu(a)).merge(
        b.assign(nu=nominal_nu(b)), on=key, suffixes=("", "_other")
    )
    out = merged[key].copy()
    for q in quantities:
        if q in merged and f"{q}_other" in merged:
            va, vb = merged[q], merged[f"{q}_other"]
            out[f"{q} ratio"] = va / vb
            out[f"{q} z"] = (va - vb) / np.hypot(merged[f"{q}_err"], merged[f"{q}_err_other"])
    return out.sort_values(key).reset_index(drop=True)


#: Volume fraction whose slowest speeds :func:`lnv_law_test` tests by default (the densest of
#: the paper's sweeps).
LNV_LAW_NU = 0.86


def lnv_law_test(study: StudyTables, nu: float = LNV_LAW_NU, n_slow: int = 5) -> pd.DataFrame:
    """Is U (and T_g) linear in ln v at the slowest steady speeds, or does it level off?

    The model comparison of :func:`analysis.stats.lnv_model.compare` on the ``n_slow`` slowest
    steady speeds of the sweep table (seed means; errors the larger of the seed-to-seed and
    the block error), per quantity (U and T_g), with the verdict on the paper's law by the
    report's rule (:func:`analysis.stats.verdicts.verdict`): the claim's p-value is the
    smaller of the single line's goodness of fit and ``p_rising``, the one-sided p-value of
    its slope against a slope >= 0 (the paper's U and T_g grow with v: a line that falls
    with ln v fits the data but not the law); the alternative's is that of the line that
    levels off.
    """
    sw = study.sweep
    if sw.empty:
        return pd.DataFrame()
    at_nu = nominal_nu(sw) == round(nu, NU_DECIMALS)
    grp = sw[at_nu & sw.get("steady", True)].sort_values("v_wall").iloc[:n_slow]
    if len(grp) < lnv_model.MIN_SPEEDS:
        return pd.DataFrame()
    rows = []
    for q in ("U", "T_g"):
        v = grp["v_wall"].to_numpy()
        y, e = grp[q].to_numpy(), grp[f"{q}_err"].to_numpy()
        r = lnv_model.compare(v, y, e)
        rising = stats.norm.cdf(r["slope"] / r["slope_err"]) if r["slope_err"] > 0 else np.nan
        p_claim = float(np.fmin(r["p_line"], rising))
        verdict = verdicts.verdict(p_claim, r["p_broken"])
        rows.append({"quantity": q, **r, "p_rising": rising, "verdict": verdict})
    return pd.DataFrame(rows)


#: Significance [standard errors] at which a shape counts as non-Gaussian.
SHAPE_SIGMAS = 3.0


def distribution_shapes(study: StudyTables) -> pd.DataFrame:
    """Claim 10: are the distributions non-Gaussian?  The fitted shapes per run, and a verdict.

    Per steady and sweep run (``distribution_shapes.csv``, block-bootstrap errors): the tail
    exponents ``alpha`` of ``u'_x, u'_y`` (2 for a Gaussian), their flatness (3), the
    force-tail decay rate ``beta`` (1 for an exponential) and the Gamma shape ``k_kin`` of
    ``e_kin'`` (3/2 in equilibrium).  Verdict ``non-Gaussian`` when an exponent lies
    below 2 or a flatness above 3 by more than :data:`SHAPE_SIGMAS` errors, ``Gaussian
    within errors`` when all lie within, ``undetermined`` without errors.
    """
    sh = study.read("distribution_shapes")
    if sh.empty:
        return pd.DataFrame()
    # a Gaussian's value and the side a non-Gaussian one lies on: flatter tails, larger flatness
    gaussian = (("alpha", shapes.GAUSSIAN_ALPHA, 1), ("flatness", shapes.GAUSSIAN_FLATNESS, -1))
    rows = []
    for _, r in sh.sort_values(["protocol", "nu", "v_wall", "seed"]).iterrows():
        row = {"protocol": r["protocol"], "nu": round(r["nu"], NU_DECIMALS)}
        row |= {"v_wall": r["v_wall"], "seed": r["seed"]}
        z = []
        for q in shapes.VELOCITY_COMPONENTS:
            for name, ref, sign in gaussian:
                value, err = r.get(f"{name}_{q}", np.nan), r.get(f"{name}_{q}_err", np.nan)
                row |= {f"{name}_{q}": value, f"{name}_{q}_err": err}
                z.append(sign * (ref - value) / err if err > 0 else np.nan)
        for name in ("beta_f", "k_kin"):
            row |= {name: r.get(name, np.nan), f"{name}_err": r.get(f"{name}_err", np.nan)}
        z = np.array(z, dtype=float)
        if np.any(z > SHAPE_SIGMAS):
            row["verdict"] = "non-Gaussian"
        elif np.isfinite(z).all():
            row["verdict"] = "Gaussian within errors"
        else:
            row["verdict"] = "undetermined"
        rows.append(row)
    return pd.DataFrame(rows)
