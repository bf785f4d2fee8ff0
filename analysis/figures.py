"""The paper's figures from the aggregate tables (matplotlib, PNG + PDF).

Each ``fig*`` function takes tidy DataFrames (as written by the workflow's
aggregate rules) and returns a :class:`matplotlib.figure.Figure`;
:func:`save` writes it.  Energies are per particle in ``m_d (d_m/tau)^2``;
Figs. 1 and 2 scale them by ``v^2`` as the paper does (the mean disk mass is
1, so the paper's additional scaling by the mean mass is implicit).

The figures are plain :class:`~matplotlib.figure.Figure` objects, made without
pyplot: importing this module sets no backend and registers no figure with
pyplot, so it leaves a notebook's or an application's matplotlib setup alone,
and a figure nobody holds is freed like any other object.

The tables of 3D runs (spheres) have the same columns (3D adds ``sigma_zz``, ``W_zz``), so
every figure draws them alike; the equilibrium references of the distribution figures
(the Gamma shape 3/2 of a disk's kinetic energy) are those of disks.
"""

from __future__ import annotations

import itertools

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from .cells import LEES_EDWARDS, WALLS
from .shapes import (
    EQUILIBRIUM_GAMMA_SHAPES,
    VELOCITY_COMPONENTS,
    gamma_pdf,
    gaussian_pdf,
)
from .studytables import nominal_nu
from .temperature_figure import temperature_comparison  # noqa: F401  (drawn by name)

ENERGY_UNIT = r"$m_d (d_m/\tau)^2$"


def _steady_mask(grp: pd.DataFrame) -> np.ndarray:
    """Rows of a sweep table that passed the stationarity test (all, if the table has no flag)."""
    if "steady" not in grp:
        return np.ones(len(grp), dtype=bool)
    return grp["steady"].astype(bool).to_numpy()


def _errorbar_by_steadiness(ax, x, y, xerr, yerr, steady, fmt, label, **kw):
    """Steady points filled, unsteady ones open (and labelled once), same colour."""
    line = ax.errorbar(
        x[steady],
        y[steady],
        xerr=None if xerr is None else xerr[steady],
        yerr=None if yerr is None else yerr[steady],
        fmt=fmt,
        # drawn even when empty, for the colour; a leading "_" keeps it out of the legend
        label=label if steady.any() else f"_{label}",
        **kw,
    )
    if (~steady).any():
        ax.errorbar(
            x[~steady],
            y[~steady],
            xerr=None if xerr is None else xerr[~steady],
            yerr=None if yerr is None else yerr[~steady],
            fmt=fmt.replace("-", ""),
            mfc="none",
            label=f"{label} (not steady)",
            **(kw | {"color": line[0].get_color()}),
        )


def _empty(ax, what: str) -> None:
    ax.text(0.5, 0.5, f"no {what} in this study", ha="center", va="center", transform=ax.transAxes)


#: Names of the geometries in titles and legends.
GEOMETRY_NAMES = {WALLS: "walls", LEES_EDWARDS: "Lees-Edwards"}


def _panel_key(df: pd.DataFrame) -> pd.Series:
    """The panel of each row of a sweep table: ``ν = <nu>``, and its geometry where the table
    holds more than one (a study with walls and Lees-Edwards sweeps side by side)."""
    key = nominal_nu(df).map(lambda nu: f"ν = {nu:.3g}")
    if "geometry" in df and df["geometry"].nunique() > 1:
        key = key + ", " + df["geometry"].map(lambda g: GEOMETRY_NAMES.get(g, g))
    return key


def _panel_keys(df: pd.DataFrame) -> list[str]:
    """The panels of :func:`_panel_key`, by nu, then geometry."""
    if df.empty:
        return []
    order = pd.DataFrame({"nu": nominal_nu(df), "key": _panel_key(df)}).drop_duplicates()
    return order.sort_values(["nu", "key"])["key"].tolist()


