"""Sub-box number fluctuations by hand and on an ideal gas (Gamma = 1 at every side), the
density temperature's arithmetic and the pressure slopes of the comparison table."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from analysis.dumps.dumpformat import TYPE_FLOW
from analysis.study import density_fluctuations as dens
from analysis.study import temperature_comparison


def test_subbox_counts_by_hand():
    box = np.array([[0.0, 4.0], [-1.0, 3.0]])
    # sides 2: a 2 x 2 tiling; x = 4.5 wraps to 0.5; y = 2.9 is in the top row
    x = np.array([0.5, 1.5, 2.5, 4.5, 3.9])
    y = np.array([-0.5, 0.9, 1.5, 2.9, -1.0])
    counts = dens.subbox_counts(x, y, box, 2.0)
    # sub-box index i * n_y + j, i along x, j along y
    assert list(counts) == [2, 1, 1, 1]
    # side 3: one sub-box [0, 3) x [-1, 2); the rest of the box is left out
    assert list(dens.subbox_counts(x, y, box, 3.0)) == [3]
    with pytest.raises(ValueError, match="no sub-box of side 5"):
        dens.subbox_counts(x, y, box, 5.0)


def ideal_gas_frames(n_frames: int, n: int, L: float, seed: int):
    rng = np.random.default_rng(seed)
    box = np.array([[0.0, L], [0.0, L], [-0.5, 0.5]])
    for _ in range(n_frames):
        yield SimpleNamespace(
            x=rng.uniform(0, L, n),
            y=rng.uniform(0, L, n),
            type=np.full(n, TYPE_FLOW),
            box=box,
        )


def test_an_ideal_gas_has_gamma_one_at_every_side():
    """Uniform independent points, N fixed: the counts are binomial, <dN^2>/<N> = 1 - f, so
    Gamma(L) = 1 at every side and the extrapolation gives 1."""
    table = dens.number_fluctuations(ideal_gas_frames(400, 500, 20.0, seed=1), (2.0, 4.0, 5.0))
    finite, limit = table.iloc[:-1], table.iloc[-1]
    assert np.all(np.abs(finite["ratio"] - (1.0 - finite["share"])) < 3 * finite["ratio_err"])
    assert np.all(np.abs(finite["Gamma"] - 1.0) < 3 * finite["Gamma_err"])
    assert finite["share"].tolist() == pytest.approx([0.01, 0.04, 0.0625])
    assert np.isinf(limit["side"])
    assert abs(limit["Gamma"] - 1.0) < 3 * limit["Gamma_err"]
    assert limit["Gamma_err"] < 0.1


def test_extrapolation_of_an_exact_closed_box_ratio():
    """<dN^2>/<N> = Gamma(L) - f Gamma_inf with Gamma(L) = 0.3 + 0.4/L: the fit returns 0.3
    and 0.4 (dividing by 1 - f instead would not)."""
    sides = np.array([2.0, 4.0, 8.0])
    shares = sides**2 / 400.0
    ratio = 0.3 + 0.4 / sides - shares * 0.3
    value, err, c = dens.extrapolate(sides, shares, ratio, np.full(3, 0.01))
    assert value == pytest.approx(0.3, rel=1e-12)
    assert c == pytest.approx(0.4, rel=1e-12)
    assert err > 0


def test_density_temperature_arithmetic():
    # Gamma_inf 0.1, <a> 0.8 d_m^2, dP/dnu 1250 m_d/tau^2: T = 100
    assert dens.density_temperature(0.1, 0.8, 1250.0) == pytest.approx(100.0)


def test_pressure_slopes_at_each_speed():
    table = pd.DataFrame(
        {
            "nu": [0.80, 0.82, 0.86, 0.80, 0.86],
            "v_wall": [1.0, 1.0, 1.0, 0.1, 0.1],
            "P": [100.0, 140.0, 220.0, 10.0, 40.0],
            "P_err": [3.0, 3.0, 3.0, 1.0, 2.0],
        }
    )
    slope, err = temperature_comparison.pressure_slopes(table, table)
    # P linear in nu at v = 1 (2000 per unit nu): every stencil gives the slope exactly
    assert slope[:3] == pytest.approx([2000.0, 2000.0, 2000.0])
    # two points: one difference (40 - 10) / 0.06, its error sqrt(1 + 4) / 0.06
    assert slope[3:] == pytest.approx([500.0, 500.0])
    assert err[3:] == pytest.approx([np.sqrt(5.0) / 0.06] * 2)
    # the end point of three: (P1 - P0) / h, error sqrt(2) 3 / 0.02
    assert err[0] == pytest.approx(np.sqrt(2.0) * 3.0 / 0.02)
