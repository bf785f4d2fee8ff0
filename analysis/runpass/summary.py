"""The system row of a run: window means with block errors, stationarity, energy closure.

From a run's cell-window table (:class:`analysis.runpass.windows.CellTable`):
:func:`system_timeseries` gives the per-window system values (particle-weighted
over cells; per-area quantities averaged over the equal-area cells) and
:func:`system_summary` the run's one row of ``system.csv``: the means over the
analysed windows with block-average errors (:func:`block_average`), the
stationarity verdict (:mod:`analysis.stats.stationarity`), the energy closure
(:func:`energy_closure`), ``R_E`` and the heat-flux tests (:mod:`analysis.frame.heat`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..core import estimates, rundir
from ..core.runmeta import RunMeta
from ..core.settings import AnalysisSettings, resolve
from ..frame import energies, heat
from ..frame import stress as stress_
from ..stats import band, equilibration, stationarity
from .windows import WINDOW_COLUMNS, WINDOW_MECHANICS, CellTable

#: Quantities averaged to system values (particle-weighted over cells) with block errors.
#: ``dU2`` and ``U_cv`` are the fluctuation and its matching energy of the ``du2`` setting.
CELL_QUANTITIES = (
    "T_k",
    "T_e",
    "T_g",
    "E_e",
    "E_e_mean",
    "E_kin",
    "U",
    "n_c",
    "x_mean",
    "E_kin_comoving",
    "U_lab",
    "dU2_lab",
    "U_comoving",
    "dU2_comoving",
    "E_e_t",
)
#: Whole-system values of a window (one per window, the same in each of its cells' rows).
WINDOW_QUANTITIES = energies.SYSTEM_STAT_KEYS
#: Per-area cell quantities: the system value of a window is their mean over cells
#: (``sigma_zz`` in 3D runs only).
AREA_QUANTITIES = ("sigma_xx", "sigma_yy", "sigma_xy", "sigma_yx", "sigma_zz", "Gamma")
#: System values derived per window: from the system stress (and, for ``R_E``, the wall
#: speed), and the width of the sheared band from the velocity profile (:mod:`analysis.stats.band`).
DERIVED_QUANTITIES = ("P", "mu_eff", "I", "R_E", "band_width")
SYSTEM_QUANTITIES = CELL_QUANTITIES + WINDOW_QUANTITIES + ("U_cv", "dU2")


def _weighted_by_window(cells_df: pd.DataFrame, quantities) -> pd.DataFrame:
    """Per window, particle-weighted mean of each quantity over cells where it is defined."""
    out = {}
    n = cells_df["n_particles"].to_numpy()
    for q in quantities:
        v = cells_df[q].to_numpy()
        ok = np.isfinite(v) & (n > 0)
        wq = pd.DataFrame(
            {
                "window": cells_df["window"],
                "wv": np.where(ok, n * v, 0.0),
                "w": np.where(ok, n, 0.0),
            }
        )
        g = wq.groupby("window").sum()
        out[q] = g["wv"] / g["w"].where(g["w"] > 0)
    return pd.DataFrame(out)


def system_timeseries(cells_df: pd.DataFrame) -> pd.DataFrame:
    """Per-window system values (particle-weighted averages over cells), e.g. for Fig. 2.

    Returns
    -------
    DataFrame
        One row per window: ``window, t_start, t_end, strain, nu, H``,
        ``n_particles`` (total), and :data:`SYSTEM_QUANTITIES`; with the mechanics
        columns also ``P, mu_eff, I`` and, with ``vx_mean``, ``band_width`` [d_m].
    """
    window_cols = [
        c
        for c in (*WINDOW_COLUMNS[1:], "transient", *WINDOW_QUANTITIES, *WINDOW_MECHANICS)
        if c in cells_df
    ]
    first = cells_df.groupby("window")[window_cols].first()
    total = cells_df.groupby("window")["n_particles"].sum()
    weighted = [q for q in CELL_QUANTITIES if q in cells_df]
    # stress and dissipation density are per area: the system value is the plain mean over
    # the (equal-area) cells
    by_area = cells_df.groupby("window")[[q for q in AREA_QUANTITIES if q in cells_df]].mean()
    ts = pd.concat([first, total, _weighted_by_window(cells_df, weighted), by_area], axis=1)
    if "sigma_yy" in ts:
        ts["P"] = stress_.pressure(ts["sigma_xx"], ts["sigma_yy"], ts.get("sigma_zz"))
        ts["mu_eff"] = stress_.effective_friction(ts["sigma_xy"], ts["sigma_yy"])
        ts["I"] = stress_.inertial_number(ts["gamma_dot_wall"], ts["P"], ts["rho_grain"])
    if {"vx_mean", "v_wall"} <= set(cells_df):
        ts["band_width"] = band.band_width_by_window(cells_df)
    return ts.reset_index()


def block_average(values) -> tuple[float, float]:
    """Mean and block-average standard error ``std(ddof=1) / sqrt(n)`` of per-window values.

    The error is NaN for a single window.
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return np.nan, np.nan
    err = float(np.std(v, ddof=1) / np.sqrt(v.size)) if v.size > 1 else np.nan
    return float(np.mean(v)), err