def _panels_per_nu(df: pd.DataFrame, what: str, width: float, height: float, sharey: bool = False):
    """One panel per volume fraction in ``df['nu']``: (figure, axes, sorted nu values).

    With no data, one panel saying so and an empty list of nu.
    """
    nus = sorted(nominal_nu(df).unique()) if not df.empty else []
    fig = Figure(figsize=(width * max(1, len(nus)), height))
    axes = fig.subplots(1, max(1, len(nus)), sharey=sharey, squeeze=False)
    if not nus:
        _empty(axes[0][0], what)
    return fig, axes[0], nus


def _panels_per_key(df: pd.DataFrame, what: str, width: float, height: float):
    """One panel per :func:`_panel_keys` of a sweep table: (figure, axes, keys)."""
    keys = _panel_keys(df)
    fig = Figure(figsize=(width * max(1, len(keys)), height))
    axes = fig.subplots(1, max(1, len(keys)), squeeze=False)
    if not keys:
        _empty(axes[0][0], what)
    return fig, axes[0], keys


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
            _empty(ax, "ramp profiles")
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
    axes[0].set_ylabel(r"$E_e / v^2$")
    axes[1].set_ylabel(r"$T_k / v^2$")
    where = "the top of the box" if geometry == LEES_EDWARDS else "the shearing wall"
    for ax in axes:
        ax.set_xlabel(rf"distance from {where} $y$ [$d_m$]")
    axes[1].legend(fontsize=8)
    fig.suptitle("Elastic energy and kinetic temperature across the gap (ramp in ν)")
    return fig


def fig2_timeseries(series: pd.DataFrame):
    """Paper Fig. 2: T_k, T_e and <E_e> (scaled by v^2) against time for each steady nu.

    Parameters
    ----------
    series : DataFrame
        Columns ``nu, crossings, T_k, T_e, E_e_mean, v_wall`` (one row per window);
        ``crossings`` is time in units of the wall's domain-crossing time ``L_x / v``.
    """
    fig, axes, nus = _panels_per_nu(series, "steady runs", 3.2, 3.4, sharey=True)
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


