"""Distributions of per-particle energies across a study's runs.

Each run's histograms and moments are accumulated in its one pass
(:class:`analysis.runpass.histograms.EnergyHistograms`) and written beside its other
tables (:data:`analysis.core.rundir.HISTOGRAMS_TABLE`, :data:`analysis.core.rundir.MOMENTS_TABLE`);
this module gathers them into the study's tables, each row labelled with its
run's ``nu``, ``v_wall`` and ``seed``.  Nothing here reads a dump.

:func:`distribution_tables` does the same for the shapes of the distributions
(:class:`analysis.runpass.fluctuations.FluctuationHistograms`, :mod:`analysis.stats.shapes`):
each run's histograms scaled by its final rms or mean (the bin edges divided by it, which is exact),
and the fitted tail exponents, flatness and Gamma shapes with their block-bootstrap errors.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..core import rundir
from ..core.runmeta import RunMeta
from ..core.tables import read_table
from ..stats import shapes
from ..stats.shapes import SUM_COLUMNS, VELOCITY_COMPONENTS

#: Names of the two per-particle energies in the distribution table.
ENERGY_KINDS = {"e_kin": "kinetic", "e_el": "elastic"}


def _labels(meta: RunMeta) -> dict:
    return {"nu": meta.nu, "v_wall": meta.v_wall, "seed": meta.seed}


def _shape_labels(meta: RunMeta) -> dict:
    return {"protocol": meta.protocol} | _labels(meta)


def energy_distribution_table(run_dirs) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Histograms and moments of per-particle energies of each run, labelled by its parameters.

    Parameters
    ----------
    run_dirs : sequence of path
        Analysed runs (their ``meta.json`` and per-run histogram and moment tables).

    Returns
    -------
    hist : DataFrame
        The runs' histograms (``quantity, bin_lo, bin_hi, count, pdf``) with ``kind``
        (``kinetic`` or ``elastic``), ``nu, v_wall, seed``.
    moments : DataFrame
        The runs' moments (:meth:`analysis.runpass.histograms.EnergyHistograms.result`) with
        ``nu, v_wall, seed``.
    """
    hists, moments = [], []
    for run_dir in map(Path, run_dirs):
        labels = _labels(RunMeta.read(run_dir))
        hist = read_table(run_dir / rundir.HISTOGRAMS_TABLE)
        hists.append(hist.assign(kind=hist["quantity"].map(ENERGY_KINDS), **labels))
        moments.append(read_table(run_dir / rundir.MOMENTS_TABLE).assign(**labels))
    if not hists:
        return pd.DataFrame(), pd.DataFrame()
    return pd.concat(hists, ignore_index=True), pd.concat(moments, ignore_index=True)


#: Gamma shapes reported per energy: of ``e_kin`` (``k_kin``) and ``e_el`` (``k_el``).
GAMMA_SHAPES = {"e_kin": "k_kin", "e_el": "k_el"}


def _scaled_rows(lo, hi, counts, n: int, scale: float) -> pd.DataFrame:
    """Bins divided by ``scale``; pdf normalised over all ``n`` samples of the run."""
    lo, hi = np.asarray(lo, dtype=float) / scale, np.asarray(hi, dtype=float) / scale
    counts = np.asarray(counts)
    return pd.DataFrame(
        {"x_lo": lo, "x_hi": hi, "count": counts, "pdf": counts / (max(n, 1) * (hi - lo))}
    )


