"""The numbers a reproduction of the paper is judged by, from a study's tables.

Each function reads the aggregate tables the workflow wrote under
``results/<study>/tables`` and returns plain numbers; :func:`report` prints
them all as Markdown.  From the command line:
``python -m simulation.reproduce results/paper`` (add ``--compare
results/other ...`` for a side-by-side table of the main numbers, as in the
sensitivity section of ``docs/reproduction.md``).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from . import tables, thermo
from .settings import AnalysisSettings, resolve


def _table(results: Path, name: str) -> pd.DataFrame:
    path = Path(results) / "tables" / f"{name}.csv"
    return tables.read_table(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()


def crossover_nu(results: Path) -> float:
    """Volume fraction where E_e overtakes T_k during the ramp (linear interpolation in nu of
    log(E_e/T_k) over the ramp's per-window system values); NaN if it never crosses."""
    cells_paths = sorted(Path(results).glob("ramp/*/*/seed~*/cells.csv"))
    if not cells_paths:
        return float("nan")
    ts = tables.system_timeseries(tables.read_table(cells_paths[0])).sort_values("nu")
    ratio = np.log(ts["E_e"].to_numpy() / ts["T_k"].to_numpy())
    nu = ts["nu"].to_numpy()
    above = np.flatnonzero(np.isfinite(ratio) & (ratio > 0))
    if above.size == 0 or above[0] == 0:
        return float("nan")
    i = above[0]
    return float(nu[i - 1] + (nu[i] - nu[i - 1]) * (0 - ratio[i - 1]) / (ratio[i] - ratio[i - 1]))


def y_dependence(results: Path) -> pd.DataFrame:
    """Across-gap variation of E_e and T_k at each ramp nu bin: max/min over cells."""
    prof = _table(results, "ramp_profiles")
    rows = []
    for nu, grp in prof.groupby("nu_bin") if not prof.empty else []:
        row = {"nu": nu, "cells": len(grp)}
        for q in ("E_e", "T_k"):
            vals = grp[q][grp[q] > 0]
            row[f"{q}_max_over_min"] = float(vals.max() / vals.min()) if len(vals) else float("nan")
        rows.append(row)
    return pd.DataFrame(rows)


def steady_ratios(results: Path) -> pd.DataFrame:
    """T_e/T_k and E_e/T_k of each steady run."""
    st = _table(results, "steady_runs")
    if st.empty:
        return st
    return pd.DataFrame(
        {
            "nu": st["nu"].round(4),
            "v_wall": st["v_wall"],
            "strain": st["strain"],
            "T_e/T_k": st["T_e"] / st["T_k"],
            "E_e/T_k": st["E_e"] / st["T_k"],
        }
    )


def _all_runs(results: Path) -> pd.DataFrame:
    """System rows of every steady and sweep run of a study (``protocol`` tells them apart)."""
    frames = [_table(results, name) for name in ("steady_runs", "sweep_runs")]
    frames = [f for f in frames if not f.empty]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def mechanics_table(results: Path) -> pd.DataFrame:
    """Per steady and sweep run: pressure, mu_eff, I, R_E, E_e/T_k, the momentum balance
    (sigma_yy / f_top_y, sigma_xy / f_top_x) and the energy closure."""
    runs = _all_runs(results)
    if runs.empty or "P" not in runs:
        return pd.DataFrame()
    return pd.DataFrame(
        {
            "protocol": runs["protocol"],
            "nu": runs["nu"].round(4),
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


def re_crossover(results: Path) -> pd.DataFrame:
    """Does R_E predict E_e/T_k?  A line log(E_e/T_k) = log A + b log R_E over the runs, and
    R_E where E_e = T_k on it: once over every steady and sweep run (both sides of the
    crossover), once over the steady ones only (where the stationarity flag exists)."""
    runs = _all_runs(results)
    if runs.empty or "R_E" not in runs:
        return pd.DataFrame()
    selections = {"all runs": np.ones(len(runs), dtype=bool)}
    if "steady" in runs:
        selections["steady runs"] = runs["steady"].astype(bool).to_numpy()
    rows = []
    for name, keep in selections.items():
        sel = runs[keep]
        ratio = sel["E_e"] / sel["T_k"]
        ok = (sel["R_E"] > 0) & (ratio > 0) & np.isfinite(ratio)
        if ok.sum() < 3:
            continue
        x, y = np.log(sel["R_E"][ok]), np.log(ratio[ok])
        (b, log_a), cov = np.polyfit(x, y, 1, cov=True)
        rows.append(
            {
                "runs": name,
                "n": int(ok.sum()),
                "slope_b": b,
                "slope_b_err": float(np.sqrt(cov[0, 0])),
                "prefactor_A": float(np.exp(log_a)),
                "R_E_at_E_e_eq_T_k": float(np.exp(-log_a / b)),
                "rms_scatter_decades": float(np.std(y - (b * x + log_a)) / np.log(10)),
            }
        )
    return pd.DataFrame(rows)


#: Per-run numbers of the Fourier test and the local energy balance (analysis.heat).
HEAT_COLUMNS = (
    "fourier_share_T_g",
    "fourier_share_T_k",
    "kappa_T_g",
    "kappa_T_k",
    "heat_balance_closure",
)


def heat_table(results: Path) -> pd.DataFrame:
    """Per steady run: the Fourier shares and conductivities for T_g and T_k and the local
    energy-balance closure."""
    st = _table(results, "steady_runs")
    if st.empty or "fourier_share_T_g" not in st:
        return pd.DataFrame()
    out = st[["nu", "v_wall", "seed", "n_cells", *HEAT_COLUMNS]].copy()
    out["nu"] = out["nu"].round(4)
    return out.sort_values(["nu", "seed"], ignore_index=True)


def heat_by_speed(results: Path) -> pd.DataFrame:
    """The heat numbers of the sweeps' steady runs per nu and speed: seed mean and
    seed-to-seed standard error (``std / sqrt(n_seeds)``, NaN for one seed)."""
    runs = _table(results, "sweep_runs")
    if runs.empty or "fourier_share_T_g" not in runs:
        return pd.DataFrame()
    if "steady" in runs:
        runs = runs[runs["steady"].astype(bool)]
    rows = []
    for (nu, v), grp in runs.groupby([runs["nu"].round(4), "v_wall"]):
        row = {"nu": nu, "v_wall": v, "seeds": len(grp)}
        for col in HEAT_COLUMNS:
            row[col], row[f"{col}_err"] = tables.block_average(grp[col])
        rows.append(row)
    return pd.DataFrame(rows)


def fits(results: Path) -> pd.DataFrame:
    """Exponent a of U ~ T_g^a (seed-inclusive error) and the ln v slopes with their
    significance (slope / error), per nu."""
    ft = _table(results, "sweep_fits")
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
    out = ft[[c for c in cols if c in ft]].assign(nu=ft["nu"].round(4))
    out["B/B_err"] = ft["B"] / ft["B_err"]
    out["D/D_err"] = ft["D"] / ft["D_err"]
    return out


def lnv_quality(results: Path, slow_fraction: float = 0.5) -> pd.DataFrame:
    """R^2 of the linear fits of U and T_g against ln v over the slowest speeds, per nu."""
    sw = _table(results, "sweep")
    rows = []
    for nu, grp in sw.groupby(sw["nu"].round(4)) if not sw.empty else []:
        grp = grp.sort_values("v_wall")
        slow = grp[thermo.slow_speeds(grp["v_wall"], slow_fraction)]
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


def temperature_ratios(results: Path) -> pd.DataFrame:
    """T_k/T_g and T_m/T_g (both T_m forms) at the slowest and fastest speed of each sweep."""
    runs = _table(results, "sweep_runs")
    rows = []
    for nu, grp in runs.groupby(runs["nu"].round(4)) if not runs.empty else []:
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


def tm_form_agreement(results: Path) -> pd.DataFrame:
    """Median |log10(T_m/T_g)| and |log10(T_m/T_k)| over each sweep for both T_m forms."""
    runs = _table(results, "sweep_runs")
    rows = []
    for nu, grp in runs.groupby(runs["nu"].round(4)) if not runs.empty else []:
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


def strains(results: Path) -> pd.DataFrame:
    """Strain covered by each shear run (and whether max_time capped it)."""
    runs = pd.concat(
        [_table(results, "steady_runs"), _table(results, "sweep_runs")], ignore_index=True
    )
    if runs.empty:
        return runs
    return runs[["protocol", "nu", "v_wall", "strain", "strain_analysed"]].assign(
        nu=runs["nu"].round(4)
    )


def stationarity_table(results: Path) -> pd.DataFrame:
    """Per sweep run: start, steady verdict, drifts of U and T_g (relative, with t) and the
    strain it needed to become stationary."""
    runs = _table(results, "sweep_runs")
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
        "strain_to_steady",
    ]
    out = runs[[c for c in cols if c in runs]].assign(nu=runs["nu"].round(4))
    return out.sort_values(["nu", "v_wall", "seed"], ascending=[True, False, True])


def steady_state_strain(results: Path) -> pd.DataFrame:
    """Strain to steady state from rest (the ladders' first rungs) and after a step down in v:
    median and range over the runs, per nu and start."""
    st = stationarity_table(results)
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


#: dU2 definitions compared in :func:`du2_comparison` (columns dU2_<def>, U_<def> of the rows).
DU2_DEFINITIONS = ("lab", "comoving", "system")


def du2_comparison(results: Path, steady_only: bool = True) -> pd.DataFrame:
    """T_m against T_k and T_g for every dU2 definition and both T_m forms, per nu.

    Each definition is paired with its own U for c_v; the ratios are the medians over
    the sweep's speeds (steady ones when ``steady_only``), with their range.
    """
    runs = _table(results, "sweep_runs")
    rows = []
    if runs.empty or "dU2_comoving" not in runs:
        return pd.DataFrame()
    for nu, grp in runs.groupby(runs["nu"].round(4)):
        for du2 in DU2_DEFINITIONS:
            pick = grp.assign(
                dU2=grp[f"dU2_{du2}"],
                dU2_err=grp[f"dU2_{du2}_err"],
                U_cv=grp[f"U_{du2}"],
                U_cv_err=grp[f"U_{du2}_err"],
            )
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


def overlap(results: Path, other: Path, quantities=("T_k", "T_g", "U", "E_e")) -> pd.DataFrame:
    """Size effect: seed-mean sweep values of two studies at the speeds and nu they share,
    as ratios ``results / other``."""
    a, b = _table(results, "sweep"), _table(other, "sweep")
    if a.empty or b.empty:
        return pd.DataFrame()
    key = [a["nu"].round(4), a["v_wall"]]
    merged = a.assign(nu=key[0]).merge(
        b.assign(nu=b["nu"].round(4)), on=["nu", "v_wall"], suffixes=("", "_other")
    )
    out = merged[["nu", "v_wall"]].copy()
    for q in quantities:
        if q in merged and f"{q}_other" in merged:
            out[f"{q} ratio"] = merged[q] / merged[f"{q}_other"]
    return out


def chi2_survival(chi2: float, dof: int) -> float:
    """P(X >= chi2) for a chi-squared variable with ``dof`` (integer >= 1) degrees of freedom."""
    x = 0.5 * chi2
    if dof % 2 == 0:
        return math.exp(-x) * sum(x**i / math.factorial(i) for i in range(dof // 2))
    tail = sum(x ** (i + 0.5) / math.gamma(i + 1.5) for i in range((dof - 1) // 2))
    return math.erfc(math.sqrt(x)) + math.exp(-x) * tail


def _weighted_line(x, y, err) -> tuple[float, float, float]:
    """Slope, its error and chi^2 of a weighted least-squares line (weights 1/err^2)."""
    w = 1.0 / np.square(err)
    X = np.column_stack([np.ones_like(x), x])
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    coef = cov @ (X.T @ (w * y))
    return float(coef[1]), float(math.sqrt(cov[1, 1])), float(np.sum(w * (y - X @ coef) ** 2))


def lnv_law_test(results: Path, nu: float = 0.86, n_slow: int = 5) -> pd.DataFrame:
    """Is one line in ln v consistent with the slowest steady speeds of a sweep?

    For U and T_g over the ``n_slow`` slowest steady speeds: the weighted line's slope,
    its chi^2 and p-value (one ln v law fits if p is not small), and the slopes of the
    slower and the faster three of them (sharing the middle speed when ``n_slow = 5``).
    """
    sw = _table(results, "sweep")
    if sw.empty:
        return pd.DataFrame()
    grp = sw[(sw["nu"].round(4) == round(nu, 4)) & sw.get("steady", True)].sort_values("v_wall")
    grp = grp.iloc[:n_slow]
    rows = []
    for q in ("U", "T_g"):
        x, y, e = np.log(grp["v_wall"].to_numpy()), grp[q].to_numpy(), grp[f"{q}_err"].to_numpy()
        if len(x) < 3:
            continue
        slope, slope_err, chi2 = _weighted_line(x, y, e)
        dof = len(x) - 2
        slow = _weighted_line(x[:3], y[:3], e[:3])
        fast = _weighted_line(x[-3:], y[-3:], e[-3:])
        rows.append(
            {
                "quantity": q,
                "speeds": len(x),
                "v_max": float(grp["v_wall"].max()),
                "slope": slope,
                "slope_err": slope_err,
                "chi2": chi2,
                "dof": dof,
                "p": chi2_survival(chi2, dof),
                "slow slope": slow[0],
                "slow slope_err": slow[1],
                "fast slope": fast[0],
                "fast slope_err": fast[1],
                "difference/sigma": (fast[0] - slow[0]) / math.hypot(slow[1], fast[1]),
            }
        )
    return pd.DataFrame(rows)


def main_numbers(results: Path) -> dict:
    """The headline numbers of a study, for side-by-side comparisons."""
    out = {"study": Path(results).name}
    st = steady_ratios(results)
    for _, r in st.iterrows():
        out[f"T_e/T_k nu={r['nu']:g}"] = r["T_e/T_k"]
    ft = fits(results)
    for _, r in ft.iterrows():
        out[f"a nu={r['nu']:g}"] = r["a"]
    sw = _table(results, "sweep_runs")
    for _, r in sw.iterrows():
        key = f"nu={round(r['nu'], 4):g} v={r['v_wall']:g}"
        out[f"T_k {key}"] = r["T_k"]
        out[f"T_g {key}"] = r["T_g"]
    return out


#: Analysis settings varied by :func:`analysis_sensitivity` (factors on the study's values).
SENSITIVITY_FACTORS = {"cell_width": (0.5, 2.0), "window_frames": (0.5, 2.0)}


def analysis_sensitivity(
    results: Path,
    settings: AnalysisSettings | dict | None = None,
    runs_glob: str = "steady/*/*/seed~*",
) -> pd.DataFrame:
    """How the system values of finished runs move when cells and windows change.

    Each run matching ``runs_glob`` is re-analysed with ``cell_width`` and
    ``window_frames`` multiplied by the factors of :data:`SENSITIVITY_FACTORS`
    (one at a time); rows give T_k, T_e, E_e, T_g relative to the study's own
    analysis.
    """
    rows = []
    for run_dir in sorted(Path(results).glob(runs_glob)):
        if not (run_dir / "meta.json").exists():
            continue
        base_settings = resolve(settings)
        base = tables.analyze_run(run_dir, base_settings)[1].iloc[0]
        run = run_dir.relative_to(results).as_posix()
        for key, factors in SENSITIVITY_FACTORS.items():
            for f in factors:
                old = getattr(base_settings, key)
                new = max(1, int(round(old * f))) if key == "window_frames" else old * f
                label = f"{key}={new:g}"
                try:
                    row = tables.analyze_run(run_dir, base_settings.replace(**{key: new}))[1].iloc[
                        0
                    ]
                except ValueError as exc:  # e.g. fewer frames than one window
                    rows.append({"run": run, "setting": label, "error": str(exc)})
                    continue
                rows.append(
                    {
                        "run": run,
                        "setting": label,
                        **{f"{q}/base": row[q] / base[q] for q in ("T_k", "T_e", "E_e", "T_g")},
                    }
                )
    return pd.DataFrame(rows)


def markdown_table(df: pd.DataFrame) -> str:
    """A table as Markdown, floats with 3 significant digits."""
    if df.empty:
        return "(no data)\n"
    cols = list(df.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in df.iterrows():
        lines.append(
            "| "
            + " | ".join(
                f"{r[c]:.3g}" if isinstance(r[c], (float, np.floating)) else str(r[c]) for c in cols
            )
            + " |"
        )
    return "\n".join(lines) + "\n"


def report(results: Path, compare=()) -> str:
    """Every reproduction number of ``results`` as Markdown, with other studies beside it."""
    parts = [
        f"# Reproduction numbers of {results}\n",
        f"Crossover nu_c (E_e = T_k during the ramp): {crossover_nu(results):.4f}\n",
        "## y-dependence (ramp profiles)\n",
        markdown_table(y_dependence(results)),
        "## Steady runs\n",
        markdown_table(steady_ratios(results)),
        "## Power-law and ln v fits\n",
        markdown_table(fits(results)),
        "## ln v fit quality (slow half of the speeds)\n",
        markdown_table(lnv_quality(results)),
        "## Temperature ratios at the sweep endpoints\n",
        markdown_table(temperature_ratios(results)),
        "## Which T_m form\n",
        markdown_table(tm_form_agreement(results)),
        "## Strain covered\n",
        markdown_table(strains(results)),
        "## Stationarity of the sweep runs\n",
        markdown_table(stationarity_table(results)),
        "## Strain to steady state\n",
        markdown_table(steady_state_strain(results)),
        "## One ln v line over the slowest steady speeds? (nu = 0.86)\n",
        markdown_table(lnv_law_test(results)),
        "## dU2 definition x T_m form (steady speeds)\n",
        markdown_table(du2_comparison(results)),
        "## Mechanics: pressure, mu_eff, I, R_E, momentum balance, energy closure\n",
        markdown_table(mechanics_table(results)),
        "## Does R_E predict E_e/T_k?\n",
        markdown_table(re_crossover(results)),
        "## Heat flux: Fourier test and local balance (steady runs)\n",
        markdown_table(heat_table(results)),
        "## Heat flux over the sweeps (steady runs, seed mean and error)\n",
        markdown_table(heat_by_speed(results)),
    ]
    if compare:
        table = (
            pd.DataFrame([main_numbers(Path(r)) for r in (results, *compare)]).set_index("study").T
        )
        parts += [
            "## Main numbers side by side\n",
            markdown_table(table.reset_index().rename(columns={"index": "quantity"})),
        ]
        for other in compare:
            parts += [
                f"## Shared sweep points: {Path(results).name} / {Path(other).name}\n",
                markdown_table(overlap(results, Path(other))),
            ]
    return "\n".join(parts)