def band_width(series: pd.DataFrame):
    """The width of the sheared band against strain, per steady run, with U beside it.

    Top: ``band_width / H`` (:mod:`analysis.band`: the depth below the moving wall where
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
        _empty(top, "steady runs with a velocity profile")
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


def _col(df: pd.DataFrame, name: str):
    """A column as an array, or None if the table lacks it."""
    return df[name].to_numpy() if name in df else None


def _power_law(fit: pd.Series, t_g: np.ndarray) -> np.ndarray:
    return fit["C"] * t_g ** fit["a"]


def fig3_tg_vs_u(sweep: pd.DataFrame, fits: pd.DataFrame):
    """Paper Fig. 3: T_g against U (log-log) per nu with the power-law fits U = C T_g^a.

    The inset of the densest nu shows U and T_g against ln v for the slow speeds.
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
    fig, axes, keys = _panels_per_key(sweep, "speed sweeps", 4.2, 3.8)
    if not keys:
        return fig
    for ax, key in zip(axes, keys):
        grp = sweep[_panel_key(sweep) == key].sort_values("v_wall")
        _errorbar_by_steadiness(
            ax,
            grp["U"].to_numpy(),
            grp["T_g"].to_numpy(),
            _col(grp, "U_err"),
            _col(grp, "T_g_err"),
            _steady_mask(grp),
            "o",
            "data",
            ms=4,
        )
        fit = fits[_panel_key(fits) == key] if not fits.empty else fits
        if not fit.empty and np.isfinite(fit.iloc[0]["a"]):
            f = fit.iloc[0]
            t_g = np.geomspace(grp["T_g"].min(), grp["T_g"].max(), 50)
            # the fit is U = C T_g^a; drawn, like the data, as T_g against U (slope 1/a)
            ax.plot(
                _power_law(f, t_g),
                t_g,
                "-",
                color=ax.containers[0].lines[0].get_color() if ax.containers else None,
                label=f"fit $U = C\\,T_g^{{a}}$, a = {f['a']:.2f} ± {f['a_err']:.2f}",
            )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$U$ [" + ENERGY_UNIT + "]")
        ax.set_ylabel(r"$T_g$ [" + ENERGY_UNIT + "]")
        ax.set_title(key)
        ax.legend(fontsize=7, loc="upper left")
    # inset: U and T_g against ln v for slow shearing at the densest nu (its last panel)
    key = keys[-1]
    grp = sweep[_panel_key(sweep) == key].sort_values("v_wall")
    fit = fits[_panel_key(fits) == key] if not fits.empty else fits
    if not fit.empty and np.isfinite(fit.iloc[0]["v_slow_max"]):
        f = fit.iloc[0]
        grp = grp[grp["v_wall"] <= f["v_slow_max"]]
        ins = axes[-1].inset_axes([0.58, 0.1, 0.38, 0.33])
        ln_v = np.log(grp["v_wall"].to_numpy())
        for q, marker, (a, b), name in (
            ("U", "o", (f["A"], f["B"]), "U"),
            ("T_g", "s", (f["C_prime"], f["D"]), r"$T_g$"),
        ):
            bars = ins.errorbar(
                ln_v, grp[q], yerr=_col(grp, f"{q}_err"), fmt=marker, ms=3, capsize=1.5,
                label=name,
            )  # fmt: skip
            # each ln v fit in the colour of the data it fits
            ins.plot(ln_v, a + b * ln_v, "-", lw=1, color=bars.lines[0].get_color())
        ins.set_xlabel(r"$\ln v$", fontsize=7)
        ins.set_ylabel(r"$U$, $T_g$", fontsize=7)
        ins.set_title("slow speeds: lines are the ln v fits", fontsize=6)
        ins.tick_params(labelsize=6)
        ins.legend(fontsize=6)
    return fig


def fig4_temperatures(sweep: pd.DataFrame):
    """Paper Fig. 4: T_g, T_k and T_m against v per nu; inset E_kin and <E_e>.

    Open markers: speeds whose runs did not pass the stationarity test.

    Parameters
    ----------
    sweep : DataFrame
        Columns ``nu, v_wall, T_g, T_k, T_m, E_kin, E_e_mean`` and ``*_err``.
    """
    fig, axes, keys = _panels_per_key(sweep, "speed sweeps", 4.2, 3.8)
    if not keys:
        return fig
    for ax, key in zip(axes, keys):
        grp = sweep[_panel_key(sweep) == key].sort_values("v_wall")
        steady = _steady_mask(grp)
        for col, marker, label in (
            ("T_g", "o", r"$T_g$"),
            ("T_k", "s", r"$T_k$"),
            ("T_m", "^", r"$T_m$"),
        ):
            if col not in grp or not np.isfinite(grp[col].to_numpy(dtype=float)).any():
                continue  # nothing to draw (no fit, no T_m): no legend entry either
            _errorbar_by_steadiness(
                ax,
                grp["v_wall"].to_numpy(),
                grp[col].to_numpy(),
                None,
                _col(grp, f"{col}_err"),
                steady,
                marker + "-",
                label,
                ms=4,
                capsize=2,
            )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"wall speed $v$ [$d_m/\tau$]")
        ax.set_ylabel("temperature [" + ENERGY_UNIT + "]")
        ax.set_title(key)
        ax.legend(fontsize=7, loc="upper left", framealpha=0.6)
        ins = ax.inset_axes([0.62, 0.1, 0.35, 0.3])
        ins.loglog(grp["v_wall"], grp["E_kin"], "o-", ms=3, label=r"$E_{kin}$")
        ins.loglog(grp["v_wall"], grp["E_e_mean"], "s-", ms=3, label=r"$\langle E_e\rangle$")
        ins.set_xlabel(r"$v$ [$d_m/\tau$]", fontsize=6)
        ins.set_ylabel("energy", fontsize=6)
        ins.tick_params(labelsize=6)
        ins.legend(fontsize=6)
    return fig