def system_summary(
    cells_df: pd.DataFrame, meta: RunMeta, settings: AnalysisSettings | dict | None = None
) -> pd.DataFrame:
    """The run's system row: window means of the system values with block errors.

    Only the analysed windows (not ``transient``) enter the means.  The
    stationarity test (:func:`analysis.stationarity.stationarity`) is applied to
    their per-window U, T_g, E_e and T_k against strain, and the strain a run
    needed to reach its stationary part is estimated from all its windows
    (:func:`analysis.stats.equilibration.equilibration_strain` on U and T_g, the larger).

    Returns
    -------
    DataFrame
        One row: ``protocol, geometry`` (``walls`` or ``lees_edwards``), ``n_flow``
        (flow disks), ``nu`` (meta, the prepared packing's), ``nu_measured``
        (mean over analysed windows), ``v_wall, v_star, seed, strain`` (whole
        run), ``start`` (``rest`` or ``ladder``), ``strain_before`` (shear the
        packing had seen before this run), ``strain_analysed`` (covered by the
        analysed windows), ``n_windows, window_frames, n_cells``, ``steady``,
        ``drift_Q, drift_Q_err, drift_Q_t, drift_Q_detectable`` (Q = U, T_g, E_e, T_k),
        ``detectable_drift``, ``drift_critical_t``, ``window_correlation``; for a run with a
        power target ``power_target, power_met, power_chunks``; ``strain_to_steady``, then
        ``Q`` and ``Q_err`` for each of :data:`SYSTEM_QUANTITIES`.
    """
    cfg = resolve(settings)
    full = system_timeseries(cells_df)
    # the fluctuation chosen by the du2 setting and the mean of the same energy (for c_v)
    full["dU2"], full["U_cv"] = full[f"dU2_{cfg.du2}"], full[f"U_{cfg.du2}"]
    ts = full[~full["transient"].astype(bool)] if "transient" in full else full
    n_cells = int(cells_df.groupby("window").size().iloc[0])
    t0, t1 = ts["t_start"].iloc[0], ts["t_end"].iloc[-1]
    H_mean = float(ts["H"].mean())
    row = {
        "protocol": meta.protocol,
        "geometry": meta.geometry,
        "contact_law": meta.contact.name,
        "dimension": meta.dimension,
        "n_flow": meta.n_flow,
        "nu": meta.nu,
        "nu_measured": float(ts["nu"].mean()),
        "v_wall": meta.v_wall,
        "v_star": meta.v_star,
        "seed": meta.seed,
        "strain": meta.strain,
        "strain_analysed": meta.v_wall * (t1 - t0) / H_mean,
        "start": meta.start,
        "strain_before": meta.strain_before,
        "n_windows": len(ts),
        "window_frames": cfg.window_frames,
        "n_cells": n_cells,
        "du2": cfg.du2,
    }
    row.update(
        stationarity.stationarity(
            ts,
            sigma=cfg.steady_sigma,
            tolerance=cfg.steady_tolerance,
            max_correlation=cfg.steady_max_correlation,
            power=cfg.steady_power,
        )
    )
    if meta.power is not None:  # a run continued in chunks of strain to a power target
        row["power_target"] = meta.power.target
        row["power_met"] = meta.power.met
        row["power_chunks"] = meta.power.chunks
    # the later of the two; np.fmax so that one undefined estimate does not hide the other
    to_steady = (equilibration.equilibration_strain(full["strain"], full[q]) for q in ("U", "T_g"))
    row["strain_to_steady"] = float(np.fmax(*to_steady))
    if "P" in ts:
        ts = ts.assign(
            R_E=estimates.elastic_kinetic_ratio_of_run(
                ts["P"], ts["rho_grain"], meta.v_wall, meta, D_MEAN
            )
        )
    mech = [*WINDOW_MECHANICS, *AREA_QUANTITIES, *DERIVED_QUANTITIES]
    for q in (*SYSTEM_QUANTITIES, *mech):
        if q in ts:  # hand-built cell tables (tests, notebooks) may lack the window columns
            row[q], row[q + "_err"] = block_average(ts[q])
    if "P_in" in ts:
        row.update(energy_closure(ts))
    if "q_y" in cells_df:
        profile = heat.strip_profile(cells_df)
        row.update(heat.fourier_test(profile))
        row["heat_balance_closure"] = heat.balance_closure(profile)
    return pd.DataFrame([row])


