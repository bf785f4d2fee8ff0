"""What the figures of every family share: units, panels per volume fraction, steady and
unsteady points told apart, the note of an empty panel.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..core.cells import LEES_EDWARDS, WALLS
from ..study.studytables import nominal_nu

ENERGY_UNIT = r"$m_d (d_m/\tau)^2$"


def steady_mask(grp: pd.DataFrame) -> np.ndarray:
    """Rows of a sweep table that passed the stationarity test (all, if the table has no flag)."""
    if "steady" not in grp:
        return np.ones(len(grp), dtype=bool)
    return grp["steady"].astype(bool).to_numpy()


def errorbar_by_steadiness(ax, x, y, xerr, yerr, steady, fmt, label, **kw):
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


def mark_empty(ax, what: str) -> None:
    ax.text(0.5, 0.5, f"no {what} in this study", ha="center", va="center", transform=ax.transAxes)


#: Names of the geometries in titles and legends.
GEOMETRY_NAMES = {WALLS: "walls", LEES_EDWARDS: "Lees-Edwards"}


def panel_key(df: pd.DataFrame) -> pd.Series:
    """The panel of each row of a sweep table: ``ν = <nu>``, and its geometry where the table
    holds more than one (a study with walls and Lees-Edwards sweeps side by side)."""
    key = nominal_nu(df).map(lambda nu: f"ν = {nu:.3g}")
    if "geometry" in df and df["geometry"].nunique() > 1:
        key = key + ", " + df["geometry"].map(lambda g: GEOMETRY_NAMES.get(g, g))
    return key


def panel_keys(df: pd.DataFrame) -> list[str]:
    """The panels of :func:`panel_key`, by nu, then geometry."""
    if df.empty:
        return []
    order = pd.DataFrame({"nu": nominal_nu(df), "key": panel_key(df)}).drop_duplicates()
    return order.sort_values(["nu", "key"])["key"].tolist()


def panels_per_nu(df: pd.DataFrame, what: str, width: float, height: float, sharey: bool = False):
    """One panel per volume fraction in ``df['nu']``: (figure, axes, sorted nu values).

    With no data, one panel saying so and an empty list of nu.
    """
    nus = sorted(nominal_nu(df).unique()) if not df.empty else []
    fig = Figure(figsize=(width * max(1, len(nus)), height))
    axes = fig.subplots(1, max(1, len(nus)), sharey=sharey, squeeze=False)
    if not nus:
        mark_empty(axes[0][0], what)
    return fig, axes[0], nus


def panels_per_key(df: pd.DataFrame, what: str, width: float, height: float):
    """One panel per :func:`panel_keys` of a sweep table: (figure, axes, keys)."""
    keys = panel_keys(df)
    fig = Figure(figsize=(width * max(1, len(keys)), height))
    axes = fig.subplots(1, max(1, len(keys)), squeeze=False)
    if not keys:
        mark_empty(axes[0][0], what)
    return fig, axes[0], keys


def column(df: pd.DataFrame, name: str):
    """A column as an array, or None if the table lacks it."""
    return df[name].to_numpy() if name in df else None
