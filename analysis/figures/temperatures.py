"""The effective-temperature figures: T_ER beside T_k, T_g and T_m
(:func:`effective_temperatures`), and every temperature at the same states
(:func:`temperature_comparison`).
"""

from __future__ import annotations

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from .common import ENERGY_UNIT, mark_empty
from .registry import study_figure

#: Markers of the candidate temperatures in :func:`effective_temperatures`.
CANDIDATE_STYLE = {
    "T_k2": ("v", "T_k (translational)"),
    "T_g": ("s", "T_g"),
    "T_m_comoving": ("D", "T_m (comoving δU²)"),
    "T_m_lab": ("d", "T_m (lab δU²)"),
    "T_m_system": ("P", "T_m (system δU²)"),
}


#: The legend labels of the Einstein-relation markers.
REPORTED, AT_REFERENCE = r"$T_{ER}$ reported", r"$T_{ER}$ at the reference f"
LIGHT, HEAVY = r"$T_{ER}$ light tracers", r"$T_{ER}$ heavy tracers"


@study_figure("effective_temperatures")
def effective_temperatures(eff: pd.DataFrame):
    """The Einstein-relation temperature against the inertial number, beside T_k, T_g, T_m.

    Colour: the volume fraction (one legend); marker: the quantity (another legend, in
    black).  Panel 1: the reported ``T_ER`` of all coloured disks (filled circles: linear
    response, or ``D`` extrapolated to zero field), ``T_ER`` at the reference amplitude
    (open circles: an upper bound where ``D`` grows with the field), the reported ``T_ER`` of
    the light and heavy tracers, and the candidate temperatures (:data:`CANDIDATE_STYLE`,
    open markers, dashed).  Panel 2: ``T_ER / (P d_m^2)``; panel 3: ``T_ER / T_g``: what T_ER
    scales with.  Panel 4: the heat flux's Fourier verdict, the share of strips where ``q_y``
    runs down the gradient of ``T_g`` (filled) and of ``T_k`` (open); 0.5 is a coin toss.
    A value that is not positive (an extrapolation lost in its error) cannot sit on a log
    axis: it is drawn as an open triangle at the bottom of its panel and counted in the panel.

    Parameters
    ----------
    eff : DataFrame
        :func:`analysis.study.effective.effective_temperatures`.
    """
    from matplotlib.lines import Line2D

    fig = Figure(figsize=(17.0, 4.2), layout="constrained")
    left, over_p, over_g, fourier = fig.subplots(1, 4)
    if eff.empty:
        for ax in (left, over_p, over_g, fourier):
            mark_empty(ax, "response runs (config section response)")
        return fig
    candidates = {q: style for q, style in CANDIDATE_STYLE.items() if q in eff}
    nus = sorted(eff["nu"].unique())
    colours = dict(zip(nus, matplotlib.colormaps["viridis"](np.linspace(0.0, 0.85, len(nus)))))
    lost = {left: 0, over_p: 0, over_g: 0}
    floors = {}
    for ax, values in (
        (left, eff[["T_ER_reported", "T_ER", *candidates]].to_numpy(dtype=float)),
        (over_p, (eff["T_ER_reported"] / eff["P"]).to_numpy(dtype=float)),
        (over_g, (eff["T_ER"] / eff["T_g"]).to_numpy(dtype=float)),
    ):
        positive = values[values > 0]
        floors[ax] = positive.min() / 3.0 if positive.size else 1.0

    shown = set()  # the keys of the quantities drawn (a key for nothing drawn is left out)

    def draw(ax, x, y, err, fmt, colour, key=None, **kw):
        y = np.asarray(y, dtype=float)
        good = y > 0
        if np.isfinite(y).any():
            shown.add(key)
        if good.any():
            yerr = None if err is None else np.asarray(err, dtype=float)[good]
            ax.errorbar(np.asarray(x)[good], y[good], yerr=yerr, fmt=fmt, color=colour,
                        capsize=2, **kw)  # fmt: skip
        bad = np.isfinite(y) & ~good
        if bad.any():
            ax.plot(np.asarray(x)[bad], np.full(int(bad.sum()), floors[ax]), "v", mfc="none",
                    color=colour, ms=6)  # fmt: skip
            lost[ax] += int(bad.sum())

    for nu, grp in eff.groupby("nu"):
        c = colours[nu]
        both = grp[grp["species"] == "all"].sort_values("I")
        draw(left, both["I"], both["T_ER_reported"], both["T_ER_reported_err"], "o", c,
             key=REPORTED, ms=6)  # fmt: skip
        draw(left, both["I"], both["T_ER"], both["T_ER_err"], "o", c, key=AT_REFERENCE,
             mfc="none", ms=8)  # fmt: skip
        for species, marker, key in (("light", "<", LIGHT), ("heavy", ">", HEAVY)):
            sp = grp[grp["species"] == species].sort_values("I")
            draw(left, sp["I"], sp["T_ER_reported"], None, marker, c, key=key, ms=4)
        for name, (marker, label) in candidates.items():
            left.plot(both["I"], both[name], marker + "--", mfc="none", color=c, ms=4, lw=0.6)
            if np.isfinite(both[name].to_numpy(dtype=float)).any():
                shown.add(label)
        draw(over_p, both["I"], both["T_ER_reported"] / both["P"],
             both["T_ER_reported_err"] / both["P"], "o-", c, ms=6)  # fmt: skip
        draw(over_g, both["I"], both["T_ER"] / both["T_g"], both["T_ER_err"] / both["T_g"],
             "s--", c, mfc="none", ms=6)  # fmt: skip
        fourier.plot(both["I"], both["fourier_share_T_g"], "o-", color=c)
        fourier.plot(both["I"], both["fourier_share_T_k"], "o--", mfc="none", color=c)
    fourier.axhline(0.5, color="0.6", lw=0.8)
    fourier.set_ylim(0.0, 1.0)
    fourier.set_ylabel(
        r"share of strips with $q_y$ down $\nabla T_g$ (filled), $\nabla T_k$ (open)"
    )
    for ax in (left, over_p, over_g, fourier):
        ax.set_xscale("log")
        ax.set_xlabel(r"inertial number $I = \dot\gamma d_m / \sqrt{P/\rho}$")
    for ax, what in ((left, "temperatures"), (over_p, "reported T_ER"), (over_g, "T_ER")):
        if not (ax.lines or ax.containers):
            mark_empty(ax, what)
            continue
        ax.set_yscale("log")
        if lost[ax]:
            ax.text(0.02, 0.02, f"{lost[ax]} not positive (open triangles)", fontsize=6,
                    transform=ax.transAxes)  # fmt: skip
    left.set_ylabel("temperature [" + ENERGY_UNIT + "]")
    over_p.set_ylabel(r"$T_{ER} / (P d_m^2)$ (reported)")
    over_g.set_ylabel(r"$T_{ER} / T_g$ (at the reference amplitude)")
    k = "k"
    quantities = [
        Line2D([], [], color=k, marker="o", ls="", label=REPORTED),
        Line2D([], [], color=k, marker="o", mfc="none", ls="", label=AT_REFERENCE),
        Line2D([], [], color=k, marker="<", ls="", label=LIGHT),
        Line2D([], [], color=k, marker=">", ls="", label=HEAVY),
        *(
            Line2D([], [], color=k, marker=marker, mfc="none", ls="--", lw=0.6, label=label)
            for marker, label in candidates.values()
        ),
    ]
    volume = [
        Line2D([], [], color=colours[nu], marker="s", ls="", label=f"ν = {nu:.3g}") for nu in nus
    ]
    # outside the panels, so that no key covers data: the quantities (marker), then the
    # volume fractions (colour)
    quantities = [h for h in quantities if h.get_label() in shown]
    fig.legend(handles=quantities, fontsize=6, loc="outside right upper", title="marker")
    fig.legend(handles=volume, fontsize=6, loc="outside right lower", title="colour")
    return fig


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


@study_figure("temperature_comparison")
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
        :func:`analysis.study.temperature_comparison.compare`.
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
