"""The paper's own figures: Fig. 1 (profiles), Fig. 2 (time series) with the shear-band
width, Fig. 3 (T_g against U) and Fig. 4 (the temperatures against nu).
"""

from __future__ import annotations

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..core.cells import LEES_EDWARDS, WALLS
from ..study.studytables import nominal_nu
from .common import (
    ENERGY_UNIT,
    column,
    errorbar_by_steadiness,
    mark_empty,
    panel_key,
    panel_keys,
    panels_per_nu,
    steady_mask,
)
from .registry import study_figure


@study_figure("ramp_profiles")
def fig1_profiles(profiles: pd.DataFrame, geometry: str = WALLS):
    """Paper Fig. 1: E_e/v^2 and T_k/v^2 against distance y from the shearing wall.

    Parameters
    ----------
    profiles : DataFrame
        Columns ``nu_bin, y_from_top, E_e, T_k, v_wall`` (one row per cell and nu bin).
    geometry : {"walls", "lees_edwards"}
        The study's geometry: in the Lees-Edwards box y is measured from the top of the
        box, which moves at the shear speed but is no wall.
    """
    fig = Figure(figsize=(9, 3.8))
    axes = fig.subplots(1, 2, sharex=True)
    if profiles.empty:
        for ax in axes:
            mark_empty(ax, "ramp profiles")
        return fig
    colors = matplotlib.colormaps["viridis"](np.linspace(0, 0.9, profiles["nu_bin"].nunique()))
    for color, (nu, grp) in zip(colors, profiles.groupby("nu_bin")):
        grp = grp.sort_values("y_from_top")
        for ax, col, marker in ((axes[0], "E_e", "o-"), (axes[1], "T_k", "s-")):
            sel = grp[grp[col] > 0]  # a cell without contacts has E_e = 0: no point on a log axis
            ax.semilogy(
                sel["y_from_top"],
                sel[col] / sel["v_wall"] ** 2,
                marker,
                color=color,
                ms=3,
                label=f"ν={nu:.2f}",
            )
    # an energy over a speed squared is a mass: m_d (d_m/tau)^2 / (d_m/tau)^2
    axes[0].set_ylabel(r"$E_e / v^2$ [$m_d$]")
    axes[1].set_ylabel(r"$T_k / v^2$ [$m_d$]")
    where = "the top of the box" if geometry == LEES_EDWARDS else "the shearing wall"
    for ax in axes:
        ax.set_xlabel(rf"distance from {where} $y$ [$d_m$]")
    axes[1].legend(fontsize=8)
    fig.suptitle("Elastic energy and kinetic temperature across the gap (ramp in ν)")
    return fig


@study_figure("steady_timeseries")
def fig2_timeseries(series: pd.DataFrame):
    """Paper Fig. 2: T_k, T_e and <E_e> (scaled by v^2) against time for each steady nu.

    Parameters
    ----------
    series : DataFrame
        Columns ``nu, crossings, T_k, T_e, E_e_mean, v_wall`` (one row per window);
        ``crossings`` is time in units of the wall's domain-crossing time ``L_x / v``.
    """
    fig, axes, nus = panels_per_nu(series, "steady runs", 3.2, 3.4, sharey=True)
    if not nus:
        return fig
    for ax, nu in zip(axes, nus):
        grp = series[nominal_nu(series) == nu].sort_values("crossings")
        v2 = grp["v_wall"].to_numpy() ** 2
        ax.semilogy(grp["crossings"], grp["T_k"] / v2, "-", label=r"$T_k$")
        ax.semilogy(grp["crossings"], grp["T_e"] / v2, "--", label=r"$T_e$")
        ax.semilogy(grp["crossings"], grp["E_e_mean"] / v2, ":", label=r"$\langle E_e\rangle$")
        ax.set_title(f"ν = {nu:.3g}")
        ax.set_xlabel(r"$t$ [$L_x / v$]")
    axes[0].set_ylabel(r"energy / $v^2$")
    axes[0].legend(fontsize=8)
    return fig


