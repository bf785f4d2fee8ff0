"""Tables across runs: steady series, sweeps with fits, ramp profiles, heat profiles.

Thin functions over the per-run tables (:mod:`analysis.core.tables`,
:mod:`analysis.runpass.summary`) and :mod:`analysis.study.thermo`; the workflow's aggregate rules
call them, and so can a notebook.  The energy distributions across runs are in
:mod:`analysis.study.distributions`.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..core import tables
from ..core.runmeta import RunMeta
from ..core.settings import DU2_DEFINITIONS
from ..frame import heat
from ..runpass import summary
from . import thermo

#: Quantities averaged into the ramp's y-profiles.
PROFILE_QUANTITIES = ("E_e", "E_e_mean", "T_k", "T_e", "T_g", "n_c")


def concat_tables(paths) -> pd.DataFrame:
    """Concatenate per-run CSV tables (empty frame for no paths)."""
    frames = [tables.read_table(p) for p in paths]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def steady_timeseries(cells_paths) -> pd.DataFrame:
    """Per-window system values of each steady run, with time in wall crossings.

    ``crossings`` = window-centre time divided by ``L_x / v``, the paper's time unit
    (the time the shearing wall takes to cross the domain once).
    """
    out = []
    for path in cells_paths:
        meta, ts = _run_timeseries(path)
        ts.insert(0, "nu_run", meta.nu)
        t_mid = 0.5 * (ts["t_start"] + ts["t_end"])
        ts["crossings"] = t_mid * meta.v_wall / meta.L_x
        out.append(ts)
    if not out:
        return pd.DataFrame()
    ts = pd.concat(out, ignore_index=True)
    # the run's nominal nu labels the series; the measured one stays in nu_measured
    return ts.rename(columns={"nu": "nu_measured", "nu_run": "nu"})


def ramp_timeseries(cells_paths) -> pd.DataFrame:
    """Per-window system values of each ramp run (its measured nu rising), with the run's
    ``v_wall`` and ``seed``: the crossover at each speed (:func:`analysis.study.claims.
    crossover_table`) from the shipped table, without the runs' cell tables."""
    out = [_run_timeseries(path)[1] for path in cells_paths]
    return pd.concat(out, ignore_index=True) if out else pd.DataFrame()


def _run_timeseries(cells_path) -> tuple[RunMeta, pd.DataFrame]:
    """A run's record and its per-window system values (:func:`analysis.runpass.summary.
    system_timeseries` of its cell table), led by the run's ``v_wall`` and ``seed``."""
    meta = RunMeta.read(Path(cells_path).parent)
    ts = summary.system_timeseries(tables.read_table(cells_path))
    ts.insert(0, "v_wall", meta.v_wall)
    ts.insert(1, "seed", meta.seed)
    return meta, ts


def sweeps(system_paths, settings=None) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """Sweep tables: (all run rows, one row per nu and v with c_v and T_m, one fit row per nu).

    One sweep per ``nu`` and ``geometry`` (a column of both tables where the system rows
    have it).  The per-speed table has ``T_m`` of the configured δU² definition and
    ``T_m_<d>`` of every definition ``d`` (:func:`analysis.study.thermo.model_temperature_by_du2`).
    """
    rows = concat_tables(system_paths)
    if rows.empty:
        return rows, pd.DataFrame(), pd.DataFrame()
    per_v, fits = [], []
    every_du2 = all(f"dU2_{d}" in rows for d in DU2_DEFINITIONS)  # tables of older runs lack them
    # one sweep per nu and geometry: a study may hold walls and Lees-Edwards sweeps side by side
    keys = [rows["nu"].round(6)] + ([rows["geometry"]] if "geometry" in rows else [])
    for _, grp in rows.groupby(keys):
        sw, summary = thermo.sweep_from_settings(grp, settings)
        if every_du2:
            by_du2 = thermo.model_temperature_by_du2(grp, settings)
            sw = sw.merge(by_du2, on="v_wall", how="left", validate="one_to_one")
        if "geometry" in grp:
            sw.insert(1, "geometry", grp["geometry"].iloc[0])
            summary = {"geometry": grp["geometry"].iloc[0], **summary}
        per_v.append(sw)
        fits.append(summary)
    return rows, pd.concat(per_v, ignore_index=True), thermo.fit_summary_frame(fits)


def ramp_profiles(cells: pd.DataFrame, nu_bins, halfwidth: float) -> pd.DataFrame:
    """y-profiles of the ramp at given volume fractions (paper Fig. 1).

    For each ``nu_bin``, the windows whose mean nu lies within ``halfwidth`` are
    averaged per cell, weighted by the number of particles.  ``y_from_top`` is the
    distance of the cell centre from the shearing (top) wall [d_m].

    Returns
    -------
    DataFrame
        ``nu_bin, n_windows, cell, y_lo, y_hi, y_from_top, v_wall`` and
        :data:`PROFILE_QUANTITIES`; bins no window reaches are left out.
    """
    out = []
    for nu_bin in nu_bins if not cells.empty else []:
        sel = cells[(cells["nu"] - nu_bin).abs() <= halfwidth]
        if sel.empty:
            continue
        w = sel["n_particles"]
        grouped = sel.assign(**{q: sel[q] * w for q in PROFILE_QUANTITIES}, w=w).groupby("cell")
        sums = grouped[[*PROFILE_QUANTITIES, "w"]].sum()
        prof = sums[list(PROFILE_QUANTITIES)].div(sums["w"].where(sums["w"] > 0), axis=0)
        geo = grouped[["y_lo", "y_hi", "H"]].mean()
        prof = pd.concat([geo, prof], axis=1).reset_index()
        prof["y_from_top"] = prof["H"] - 0.5 * (prof["y_lo"] + prof["y_hi"])
        prof.insert(0, "nu_bin", float(nu_bin))
        prof.insert(1, "n_windows", sel["window"].nunique())
        prof["v_wall"] = float(sel["v_wall"].iloc[0])
        out.append(prof)
    return (
        pd.concat(out, ignore_index=True)
        if out
        else pd.DataFrame(
            columns=[
                "nu_bin",
                "n_windows",
                "cell",
                "y_lo",
                "y_hi",
                "H",
                *PROFILE_QUANTITIES,
                "y_from_top",
                "v_wall",
            ]
        )
    )


def heat_profiles(cells_paths) -> pd.DataFrame:
    """Heat-flux profiles (:func:`analysis.frame.heat.strip_profile`) of runs, labelled by run.

    Returns
    -------
    DataFrame
        One row per run and strip: ``nu, v_wall, seed, H``, then the profile
        columns, with ``y_from_top`` the strip centre's distance from the
        moving wall [d_m].
    """
    out = []
    for path in cells_paths:
        meta = RunMeta.read(Path(path).parent)
        cells = tables.read_table(path)
        if "q_y" not in cells:
            continue
        prof = heat.strip_profile(cells)
        H = float(cells.loc[~cells["transient"].astype(bool), "H"].mean())
        prof.insert(0, "nu", meta.nu)
        prof.insert(1, "v_wall", meta.v_wall)
        prof.insert(2, "seed", meta.seed)
        prof.insert(3, "H", H)
        prof["y_from_top"] = H - prof["y"]
        out.append(prof)
    return pd.concat(out, ignore_index=True) if out else pd.DataFrame()
