"""Does a change of force law or parameter "modify only details"?  Variant against baseline.

The paper states that "variation of the parameters or the force model modify only details of
the results".  A variant study (another tangential law, stiffness, friction coefficient, size
distribution or time step) is compared with the baseline at the volume fractions and speeds
both ran, per observable:

* the seed means of each study's sweep runs at that point (:func:`point_means`, the errors
  of :func:`analysis.study.thermo.seed_mean`, as in the sweep table);
* the ratio variant / baseline and its error, and ``z``, the difference in combined standard
  errors;
* a verdict on "only details" by the report's rule (:mod:`analysis.stats.verdicts`) as an
  equivalence question on the log ratio: the claim is a change within :data:`DETAIL`
  (a factor 1.25 either way), the alternative a change of at least :data:`NOT_A_DETAIL`
  (a factor 2); the p-value of each is that of the log ratio's distance from its interval.

Observables (:data:`OBSERVABLES`) are the quasi-static ones in units of the pressure
(``U/(P d_m^2)``, ``T_g/(P d_m^2)``), the effective friction, ``T_k/T_g``, ``E_e/T_k`` and
the inertial number at the same speed.  The crossover of the ramps, ``nu_c`` where E_e
overtakes T_k, is compared per ramp speed as a difference (:func:`compare_crossover`): a
shift within :data:`NU_C_DETAIL` is a detail, one of at least :data:`NU_C_NOT_A_DETAIL` is
not.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..stats import verdicts
from . import claims, thermo
from .studytables import NU_DECIMALS, StudyTables, nominal_nu

#: A change within this factor either way is a detail (the claim).
DETAIL = 1.25
#: A change of at least this factor either way is not a detail (the alternative).
NOT_A_DETAIL = 2.0
#: A shift of the crossover nu_c within this either way is a detail (half the 0.02 between
#: the volume fractions of the paper's sweeps), one of at least :data:`NU_C_NOT_A_DETAIL`
#: (a whole step) is not.
NU_C_DETAIL = 0.01
NU_C_NOT_A_DETAIL = 0.02


def _ratio(runs: pd.DataFrame, num: str, den: str) -> tuple[pd.Series, pd.Series]:
    value = runs[num] / runs[den]
    rel = np.hypot(runs[f"{num}_err"] / runs[num], runs[f"{den}_err"] / runs[den])
    return value, np.abs(value) * rel


#: Observable name -> function of the sweep runs giving (value, block error) per run.
OBSERVABLES = {
    "U/(P d^2)": lambda r: _ratio(r, "U", "P"),
    "T_g/(P d^2)": lambda r: _ratio(r, "T_g", "P"),
    "mu_eff": lambda r: (r["mu_eff"], r["mu_eff_err"]),
    "T_k/T_g": lambda r: _ratio(r, "T_k", "T_g"),
    "E_e/T_k": lambda r: _ratio(r, "E_e", "T_k"),
    "I": lambda r: (r["I"], r["I_err"]),
    "P": lambda r: (r["P"], r["P_err"]),
}


def _points(study: StudyTables):
    """The sweep runs grouped by nominal nu and speed (none for a study without sweeps)."""
    runs = study.sweep_runs
    if runs.empty:
        return iter(())
    return iter(runs.assign(nu=nominal_nu(runs)).groupby(["nu", "v_wall"]))


def point_means(study: StudyTables, steady_only: bool = True) -> pd.DataFrame:
    """Per nu and speed: each observable's seed mean, its error and the number of seeds.

    The steady runs of a point only, where it has any (as the sweep fits take them).
    """
    rows = []
    for (nu, v), grp in _points(study):
        if steady_only and "steady" in grp and grp["steady"].astype(bool).any():
            grp = grp[grp["steady"].astype(bool)]
        row = {"nu": nu, "v_wall": v, "seeds": len(grp)}
        for name, of in OBSERVABLES.items():
            row[name], row[f"{name}_err"], _, _ = thermo.seed_mean(*of(grp))
        rows.append(row)
    return pd.DataFrame(rows)


def detail_verdict(ratio: float, ratio_err: float) -> str:
    """The verdict on "only details" for one ratio variant/baseline (module docstring)."""
    return verdicts.ratio_verdict(ratio, ratio_err, DETAIL, NOT_A_DETAIL)


def compare(variant: StudyTables, baseline: StudyTables) -> pd.DataFrame:
    """Per observable, nu and speed both studies ran: both values, the ratio, z and the
    verdict on "only details"."""
    a, b = point_means(variant), point_means(baseline)
    if a.empty or b.empty:
        return pd.DataFrame()
    merged = a.merge(b, on=["nu", "v_wall"], suffixes=("", "_base"))
    rows = []
    for _, r in merged.iterrows():
        for name in OBSERVABLES:
            value, err = r[name], r[f"{name}_err"]
            base, base_err = r[f"{name}_base"], r[f"{name}_err_base"]
            ratio = value / base if base else math.nan
            ratio_err = abs(ratio) * math.hypot(err / value, base_err / base) if value else math.nan
            rows.append(
                {
                    "study": variant.name,
                    "observable": name,
                    "nu": round(float(r["nu"]), NU_DECIMALS),
                    "v_wall": r["v_wall"],
                    "seeds": int(r["seeds"]),
                    "seeds_base": int(r["seeds_base"]),
                    "value": value,
                    "value_err": err,
                    "baseline": base,
                    "baseline_err": base_err,
                    "ratio": ratio,
                    "ratio_err": ratio_err,
                    "z": (value - base) / math.hypot(err, base_err),
                    "verdict": detail_verdict(ratio, ratio_err),
                }
            )
    return pd.DataFrame(rows)


#: Observables compared at equal inertial number (:func:`compare_at_equal_I`): those of the
#: quasi-static rheology, functions of I alone in the rigid limit.
AT_EQUAL_I = ("U/(P d^2)", "T_g/(P d^2)", "mu_eff", "T_k/T_g", "E_e/T_k")


def compare_at_equal_I(variant: StudyTables, baseline: StudyTables) -> pd.DataFrame:
    """Per observable of :data:`AT_EQUAL_I` and variant point: the baseline interpolated to the
    variant's inertial number (linear in log I of the log observable between the baseline's
    neighbouring speeds at the same nu; its error interpolated alike), the ratio, z and the
    verdict.  A stiffness variant changes P, and so I at one speed: at equal speed it is
    compared at another state, at equal I at the same one.  Points outside the baseline's
    range of I are left out."""
    a, b = point_means(variant), point_means(baseline)
    if a.empty or b.empty:
        return pd.DataFrame()
    rows = []
    for _, r in a.iterrows():
        base = b[np.isclose(b["nu"], r["nu"])].sort_values("I")
        if len(base) < 2 or not base["I"].min() <= r["I"] <= base["I"].max():
            continue
        log_i = np.log(base["I"].to_numpy())
        for name in AT_EQUAL_I:
            y, e = base[name].to_numpy(), base[f"{name}_err"].to_numpy()
            if not (np.all(y > 0) and r[name] > 0):
                continue
            ref = float(np.exp(np.interp(math.log(r["I"]), log_i, np.log(y))))
            ref_err = ref * float(np.interp(math.log(r["I"]), log_i, e / y))
            ratio = r[name] / ref
            ratio_err = ratio * math.hypot(r[f"{name}_err"] / r[name], ref_err / ref)
            rows.append(
                {
                    "study": variant.name,
                    "observable": name,
                    "nu": round(float(r["nu"]), NU_DECIMALS),
                    "v_wall": r["v_wall"],
                    "I": r["I"],
                    "seeds": int(r["seeds"]),
                    "value": r[name],
                    "value_err": r[f"{name}_err"],
                    "baseline_at_I": ref,
                    "baseline_at_I_err": ref_err,
                    "ratio": ratio,
                    "ratio_err": ratio_err,
                    "z": (r[name] - ref) / math.hypot(r[f"{name}_err"], ref_err),
                    "verdict": detail_verdict(ratio, ratio_err),
                }
            )
    return pd.DataFrame(rows)


def seed_over_block(study: StudyTables, quantities=("U", "T_g", "T_k", "E_e", "P")) -> pd.DataFrame:
    """Per nu, speed and quantity of the sweep runs: the seed-to-seed standard deviation over
    the mean block error of one run (the realisation scatter a single seed's error misses)."""
    rows = []
    for (nu, v), grp in _points(study):
        if len(grp) < 2:
            continue
        for q in quantities:
            if q in grp and f"{q}_err" in grp:
                sd = float(np.std(grp[q], ddof=1))
                rows.append(
                    {"nu": nu, "v_wall": v, "quantity": q, "seeds": len(grp),
                     "seed_sd_over_block": sd / float(grp[f"{q}_err"].mean())}
                )  # fmt: skip
    return pd.DataFrame(rows)


def crossover_means(study: StudyTables) -> pd.DataFrame:
    """Per ramp speed: the mean crossover ``nu_c`` over the seeds that cross, its standard
    error (the seeds' spread over sqrt(n); NaN with one seed) and the number of seeds."""
    table = claims.crossover_table(study).dropna(subset=["nu_c"])
    rows = []
    for v, grp in table.groupby("v_wall", sort=False):
        n = len(grp)
        err = float(grp["nu_c"].std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan
        rows.append({"v_wall": v, "seeds": n, "nu_c": float(grp["nu_c"].mean()), "nu_c_err": err})
    return pd.DataFrame(rows, columns=["v_wall", "seeds", "nu_c", "nu_c_err"])


def compare_crossover(variant: StudyTables, baseline: StudyTables) -> pd.DataFrame:
    """Per ramp speed both studies ran: both crossovers, the shift variant - baseline, its
    error (the two seed errors combined), z and the verdict on "only details"
    (:data:`NU_C_DETAIL`, :data:`NU_C_NOT_A_DETAIL`)."""
    a, b = crossover_means(variant), crossover_means(baseline)
    merged = a.merge(b, on="v_wall", suffixes=("", "_base"))
    rows = []
    for _, r in merged.iterrows():
        shift = r["nu_c"] - r["nu_c_base"]
        err = math.hypot(r["nu_c_err"], r["nu_c_err_base"])
        rows.append(
            {
                "study": variant.name,
                "v_wall": r["v_wall"],
                "seeds": int(r["seeds"]),
                "seeds_base": int(r["seeds_base"]),
                "nu_c": r["nu_c"],
                "nu_c_err": r["nu_c_err"],
                "nu_c_base": r["nu_c_base"],
                "nu_c_base_err": r["nu_c_err_base"],
                "shift": shift,
                "shift_err": err,
                "z": shift / err if err > 0 else math.nan,
                "verdict": verdicts.difference_verdict(
                    shift, err, NU_C_DETAIL, NU_C_NOT_A_DETAIL
                ),
            }
        )
    return pd.DataFrame(rows)