def energy_distributions(dist: pd.DataFrame):
    """Distributions of per-particle kinetic and elastic energies per steady nu.

    Parameters
    ----------
    dist : DataFrame
        Columns ``nu, kind ('kinetic' or 'elastic'), bin_lo, bin_hi, pdf``.
    """
    fig = Figure(figsize=(9, 3.8))
    axes = fig.subplots(1, 2)
    if dist.empty:
        for ax in axes:
            _empty(ax, "energy distributions")
        return fig
    for ax, kind in zip(axes, ("kinetic", "elastic")):
        sub = dist[dist["kind"] == kind]
        for nu, grp in sub.groupby("nu"):
            centre = np.sqrt(grp["bin_lo"] * grp["bin_hi"])
            keep = grp["pdf"] > 0
            ax.loglog(centre[keep], grp["pdf"][keep], "-", label=f"ν={nu:.3g}")
        ax.set_xlabel(f"per-particle {kind} energy [" + ENERGY_UNIT + "]")
        ax.set_ylabel("probability density")
        ax.legend(fontsize=7)
    return fig


#: Rows of the distribution figures: the protocol and the run parameter its colours tell
#: apart (the other one, when it varies too, by the line style).
DISTRIBUTION_ROWS = (("steady", "nu"), ("sweep", "v_wall"))
_LINE_STYLES = ("-", "--", "-.", ":")


def _runs_by(df: pd.DataFrame, protocol: str, key: str):
    """``(colour, line style, label, rows)`` of each run of ``protocol`` in ``df``: colour by
    ``key``, line style by the other parameter."""
    if df.empty or "protocol" not in df:
        return []
    sub = df[df["protocol"] == protocol].assign(_nu=lambda d: nominal_nu(d))
    other = "v_wall" if key == "nu" else "nu"
    key_col, other_col = ("_nu" if key == "nu" else key), ("_nu" if other == "nu" else other)
    values, others = sorted(sub[key_col].unique()), sorted(sub[other_col].unique())
    colours = matplotlib.colormaps["viridis"](np.linspace(0.0, 0.9, max(len(values), 1)))
    out = []
    for (nu, v, seed), grp in sub.groupby(["_nu", "v_wall", "seed"]):
        run = {"_nu": nu, "v_wall": v}
        label = f"ν = {nu:.3g}, v = {v:g}" + (f", seed {seed}" if seed != sub["seed"].min() else "")
        style = _LINE_STYLES[others.index(run[other_col]) % len(_LINE_STYLES)]
        out.append((colours[values.index(run[key_col])], style, label, grp))
    return out


def _shape_of(shapes: pd.DataFrame, grp: pd.DataFrame, column: str) -> str:
    """`` col = value +- err`` of the run of ``grp`` in the shapes table (empty if absent)."""
    if shapes.empty or column not in shapes:
        return ""
    r = grp.iloc[0]
    row = shapes[
        (shapes["protocol"] == r["protocol"])
        & np.isclose(shapes["nu"], r["nu"])
        & np.isclose(shapes["v_wall"], r["v_wall"])
        & (shapes["seed"] == r["seed"])
    ]
    if row.empty or not np.isfinite(row[column].iloc[0]):
        return ""
    return f" {row[column].iloc[0]:.2f} ± {row[column + '_err'].iloc[0]:.2f}"


def _centres(grp: pd.DataFrame, log: bool = False):
    """Bin centres (geometric for log bins) and pdf of the occupied bins."""
    keep = grp["pdf"] > 0
    lo, hi = grp["x_lo"][keep], grp["x_hi"][keep]
    return (np.sqrt(lo * hi) if log else 0.5 * (lo + hi)), grp["pdf"][keep]


