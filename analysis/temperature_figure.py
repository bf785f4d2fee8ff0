"""The figure of every effective temperature at the same state points
(:func:`temperature_comparison`, drawn from ``temperature_comparison.csv``)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

#: Each member's markers are shifted along I by this factor per member, so that members
#: measured at the same state do not overprint one another.
DODGE = 1.04
#: Each temperature's column, marker, colour and legend label (one key per definition).
MEMBERS = (
    ("T_k", "v", "tab:blue", r"$T_k$ (kinetic)"),
    ("T_g", "s", "tab:orange", r"$T_g$ (generalized)"),
    ("T_m", "D", "tab:green", r"$T_m$ (energy fluctuations)"),
    ("T_ER_all", "o", "tab:red", r"$T_{ER}$ (Einstein, all disks)"),
    ("T_ER_light", "<", "tab:pink", r"$T_{ER}$ light tracers"),
    ("T_ER_heavy", ">", "tab:brown", r"$T_{ER}$ heavy tracers"),
    ("T_GK", "^", "tab:purple", r"$T_{GK}$ (Green-Kubo)"),
    ("T_rho", "P", "tab:gray", r"$T_\rho$ (density)"),
)


def temperature_comparison(table: pd.DataFrame):
    """Every temperature in units of ``P d_m^2`` against the inertial number, one panel per
    volume fraction, with seed errors; the members of one state are spread along I by
    :data:`DODGE` per member so that they do not overprint.  A member that is missing at a
    point (not measured, or not in its linear regime) is not drawn; one that is not positive
    (an estimate lost in its error) is marked by an open marker at the bottom of the axis and
    named in the panel.

    Parameters
    ----------
    table : DataFrame
        :func:`analysis.temperature_comparison.compare`.
    """
    nus = sorted(table["nu"].unique()) if not table.empty else []
    fig = Figure(figsize=(4.6 * max(1, len(nus)) + 2.4, 4.0), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, max(1, len(nus)), squeeze=False)[0])
    if not nus:
        axes[0].text(0.5, 0.5, "no response runs in this study", ha="center", va="center",
                     transform=axes[0].transAxes)  # fmt: skip
        axes[0].set_axis_off()
        return fig
    for ax, nu in zip(axes, nus):
        here = table[np.isclose(table["nu"], nu)].sort_values("I")
        lost = []
        positive = here[[f"{q}_over_P" for q, *_ in MEMBERS]].to_numpy()
        floor = np.nanmin(np.where(positive > 0, positive, np.nan)) / 3.0
        for k, (q, marker, colour, label) in enumerate(MEMBERS):
            ratio, err = here[f"{q}_over_P"], here[f"{q}_over_P_err"]
            x = here["I"] * DODGE ** (k - (len(MEMBERS) - 1) / 2)
            good = ratio > 0
            if good.any():
                ax.errorbar(x[good], ratio[good], yerr=err[good], fmt=marker,
                            color=colour, ms=6, capsize=2, label=label)  # fmt: skip
            bad = ratio.notna() & ~good
            if bad.any():
                ax.plot(x[bad], np.full(int(bad.sum()), floor), marker, mfc="none",
                        color=colour, ms=6)  # fmt: skip
                lost.append(label)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(rf"inertial number $I$ (members offset by {DODGE - 1:.0%} each)")
        ax.set_ylabel(r"$T\,/\,(P d_m^2)$")
        ax.set_title(f"ν = {nu:.3g}")
        if lost:
            ax.text(0.02, 0.02, "not positive (open, at the bottom): " + ", ".join(lost),
                    transform=ax.transAxes, fontsize=6, va="bottom")  # fmt: skip
        if not np.isfinite(here[[f"T_ER_{s}_over_P" for s in ("all", "light", "heavy")]]).any(
            axis=None
        ):
            ax.text(0.02, 0.98, r"no $T_{ER}$ in its linear regime at this ν", fontsize=6,
                    transform=ax.transAxes, va="top")  # fmt: skip
    handles, labels = axes[0].get_legend_handles_labels()
    for ax in axes[1:]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, loc="outside right upper", fontsize=7)
    return fig
