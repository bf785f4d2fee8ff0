"""The width of the sheared band: how far from the moving boundary the mean flow reaches.

Between walls a dense packing often shears in a band next to the moving wall while the
rest creeps or stays still; the band's width against strain says whether (and after how
much strain) the flow reaches a steady shape.

The moving boundary (top wall, or the top of the Lees-Edwards box) moves at ``v_wall``
and the bottom one is at rest, in both geometries.  The **band width** of a window is the
distance below the moving boundary [d_m] at which the strip-mean flow velocity ``v_x``,
scanned from the top strip down, first falls to :data:`BAND_FRACTION` of ``v_wall``
(linear interpolation between strip centres; the gap ``H`` when it never does).  A
uniform shear (linear profile from 0 to ``v_wall``) has width ``(1 - BAND_FRACTION) H``
= 0.9 H; a band localised at the wall a few d_m.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

#: Fraction of the wall speed at which the band ends.
BAND_FRACTION = 0.1


def band_width(y_mid, vx, H: float, v_wall: float, fraction: float = BAND_FRACTION) -> float:
    """Band width of one velocity profile (module docstring).

    Parameters
    ----------
    y_mid : array_like
        Strip centres [d_m above the bottom], any order.
    vx : array_like
        Mean flow velocity of each strip [d_m/tau]; NaN strips (empty) are skipped.
    H : float
        Gap [d_m]: the moving boundary is at ``y = H``.
    v_wall : float
        Speed of the moving boundary [d_m/tau], > 0.
    fraction : float
        Fraction of ``v_wall`` that ends the band.

    Returns
    -------
    float
        Distance from the moving boundary [d_m]; ``H`` when no strip falls below the
        threshold, NaN with no finite strip.
    """
    if not v_wall > 0:
        raise ValueError(f"v_wall must be > 0, got {v_wall}")
    y, v = np.asarray(y_mid, dtype=float), np.asarray(vx, dtype=float)
    keep = np.isfinite(y) & np.isfinite(v)
    y, v = y[keep], v[keep]
    if y.size == 0:
        return float("nan")
    order = np.argsort(-y)  # from the moving boundary down
    depth, v = H - y[order], v[order] / v_wall
    below = np.flatnonzero(v <= fraction)
    if below.size == 0:
        return float(H)
    k = int(below[0])
    if k == 0:  # the top strip already slower: the band ends between the boundary and it
        return float(depth[0] * (1.0 - fraction) / (1.0 - v[0]))
    # between strip k-1 (faster) and k: where v crosses the fraction
    t = (v[k - 1] - fraction) / (v[k - 1] - v[k])
    return float(depth[k - 1] + t * (depth[k] - depth[k - 1]))


def band_width_by_window(cells_df: pd.DataFrame, fraction: float = BAND_FRACTION) -> pd.Series:
    """Band width of every window of a cells table (``analysis.runpass.per_run`` output).

    The strip profile of a window is the particle-weighted mean of ``vx_mean`` over its
    x-bins.  Needs ``window, cell, y_lo, y_hi, H, v_wall, n_particles, vx_mean``.

    Returns
    -------
    Series
        Band width [d_m] indexed by ``window``; NaN in a window with ``v_wall <= 0``.
    """
    df = cells_df[["window", "cell", "y_lo", "y_hi", "H", "v_wall", "n_particles", "vx_mean"]]
    w = df["n_particles"].where(np.isfinite(df["vx_mean"]), 0.0)
    strips = (
        df.assign(wv=w * df["vx_mean"].fillna(0.0), w=w, y=0.5 * (df["y_lo"] + df["y_hi"]))
        .groupby(["window", "cell"])
        .agg(wv=("wv", "sum"), w=("w", "sum"), y=("y", "mean"), H=("H", "first"))
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        strips["vx"] = strips["wv"] / strips["w"].where(strips["w"] > 0)
    v_wall = df.groupby("window")["v_wall"].first()
    widths = {
        win: band_width(grp["y"], grp["vx"], grp["H"].iloc[0], v_wall[win], fraction)
        if v_wall[win] > 0
        else np.nan  # no moving boundary (a packing at rest): no band
        for win, grp in strips.groupby(level="window")
    }
    return pd.Series(widths, name="band_width").rename_axis("window")
