"""Figures of the robustness studies: each variant against the baseline at equal inertial
number, and U/(P d_m^2) against I for several force laws on one axis.

``python -m analysis.figures.robustness BASELINE VARIANT [VARIANT ...] -o OUT_DIR`` draws both
from the studies' tables (``results/<study>`` or shipped ``docs/results/<study>``
directories): ``robustness_ratios.png`` (:func:`robustness_ratios`, the ratios of
:func:`analysis.study.robustness.compare_at_equal_I`) and ``scaled_energy_against_I.png``
(:func:`scaled_energy_against_I`, every study given, the baseline first).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..study import robustness
from ..study.studytables import StudyTables, finished_study
from . import figure_files
from .common import tidy_log_ticks

#: Axis label of each observable of :data:`analysis.study.robustness.AT_EQUAL_I`.
OBSERVABLE_LABELS = {
    "U/(P d^2)": r"$U/(P d_m^2)$",
    "T_g/(P d^2)": r"$T_g/(P d_m^2)$",
    "mu_eff": r"$\mu_{eff}$",
    "T_k/T_g": r"$T_k/T_g$",
    "E_e/T_k": r"$E_e/T_k$",
}
#: Marker of each variant, in the order given (one colour and marker per variant: one key).
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "<", ">", "h")


def variant_label(name: str) -> str:
    """A study's name without the ``robust_`` prefix the robustness configs give it."""
    return name.removeprefix("robust_")


def robustness_ratios(comparisons: pd.DataFrame) -> Figure:
    """Each observable's ratio variant / baseline at equal I, with its error, per variant.

    Parameters
    ----------
    comparisons : DataFrame
        Rows of :func:`analysis.study.robustness.compare_at_equal_I` for one or more variants
        (columns ``study, observable, nu, I, ratio, ratio_err``).

    Returns
    -------
    Figure
        One row of panels per observable, one column per volume fraction; the band of a
        "detail" (a factor :data:`analysis.study.robustness.DETAIL` either way) shaded, the
        factor :data:`analysis.study.robustness.NOT_A_DETAIL` dashed.  A ratio that is not
        positive (a log axis cannot show it) is marked by a cross on the lower edge.
    """
    if comparisons.empty:
        raise ValueError("robustness_ratios: no comparison rows (no variant overlaps the baseline)")
    observables = [o for o in robustness.AT_EQUAL_I if o in set(comparisons["observable"])]
    nus = sorted(comparisons["nu"].unique(), reverse=True)
    studies = list(dict.fromkeys(comparisons["study"]))
    fig = Figure(figsize=(3.6 * len(nus) + 1.8, 2.2 * len(observables)), layout="constrained")
    axes = fig.subplots(len(observables), len(nus), sharex="col", squeeze=False)
    colours = {s: f"C{k}" for k, s in enumerate(studies)}
    for row, name in enumerate(observables):
        for col, nu in enumerate(nus):
            ax = axes[row, col]
            ax.axhspan(1 / robustness.DETAIL, robustness.DETAIL, color="0.9", zorder=0)
            for bound in (1 / robustness.NOT_A_DETAIL, robustness.NOT_A_DETAIL):
                ax.axhline(bound, color="0.5", ls="--", lw=0.8)
            ax.axhline(1.0, color="0.3", lw=0.8)
            at = (comparisons["observable"] == name) & np.isclose(comparisons["nu"], nu)
            sel = comparisons[at]
            for k, study in enumerate(studies):
                pts = sel[sel["study"] == study]
                good = pts["ratio"] > 0
                ax.errorbar(
                    pts["I"][good], pts["ratio"][good], yerr=pts["ratio_err"][good],
                    fmt=MARKERS[k % len(MARKERS)], color=colours[study], ms=4, capsize=2,
                    label=variant_label(study) if row == 0 and col == 0 else None,
                )  # fmt: skip
                if (~good).any():  # not drawable on a log axis: marked at the lower edge
                    ax.plot(pts["I"][~good], np.full((~good).sum(), 0.3), "x",
                            color=colours[study], transform=ax.get_xaxis_transform())  # fmt: skip
            ax.set_xscale("log")
            ax.set_yscale("log")
            if row == 0:
                ax.set_title(f"ν = {nu:g}")
            if col == 0:
                ax.set_ylabel(f"{OBSERVABLE_LABELS[name]}\nvariant / baseline")
            if row == len(observables) - 1:
                ax.set_xlabel("inertial number $I$")
    fig.legend(loc="outside right upper", title="variant", fontsize=8)
    return tidy_log_ticks(fig)


def scaled_energy_against_I(studies: list[StudyTables], nu: float = 0.86) -> Figure:
    """``U/(P d_m^2)`` against the inertial number at ``nu`` for each study (seed means of the
    steady sweep runs, :func:`analysis.study.robustness.point_means`), one colour each.

    Raises
    ------
    ValueError
        If no study has a sweep point at ``nu``.
    """
    fig = Figure(figsize=(5.5, 4.0), layout="constrained")
    ax = fig.subplots()
    drawn = 0
    for k, study in enumerate(studies):
        means = robustness.point_means(study)
        if means.empty:
            continue
        pts = means[np.isclose(means["nu"], nu)].sort_values("I")
        if pts.empty:
            continue
        ax.errorbar(
            pts["I"], pts["U/(P d^2)"], xerr=pts["I_err"], yerr=pts["U/(P d^2)_err"],
            fmt=f"{MARKERS[k % len(MARKERS)]}-", color=f"C{k}", ms=4, capsize=2,
            label=variant_label(study.name),
        )  # fmt: skip
        drawn += 1
    if not drawn:
        raise ValueError(f"scaled_energy_against_I: no study has sweep points at nu = {nu:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("inertial number $I$")
    ax.set_ylabel(r"$U/(P d_m^2)$")
    ax.set_title(f"ν = {nu:g}, seed means")
    ax.legend(fontsize=8)
    return tidy_log_ticks(fig)


def main(argv=None) -> None:
    """Draw both robustness figures (module docstring)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("baseline", help="the baseline study's directory")
    ap.add_argument("variants", nargs="+", help="the variant studies' directories")
    ap.add_argument("-o", "--out", required=True, help="directory for the PNG and PDF files")
    ap.add_argument(
        "--energy-studies",
        nargs="+",
        metavar="STUDY",
        help="the studies of the U/(P d_m^2) figure (default: the baseline and every variant), "
        "e.g. the friction laws",
    )
    args = ap.parse_args(argv)
    baseline = finished_study(args.baseline)
    variants = [finished_study(v) for v in args.variants]
    energy = [finished_study(s) for s in args.energy_studies] if args.energy_studies else None
    comparisons = pd.concat(
        [robustness.compare_at_equal_I(v, baseline) for v in variants], ignore_index=True
    )
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, fig in (
        ("robustness_ratios", robustness_ratios(comparisons)),
        ("scaled_energy_against_I", scaled_energy_against_I(energy or [baseline, *variants])),
    ):
        figure_files.save(fig, out / f"{name}.png", out / f"{name}.pdf")
        print(f"wrote {out / name}.png")


if __name__ == "__main__":
    main()
