"""What the figures of every family share: units, panels per volume fraction, steady and
unsteady points told apart, the note of an empty panel, legend keys, log-axis ticks.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib import ticker
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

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


#: The colour of a legend key that encodes something other than colour (a marker, a line
#: style): neutral, so that it is not read as one of the data colours.
KEY_COLOUR = "0.35"


def colour_key(colour, label: str) -> Line2D:
    """A legend key for what a colour encodes (a short solid line in that colour)."""
    return Line2D([], [], color=colour, lw=2.0, label=label)


def style_key(style: str, label: str) -> Line2D:
    """A legend key for what a line style encodes (in :data:`KEY_COLOUR`)."""
    return Line2D([], [], color=KEY_COLOUR, ls=style, lw=1.0, label=label)


def _plain_number(value: float, _pos=None) -> str:
    """A tick label of a short log axis: 0.02, 5, 300, 2e-05."""
    return f"{value:g}".replace("-", "\N{MINUS SIGN}")


def tidy_log_ticks(fig: Figure) -> Figure:
    """Log axes labelled without overprinting, on every axes of ``fig`` (insets too).

    Matplotlib labels the minor ticks of a log axis that spans less than a decade or so,
    and on a narrow panel ``2x10^0 3x10^0 4x10^0`` run into each other.  Here the minor ticks
    stay unlabelled; an axis with fewer than two decades in view is labelled at 1, 2 and 5
    times the powers of ten (every integer multiple below half a decade), in plain numbers;
    one with more at the decades.
    """
    for ax in fig.axes:
        for a in (ax, *getattr(ax, "child_axes", [])):
            for axis, (lo, hi) in ((a.xaxis, a.get_xlim()), (a.yaxis, a.get_ylim())):
                if axis.get_scale() != "log" or not (lo > 0 and hi > 0):
                    continue
                axis.set_minor_formatter(ticker.NullFormatter())
                decades = abs(np.log10(hi / lo))
                if decades < 2.0:
                    # a fraction of a decade: every integer multiple; up to two: 1, 2, 5
                    subs = np.arange(1.0, 10.0) if decades < 0.5 else (1.0, 2.0, 5.0)
                    axis.set_major_locator(ticker.LogLocator(base=10.0, subs=subs))
                    axis.set_major_formatter(ticker.FuncFormatter(_plain_number))
    return fig
