"""The distribution figures: per-particle energies, velocity fluctuations, scaled energies
and contact forces, with their equilibrium references.
"""

from __future__ import annotations

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..stats.shapes import EQUILIBRIUM_GAMMA_SHAPES, VELOCITY_COMPONENTS, gamma_pdf, gaussian_pdf
from ..study.studytables import nominal_nu
from .common import ENERGY_UNIT, colour_key, mark_empty, style_key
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
#: The parameters in the keys, in math type (an upright v and ν look alike).
_KEY_NAMES = {"nu": r"$\nu$", "v_wall": r"$v$"}


def _runs_by(df: pd.DataFrame, protocol: str, key: str):
    """The runs of ``protocol`` in ``df``, coloured by ``key`` and styled by the other
    parameter: ``(runs, keys)``, ``runs`` a list of ``(colour, line style, label, rows)``
    (seeds of one state share colour and style), ``keys`` the legend keys of the colours
    and, where the other parameter varies, of the line styles."""
    if df.empty or "protocol" not in df:
        return [], []
    sub = df[df["protocol"] == protocol].assign(_nu=lambda d: nominal_nu(d))
    if sub.empty:
        return [], []
    other = "v_wall" if key == "nu" else "nu"
    key_col, other_col = ("_nu" if key == "nu" else key), ("_nu" if other == "nu" else other)
    values, others = sorted(sub[key_col].unique()), sorted(sub[other_col].unique())
    colours = matplotlib.colormaps["viridis"](np.linspace(0.0, 0.9, max(len(values), 1)))
    runs = []
    for (nu, v, seed), grp in sub.groupby(["_nu", "v_wall", "seed"]):
        run = {"_nu": nu, "v_wall": v}
        label = f"ν = {nu:.3g}, v = {v:g}, seed {seed}"
        style = _LINE_STYLES[others.index(run[other_col]) % len(_LINE_STYLES)]
        runs.append((colours[values.index(run[key_col])], style, label, grp))
    keys = [colour_key(c, f"{_KEY_NAMES[key]} = {x:.3g}") for c, x in zip(colours, values)]
    if len(others) > 1:
        keys += [
            style_key(_LINE_STYLES[k % len(_LINE_STYLES)], f"{_KEY_NAMES[other]} = {x:.3g}")
            for k, x in enumerate(others)
        ]
    return runs, keys


def _key_outside(ax, handles, title: str) -> None:
    """The row's key to the right of its last panel (inside, it covered the curves)."""
    ax.legend(
        handles=handles, fontsize=6, title=title, title_fontsize=6,
        loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
    )  # fmt: skip


def _centres(grp: pd.DataFrame, log: bool = False):
    """Bin centres (geometric for log bins) and pdf of the occupied bins."""
    keep = grp["pdf"] > 0
    lo, hi = grp["x_lo"][keep], grp["x_hi"][keep]
    return (np.sqrt(lo * hi) if log else 0.5 * (lo + hi)), grp["pdf"][keep]


def _drawn(ax, label: str) -> Line2D:
    """The curve drawn on ``ax`` under ``label`` (a reference curve, as its own key)."""
    return next(line for line in ax.lines if line.get_label() == label)


@study_figure("velocity_distributions")
def velocity_distributions(vel: pd.DataFrame):
    """Distributions of the velocity fluctuations about the local mean flow, scaled by their rms.

    Rows: steady runs coloured by nu, sweep runs by wall speed (the other parameter by the
    line style, seeds alike); columns ``u'_x``, ``u'_y``; log-linear, with the unit Gaussian
    (dashed).  The tail exponents ``alpha`` of each run are in the ``distribution_shapes``
    table.

    Parameters
    ----------
    vel : DataFrame
        ``protocol, nu, v_wall, seed, quantity ('u' or 'v'), x_lo, x_hi, pdf``.
    """
    rows = [(protocol, *_runs_by(vel, protocol, key)) for protocol, key in DISTRIBUTION_ROWS]
    rows = [row for row in rows if row[1]] or rows[:1]  # a protocol without runs: no row
    fig = Figure(figsize=(10.5, 3.5 * len(rows)), layout="constrained")
    axes = fig.subplots(len(rows), len(VELOCITY_COMPONENTS), squeeze=False)
    grid = np.linspace(-5.0, 5.0, 201)
    for row, (protocol, runs, keys) in zip(axes, rows):
        for ax, (q, name) in zip(row, VELOCITY_COMPONENTS.items()):
            if not runs:
                mark_empty(ax, "runs with velocity distributions")
                continue
            for colour, style, label, grp in runs:
                x, pdf = _centres(grp[grp["quantity"] == q])
                ax.semilogy(x, pdf, style, color=colour, lw=1.0, label=label)
            ax.semilogy(grid, gaussian_pdf(grid), "k--", lw=0.8, label="unit Gaussian")
            ax.set_xlabel(f"${name}$ / rms ({protocol} runs)")
            ax.set_ylabel("probability density")
        if runs:
            gaussian = _drawn(row[-1], "unit Gaussian")
            _key_outside(row[-1], [*keys, gaussian], f"{protocol} runs")
    return fig


