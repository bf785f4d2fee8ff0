"""Which temperature is a temperature: the Einstein-relation T_ER against T_k, T_g and T_m.

From the response runs' per-run tables (``einstein.csv`` and ``system.csv``, written by
the one pass, :mod:`analysis.runpass.tracers`) and the study's sweep table (``T_m``):

:func:`response_runs`
    One row per response run and selection of disks (``all``, ``light``, ``heavy``): the
    estimates with the run's parameters (``nu``, ``v_wall``, ``seed``,
    ``force_per_pressure``) and its system values (``P``, ``I``, ``T_k``, ``T_g``,
    ``E_e``), with the run's heat-flux Fourier shares.
:func:`effective_temperatures`
    One row per ``nu``, ``v_wall`` and selection: the seed means (errors ``s/sqrt(n)``
    over seeds with the seeds' own errors as a floor, :func:`analysis.stats.means.combine_seeds`;
    a single seed keeps its block error) at the reference amplitude (the
    smallest whose mobility is resolved),
    the linear-response check against each other amplitude: ``status`` is ``ok`` where
    ``mu`` and ``D`` agree within :data:`analysis.stats.means.LINEAR_SIGMA` standard errors,
    ``nonlinear`` (no ``T_ER_reported``) where ``mu`` does not, and ``D extrapolated``
    where ``mu`` agrees but ``D`` grows with the field (the two colours driven through
    each other spread along it): ``T_ER_reported`` is then ``T_ER_0 = D_0 / mu`` with the
    zero-field ``D_0`` of :func:`zero_field`; where the study has a field-free continuation
    (amplitude 0), ``D_0`` is its measured ``D`` instead, and the status ``ok`` (the
    reference's ``D`` agrees with it) or ``D field-free`` (``T_ER_0`` with the field-free
    ``D``); ``unchecked`` where no other amplitude
    resolves the mobility, ``unresolved`` where none does; the sweep's ``T_m`` (and
    ``T_m_<d>`` of each δU² definition ``d``) at that ``nu`` and ``v_wall`` where the
    study has one, and the ratios of ``T_ER_reported`` to each candidate temperature and to
    the pressure scale ``P d_m^2``.

Units: temperatures [m_d (d_m/tau)^2], ``P`` [m_d/tau^2], ``d_m = 1``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..core import rundir
from ..core.runmeta import RunMeta
from ..core.settings import DU2_DEFINITIONS
from ..core.tables import read_table
from ..stats import einstein, means

#: System values of the response run copied beside its estimates.
SYSTEM_COLUMNS = (
    "P",
    "I",
    "mu_eff",
    "T_k",
    "T_g",
    "T_e",
    "E_e",
    "U",
    "fourier_share_T_g",
    "fourier_share_T_k",
)
#: Estimates averaged over seeds in :func:`effective_temperatures`.
SEED_MEANS = ("D", "mu", "T_ER", "T_slope", "T_ky", "T_k2", *SYSTEM_COLUMNS)
#: Candidate temperatures T_ER is compared with (ratio columns ``T_ER_over_<name>``).
#: ``T_m`` is the configured δU² definition's, ``T_m_<d>`` each definition's.
MODEL_TEMPERATURES = ("T_m", *(f"T_m_{d}" for d in DU2_DEFINITIONS))
CANDIDATES = ("T_k2", "T_ky", "T_k", "T_g", *MODEL_TEMPERATURES)


def response_runs(run_dirs) -> pd.DataFrame:
    """The per-run Einstein estimates of the response runs, labelled with their parameters.

    Parameters
    ----------
    run_dirs : sequence of path
        Analysed response runs (their ``meta.json``, ``einstein.csv`` and ``system.csv``).
    """
    rows = []
    for run_dir in map(Path, run_dirs):
        meta = RunMeta.read(run_dir)
        est = read_table(run_dir / rundir.EINSTEIN_TABLE)
        system = read_table(run_dir / rundir.SYSTEM_TABLE).iloc[0]
        labels = {"nu": meta.nu, "v_wall": meta.v_wall, "seed": meta.seed}
        labels["geometry"] = meta.geometry
        for q in SYSTEM_COLUMNS:
            labels[q] = float(system[q]) if q in system else np.nan
        labels["strain_analysed"] = float(system["strain_analysed"])
        rows.append(est.assign(**labels))
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()


def seed_mean(grp: pd.DataFrame, q: str) -> tuple[float, float]:
    """Seed mean of column ``q`` of the runs ``grp`` and its error
    (:func:`analysis.stats.means.combine_seeds`, with the runs' ``q_err`` where the table has
    it)."""
    errors = grp[f"{q}_err"] if f"{q}_err" in grp else None
    return means.combine_seeds(grp[q], errors)


def effective_temperatures(runs: pd.DataFrame, sweep: pd.DataFrame) -> pd.DataFrame:
    """Seed means of the estimates at the smallest force, the linear-response verdict and
    the comparison with the candidate temperatures (module docstring).

    Parameters
    ----------
    runs : DataFrame
        :func:`response_runs`.
    sweep : DataFrame
        The study's sweep table (``nu, v_wall`` and :data:`MODEL_TEMPERATURES` with
        ``_err``); may be empty.
    """
    if runs.empty:
        return pd.DataFrame()
    out = []
    keys = [runs["nu"].round(6), runs["v_wall"], runs["species"]]
    for (nu, v, species), grp in runs.groupby(keys, sort=True):
        everything = sorted(grp["force_per_pressure"].unique())
        at = {f: grp[grp["force_per_pressure"] == f] for f in everything}
        field_free = at.pop(0.0, None)  # a continuation without field: the unperturbed D
        forces = [f for f in everything if f > 0]
        # the reference: the smallest amplitude whose mobility is resolved (else the smallest)
        resolved = [f for f in forces if np.isfinite(seed_mean(at[f], "T_ER")[0])]
        reference = resolved[0] if resolved else forces[0]
        ref = at[reference]
        row = {"nu": nu, "v_wall": v, "species": species, "n_seeds": int(ref["seed"].nunique())}
        row["force_per_pressure"] = reference
        for q in SEED_MEANS:
            row[q], row[f"{q}_err"] = seed_mean(ref, q)
        row["status"] = "unchecked" if resolved else "unresolved"
        row["D_0"] = row["D_0_err"] = np.nan
        D_grows = False
        for f in forces:
            if f == reference:
                continue
            mu_f, mu_f_err = seed_mean(at[f], "mu")
            checked = abs(mu_f) >= einstein.RESOLVE_SIGMA * mu_f_err  # a resolved comparison
            agree = {}
            for q in ("mu", "D"):
                value, err = seed_mean(at[f], q)
                agree[q], z = means.linear_response(row[q], row[f"{q}_err"], value, err)
                row[f"{q}_at_{f:g}"], row[f"{q}_at_{f:g}_err"] = value, err
                row[f"z_{q}_at_{f:g}"] = z
            if resolved and checked:
                if not agree["mu"]:
                    row["status"] = "nonlinear"
                elif row["status"] == "unchecked":
                    row["status"] = "ok"
                if not agree["D"] and np.isnan(row["D_0"]):
                    D_grows = True
                    pair = sorted(
                        [(reference, row["D"], row["D_err"]), (f, *seed_mean(at[f], "D"))]
                    )
                    row["D_0"], row["D_0_err"] = zero_field(*pair[0], *pair[1])
        if row["status"] == "ok" and D_grows:
            row["status"] = "D extrapolated"
        if field_free is not None:
            # the field-free D is the unperturbed one the Einstein relation pairs with mu
            row["D_0"], row["D_0_err"] = seed_mean(field_free, "D")
            agree, z = means.linear_response(row["D"], row["D_err"], row["D_0"], row["D_0_err"])
            row["z_D_at_0"] = z
            if row["status"] in ("ok", "D extrapolated"):
                row["status"] = "ok" if agree else "D field-free"
        row["T_ER_0"] = row["D_0"] / row["mu"]
        row["T_ER_0_err"] = abs(row["T_ER_0"]) * np.hypot(
            row["D_0_err"] / row["D_0"], row["mu_err"] / row["mu"]
        )
        point = _sweep_point(sweep, nu, v, grp["geometry"].iloc[0] if "geometry" in grp else None)
        for name in MODEL_TEMPERATURES:
            found = point is not None and name in point
            row[name] = float(point[name]) if found else np.nan
            row[f"{name}_err"] = float(point[f"{name}_err"]) if found else np.nan
        # linear response: the reference's T_ER; a D raised by the field: its zero-field value
        T_ER, T_ER_err = {
            "ok": (row["T_ER"], row["T_ER_err"]),
            "D extrapolated": (row["T_ER_0"], row["T_ER_0_err"]),
            "D field-free": (row["T_ER_0"], row["T_ER_0_err"]),
        }.get(row["status"], (np.nan, np.nan))
        row["T_ER_reported"], row["T_ER_reported_err"] = T_ER, T_ER_err
        for name in CANDIDATES:
            row[f"T_ER_over_{name}"] = T_ER / row[name] if row[name] else np.nan
        row["T_ER_over_P"] = T_ER / row["P"] if row["P"] else np.nan
        out.append(row)
    return pd.DataFrame(out)


def _sweep_point(sweep: pd.DataFrame, nu: float, v_wall: float, geometry=None):
    """The sweep table's row at ``nu`` and ``v_wall`` (and the runs' geometry, where both
    tables have one), or None."""
    if sweep.empty:
        return None
    here = np.isclose(sweep["nu"], nu) & np.isclose(sweep["v_wall"], v_wall)
    if geometry is not None and "geometry" in sweep:
        here &= sweep["geometry"] == geometry
    return sweep[here].iloc[0] if here.any() else None


def zero_field(f_1, D_1, err_1, f_2, D_2, err_2) -> tuple[float, float]:
    """``D`` at zero field from two amplitudes ``f_1 < f_2``, its leading correction even in
    ``f`` (the response to ``+f`` and ``-f`` is the same): ``D(f) = D_0 + a f^2``.

    Returns
    -------
    (D_0, error) : tuple of float
        ``(f_2^2 D_1 - f_1^2 D_2) / (f_2^2 - f_1^2)`` and its propagated error.
    """
    w_1, w_2 = f_2**2, f_1**2
    span = w_1 - w_2
    return (w_1 * D_1 - w_2 * D_2) / span, float(np.hypot(w_1 * err_1, w_2 * err_2) / span)