@study_figure("steady_timeseries")
def band_width(series: pd.DataFrame):
    """The width of the sheared band against strain, per steady run, with U beside it.

    Top: ``band_width / H`` (:mod:`analysis.stats.band`: the depth below the moving wall where
    the mean flow falls to 10 % of the wall speed; 0.9 is a uniform shear across the gap).
    Bottom: ``U`` [energy per particle] of the same windows, to see whether the energy
    settles with the band.  One line per nu and seed; transient windows included.

    Parameters
    ----------
    series : DataFrame
        ``steady_timeseries.csv``: ``nu, seed, strain, H, band_width, U`` per window.
    """
    fig = Figure(figsize=(6.4, 6.0), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    if series.empty or "band_width" not in series:
        mark_empty(top, "steady runs with a velocity profile")
        return fig
    nus = sorted(nominal_nu(series).unique())
    colours = dict(zip(nus, matplotlib.colormaps["viridis"](np.linspace(0.0, 0.85, len(nus)))))
    for (nu, seed), grp in series.groupby([nominal_nu(series), "seed"]):
        grp = grp.sort_values("strain")
        label = f"ν = {nu:.3g}, seed {seed}"
        top.plot(
            grp["strain"], grp["band_width"] / grp["H"], "o-", ms=3, color=colours[nu], label=label
        )
        bottom.semilogy(grp["strain"], grp["U"], "o-", ms=3, color=colours[nu])
    top.axhline(0.9, color="0.6", lw=0.8, ls=":")
    top.set_ylim(0.0, 1.05)
    top.set_ylabel(r"band width / $H$")
    top.legend(fontsize=7)
    bottom.set_xlabel(r"strain $\gamma = v t / H$")
    bottom.set_ylabel(r"$U$ [" + ENERGY_UNIT + "]")
    return fig


def _power_law(fit: pd.Series, t_g: np.ndarray) -> np.ndarray:
    return fit["C"] * t_g ** fit["a"]


def _slow_fit(sweep: pd.DataFrame, fits: pd.DataFrame, key: str):
    """(rows, fit) of the slow speeds of panel ``key`` with their ln v fits, or None."""
    fit = fits[panel_key(fits) == key] if not fits.empty else fits
    if fit.empty or not np.isfinite(fit.iloc[0]["v_slow_max"]):
        return None
    f = fit.iloc[0]
    grp = sweep[panel_key(sweep) == key].sort_values("v_wall")
    return grp[grp["v_wall"] <= f["v_slow_max"]], f


@study_figure("sweep", "sweep_fits")
def fig3_tg_vs_u(sweep: pd.DataFrame, fits: pd.DataFrame):
    """Paper Fig. 3: T_g against U (log-log) per nu with the power-law fits U = C T_g^a.

    The fit ``U = C T_g^a`` is drawn, like the data, as ``T_g = (U/C)^(1/a)`` (slope 1/a).
    The paper's inset, U and T_g against ln v for the slow speeds of the densest nu with
    the fits ``U = A + B ln v`` and ``T_g = C' + D ln v``, is a last panel of its own.
    Open markers: speeds whose runs did not pass the stationarity test (not fitted
    when ``analysis.steady_only``).

    Parameters
    ----------
    sweep : DataFrame
        Columns ``nu, v_wall, U, T_g`` (and ``U_err, T_g_err``).
    fits : DataFrame
        One row per nu: ``nu, a, a_err, C`` (power law) and ``A, B, C_prime, D, v_slow_max``
        (``U = A + B ln v``, ``T_g = C_prime + D ln v`` for the slow speeds).
    """
    keys = panel_keys(sweep)
    slow = _slow_fit(sweep, fits, keys[-1]) if keys else None
    n = max(1, len(keys)) + (slow is not None)
    fig = Figure(figsize=(4.2 * n, 3.9), layout="constrained")
    axes = fig.subplots(1, n, squeeze=False)[0]
    if not keys:
        mark_empty(axes[0], "speed sweeps")
        return fig
    for ax, key in zip(axes, keys):
        grp = sweep[panel_key(sweep) == key].sort_values("v_wall")
        errorbar_by_steadiness(
            ax,
            grp["U"].to_numpy(),
            grp["T_g"].to_numpy(),
            column(grp, "U_err"),
            column(grp, "T_g_err"),
            steady_mask(grp),
            "o",
            "data",
            ms=4,
        )
        fit = fits[panel_key(fits) == key] if not fits.empty else fits
        if not fit.empty and np.isfinite(fit.iloc[0]["a"]):
            f = fit.iloc[0]
            t_g = np.geomspace(grp["T_g"].min(), grp["T_g"].max(), 50)
            ax.plot(
                _power_law(f, t_g),
                t_g,
                "-",
                color=ax.containers[0].lines[0].get_color() if ax.containers else None,
                label=f"fit $U = C\\,T_g^{{a}}$ (slope 1/a), a = {f['a']:.2f} ± {f['a_err']:.2f}",
            )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$U$ [" + ENERGY_UNIT + "]")
        ax.set_ylabel(r"$T_g$ [" + ENERGY_UNIT + "]")
        ax.set_title(key)
        ax.legend(fontsize=7, loc="upper left")
    if slow is not None:
        grp, f = slow
        ax = axes[-1]
        ln_v = np.log(grp["v_wall"].to_numpy())
        for q, marker, (a, b), name in (
            ("U", "o", (f["A"], f["B"]), "U"),
            ("T_g", "s", (f["C_prime"], f["D"]), r"$T_g$"),
        ):
            bars = ax.errorbar(
                ln_v, grp[q], yerr=column(grp, f"{q}_err"), fmt=marker, ms=4, capsize=2,
                label=name,
            )  # fmt: skip
            # each ln v fit in the colour of the data it fits, named as what it fits
            ax.plot(
                ln_v, a + b * ln_v, "-", lw=1, color=bars.lines[0].get_color(),
                label=f"fit {name} = {a:.3g} + ({b:.2g}) ln v",
            )  # fmt: skip
        ax.set_xlabel(r"$\ln v$ ($v$ in $d_m/\tau$)")
        ax.set_ylabel(r"$U$, $T_g$ [" + ENERGY_UNIT + "]")
        ax.set_title(f"{keys[-1]}, slow speeds")
        ax.margins(y=0.4)  # head room, so that the key finds a corner free of data
        ax.legend(fontsize=7)
    return fig


@study_figure("sweep")
def fig4_temperatures(sweep: pd.DataFrame):
    """Paper Fig. 4: T_g, T_k and T_m against v per nu; below, the paper's inset, E_kin and
    <E_e> against v.

    The paper draws the energies as insets; here they are a second row of panels, so that
    nothing covers the temperatures.  Open markers: speeds whose runs did not pass the
    stationarity test.  One legend per row (the encoding is the same in every panel).

    Parameters
    ----------
    sweep : DataFrame
        Columns ``nu, v_wall, T_g, T_k, T_m, E_kin, E_e_mean`` and ``*_err``.
    """
    keys = panel_keys(sweep)
    fig = Figure(figsize=(4.2 * max(1, len(keys)) + 1.4, 6.4), layout="constrained")
    grid = fig.subplots(2, max(1, len(keys)), squeeze=False, sharex="col")
    if not keys:
        mark_empty(grid[0][0], "speed sweeps")
        return fig
    rows = (
        (grid[0], "temperature", (("T_g", "o", r"$T_g$"), ("T_k", "s", r"$T_k$"),
                                  ("T_m", "^", r"$T_m$"))),
        (grid[1], "energy", (("E_kin", "o", r"$E_{kin}$"),
                             ("E_e_mean", "s", r"$\langle E_e\rangle$"))),
    )  # fmt: skip
    for axes, what, curves in rows:
        for ax, key in zip(axes, keys):
            grp = sweep[panel_key(sweep) == key].sort_values("v_wall")
            steady = steady_mask(grp)
            for col, marker, label in curves:
                if col not in grp or not np.isfinite(grp[col].to_numpy(dtype=float)).any():
                    continue  # nothing to draw (no fit, no T_m): no legend entry either
                errorbar_by_steadiness(
                    ax,
                    grp["v_wall"].to_numpy(),
                    grp[col].to_numpy(),
                    None,
                    column(grp, f"{col}_err"),
                    steady,
                    marker + "-",
                    label,
                    ms=4,
                    capsize=2,
                )
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_ylabel(f"{what} [" + ENERGY_UNIT + "]")
            if what == "temperature":
                ax.set_title(key)
            else:
                ax.set_xlabel(r"wall speed $v$ [$d_m/\tau$]")
        # one key per row, outside the panels: the union of the panels' entries
        entries = {}
        for ax in axes:
            entries.update(zip(*reversed(ax.get_legend_handles_labels())))
        fig.legend(
            list(entries.values()), list(entries), fontsize=7,
            loc="outside right upper" if what == "temperature" else "outside right lower",
        )  # fmt: skip
    return fig