def velocity_distributions(vel: pd.DataFrame, shapes: pd.DataFrame):
    """Distributions of the velocity fluctuations about the local mean flow, scaled by their rms.

    Rows: steady runs per nu, sweep runs per wall speed; columns ``u'_x``, ``u'_y``;
    log-linear, with the unit Gaussian (dashed).  Legends give the tail exponent
    ``alpha`` of ``P ~ exp(-c |u/rms|^alpha)`` beyond one rms, with its block-bootstrap
    error (:func:`analysis.distributions.distribution_tables`).

    Parameters
    ----------
    vel : DataFrame
        ``protocol, nu, v_wall, seed, quantity ('u' or 'v'), x_lo, x_hi, pdf``.
    shapes : DataFrame
        The shapes table (``alpha_u, alpha_u_err, alpha_v, alpha_v_err`` per run).
    """
    fig = Figure(figsize=(9.5, 7.0), layout="constrained")
    axes = fig.subplots(len(DISTRIBUTION_ROWS), len(VELOCITY_COMPONENTS), squeeze=False)
    grid = np.linspace(-5.0, 5.0, 201)
    for row, (protocol, key) in zip(axes, DISTRIBUTION_ROWS):
        runs = _runs_by(vel, protocol, key)
        for ax, (q, name) in zip(row, VELOCITY_COMPONENTS.items()):
            if not runs:
                _empty(ax, f"{protocol} runs with velocity distributions")
                continue
            for colour, style, label, grp in runs:
                x, pdf = _centres(grp[grp["quantity"] == q])
                alpha = _shape_of(shapes, grp, f"alpha_{q}")
                text = label + (f", α ={alpha}" if alpha else "")
                ax.semilogy(x, pdf, style, color=colour, lw=1.0, label=text)
            ax.semilogy(grid, gaussian_pdf(grid), "k--", lw=0.8, label="unit Gaussian")
            ax.set_xlabel(f"${name}$ / rms ({protocol} runs)")
            ax.set_ylabel("probability density")
            ax.legend(fontsize=6)
    return fig


def scaled_energy_distributions(energies: pd.DataFrame, forces: pd.DataFrame, dimension: int = 2):
    """Per-particle kinetic and elastic energies scaled by their means, with references.

    Rows: steady runs per nu, sweep runs per wall speed.  Left: ``e_kin'/<e_kin'>`` with
    the equilibrium references, Gamma distributions of unit mean and shape 3/2 (two
    translations and one rotation at one temperature) and 1 (the translations alone,
    exponential); for spheres (``dimension`` 3) shapes 3 (three and three) and 3/2.
    Right: ``e_el/<e_el>`` (no equilibrium reference) beside the energy of a single contact
    ``f_n^2/<f_n^2>`` from the measured normal forces (dotted, same colour).

    Parameters
    ----------
    energies : DataFrame
        ``protocol, nu, v_wall, seed, kind ('kinetic' or 'elastic'), x_lo, x_hi, pdf``.
    forces : DataFrame
        ``protocol, nu, v_wall, seed, quantity ('f_n' or 'e_contact'), x_lo, x_hi, pdf``.
    dimension : int
        2 (disks) or 3 (spheres): which equilibrium references.
    """
    all_dof, translations = EQUILIBRIUM_GAMMA_SHAPES[dimension]
    grains = {2: "2 translations + 1 rotation", 3: "3 translations + 3 rotations"}[dimension]
    fig = Figure(figsize=(9.5, 7.0), layout="constrained")
    axes = fig.subplots(len(DISTRIBUTION_ROWS), 2, squeeze=False)
    grid = np.logspace(-4, 1.5, 200)
    for row, (protocol, key) in zip(axes, DISTRIBUTION_ROWS):
        runs = _runs_by(energies, protocol, key)
        contact = {label: g for _, _, label, g in _runs_by(forces, protocol, key)}
        kin, el = row
        if not runs:
            _empty(kin, f"{protocol} runs with energy distributions")
            _empty(el, f"{protocol} runs with energy distributions")
            continue
        for colour, style, label, grp in runs:
            for ax, kind in ((kin, "kinetic"), (el, "elastic")):
                x, pdf = _centres(grp[grp["kind"] == kind], log=True)
                ax.loglog(x, pdf, style, color=colour, lw=1.0, label=label)
            if label in contact:
                c = contact[label]
                x, pdf = _centres(c[c["quantity"] == "e_contact"], log=False)
                el.loglog(x, pdf, ":", color=colour, lw=0.8)
        for shape, style, name in (
            (all_dof, "k--", f"Gamma({all_dof:g}): equilibrium, {grains}"),
            (translations, "k:", f"Gamma({translations:g}): equilibrium, translations alone"),
        ):
            kin.loglog(grid, gamma_pdf(grid, shape), style, lw=0.8, label=name)
        el.plot([], [], "k:", lw=1.0, label=r"one contact, $f_n^2/\langle f_n^2\rangle$")
        kin.set_xlabel(rf"$e_{{kin}}' / \langle e_{{kin}}' \rangle$ ({protocol} runs)")
        el.set_xlabel(rf"$e_{{el}} / \langle e_{{el}} \rangle$ ({protocol} runs)")
        for ax in row:
            ax.set_ylabel("probability density")
            ax.set_ylim(bottom=1e-6)
            ax.legend(fontsize=6)
    return fig