@study_figure("scaled_energy_distributions", "force_distributions")
def scaled_energy_distributions(energies: pd.DataFrame, forces: pd.DataFrame, dimension: int = 2):
    """Per-particle kinetic and elastic energies scaled by their means, with references.

    Rows: steady runs coloured by nu, sweep runs by wall speed (as
    :func:`velocity_distributions`).  Left: ``e_kin'/<e_kin'>`` with the equilibrium
    references, Gamma distributions of unit mean and shape 3/2 (two translations and one
    rotation at one temperature) and 1 (the translations alone, exponential); for spheres
    (``dimension`` 3) shapes 3 (three and three) and 3/2.  Right: ``e_el/<e_el>`` (no
    equilibrium reference) beside the energy of a single contact ``f_n^2/<f_n^2>`` from the
    measured normal forces (dotted, in each run's colour).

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
    rows = [(p, k, *_runs_by(energies, p, k)) for p, k in DISTRIBUTION_ROWS]
    rows = [row for row in rows if row[2]] or rows[:1]  # a protocol without runs: no row
    fig = Figure(figsize=(10.5, 3.5 * len(rows)), layout="constrained")
    axes = fig.subplots(len(rows), 2, squeeze=False)
    grid = np.logspace(-4, 1.5, 200)
    for row, (protocol, key, runs, keys) in zip(axes, rows):
        contact = {label: g for _, _, label, g in _runs_by(forces, protocol, key)[0]}
        kin, el = row
        if not runs:
            mark_empty(kin, "runs with energy distributions")
            mark_empty(el, "runs with energy distributions")
            continue
        contact_key = None
        for colour, style, label, grp in runs:
            for ax, kind in ((kin, "kinetic"), (el, "elastic")):
                x, pdf = _centres(grp[grp["kind"] == kind], log=True)
                ax.loglog(x, pdf, style, color=colour, lw=1.0, label=label)
            if label in contact:
                c = contact[label]
                x, pdf = _centres(c[c["quantity"] == "e_contact"], log=False)
                if np.isfinite(pdf).any() and len(x):
                    (contact_key,) = el.loglog(x, pdf, ":", color=colour, lw=0.8)
        references = []
        for shape, style, name in (
            (all_dof, "k--", f"Gamma({all_dof:g}): equilibrium, {grains}"),
            (translations, "k:", f"Gamma({translations:g}): equilibrium, translations alone"),
        ):
            references += kin.loglog(grid, gamma_pdf(grid, shape), style, lw=0.8, label=name)
        if contact_key is not None:  # the key of the dotted single-contact curves
            references.append(
                style_key(":", r"one contact, $f_n^2/\langle f_n^2\rangle$ (right, run colours)")
            )
        kin.set_xlabel(rf"$e_{{kin}}' / \langle e_{{kin}}' \rangle$ ({protocol} runs)")
        el.set_xlabel(rf"$e_{{el}} / \langle e_{{el}} \rangle$ ({protocol} runs)")
        for ax in row:
            ax.set_ylabel("probability density")
            ax.set_ylim(bottom=1e-6)
        _key_outside(el, keys + references, f"{protocol} runs")
    return fig


@study_figure("force_distributions")
def force_distributions(forces: pd.DataFrame):
    """Distribution of the normal contact force ``P(f_n/<f_n>)`` per nu and per wall speed.

    Repulsive contacts of flow disks with flow and wall disks; log-linear, with the unit
    exponential (dotted).  Steady runs coloured by nu, sweep runs by wall speed (as
    :func:`velocity_distributions`).  The decay rates ``beta`` of ``P ~ exp(-beta
    f_n/<f_n>)`` beyond the mean are in the ``distribution_shapes`` table.

    Parameters
    ----------
    forces : DataFrame
        ``protocol, nu, v_wall, seed, quantity ('f_n' or 'e_contact'), x_lo, x_hi, pdf``.
    """
    panels = [(p, *_runs_by(forces, p, k)) for p, k in DISTRIBUTION_ROWS]
    panels = [panel for panel in panels if panel[1]] or panels[:1]
    fig = Figure(figsize=(5.6 * len(panels), 3.8), layout="constrained")
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    grid = np.linspace(0.0, 8.0, 100)
    for ax, (protocol, runs, keys) in zip(axes, panels):
        if not runs:
            mark_empty(ax, "runs with contact forces")
            continue
        for colour, style, label, grp in runs:
            x, pdf = _centres(grp[grp["quantity"] == "f_n"])
            ax.semilogy(x, pdf, style, color=colour, lw=1.0, label=label)
        ax.semilogy(grid, np.exp(-grid), "k:", lw=0.8, label=r"$e^{-f}$")
        ax.set_xlabel(rf"$f_n / \langle f_n \rangle$ ({protocol} runs)")
        ax.set_ylabel("probability density")
        _key_outside(ax, keys + [_drawn(ax, r"$e^{-f}$")], f"{protocol} runs")
    return fig
