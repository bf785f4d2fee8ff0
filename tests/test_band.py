"""The width of the sheared band against hand-computed profiles."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis.stats import band

H = 20.0
Y = np.arange(1.0, 20.0, 2.0)  # strip centres of ten 2 d_m strips


def test_a_uniform_shear_fills_nine_tenths_of_the_gap():
    """v = v_wall y / H is linear, so the interpolation is exact: v = 0.1 v_wall at y = 2."""
    assert band.band_width(Y, 3.0 * Y / H, H, 3.0) == pytest.approx(0.9 * H)


def test_a_band_at_the_wall_has_its_decay_length_times_ln_10():
    """v = v_wall exp(-(H - y)/lam) reaches 0.1 v_wall at lam ln 10 below the wall; strips
    every 0.1 d_m make the linear interpolation error negligible."""
    lam = 2.5
    y = np.arange(0.05, H, 0.1)
    width = band.band_width(y, np.exp(-(H - y) / lam), H, 1.0)
    assert width == pytest.approx(lam * math.log(10.0), rel=1e-3)


def test_order_empty_strips_and_the_edge_cases():
    v = Y / H
    shuffled = np.random.default_rng(0).permutation(len(Y))
    assert band.band_width(Y[shuffled], v[shuffled], H, 1.0) == pytest.approx(0.9 * H)
    with_gap = v.copy()
    with_gap[4] = np.nan  # an empty strip is skipped, not taken as at rest
    assert band.band_width(Y, with_gap, H, 1.0) == pytest.approx(0.9 * H)
    # a plug: never below 10 % of the wall speed -> the whole gap
    assert band.band_width(Y, np.full_like(Y, 0.5), H, 1.0) == H
    # a slipping wall: the top strip (1 d_m below it) at 5 %: from (0, 1) to (1, 0.05)
    assert band.band_width([19.0, 17.0], [0.05, 0.0], H, 1.0) == pytest.approx(0.9 / 0.95)
    assert math.isnan(band.band_width(Y, np.full_like(Y, np.nan), H, 1.0))
    with pytest.raises(ValueError, match="v_wall"):
        band.band_width(Y, v, H, 0.0)


def test_each_window_averages_its_x_bins_by_their_disks():
    """Two x-bins per strip with 1 and 3 disks: the strip velocity is (v_1 + 3 v_2) / 4."""
    rows = []
    for window, scale in ((0, 1.0), (1, 0.5)):
        for cell, (y_lo, y_hi) in enumerate(zip(Y - 1, Y + 1, strict=True)):
            v = scale * Y[cell] / H
            for n, vx in ((1, v + 0.3), (3, v - 0.1)):  # weighted mean: v exactly
                rows.append(
                    {"window": window, "cell": cell, "y_lo": y_lo, "y_hi": y_hi, "H": H}
                    | {"v_wall": 1.0, "n_particles": n, "vx_mean": vx}
                )
    widths = band.band_width_by_window(pd.DataFrame(rows))
    assert list(widths.index) == [0, 1]
    assert widths[0] == pytest.approx(0.9 * H)
    # half the speed everywhere: 0.1 v_wall at y = 4 (v = 0.5 y / 20)
    assert widths[1] == pytest.approx(H - 4.0)
    at_rest = band.band_width_by_window(pd.DataFrame(rows).assign(v_wall=0.0))
    assert at_rest.isna().all()  # no moving boundary, no band