def force_distributions(forces: pd.DataFrame, shapes: pd.DataFrame):
    """Distribution of the normal contact force ``P(f_n/<f_n>)`` per nu and per wall speed.

    Repulsive contacts of flow disks with flow and wall disks; log-linear, with the unit
    exponential (dotted).  Legends give the decay rate ``beta`` of ``P ~ exp(-beta
    f_n/<f_n>)`` beyond the mean, with its block-bootstrap error.

    Parameters
    ----------
    forces : DataFrame
        ``protocol, nu, v_wall, seed, quantity ('f_n' or 'e_contact'), x_lo, x_hi, pdf``.
    shapes : DataFrame
        The shapes table (``beta_f, beta_f_err`` per run).
    """
    fig = Figure(figsize=(9.5, 3.8), layout="constrained")
    axes = fig.subplots(1, len(DISTRIBUTION_ROWS), squeeze=False)[0]
    grid = np.linspace(0.0, 8.0, 100)
    for ax, (protocol, key) in zip(axes, DISTRIBUTION_ROWS):
        runs = _runs_by(forces, protocol, key)
        if not runs:
            _empty(ax, f"{protocol} runs with contact forces")
            continue
        for colour, style, label, grp in runs:
            x, pdf = _centres(grp[grp["quantity"] == "f_n"])
            beta = _shape_of(shapes, grp, "beta_f")
            text = label + (f", β ={beta}" if beta else "")
            ax.semilogy(x, pdf, style, color=colour, lw=1.0, label=text)
        ax.semilogy(grid, np.exp(-grid), "k:", lw=0.8, label=r"$e^{-f}$")
        ax.set_xlabel(rf"$f_n / \langle f_n \rangle$ ({protocol} runs)")
        ax.set_ylabel("probability density")
        ax.legend(fontsize=6)
    return fig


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
            _errorbar_by_steadiness(
                ax,
                grp[x].to_numpy(),
                (grp.eval(y) if isinstance(y, str) else y[sel]).to_numpy(),
                None if xerr is None else xerr[sel].to_numpy(),
                None if yerr is None else yerr[sel].to_numpy(),
                _steady_mask(grp),
                marker,
                f"ν={nu:.3g} {protocol}{where}",
                color=colours[k % len(colours)],
                ms=4,
                capsize=2,
                **({"mew": 1.5} if geo == LEES_EDWARDS and mixed else {}),
            )