def run_distributions(run_dir) -> dict[str, pd.DataFrame]:
    """The scaled distributions and their shapes of one analysed run.

    Parameters
    ----------
    run_dir : path
        An analysed run: ``meta.json``, the energy histograms and moments, the fluctuation
        histograms and power sums (:mod:`analysis.core.rundir`).

    Returns
    -------
    dict
        ``velocity``: ``quantity`` (``u, v``), ``x_lo, x_hi`` (in units of the run's rms of
        that component), ``count, pdf``.  ``energies``: ``kind`` (``kinetic, elastic``),
        ``x_lo, x_hi`` (in units of the run's mean energy), ``count, pdf`` (disks without
        contacts are in the elastic normalisation, not in its logarithmic bins).
        ``forces``: ``quantity`` ``f_n`` (``x = f_n/<f_n>``) and ``e_contact``
        (``x = f_n^2/<f_n^2>``, the energy ``f_n^2/2k_n`` of a linear contact over its
        mean), ``x_lo, x_hi, count, pdf``.  ``shapes``: one row, see
        :func:`distribution_tables`.  Each row is labelled ``protocol, nu, v_wall, seed``.
    """
    run_dir = Path(run_dir)
    labels = _shape_labels(RunMeta.read(run_dir))
    hist = read_table(run_dir / rundir.FLUCTUATION_HISTOGRAMS_TABLE)
    sums_table = read_table(run_dir / rundir.FLUCTUATION_MOMENTS_TABLE)
    n_blocks = int(sums_table["block"].max()) + 1
    sums = {
        q: g.sort_values("block")[list(SUM_COLUMNS)].to_numpy(dtype=float)
        for q, g in sums_table.groupby("quantity")
    }
    per_block = {}
    for q, g in hist.groupby("quantity"):
        g = g.sort_values(["block", "bin_lo"])
        counts = g["count"].to_numpy().reshape(n_blocks, -1)
        first = g[g["block"] == 0]
        edges = np.append(first["bin_lo"].to_numpy(), first["bin_hi"].to_numpy()[-1])
        per_block[q] = (edges, counts)
    shape = {"n_blocks": n_blocks}
    velocity, forces = [], []
    for q in VELOCITY_COMPONENTS:
        total = sums[q].sum(axis=0)
        flat, flat_err = shapes.block_bootstrap(shapes.flatness, sums[q])
        shape |= {f"flatness_{q}": float(flat), f"flatness_{q}_err": float(flat_err)}
        if q not in per_block:
            continue
        edges, counts = per_block[q]
        fit = shapes.tail_bootstrap(edges, counts, sums[q], symmetric=True)
        shape |= {
            f"alpha_{q}": fit["alpha"],
            f"alpha_{q}_err": fit["alpha_err"],
            f"c_{q}": fit["c"],
            f"n_tail_{q}": fit["n_tail"],
        }
        rows = _scaled_rows(edges[:-1], edges[1:], counts.sum(axis=0), total[0], shapes.rms(total))
        velocity.append(rows.assign(quantity=q))
    if "f_n" in per_block:
        edges, counts = per_block["f_n"]
        total = sums["f_n"].sum(axis=0)
        fit = shapes.tail_bootstrap(edges, counts, sums["f_n"], symmetric=False, alpha=1.0)
        shape |= {"beta_f": fit["c"], "beta_f_err": fit["c_err"], "n_tail_f": fit["n_tail"]}
        n, f_mean = int(total[0]), shapes.mean(total)
        c = counts.sum(axis=0)
        forces.append(_scaled_rows(edges[:-1], edges[1:], c, n, f_mean).assign(quantity="f_n"))
        # the contact energy f^2/2k_n over its mean: the same counts in edges f^2/<f^2>
        mean_f2 = total[2] / total[0]
        forces.append(
            _scaled_rows(edges[:-1] ** 2, edges[1:] ** 2, c, n, mean_f2).assign(
                quantity="e_contact"
            )
        )
    for q, name in GAMMA_SHAPES.items():
        k, k_err = shapes.block_bootstrap(shapes.gamma_shape, sums[q])
        shape |= {name: float(k), f"{name}_err": float(k_err)}
    e_hist = read_table(run_dir / rundir.HISTOGRAMS_TABLE)
    e_mom = read_table(run_dir / rundir.MOMENTS_TABLE).set_index("quantity")
    energies = [
        _scaled_rows(
            g["bin_lo"],
            g["bin_hi"],
            g["count"],
            int(e_mom.loc[q, "n"]),
            float(e_mom.loc[q, "mean"]),
        ).assign(kind=ENERGY_KINDS[q])
        for q, g in e_hist.groupby("quantity")
        if e_mom.loc[q, "mean"] > 0
    ]

    def labelled(frames):
        return pd.concat(frames, ignore_index=True).assign(**labels) if frames else pd.DataFrame()

    return {
        "velocity": labelled(velocity),
        "energies": labelled(energies),
        "forces": labelled(forces),
        "shapes": pd.DataFrame([labels | shape]),
    }


#: The tables of :func:`distribution_tables`, in order.
DISTRIBUTION_TABLES = ("velocity", "energies", "forces", "shapes")


def distribution_tables(run_dirs) -> dict[str, pd.DataFrame]:
    """The scaled distributions and their shapes of every run (:func:`run_distributions`).

    Parameters
    ----------
    run_dirs : sequence of path
        Analysed steady and sweep runs.

    Returns
    -------
    dict
        :data:`DISTRIBUTION_TABLES`, each the runs' tables one after the other.  The
        ``shapes`` table has one row per run: ``protocol, nu, v_wall, seed, n_blocks``;
        per velocity component ``q`` in ``u, v``: ``alpha_q, alpha_q_err`` (exponent of
        the tail ``exp(-c |u'/rms|^alpha)`` beyond one rms), ``c_q``, ``n_tail_q``,
        ``flatness_q, flatness_q_err`` (``<u'^4>/<u'^2>^2``); ``beta_f, beta_f_err``
        (decay rate of ``exp(-beta f_n/<f_n>)`` beyond the mean), ``n_tail_f``;
        ``k_kin, k_kin_err, k_el, k_el_err`` (moment-matched Gamma shapes of the scaled
        energies).  Errors: block bootstrap (:mod:`analysis.stats.shapes`).
    """
    per_run = [run_distributions(d) for d in run_dirs]
    out = {}
    for name in DISTRIBUTION_TABLES:
        frames = [r[name] for r in per_run if not r[name].empty]
        out[name] = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    return out
