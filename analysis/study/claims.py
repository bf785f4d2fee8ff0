"""The numbers a reproduction of the paper is judged by, computed from a study's tables.

Every function takes the study's :class:`~analysis.study.studytables.StudyTables`
(which reads each table once, however many numbers use it) and returns plain
numbers or a small DataFrame, empty when the study lacks the runs it needs;
:func:`analysis.study.reproduction.report` prints them all as Markdown.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..core import estimates
from ..core.settings import DU2_DEFINITIONS
from ..runpass import summary
from ..stats.fits import slow_speeds
from . import thermo
from .studytables import StudyTables, nominal_nu


def crossover_nu(study: StudyTables) -> float:
    """Volume fraction where E_e overtakes T_k during the study's first ramp (the first
    speed's first configured seed, :func:`crossover_table`; without the ramp table, as
    written by studies of one ramp speed before it existed, the cell table of the
    alphabetically first ramp run); NaN if it never crosses or the study has no ramp."""
    table = crossover_table(study)
    if not table.empty:
        return float(table["nu_c"].iloc[0])
    if study.ramp_cells.empty:
        return float("nan")
    return crossover_of_series(summary.system_timeseries(study.ramp_cells))


def crossover_table(study: StudyTables) -> pd.DataFrame:
    """The crossover of every ramp run: ``v_wall, seed, nu_c`` in the order the runs were
    configured (speeds as listed, each with the seeds in the config's order); empty without
    the ramp table."""
    ts = study.ramp_timeseries
    if ts.empty:
        return pd.DataFrame(columns=["v_wall", "seed", "nu_c"])
    rows = [
        {"v_wall": v, "seed": int(seed), "nu_c": crossover_of_series(grp)}
        for (v, seed), grp in ts.groupby(["v_wall", "seed"], sort=False)
    ]
    return pd.DataFrame(rows)


def crossover_of_series(ts: pd.DataFrame) -> float:
    """Volume fraction where E_e overtakes T_k in a ramp's per-window system values (linear
    interpolation in nu of log(E_e/T_k) between the windows on either side of the first
    crossing); NaN if it never crosses or starts above."""
    ts = ts.sort_values("nu")
    ratio = np.log(ts["E_e"].to_numpy() / ts["T_k"].to_numpy())
    nu = ts["nu"].to_numpy()
    above = np.flatnonzero(np.isfinite(ratio) & (ratio > 0))
    if above.size == 0 or above[0] == 0:
        return float("nan")
    i = above[0]
    return float(nu[i - 1] + (nu[i] - nu[i - 1]) * (0 - ratio[i - 1]) / (ratio[i] - ratio[i - 1]))


def y_dependence(study: StudyTables) -> pd.DataFrame:
    """Across-gap variation of E_e and T_k at each ramp nu bin: max/min over cells."""
    prof = study.ramp_profiles
    rows = []
    for nu, grp in prof.groupby("nu_bin") if not prof.empty else []:
        row = {"nu": nu, "cells": len(grp)}
        for q in ("E_e", "T_k"):
            vals = grp[q][grp[q] > 0]
            row[f"{q}_max_over_min"] = float(vals.max() / vals.min()) if len(vals) else float("nan")
        rows.append(row)
    return pd.DataFrame(rows)


def steady_ratios(study: StudyTables) -> pd.DataFrame:
    """T_e/T_k and E_e/T_k of each steady run."""
    st = study.steady_runs
    if st.empty:
        return st
    return pd.DataFrame(
        {
            "nu": nominal_nu(st),
            "v_wall": st["v_wall"],
            "strain": st["strain"],
            "T_e/T_k": st["T_e"] / st["T_k"],
            "E_e/T_k": st["E_e"] / st["T_k"],
        }
    )


def mechanics_table(study: StudyTables) -> pd.DataFrame:
    """Per steady and sweep run: pressure, mu_eff, I, R_E, E_e/T_k, the momentum balance
    (sigma_yy / f_top_y, sigma_xy / f_top_x) and the energy closure."""
    runs = study.all_runs
    if runs.empty or "P" not in runs:
        return pd.DataFrame()
    return pd.DataFrame(
        {
            "protocol": runs["protocol"],
            "nu": nominal_nu(runs),
            "v_wall": runs["v_wall"],
            "seed": runs["seed"],
            "steady": runs.get("steady", True),
            "P": runs["P"],
            "mu_eff": runs["mu_eff"],
            "mu_eff_err": runs["mu_eff_err"],
            "I": runs["I"],
            "R_E": runs["R_E"],
            "E_e/T_k": runs["E_e"] / runs["T_k"],
            "sigma_yy/f_top_y": runs["sigma_yy"] / runs["f_top_y"],
            "sigma_xy/f_top_x": runs["sigma_xy"] / runs["f_top_x"],
            "energy_closure": runs["energy_closure"],
            "energy_closure_err": runs["energy_closure_err"],
        }
    ).sort_values(["protocol", "nu", "v_wall", "seed"], ignore_index=True)


def re_crossover(study: StudyTables) -> pd.DataFrame:
    """Does R_E predict E_e/T_k?  A line log(E_e/T_k) = log A + b log R_E over the runs, and
    R_E where E_e = T_k on it: once over every steady and sweep run (both sides of the
    crossover), once over the steady ones only (where the stationarity flag exists)."""
    runs = study.all_runs
    if runs.empty or "R_E" not in runs:
        return pd.DataFrame()
    selections = {"all runs": np.ones(len(runs), dtype=bool)}
    if "steady" in runs:
        selections["steady runs"] = runs["steady"].astype(bool).to_numpy()
    rows = []
    for name, keep in selections.items():
        sel = runs[keep]
        fit = estimates.power_law_fit(sel["R_E"], sel["E_e"] / sel["T_k"])
        if fit["n"] < 3:
            continue
        rows.append(
            {
                "runs": name,
                "n": fit["n"],
                "slope_b": fit["slope_b"],
                "slope_b_err": fit["slope_b_err"],
                "prefactor_A": fit["prefactor_A"],
                "R_E_at_E_e_eq_T_k": fit["x_at_y_eq_1"],
                "rms_scatter_decades": fit["rms_scatter_decades"],
            }
        )
    return pd.DataFrame(rows)


#: Per-run numbers of the Fourier test and the local energy balance (analysis.frame.heat).
HEAT_COLUMNS = (
    "fourier_share_T_g",
    "fourier_share_T_k",
    "kappa_T_g",
    "kappa_T_k",
    "heat_balance_closure",
)


def heat_table(study: StudyTables) -> pd.DataFrame:
    """Per steady run: the Fourier shares and conductivities for T_g and T_k and the local
    energy-balance closure."""
    st = study.steady_runs
    if st.empty or "fourier_share_T_g" not in st:
        return pd.DataFrame()
    out = st[["nu", "v_wall", "seed", "n_cells", *HEAT_COLUMNS]].copy()
    out["nu"] = nominal_nu(out)
    return out.sort_values(["nu", "seed"], ignore_index=True)


def heat_by_speed(study: StudyTables) -> pd.DataFrame:
    """The heat numbers of the sweeps' steady runs per nu and speed: seed mean and
    seed-to-seed standard error (``std / sqrt(n_seeds)``, NaN for one seed)."""
    runs = study.sweep_runs
    if runs.empty or "fourier_share_T_g" not in runs:
        return pd.DataFrame()
    if "steady" in runs:
        runs = runs[runs["steady"].astype(bool)]
    rows = []
    for (nu, v), grp in runs.groupby([nominal_nu(runs), "v_wall"]):
        row = {"nu": nu, "v_wall": v, "seeds": len(grp)}
        for col in HEAT_COLUMNS:
            row[col], row[f"{col}_err"] = summary.block_average(grp[col])
        rows.append(row)
    return pd.DataFrame(rows)


def fits(study: StudyTables) -> pd.DataFrame:
    """Exponent a of U ~ T_g^a (seed-inclusive error) and the ln v slopes with their
    significance (slope / error), per nu."""
    ft = study.sweep_fits
    if ft.empty:
        return ft
    cols = [
        "nu",
        "n_seeds",
        "n_power",
        "a",
        "a_err",
        "a_seed_err",
        "U_fit_min",
        "U_fit_max",
        "n_lnv",
        "v_slow_max",
        "B",
        "B_err",
        "D",
        "D_err",
    ]
    out = ft[[c for c in cols if c in ft]].assign(nu=nominal_nu(ft))
    out["B/B_err"] = ft["B"] / ft["B_err"]
    out["D/D_err"] = ft["D"] / ft["D_err"]
    return out


def lnv_quality(study: StudyTables, slow_fraction: float = 0.5) -> pd.DataFrame:
    """R^2 of the linear fits of U and T_g against ln v over the slowest speeds, per nu."""
    sw = study.sweep
    rows = []
    for nu, grp in sw.groupby(nominal_nu(sw)) if not sw.empty else []:
        grp = grp.sort_values("v_wall")
        slow = grp[slow_speeds(grp["v_wall"], slow_fraction)]
        row = {"nu": nu, "n_slow": len(slow)}
        for q in ("U", "T_g"):
            x, y = np.log(slow["v_wall"].to_numpy()), slow[q].to_numpy()
            if len(slow) >= 3:
                resid = y - np.polyval(np.polyfit(x, y, 1), x)
                row[f"R2_{q}"] = float(1 - resid.var() / y.var())
            else:
                row[f"R2_{q}"] = float("nan")
        rows.append(row)
    return pd.DataFrame(rows)


def temperature_ratios(study: StudyTables) -> pd.DataFrame:
    """T_k/T_g and T_m/T_g (both T_m forms) at the slowest and fastest speed of each sweep."""
    runs = study.sweep_runs
    rows = []
    for nu, grp in runs.groupby(nominal_nu(runs)) if not runs.empty else []:
        forms = {
            form: thermo.sweep_table(grp, tm_form=form)[0].sort_values("v_wall")
            for form in ("sqrt_ratio", "printed")
        }
        base = forms["sqrt_ratio"]
        for label, idx in (("slowest", 0), ("fastest", -1)):
            r = base.iloc[idx]
            rows.append(
                {
                    "nu": nu,
                    "speed": label,
                    "v_wall": r["v_wall"],
                    "T_k/T_g": r["T_k"] / r["T_g"],
                    "T_m/T_g (sqrt_ratio)": r["T_m"] / r["T_g"],
                    "T_m/T_g (printed)": forms["printed"].iloc[idx]["T_m"] / r["T_g"],
                    "T_m/T_k (sqrt_ratio)": r["T_m"] / r["T_k"],
                }
            )
    return pd.DataFrame(rows)


def tm_form_agreement(study: StudyTables) -> pd.DataFrame:
    """Median |log10(T_m/T_g)| and |log10(T_m/T_k)| over each sweep for both T_m forms."""
    runs = study.sweep_runs
    rows = []
    for nu, grp in runs.groupby(nominal_nu(runs)) if not runs.empty else []:
        for form in ("sqrt_ratio", "printed"):
            sw = thermo.sweep_table(grp, tm_form=form)[0]
            rows.append(
                {
                    "nu": nu,
                    "form": form,
                    "median |log10 T_m/T_g|": float(
                        np.median(np.abs(np.log10(sw["T_m"] / sw["T_g"])))
                    ),
                    "median |log10 T_m/T_k|": float(
                        np.median(np.abs(np.log10(sw["T_m"] / sw["T_k"])))
                    ),
                }
            )
    return pd.DataFrame(rows)


def strains(study: StudyTables) -> pd.DataFrame:
    """Strain covered by each shear run (and whether max_time capped it)."""
    runs = pd.concat([study.steady_runs, study.sweep_runs], ignore_index=True)
    if runs.empty:
        return runs
    return runs[["protocol", "nu", "v_wall", "strain", "strain_analysed"]].assign(
        nu=nominal_nu(runs)
    )


def stationarity_table(study: StudyTables) -> pd.DataFrame:
    """Per sweep run: start, steady verdict, drifts of U and T_g (relative, with t) and the
    strain it needed to become stationary."""
    runs = study.sweep_runs
    if runs.empty or "steady" not in runs:
        return pd.DataFrame()
    cols = [
        "nu",
        "v_wall",
        "seed",
        "start",
        "strain",
        "strain_analysed",
        "steady",
        "drift_U",
        "drift_U_t",
        "drift_T_g",
        "drift_T_g_t",
        "detectable_drift",
        "strain_to_steady",
    ]
    out = runs[[c for c in cols if c in runs]].assign(nu=nominal_nu(runs))
    return out.sort_values(["nu", "v_wall", "seed"], ascending=[True, False, True])


#: Largest detectable drift (relative over the analysed span, found with 80 % probability at
#: the test's level) a steady run may have and still count as a tested steady state: a weaker
#: test calls a run "steady" that is only too noisy to tell.
POWER_LIMIT = 0.2


def stationarity_power(study: StudyTables) -> pd.DataFrame:
    """The power of the stationarity test: per nu, how many runs called steady could hide a
    drift larger than :data:`POWER_LIMIT` in U or T_g (``detectable_drift``: the relative
    drift the test finds with 80 % probability, the larger of the two), and which speeds
    they are."""
    st = stationarity_table(study)
    if st.empty or "detectable_drift" not in st:
        return pd.DataFrame()
    rows = []
    for nu, grp in st.groupby("nu"):
        steady = grp[grp["steady"]]
        weak = steady[~(steady["detectable_drift"] <= POWER_LIMIT)]  # NaN: untested, weak too
        rows.append(
            {
                "nu": nu,
                "runs": len(grp),
                "steady runs": len(steady),
                f"steady, detectable drift > {POWER_LIMIT:g}": len(weak),
                "median detectable drift": float(grp["detectable_drift"].median()),
                "largest": float(grp["detectable_drift"].max()),
                "weak at v (seed)": ", ".join(
                    f"{v:g} ({s})" for v, s in zip(weak["v_wall"], weak["seed"], strict=True)
                )
                or "-",
            }
        )
    return pd.DataFrame(rows)


def steady_state_strain(study: StudyTables) -> pd.DataFrame:
    """Strain to steady state from rest (the ladders' first rungs) and after a step down in v:
    median and range over the runs, per nu and start."""
    st = stationarity_table(study)
    if st.empty:
        return st
    rows = []
    for (nu, start), grp in st.groupby(["nu", "start"]):
        s = grp["strain_to_steady"].dropna()
        rows.append(
            {
                "nu": nu,
                "start": start,
                "runs": len(grp),
                "steady runs": int(grp["steady"].sum()),
                "median strain to steady": float(s.median()) if len(s) else np.nan,
                "max strain to steady": float(s.max()) if len(s) else np.nan,
            }
        )
    return pd.DataFrame(rows)


def du2_comparison(study: StudyTables, steady_only: bool = True) -> pd.DataFrame:
    """T_m against T_k and T_g for every dU2 definition and both T_m forms, per nu.

    Each definition is paired with its own U for c_v; the ratios are the medians over
    the sweep's speeds (steady ones when ``steady_only``), with their range.
    """
    runs = study.sweep_runs
    rows = []
    if runs.empty or "dU2_comoving" not in runs:
        return pd.DataFrame()
    for nu, grp in runs.groupby(nominal_nu(runs)):
        for du2 in DU2_DEFINITIONS:
            pick = thermo.with_du2(grp, du2)
            for form in thermo.TM_FORMS:
                sw, _ = thermo.sweep_table(pick, tm_form=form, steady_only=steady_only)
                sw = sw[sw["steady"]] if steady_only else sw
                vs_k, vs_g = sw["T_m"] / sw["T_k"], sw["T_m"] / sw["T_g"]
                rows.append(
                    {
                        "nu": nu,
                        "dU2": du2,
                        "T_m form": form,
                        "speeds": len(sw),
                        "median T_m/T_k": float(vs_k.median()),
                        "T_m/T_k range": f"{vs_k.min():.3g}-{vs_k.max():.3g}",
                        "median T_m/T_g": float(vs_g.median()),
                        "T_m/T_g range": f"{vs_g.min():.3g}-{vs_g.max():.3g}",
                    }
                )
    return pd.DataFrame(rows)


def main_numbers(study: StudyTables) -> dict:
    """The headline numbers of a study, for side-by-side comparisons."""
    out = {"study": study.name}
    st = steady_ratios(study)
    for _, r in st.iterrows():
        out[f"T_e/T_k nu={r['nu']:g}"] = r["T_e/T_k"]
    ft = fits(study)
    for _, r in ft.iterrows():
        out[f"a nu={r['nu']:g}"] = r["a"]
    sw = study.sweep_runs
    for _, r in sw.iterrows():
        key = f"nu={round(r['nu'], 4):g} v={r['v_wall']:g}"
        out[f"T_k {key}"] = r["T_k"]
        out[f"T_g {key}"] = r["T_g"]
    return out