#: The estimate R_E of each contact law and dimension
#: (analysis.estimates.elastic_kinetic_ratio_of_run): a 2D pressure is a force per length.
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


def elastic_kinetic_ratio(steady_runs: pd.DataFrame, sweep_runs: pd.DataFrame):
    """E_e / T_k against the estimate R_E from the measured pressure and the wall speed.

    One point per run (steady and sweep runs); the dashed line is
    ``E_e / T_k = R_E``, the dotted lines mark 1 on both axes (the crossover
    the paper's estimate predicts).

    Parameters
    ----------
    steady_runs, sweep_runs : DataFrame
        System rows with ``R_E, E_e, T_k, nu, protocol, steady`` and ``*_err``.
    """
    runs = runs_of(steady_runs, sweep_runs)
    fig = Figure(figsize=(6.8, 4.2), layout="constrained")
    ax = fig.subplots()
    if runs.empty:
        _empty(ax, "runs with stress columns")
        return fig
    ratio = runs["E_e"] / runs["T_k"]
    err = ratio * np.hypot(runs["E_e_err"] / runs["E_e"], runs["T_k_err"] / runs["T_k"])
    _scatter_runs(ax, runs, "R_E", ratio, yerr=err, xerr=runs["R_E_err"])
    lo = np.nanmin([runs["R_E"].min(), ratio.min(), 0.5])
    hi = np.nanmax([runs["R_E"].max(), ratio.max(), 2.0])
    ax.plot([lo, hi], [lo, hi], "k--", lw=0.8, label=r"$E_e/T_k = R_E$")
    ax.axhline(1.0, color="grey", ls=":", lw=0.8)
    ax.axvline(1.0, color="grey", ls=":", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(R_E_LABELS.get(_one_model(runs), r"$R_E$ (each run's contact law)"))
    ax.set_ylabel(r"$E_e / T_k$")
    fig.legend(*ax.get_legend_handles_labels(), fontsize=7, loc="outside right upper")
    return fig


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
            _empty(ax, "runs with stress columns")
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


def inertial_number_scaling(steady_runs: pd.DataFrame, sweep_runs: pd.DataFrame, others=None):
    """Energies, temperatures and friction against the inertial number, per system.

    ``U, T_g, T_k`` scaled by the pressure scale ``P d_m^2``, ``mu_eff`` and ``E_e/T_k``
    against ``I = gamma_dot d_m / sqrt(P / rho)``, one point per run: colour by nu,
    marker by system (geometry and number of disks: a study may hold both geometries,
    and ``others`` adds the runs of other studies, e.g. another size), steady runs filled,
    unsteady open.  At equal ``I``, not equal wall speed, the systems can be compared: the
    shear rate of a gap scales as ``v/H``.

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
            _empty(ax, "runs with stress columns")
        return fig
    system = _system_label(runs)
    markers = dict(zip(sorted(system.unique()), SYSTEM_MARKERS * 2))
    nus = sorted(nominal_nu(runs).unique())
    colours = dict(zip(nus, matplotlib.colormaps["viridis"](np.linspace(0.0, 0.85, len(nus)))))
    for ax, (label, num, den, log) in zip(axes, SCALING_PANELS):
        y, yerr = _ratio_with_error(runs, num, den)
        for (nu, name), grp in runs.groupby([nominal_nu(runs), system]):
            sel = grp.index
            _errorbar_by_steadiness(
                ax,
                grp["I"].to_numpy(),
                y[sel].to_numpy(),
                grp["I_err"].to_numpy() if "I_err" in grp else None,
                None if yerr is None else yerr[sel].to_numpy(),
                _steady_mask(grp),
                markers[name],
                f"ν={nu:.3g}, {name}",
                color=colours[nu],
                ms=4,
                capsize=2,
            )
        ax.set_xscale("log")
        if log and (y > 0).any():
            ax.set_yscale("log")
        ax.set_xlabel(r"inertial number $I = \dot\gamma d_m / \sqrt{P/\rho}$")
        ax.set_ylabel(label)
    axes[-1].axis("off")
    axes[-1].legend(*axes[0].get_legend_handles_labels(), fontsize=7, loc="center")
    return fig


def heat_profiles(profiles: pd.DataFrame):
    """Temperatures and the flux of fluctuation energy across the gap, per steady nu.

    Top row: T_g and T_k (log axis) against the distance from the moving wall;
    bottom row: ``q_y`` with its kinetic and collisional parts (positive:
    towards the moving wall), with block errors.  Seeds of one nu are drawn
    separately.

    Parameters
    ----------
    profiles : DataFrame
        :func:`analysis.aggregate.heat_profiles`.
    """
    nus = sorted(nominal_nu(profiles).unique()) if not profiles.empty else []
    fig = Figure(figsize=(4.0 * max(1, len(nus)), 6.4), layout="constrained")
    axes = fig.subplots(2, max(1, len(nus)), squeeze=False, sharex="col")
    if not nus:
        _empty(axes[0][0], "steady runs with heat fluxes")
        _empty(axes[1][0], "steady runs with heat fluxes")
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


#: Markers of the candidate temperatures in :func:`effective_temperatures`.
CANDIDATE_STYLE = {
    "T_k2": ("v", "T_k (translational)"),
    "T_g": ("s", "T_g"),
    "T_m_comoving": ("D", "T_m (comoving δU²)"),
    "T_m_lab": ("d", "T_m (lab δU²)"),
    "T_m_system": ("P", "T_m (system δU²)"),
}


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
        :func:`analysis.effective.effective_temperatures`.
    """
    from matplotlib.lines import Line2D

    fig = Figure(figsize=(17.0, 4.2), layout="constrained")
    left, over_p, over_g, fourier = fig.subplots(1, 4)
    if eff.empty:
        for ax in (left, over_p, over_g, fourier):
            _empty(ax, "response runs (config section response)")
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

    def draw(ax, x, y, err, fmt, colour, **kw):
        y = np.asarray(y, dtype=float)
        good = y > 0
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
        draw(left, both["I"], both["T_ER_reported"], both["T_ER_reported_err"], "o", c, ms=6)
        draw(left, both["I"], both["T_ER"], both["T_ER_err"], "o", c, mfc="none", ms=8)
        for species, marker in (("light", "<"), ("heavy", ">")):
            sp = grp[grp["species"] == species].sort_values("I")
            draw(left, sp["I"], sp["T_ER_reported"], None, marker, c, ms=4)
        for name, (marker, _) in candidates.items():
            left.plot(both["I"], both[name], marker + "--", mfc="none", color=c, ms=4, lw=0.6)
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
    for ax in (left, over_p, over_g):
        ax.set_yscale("log")
        if lost[ax]:
            ax.text(0.02, 0.02, f"{lost[ax]} not positive (open triangles)", fontsize=6,
                    transform=ax.transAxes)  # fmt: skip
    left.set_ylabel("temperature [" + ENERGY_UNIT + "]")
    over_p.set_ylabel(r"$T_{ER} / (P d_m^2)$ (reported)")
    over_g.set_ylabel(r"$T_{ER} / T_g$ (at the reference amplitude)")
    k = "k"
    quantities = [
        Line2D([], [], color=k, marker="o", ls="", label=r"$T_{ER}$ reported"),
        Line2D(
            [], [], color=k, marker="o", mfc="none", ls="", label=r"$T_{ER}$ at the reference f"
        ),
        Line2D([], [], color=k, marker="<", ls="", label=r"$T_{ER}$ light tracers"),
        Line2D([], [], color=k, marker=">", ls="", label=r"$T_{ER}$ heavy tracers"),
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
    fig.legend(handles=quantities, fontsize=6, loc="outside right upper", title="marker")
    fig.legend(handles=volume, fontsize=6, loc="outside right lower", title="colour")
    return fig
