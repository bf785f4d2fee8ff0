"""Profiles across the gap of one run: the mean flow, and the cell table averaged over time.

:func:`velocity_profile` measures the mean flow, both components, from the dumps
(``cells.csv`` holds its x component per cell, ``vx_mean``: with one x-bin,
``gap_profile(cells, ["vx_mean"])`` gives the same x profile without reading a dump);
:func:`gap_profile` averages columns of a run's ``cells.csv`` over its analysed windows
and x-bins.
Both put one row per y-strip, with ``y_mid`` [d_m above the bottom wall's inner
edge] and ``y_from_top = H - y_mid``, the paper's distance from the shearing wall.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..core import rundir
from ..core.runmeta import RunLayout, RunMeta
from ..core.settings import AnalysisSettings
from . import stream
from .stream import Window, WrittenObserver


def _strip_rows(df: pd.DataFrame, quantities) -> pd.DataFrame:
    """Particle-weighted means over the rows of each strip (``cell``), with its position."""
    out = {"cell": [], "y_mid": [], "y_from_top": [], "n_particles": []}
    out.update({q: [] for q in quantities})
    for strip, grp in df.groupby("cell"):
        w = grp["n_particles"].to_numpy()
        y_mid = 0.5 * (grp["y_lo"] + grp["y_hi"]).to_numpy()
        out["cell"].append(int(strip))
        out["y_mid"].append(float(np.mean(y_mid)))
        out["y_from_top"].append(float(np.mean(grp["H"].to_numpy() - y_mid)))
        out["n_particles"].append(float(w.sum() / grp["window"].nunique()))
        for q in quantities:
            v = grp[q].to_numpy(dtype=float)
            ok = np.isfinite(v) & (w > 0)
            out[q].append(float(np.sum(w[ok] * v[ok]) / np.sum(w[ok])) if ok.any() else np.nan)
    return pd.DataFrame(out)


def gap_profile(cells_df: pd.DataFrame, quantities) -> pd.DataFrame:
    """Columns of a cells table averaged per y-strip over the analysed windows and x-bins.

    The mean is weighted by ``n_particles`` over the rows where the quantity is
    defined, as the system values are (:func:`analysis.runpass.summary.system_timeseries`).

    Parameters
    ----------
    cells_df : DataFrame
        A run's ``cells.csv`` (:func:`analysis.runpass.per_run.analyze_run`).
    quantities : sequence of str
        Columns to average; those the table lacks are left out (e.g. columns
        added by a later version of the analysis).

    Returns
    -------
    DataFrame
        One row per strip: ``cell, y_mid, y_from_top`` [d_m], ``n_particles``
        (mean per window), then the quantities present.
    """
    df = cells_df[~cells_df["transient"].astype(bool)] if "transient" in cells_df else cells_df
    return _strip_rows(df, [q for q in quantities if q in df])


class VelocityProfile(WrittenObserver):
    """Observer of the one pass: the mean flow velocity per y-strip over the analysed windows.

    The mean velocity of a strip in a window is the mass-weighted one (its
    centre-of-mass velocity, the mean flow that ``T_k`` is taken about); the
    profile averages it over windows, weighted by the disks in the strip.
    """

    name = "profile"
    files = {"profile": rundir.PROFILE_TABLE}

    def __init__(self, layout: RunLayout):
        self.grid = layout.grid
        self._rows: list[pd.DataFrame] = []

    def observe(self, window: Window) -> None:
        s, grid = window.samples, self.grid
        mass = np.bincount(s["cell"], weights=s["mass"], minlength=grid.n_cells)
        with np.errstate(invalid="ignore", divide="ignore"):
            vx = np.bincount(s["cell"], weights=s["mass"] * s["vx"], minlength=grid.n_cells) / mass
            vy = np.bincount(s["cell"], weights=s["mass"] * s["vy"], minlength=grid.n_cells) / mass
        strip, _ = grid.strip_and_bin(np.arange(grid.n_cells))
        y_lo, y_hi = grid.y_bounds(window.H)
        self._rows.append(
            pd.DataFrame(
                {
                    "window": window.index,
                    "cell": strip,
                    "H": window.H,
                    "y_lo": y_lo[strip],
                    "y_hi": y_hi[strip],
                    "n_particles": np.bincount(s["cell"], minlength=grid.n_cells)
                    / len(window.frames),
                    "vx_mean": vx,
                    "vy_mean": vy,
                }
            )
        )

    def result(self) -> pd.DataFrame:
        """One row per strip: ``cell, y_mid, y_from_top`` [d_m], ``n_particles``,
        ``vx_mean, vy_mean`` [d_m/tau]."""
        return _strip_rows(pd.concat(self._rows, ignore_index=True), ("vx_mean", "vy_mean"))


def velocity_profile(
    run_dir: str | Path,
    settings: AnalysisSettings | dict | None = None,
    backend: str = "numpy",
) -> pd.DataFrame:
    """Mean flow velocity per y-strip over the analysed windows of a run (:class:`VelocityProfile`).

    A pass of its own over the run's dumps; the workflow writes the same table in the
    run's one pass (:data:`analysis.core.rundir.PROFILE_TABLE`).

    Parameters
    ----------
    run_dir : path
        A finished run.
    settings : AnalysisSettings or dict, optional
        Used: ``cell_width``, ``x_bins``, ``window_frames``, ``transient_fraction``.
    backend : {"numpy", "mdanalysis"}
        Per-atom parser.

    Returns
    -------
    DataFrame
        See :meth:`VelocityProfile.result`.
    """
    layout = RunMeta.read(run_dir).layout(settings)
    profile = stream.run_pass(layout, [VelocityProfile(layout)], backend)[VelocityProfile.name]
    return profile
