"""Several effective temperatures at the same state points: the test the paper names.

Per volume fraction and speed of a response study, one row with every temperature the
project measures there, in m_d (d_m/tau)^2 and in units of ``P d_m^2`` (P the field-free
continuations' pressure):

* ``T_k``, ``T_g`` of the field-free continuations, and ``T_m`` of the sweep table (the
  model temperature of the energy fluctuations; NaN where the study has no sweep there);
* ``T_ER`` per tracer species (``all``, ``light``, ``heavy``): the Einstein relation in its
  linear regime (:mod:`analysis.study.einstein_linear`; NaN unless D and mu are both linear);
* ``T_GK``: the Green-Kubo temperature (:mod:`analysis.stats.green_kubo`) of the field-free
  continuations pooled, each run a block of the jackknife
  (:func:`analysis.stats.green_kubo.state_green_kubo`; a run of ten correlation times is too short
  for an estimate of its own); without a pooled row, the seed mean of the field-free runs'
  own estimates.  ``T_GK_all``, pooled over every run of the state (the weak-field ones
  too), is beside it as a check only: below jamming the colour field raises the stress
  fluctuations' integral (at nu = 0.80 by 2-6x at 0.01-0.02 P d_m) while it leaves the mean
  stress alone, so the fields are not weak for T_GK there;
* ``T_rho``: the density temperature (:mod:`analysis.study.density_fluctuations`),
  ``Gamma_inf <a> dP/dnu`` with ``dP/dnu`` at the same wall-equivalent speed from the
  pressures of the study's volume fractions, the response points' and the sweep runs'
  (``numpy.gradient``: central differences
  inside, one-sided at the ends; NaN with a single volume fraction).  At the same *speed*, not the
  same shear rate: ``gamma_dot = v / L_y`` differs by the ratio of the heights (about 7 %
  between nu = 0.80 and 0.86), which the derivative does not correct; at fixed v it picks
  up ``(gamma_dot/nu) dP/dgamma_dot``, 2-10 % of dP/dnu where P grows as gamma_dot^2 (Bagnold)
  and less in the quasi-static regime.

Seed means and errors: :func:`analysis.stats.means.combine_seeds` (the scatter of the seeds, or
each run's own error where there is one seed).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from ..core.tables import read_table, write_table
from ..stats import means
from .density_fluctuations import density_temperature
from .effective import MODEL_TEMPERATURES, _sweep_point

#: The sweep table's model temperature (the configured energy-fluctuation definition's).
MODEL_TEMPERATURE = MODEL_TEMPERATURES[0]

#: Tracer selections of the Einstein-relation columns.
SPECIES = ("all", "light", "heavy")


def _field_free(table: pd.DataFrame) -> pd.DataFrame:
    """The field-free rows of a per-run table, or every row where there are none."""
    if table.empty:
        return table
    free = table[table["force_per_pressure"] == 0.0]
    return free if not free.empty else table


def _at(table: pd.DataFrame, nu: float, v_wall: float, **columns) -> pd.DataFrame:
    """The rows of ``table`` at ``nu`` and ``v_wall`` (and the given column values); the
    table itself if it is empty (a study without such rows)."""
    if table.empty:
        return table
    here = np.isclose(table["nu"], nu) & np.isclose(table["v_wall"], v_wall)
    for name, value in columns.items():
        here &= table[name] == value
    return table[here]


def _mean(values, errors=None) -> tuple[float, float]:
    return means.combine_seeds(pd.Series(values), None if errors is None else pd.Series(errors))


def _green_kubo_at(per_run: pd.DataFrame, states: pd.DataFrame | None, nu, v) -> dict:
    """``T_GK`` (field-free), its error, ``gk_resolved``, ``gk_runs`` (runs pooled; 0 for
    the seed mean of the runs' own estimates) and ``T_GK_all`` with its error at one state
    (module docstring)."""
    pooled = _at(states, nu, v) if states is not None else pd.DataFrame()
    rows = {
        name: pooled[pooled["runs"] == name] if not pooled.empty else pooled
        for name in ("field-free", "all")
    }
    out = {}
    everything = rows["all"]
    out["T_GK_all"] = float(everything["T_GK"].iloc[0]) if not everything.empty else math.nan
    out["T_GK_all_err"] = (
        float(everything["T_GK_err"].iloc[0]) if not everything.empty else math.nan
    )
    free = rows["field-free"]
    if not free.empty:
        return out | {
            "T_GK": float(free["T_GK"].iloc[0]),
            "T_GK_err": float(free["T_GK_err"].iloc[0]),
            "gk_resolved": bool(free["resolved"].iloc[0]),
            "gk_runs": int(free["n_runs"].iloc[0]),
        }
    gk = _field_free(_at(per_run, nu, v))
    T, T_err = _mean(gk["T_GK"], gk["T_GK_err"]) if not gk.empty else (math.nan, math.nan)
    resolved = bool(gk["resolved"].all()) if not gk.empty else False
    return out | {"T_GK": T, "T_GK_err": T_err, "gk_resolved": resolved, "gk_runs": 0}


def compare(
    runs: pd.DataFrame,
    linear: pd.DataFrame,
    green_kubo: pd.DataFrame,
    density: pd.DataFrame,
    sweep: pd.DataFrame,
    sweep_runs: pd.DataFrame | None = None,
    green_kubo_states: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """One row per (nu, v_wall): the temperatures of the module docstring.

    Parameters
    ----------
    runs : DataFrame
        Per-run Einstein estimates with the runs' T_k, T_g and P
        (:func:`analysis.study.effective.response_runs`).
    linear : DataFrame
        :func:`analysis.study.einstein_linear.linear_regime` of the same runs.
    green_kubo, density : DataFrame
        The runs' Green-Kubo rows and number-fluctuation tables, concatenated.
    sweep : DataFrame
        The study's sweep table (T_m); may be empty.
    sweep_runs : DataFrame, optional
        The study's sweep runs (``sweep_runs.csv``): their seed-mean pressures at volume
        fractions without response runs join the points of ``dP/dnu``.
    green_kubo_states : DataFrame, optional
        :func:`analysis.stats.green_kubo.state_green_kubo` of the same runs: T_GK pooled per state.
    """
    if runs.empty:
        return pd.DataFrame()
    runs = runs[runs["species"] == "all"]
    out = []
    for (nu, v), grp in runs.groupby([runs["nu"].round(6), runs["v_wall"]], sort=True):
        free = _field_free(grp)
        row = {"nu": nu, "v_wall": v, "n_seeds": int(free["seed"].nunique())}
        for q in ("P", "T_k", "T_g", "I"):
            row[q], row[f"{q}_err"] = _mean(free[q])
        point = _sweep_point(sweep, nu, v)
        found = point is not None and MODEL_TEMPERATURE in point
        row["T_m"] = float(point[MODEL_TEMPERATURE]) if found else math.nan
        row["T_m_err"] = float(point[f"{MODEL_TEMPERATURE}_err"]) if found else math.nan
        for species in SPECIES:
            er = _at(linear, nu, v, species=species)
            row[f"T_ER_{species}"] = float(er["T_ER"].iloc[0]) if not er.empty else math.nan
            row[f"T_ER_{species}_err"] = float(er["T_ER_err"].iloc[0]) if not er.empty else math.nan
        row |= _green_kubo_at(green_kubo, green_kubo_states, nu, v)
        limit = _field_free(_at(density, nu, v, side=np.inf))
        row["Gamma_inf"], row["Gamma_inf_err"] = (
            _mean(limit["Gamma"], limit["Gamma_err"]) if not limit.empty else (math.nan, math.nan)
        )
        row["mean_area"] = float(limit["mean_area"].mean()) if not limit.empty else math.nan
        out.append(row)
    table = pd.DataFrame(out)
    points = _pressure_points(table, sweep_runs)
    table["dP_dnu"], table["dP_dnu_err"] = pressure_slopes(table, points)
    table["T_rho"] = density_temperature(table["Gamma_inf"], table["mean_area"], table["dP_dnu"])
    table["T_rho_err"] = table["T_rho"].abs() * np.hypot(
        table["Gamma_inf_err"] / table["Gamma_inf"], table["dP_dnu_err"] / table["dP_dnu"]
    )
    for q in ("T_k", "T_g", "T_m", *(f"T_ER_{s}" for s in SPECIES), "T_GK", "T_GK_all", "T_rho"):
        table[f"{q}_over_P"] = table[q] / table["P"]
        table[f"{q}_over_P_err"] = table[f"{q}_err"] / table["P"]
    return table


def _pressure_points(table: pd.DataFrame, sweep_runs: pd.DataFrame | None) -> pd.DataFrame:
    """The pressures ``dP/dnu`` is taken from: the comparison's own state points, and the seed
    means of the sweep runs at the (nu, speed) points without response runs (a study can add
    rungs at neighbouring nu only for the slope)."""
    own = table[["nu", "v_wall", "P", "P_err"]]
    if sweep_runs is None or sweep_runs.empty or "P" not in sweep_runs:
        return own
    rows = []
    for (nu, v), grp in sweep_runs.groupby([sweep_runs["nu"].round(6), sweep_runs["v_wall"]]):
        if np.any(np.isclose(own["nu"], nu) & np.isclose(own["v_wall"], v)):
            continue
        P, P_err = _mean(grp["P"], grp["P_err"])
        rows.append({"nu": nu, "v_wall": v, "P": P, "P_err": P_err})
    return pd.concat([own, pd.DataFrame(rows)], ignore_index=True) if rows else own


def pressure_slopes(table: pd.DataFrame, points: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    """``dP/dnu`` at each row of ``table`` (its ``nu`` and ``v_wall``), from the pressures
    ``points`` (``nu, v_wall, P, P_err``) at the same speed: ``numpy.gradient`` on the uneven
    grid (second-order central differences inside, first-order one-sided at the ends), with
    the error propagated from the pressures' errors through the same linear stencil; NaN
    where a speed has one volume fraction."""
    slope = np.full(len(table), np.nan)
    err = np.full(len(table), np.nan)
    for i, (nu, v) in enumerate(zip(table["nu"], table["v_wall"])):
        grp = points[np.isclose(points["v_wall"], v)].sort_values("nu")
        if len(grp) < 2:
            continue
        grid, P = grp["nu"].to_numpy(), grp["P"].to_numpy()
        at = int(np.argmin(np.abs(grid - nu)))
        # the stencil is linear in P: its weights are the gradient of each unit vector
        weights = np.gradient(np.eye(len(P)), grid, axis=1)[:, at]
        slope[i] = float(weights @ P)
        err[i] = float(np.sqrt(weights**2 @ grp["P_err"].to_numpy() ** 2))
    return slope, err


#: The study tables :func:`compare_study` reads (basenames under ``<study>/tables/``); the
#: pooled Green-Kubo table is optional.
INPUT_TABLES = (
    "response_runs",
    "einstein_linear",
    "green_kubo",
    "density_fluctuations",
    "sweep",
    "sweep_runs",
)


def compare_study(study_dir) -> pd.DataFrame:
    """:func:`compare` from a study's tables (``results/<study>`` or ``docs/results/<study>``):
    the comparison regenerated without the runs.

    Raises
    ------
    FileNotFoundError
        If one of :data:`INPUT_TABLES` is missing (naming it).
    """
    tables_dir = Path(study_dir) / "tables"
    frames = {}
    for name in INPUT_TABLES:
        path = tables_dir / f"{name}.csv"
        if not path.exists():
            raise FileNotFoundError(f"{path}: the comparison needs this table")
        frames[name] = read_table(path)
    states = tables_dir / "green_kubo_states.csv"
    return compare(
        frames["response_runs"],
        frames["einstein_linear"],
        frames["green_kubo"],
        frames["density_fluctuations"],
        frames["sweep"],
        frames["sweep_runs"],
        read_table(states) if states.exists() else None,
    )


def main(argv: list[str] | None = None) -> int:
    """``python -m analysis.study.temperature_comparison STUDY_DIR``: rewrite the study's
    ``temperature_comparison.csv`` from its other tables."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m analysis.study.temperature_comparison STUDY_DIR", file=sys.stderr)
        return 2
    out = Path(args[0]) / "tables" / "temperature_comparison.csv"
    write_table(compare_study(args[0]), out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
