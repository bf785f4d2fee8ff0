"""The reproduction report: every number a reproduction of the paper is judged by, as Markdown.

:func:`report` reads a study's tables once (:class:`~analysis.study.studytables.StudyTables`),
computes the numbers of :mod:`analysis.study.claims` from them and renders each as a Markdown
table; :func:`analysis_sensitivity` re-analyses finished runs with other cells and
windows.  From the command line: ``python -m simulation.reproduce results/paper`` (add
``--compare results/other ...`` for a side-by-side table of the main numbers, as in the
sensitivity section of ``docs/reproduction.md``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..core.settings import AnalysisSettings, resolve
from ..runpass import per_run
from . import robustness
from .claim_tests import (
    LNV_LAW_NU,
    distribution_shapes,
    lnv_law_test,
    overlap,
    run_agreement,
)
from .claims import (
    crossover_nu,
    du2_comparison,
    fits,
    heat_by_speed,
    heat_table,
    lnv_quality,
    main_numbers,
    mechanics_table,
    re_crossover,
    stationarity_power,
    stationarity_table,
    steady_ratios,
    steady_state_strain,
    strains,
    temperature_ratios,
    tm_form_agreement,
    y_dependence,
)
from .studytables import StudyTables

#: The report's sections in order: heading and the claim whose table follows it.
SECTIONS = (
    ("y-dependence (ramp profiles)", y_dependence),
    ("Steady runs", steady_ratios),
    ("Power-law and ln v fits", fits),
    ("ln v fit quality (slow half of the speeds)", lnv_quality),
    ("Temperature ratios at the sweep endpoints", temperature_ratios),
    ("Which T_m form", tm_form_agreement),
    ("Strain covered", strains),
    ("Stationarity of the sweep runs", stationarity_table),
    ("Strain to steady state", steady_state_strain),
    ("Power of the stationarity test (drift it finds with 80 % probability)", stationarity_power),
    (
        f"One ln v line, or a line that levels off? (slowest steady speeds, nu = {LNV_LAW_NU:g})",
        lnv_law_test,
    ),
    ("dU2 definition x T_m form (steady speeds)", du2_comparison),
    ("Mechanics: pressure, mu_eff, I, R_E, momentum balance, energy closure", mechanics_table),
    ("Does R_E predict E_e/T_k?", re_crossover),
    ("Heat flux: Fourier test and local balance (steady runs)", heat_table),
    ("Heat flux over the sweeps (steady runs, seed mean and error)", heat_by_speed),
    ("Distribution shapes (claim 10): velocity and force tails, flatness", distribution_shapes),
)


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
        base = per_run.analyze_run(run_dir, base_settings)[1].iloc[0]
        run = run_dir.relative_to(results).as_posix()
        for key, factors in SENSITIVITY_FACTORS.items():
            for f in factors:
                old = getattr(base_settings, key)
                new = max(1, int(round(old * f))) if key == "window_frames" else old * f
                label = f"{key}={new:g}"
                try:
                    row = per_run.analyze_run(run_dir, base_settings.replace(**{key: new}))[1].iloc[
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


def robustness_report(variants, baseline: Path) -> str:
    """The variants against the baseline (:func:`analysis.study.robustness.compare`), and each
    variant's ln v model comparison, as Markdown."""
    base = StudyTables(baseline)
    parts = [f"## Robustness: variants against {baseline}\n"]
    for path in variants:
        variant = StudyTables(path)
        parts += [f"### {variant.name}: at equal speed\n"]
        parts += [markdown_table(robustness.compare(variant, base))]
        parts += [f"### {variant.name}: at equal inertial number\n"]
        parts += [markdown_table(robustness.compare_at_equal_I(variant, base))]
        parts += [
            f"ln v at the slow end ({variant.name}):\n",
            markdown_table(lnv_law_test(variant)),
        ]
    return "\n".join(parts)


def missing_tables(results: Path) -> str | None:
    """Why ``results`` cannot be reported on (no such directory, no ``tables/``, no table in
    it), or None."""
    results = Path(results)
    if not results.is_dir():
        return f"{results}: no such results directory"
    tables_dir = results / "tables"
    if not tables_dir.is_dir() or not any(tables_dir.glob("*.csv")):
        return (
            f"{tables_dir}: no tables (the study has not been aggregated: run "
            "snakemake on its config first)"
        )
    return None


def report(results: Path, compare=()) -> str:
    """Every reproduction number of a study as Markdown, with other studies beside it.

    Parameters
    ----------
    results : Path
        The study's ``results/<study>`` directory.
    compare : sequence of Path
        Other studies' directories: their main numbers side by side with this study's,
        and the ratios at the sweep points they share with it.

    Returns
    -------
    str
        The report; each table of each study is read once.
    """
    study = StudyTables(results)
    parts = [
        f"# Reproduction numbers of {results}\n",
        f"Crossover nu_c (E_e = T_k during the ramp): {crossover_nu(study):.4f}\n",
    ]
    for heading, claim in SECTIONS:
        parts += [f"## {heading}\n", markdown_table(claim(study))]
    if compare:
        others = [StudyTables(r) for r in compare]
        table = pd.DataFrame([main_numbers(s) for s in (study, *others)]).set_index("study").T
        parts += [
            "## Main numbers side by side\n",
            markdown_table(table.reset_index().rename(columns={"index": "quantity"})),
        ]
        for other in others:
            parts += [
                f"## Shared sweep points: {study.name} / {other.name}\n",
                markdown_table(overlap(study, other)),
                f"## The same runs: {study.name} / {other.name} (ratio, z in standard errors)\n",
                markdown_table(run_agreement(study, other)),
            ]
    return "\n".join(parts)
