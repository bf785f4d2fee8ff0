"""The figures of the runs' mechanics: E_e/T_k against R_E, the rheology, the scaling with the
inertial number, and the heat-flux profiles.
"""

from __future__ import annotations

import itertools

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..core import estimates
from ..core.cells import LEES_EDWARDS
from ..study.studytables import nominal_nu
from .common import ENERGY_UNIT, GEOMETRY_NAMES, errorbar_by_steadiness, mark_empty, steady_mask
from .registry import study_figure


def runs_of(steady_runs: pd.DataFrame, sweep_runs: pd.DataFrame) -> pd.DataFrame:
    """Steady and sweep run rows in one table (``protocol`` tells them apart)."""
    frames = [df for df in (steady_runs, sweep_runs) if not df.empty and "P" in df]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


#: Marker of each protocol in the run-level figures.
PROTOCOL_MARKERS = {"steady": "s", "sweep": "o"}


def _scatter_runs(ax, runs: pd.DataFrame, x: str, y, yerr=None, xerr=None) -> None:
    """One point per run, coloured by nu, marked by protocol; unsteady runs open.  In a study
    with both geometries the Lees-Edwards runs have a thicker marker edge and their label."""
    colours = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    nus = sorted(nominal_nu(runs).unique())
    mixed = "geometry" in runs and runs["geometry"].nunique() > 1
    geometry = runs["geometry"] if mixed else pd.Series("", index=runs.index)
    for k, nu in enumerate(nus):
        for (protocol, marker), geo in itertools.product(
            PROTOCOL_MARKERS.items(), sorted(geometry.unique())
        ):
            sel = (nominal_nu(runs) == nu) & (runs["protocol"] == protocol) & (geometry == geo)
            if not sel.any():
                continue
            where = f", {GEOMETRY_NAMES.get(geo, geo)}" if mixed else ""
            grp = runs[sel]
            errorbar_by_steadiness(
                ax,
                grp[x].to_numpy(),
                (grp.eval(y) if isinstance(y, str) else y[sel]).to_numpy(),
                None if xerr is None else xerr[sel].to_numpy(),
                None if yerr is None else yerr[sel].to_numpy(),
                steady_mask(grp),
                marker,
                f"ν={nu:.3g} {protocol}{where}",
                color=colours[k % len(colours)],
                ms=4,
                capsize=2,
                **({"mew": 1.5} if geo == LEES_EDWARDS and mixed else {}),
            )


#: The estimate R_E of each contact law and dimension
#: (analysis.core.estimates.elastic_kinetic_ratio_of_run): a 2D pressure is a force per length.
R_E_LABELS = {
    ("hooke", 2): r"$R_E = (P d_m)^2 / (k_n m v^2)$",
    ("hertz", 2): r"$R_E = (P / E_y d_m)^{2/3} P / (\rho v^2)$",
    ("hooke", 3): r"$R_E = (P d_m^2)^2 / (k_n m v^2)$",
    ("hertz", 3): r"$R_E = (P / E_y)^{2/3} P / (\rho v^2)$",
}


def _one_model(runs: pd.DataFrame) -> tuple[str, int] | None:
    """The contact law and dimension of every row (rows analysed before the columns existed
    are linear springs, 2D), or None if the rows mix them."""
    laws = runs["contact_law"].fillna("hooke") if "contact_law" in runs else ["hooke"] * len(runs)
    dims = runs["dimension"].fillna(2) if "dimension" in runs else [2] * len(runs)
    models = {(str(law), int(dim)) for law, dim in zip(laws, dims)}
    return models.pop() if len(models) == 1 else None