#: Diameter of the mean disk, the length unit [d_m]: with the grain density it gives the mean
#: disk's mass, the ``m`` of R_E.
D_MEAN = 1.0


def energy_closure(ts: pd.DataFrame) -> dict[str, float]:
    """The energy budget over the windows of ``ts`` (consecutive, analysed).

    ``dE_dt`` is the change of the flow's mechanical energy between the first
    frame of the first window and the last frame of the last, over that time;
    ``energy_closure = (P_in - D_rate - dE_dt) / P_in`` with the window means
    of the wall power and the dissipation rate (:mod:`analysis.frame.budget`).

    The change of ``E`` between two frames is exact; the error is in the rates,
    which are means over frames of sums that fluctuate strongly (much of the
    dissipation comes from a few sliding contacts and brief collisions).
    ``energy_closure_err`` measures it from the windows: in each, the mean of
    ``P_in - D_rate`` over its frames against the exact ``dE/dt`` between its
    first and last frame; the block error of that mismatch over ``P_in``.  The
    closure is consistent with zero where it is within a few of these errors.

    Returns
    -------
    dict
        ``dE_dt`` [m_d d_m^2/tau^3], ``energy_closure`` and ``energy_closure_err``
        (NaN without wall power).
    """
    span = float(ts["t_end"].iloc[-1] - ts["t_start"].iloc[0])
    dE_dt = float(ts["E_total_last"].iloc[-1] - ts["E_total_first"].iloc[0]) / span
    p_in, d_rate = float(ts["P_in"].mean()), float(ts["D_rate"].mean())
    if p_in == 0:
        return {"dE_dt": dE_dt, "energy_closure": np.nan, "energy_closure_err": np.nan}
    exact = (ts["E_total_last"] - ts["E_total_first"]) / (ts["t_end"] - ts["t_start"])
    err = block_average(ts["P_in"] - ts["D_rate"] - exact)[1] / abs(p_in)
    return {
        "dE_dt": dE_dt,
        "energy_closure": (p_in - d_rate - dE_dt) / p_in,
        "energy_closure_err": float(err),
    }


class SystemTable(CellTable):
    """Observer of the one pass: the cell-window table and the system row drawn from it
    (``cells.csv`` and ``system.csv``), as the workflow writes them."""

    files = {"cells": rundir.CELLS_TABLE, "system": rundir.SYSTEM_TABLE}

    def outputs(self, result: pd.DataFrame) -> dict[str, pd.DataFrame]:
        """The cell table ``result`` and its :func:`system_summary`."""
        return {
            "cells": result,
            "system": system_summary(result, self.layout.meta, self.layout.settings),
        }
