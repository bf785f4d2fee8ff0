"""The distribution figures: per-particle energies, velocity fluctuations, scaled energies
and contact forces, with their equilibrium references.
"""

from __future__ import annotations

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..stats.shapes import EQUILIBRIUM_GAMMA_SHAPES, VELOCITY_COMPONENTS, gamma_pdf, gaussian_pdf
from ..study.studytables import nominal_nu
from .common import ENERGY_UNIT, mark_empty
from .registry import study_figure


@study_figure("energy_distributions")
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
            mark_empty(ax, "energy distributions")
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


@study_figure("velocity_distributions", "distribution_shapes")
def velocity_distributions(vel: pd.DataFrame, shapes: pd.DataFrame):
    """Distributions of the velocity fluctuations about the local mean flow, scaled by their rms.

    Rows: steady runs per nu, sweep runs per wall speed; columns ``u'_x``, ``u'_y``;
    log-linear, with the unit Gaussian (dashed).  Legends give the tail exponent
    ``alpha`` of ``P ~ exp(-c |u/rms|^alpha)`` beyond one rms, with its block-bootstrap
    error (:func:`analysis.study.distributions.distribution_tables`).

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
                mark_empty(ax, f"{protocol} runs with velocity distributions")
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


@study_figure("scaled_energy_distributions", "force_distributions")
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
            mark_empty(kin, f"{protocol} runs with energy distributions")
            mark_empty(el, f"{protocol} runs with energy distributions")
            continue
        # the single-contact curves are dotted in each run's colour; the first one drawn
        # carries their legend entry (none if no run has them)
        contact_key = r"one contact, $f_n^2/\langle f_n^2\rangle$ (dotted, each run's colour)"
        for colour, style, label, grp in runs:
            for ax, kind in ((kin, "kinetic"), (el, "elastic")):
                x, pdf = _centres(grp[grp["kind"] == kind], log=True)
                ax.loglog(x, pdf, style, color=colour, lw=1.0, label=label)
            if label in contact:
                c = contact[label]
                x, pdf = _centres(c[c["quantity"] == "e_contact"], log=False)
                if np.isfinite(pdf).any() and len(x):
                    el.loglog(x, pdf, ":", color=colour, lw=0.8, label=contact_key)
                    contact_key = "_one contact"  # a leading "_" keeps it out of the legend
        for shape, style, name in (
            (all_dof, "k--", f"Gamma({all_dof:g}): equilibrium, {grains}"),
            (translations, "k:", f"Gamma({translations:g}): equilibrium, translations alone"),
        ):
            kin.loglog(grid, gamma_pdf(grid, shape), style, lw=0.8, label=name)
        kin.set_xlabel(rf"$e_{{kin}}' / \langle e_{{kin}}' \rangle$ ({protocol} runs)")
        el.set_xlabel(rf"$e_{{el}} / \langle e_{{el}} \rangle$ ({protocol} runs)")
        for ax in row:
            ax.set_ylabel("probability density")
            ax.set_ylim(bottom=1e-6)
            ax.legend(fontsize=6)
    return fig


@study_figure("force_distributions", "distribution_shapes")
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
            mark_empty(ax, f"{protocol} runs with contact forces")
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