@study_figure("steady_runs", "sweep_runs")
def elastic_kinetic_ratio(steady_runs: pd.DataFrame, sweep_runs: pd.DataFrame):
    """E_e / T_k against the estimate R_E from the measured pressure and the wall speed.

    One point per run (steady and sweep runs); the solid line is the power law fitted to
    every run (:func:`analysis.core.estimates.power_law_fit`, the report's), the dashed line is
    ``E_e / T_k = R_E``, the dotted lines mark 1 on both axes (the crossover the paper's
    estimate predicts).

    Parameters
    ----------
    steady_runs, sweep_runs : DataFrame
        System rows with ``R_E, E_e, T_k, nu, protocol, steady`` and ``*_err``.
    """
    runs = runs_of(steady_runs, sweep_runs)
    fig = Figure(figsize=(6.8, 4.2), layout="constrained")
    ax = fig.subplots()
    if runs.empty:
        mark_empty(ax, "runs with stress columns")
        return fig
    ratio = runs["E_e"] / runs["T_k"]
    err = ratio * np.hypot(runs["E_e_err"] / runs["E_e"], runs["T_k_err"] / runs["T_k"])
    _scatter_runs(ax, runs, "R_E", ratio, yerr=err, xerr=runs["R_E_err"])
    lo = np.nanmin([runs["R_E"].min(), ratio.min(), 0.5])
    hi = np.nanmax([runs["R_E"].max(), ratio.max(), 2.0])
    ax.plot([lo, hi], [lo, hi], "k--", lw=0.8, label=r"$E_e/T_k = R_E$")
    # the power law the report quotes: every run, a line in log-log (claims.re_crossover)
    fit = estimates.power_law_fit(runs["R_E"], ratio)
    if fit["n"] >= 3:
        line = np.array([lo, hi])
        law = rf"{fit['prefactor_A']:.3g}\,R_E^{{{fit['slope_b']:.2f}}}"
        ax.plot(
            line,
            fit["prefactor_A"] * line ** fit["slope_b"],
            "k-",
            lw=1.0,
            label=rf"fit to every run: $E_e/T_k = {law}$",
        )
    ax.axhline(1.0, color="grey", ls=":", lw=0.8)
    ax.axvline(1.0, color="grey", ls=":", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(R_E_LABELS.get(_one_model(runs), r"$R_E$ (each run's contact law)"))
    ax.set_ylabel(r"$E_e / T_k$")
    fig.legend(*ax.get_legend_handles_labels(), fontsize=7, loc="outside right upper")
    return fig


@study_figure("steady_runs", "sweep_runs")
def rheology(steady_runs: pd.DataFrame, sweep_runs: pd.DataFrame):
    """Run-level rheology: mu_eff, nu and T_g / (P d_m^2) against the inertial number I.

    ``I = (v/H) d_m / sqrt(P / rho_grain)`` with the wall shear rate, P the
    pressure and rho_grain the disks' areal density; one point per run.

    Parameters
    ----------
    steady_runs, sweep_runs : DataFrame
        System rows with ``I, mu_eff, nu_measured, T_g, P, nu, protocol, steady``.
    """
    runs = runs_of(steady_runs, sweep_runs)
    fig = Figure(figsize=(14, 3.9), layout="constrained")
    axes = fig.subplots(1, 3)
    if runs.empty:
        for ax in axes:
            mark_empty(ax, "runs with stress columns")
        return fig
    _scatter_runs(axes[0], runs, "I", "mu_eff", yerr=runs["mu_eff_err"], xerr=runs["I_err"])
    axes[0].set_ylabel(r"$\mu_{eff} = -\sigma_{xy}/\sigma_{yy}$")
    _scatter_runs(axes[1], runs, "I", "nu_measured", xerr=runs["I_err"])
    axes[1].set_ylabel(r"volume fraction $\nu$")
    scaled = runs["T_g"] / runs["P"]
    _scatter_runs(axes[2], runs, "I", scaled, yerr=scaled * runs["T_g_err"] / runs["T_g"])
    axes[2].set_yscale("log")
    axes[2].set_ylabel(r"$T_g / (P d_m^2)$")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel(r"inertial number $I$")
    fig.legend(*axes[0].get_legend_handles_labels(), fontsize=7, loc="outside right upper")
    return fig


#: The panels of :func:`inertial_number_scaling`: (label, numerator, denominator or None, log).
SCALING_PANELS = (
    (r"$U / (P d_m^2)$", "U", "P", True),
    (r"$T_g / (P d_m^2)$", "T_g", "P", True),
    (r"$T_k / (P d_m^2)$", "T_k", "P", True),
    (r"$\mu_{eff}$", "mu_eff", None, False),
    (r"$E_e / T_k$", "E_e", "T_k", True),
)
#: Markers of the systems (geometry and size) in :func:`inertial_number_scaling`, in order.
SYSTEM_MARKERS = ("o", "s", "^", "D", "v", "P")


def _system_label(runs: pd.DataFrame) -> pd.Series:
    """``<geometry>, <n_flow> disks`` per run; ``this study`` for rows without the columns
    (tables of runs analysed before the system rows had them)."""
    labels = pd.Series("this study", index=runs.index)
    if {"geometry", "n_flow"} <= set(runs):
        known = runs["geometry"].notna() & runs["n_flow"].notna()
        geometry = runs.loc[known, "geometry"].map(lambda g: GEOMETRY_NAMES.get(g, g))
        disks = runs.loc[known, "n_flow"].astype(int).astype(str)
        labels[known] = geometry + ", " + disks + " disks"
    return labels


def _ratio_with_error(runs: pd.DataFrame, num: str, den: str | None):
    """``num / den`` per run and its error (relative errors in quadrature)."""
    if den is None:
        return runs[num], runs.get(f"{num}_err")
    ratio = runs[num] / runs[den]
    rel = np.hypot(runs[f"{num}_err"] / runs[num], runs[f"{den}_err"] / runs[den])
    return ratio, ratio.abs() * rel


def _steady_range(ax, runs: pd.DataFrame, y: pd.Series) -> None:
    """A linear axis over the steady runs' values: an unsteady run far outside them (a
    transient's negative friction) would squash the rest, so it is drawn at the edge it lies
    beyond (an open triangle) and counted in the panel."""
    steady = steady_mask(runs) & np.isfinite(y.to_numpy(dtype=float))
    if not steady.any() or steady.all():
        return
    lo, hi = float(y[steady].min()), float(y[steady].max())
    pad = 0.1 * (hi - lo) if hi > lo else 0.1 * abs(hi) or 0.1
    lo, hi = lo - pad, hi + pad
    beyond = ~steady & np.isfinite(y.to_numpy(dtype=float)) & ((y < lo) | (y > hi)).to_numpy()
    if not beyond.any():
        return
    ax.set_ylim(lo, hi)
    edge = np.where(y[beyond] < lo, lo, hi)
    ax.plot(runs["I"][beyond], edge, "v", mfc="none", color="0.3", ms=6, clip_on=False)
    ax.text(0.02, 0.02, f"{int(beyond.sum())} unsteady beyond the axis (open triangles)",
            fontsize=6, transform=ax.transAxes)  # fmt: skip


@study_figure("steady_runs", "sweep_runs")
def inertial_number_scaling(steady_runs: pd.DataFrame, sweep_runs: pd.DataFrame, others=None):
    """Energies, temperatures and friction against the inertial number, per system.

    ``U, T_g, T_k`` scaled by the pressure scale ``P d_m^2``, ``mu_eff`` and ``E_e/T_k``
    against ``I = gamma_dot d_m / sqrt(P / rho)``, one point per run: colour by nu; with
    several systems (geometry and number of disks: a study may hold both geometries, and
    ``others`` adds the runs of other studies, e.g. another size) colour by system and
    marker by nu, since their overlap is what the figure shows; steady runs filled,
    unsteady open (on a linear axis, :func:`_steady_range`).  At equal ``I``, not equal
    wall speed, the systems can be compared: the shear rate of a gap scales as ``v/H``.

    Parameters
    ----------
    steady_runs, sweep_runs : DataFrame
        System rows with ``I, P, U, T_g, T_k, E_e, mu_eff`` (and ``_err``), ``nu``,
        ``steady`` and, to tell systems apart, ``geometry, n_flow``.
    others : sequence of DataFrame, optional
        Run rows of further studies (as :func:`runs_of` gives them).
    """
    runs = runs_of(steady_runs, sweep_runs)
    extra = [df for df in (others or ()) if not df.empty and "P" in df]
    runs = pd.concat([runs, *extra], ignore_index=True) if extra else runs
    fig = Figure(figsize=(13.0, 7.2), layout="constrained")
    axes = fig.subplots(2, 3).ravel()
    if runs.empty:
        for ax in axes:
            mark_empty(ax, "runs with stress columns")
        return fig
    system = _system_label(runs)
    systems, nus = sorted(system.unique()), sorted(nominal_nu(runs).unique())
    if len(systems) > 1:
        # the systems' overlap is the point: each system its own colour, nu by the marker
        cycle = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
        colour_of = dict(zip(systems, itertools.cycle(cycle)))
        marker_of = dict(zip(nus, itertools.cycle(SYSTEM_MARKERS)))
        styles = {(nu, n): (colour_of[n], marker_of[nu]) for nu in nus for n in systems}
    else:
        shades = matplotlib.colormaps["viridis"](np.linspace(0.0, 0.85, len(nus)))
        styles = {(nu, systems[0]): (c, SYSTEM_MARKERS[0]) for nu, c in zip(nus, shades)}
    for ax, (label, num, den, log) in zip(axes, SCALING_PANELS):
        y, yerr = _ratio_with_error(runs, num, den)
        for (nu, name), grp in runs.groupby([nominal_nu(runs), system]):
            sel = grp.index
            colour, marker = styles[(nu, name)]
            errorbar_by_steadiness(
                ax,
                grp["I"].to_numpy(),
                y[sel].to_numpy(),
                grp["I_err"].to_numpy() if "I_err" in grp else None,
                None if yerr is None else yerr[sel].to_numpy(),
                steady_mask(grp),
                marker,
                f"ν={nu:.3g}, {name}",
                color=colour,
                ms=4,
                capsize=2,
            )
        ax.set_xscale("log")
        if log and (y > 0).any():
            ax.set_yscale("log")
        else:
            _steady_range(ax, runs, y)
        ax.set_xlabel(r"inertial number $I = \dot\gamma d_m / \sqrt{P/\rho}$")
        ax.set_ylabel(label)
    axes[-1].axis("off")
    axes[-1].legend(*axes[0].get_legend_handles_labels(), fontsize=7, loc="center")
    return fig


@study_figure("heat_profiles")
def heat_profiles(profiles: pd.DataFrame):
    """Temperatures and the flux of fluctuation energy across the gap, per steady nu.

    Top row: T_g and T_k (log axis) against the distance from the moving wall;
    bottom row: ``q_y`` with its kinetic and collisional parts (positive:
    towards the moving wall), with block errors.  Seeds of one nu are drawn
    separately.

    Parameters
    ----------
    profiles : DataFrame
        :func:`analysis.study.aggregate.heat_profiles`.
    """
    nus = sorted(nominal_nu(profiles).unique()) if not profiles.empty else []
    fig = Figure(figsize=(4.0 * max(1, len(nus)), 6.4), layout="constrained")
    axes = fig.subplots(2, max(1, len(nus)), squeeze=False, sharex="col")
    if not nus:
        mark_empty(axes[0][0], "steady runs with heat fluxes")
        mark_empty(axes[1][0], "steady runs with heat fluxes")
        return fig
    for k, nu in enumerate(nus):
        top, bottom = axes[0][k], axes[1][k]
        for seed, grp in profiles[nominal_nu(profiles) == nu].groupby("seed"):
            y = grp["y_from_top"]
            for ax, col, fmt in (
                (top, "T_g", "o-"),
                (top, "T_k", "s--"),
                (bottom, "q_y", "o-"),
                (bottom, "q_y_kin", "v:"),
                (bottom, "q_y_coll", "^--"),
            ):
                ax.errorbar(
                    y,
                    grp[col],
                    yerr=grp[f"{col}_err"],
                    fmt=fmt,
                    ms=3,
                    capsize=2,
                    label=f"{col} seed {seed}",
                )
        top.set_yscale("log")
        top.set_title(f"ν = {nu:.3g}")
        top.set_ylabel("temperature [" + ENERGY_UNIT + "]")
        bottom.axhline(0.0, color="grey", lw=0.6)
        bottom.set_ylabel(r"$q_y$ [$m_d/\tau^3$]")
        bottom.set_xlabel(r"distance from the moving wall [$d_m$]")
        top.legend(fontsize=6)
        bottom.legend(fontsize=6)
    return fig
