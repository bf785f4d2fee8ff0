"""Profiles across the gap: the mean flow of a real run, and cell tables averaged per strip."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from analysis.core import rundir
from analysis.core.runmeta import RunMeta
from analysis.dumps import dumpformat, readers
from analysis.runpass import per_run, profiles


def test_gap_profile_weights_by_particles_and_skips_the_transient():
    cells = pd.DataFrame(
        {
            "window": [0, 0, 1, 1, 2, 2],
            "transient": [True, True, False, False, False, False],
            "cell": [0, 1, 0, 1, 0, 1],
            "H": [4.0] * 6,
            "y_lo": [0.0, 2.0] * 3,
            "y_hi": [2.0, 4.0] * 3,
            "n_particles": [5.0, 5.0, 3.0, 4.0, 1.0, 0.0],
            "T_k": [100.0, 100.0, 1.0, 2.0, 5.0, np.nan],
        }
    )
    p = profiles.gap_profile(cells, ["T_k", "sigma_xy"])
    assert list(p.columns) == ["cell", "y_mid", "y_from_top", "n_particles", "T_k"]
    assert p["T_k"].tolist() == [pytest.approx((3 * 1 + 1 * 5) / 4), 2.0]
    assert p["y_mid"].tolist() == [1.0, 3.0]
    assert p["y_from_top"].tolist() == [3.0, 1.0]
    assert p["n_particles"].tolist() == [2.0, 2.0]


def test_velocity_profile_is_the_shear_flow(sheared_run, tiny_config):
    cfg = tiny_config["analysis"]
    meta = rundir.read_meta(sheared_run)
    p = profiles.velocity_profile(sheared_run, cfg)
    assert len(p) == RunMeta.read(sheared_run).layout(cfg).grid.n_y
    vx = p.sort_values("y_mid")["vx_mean"].to_numpy()
    # dragged by the top wall, held by the bottom one
    assert 0 < vx[0] < vx[-1] < meta["v_wall"]
    assert p["n_particles"].sum() == pytest.approx(meta["n_flow"])


def test_velocity_profile_is_the_cell_tables_vx_mean(sheared_run, tiny_config):
    """With one x-bin the dumps' profile and the cells' vx_mean averaged per strip agree."""
    cfg = dict(tiny_config["analysis"], x_bins=1)
    from_dumps = profiles.velocity_profile(sheared_run, cfg)
    cells, _ = per_run.analyze_run(sheared_run, cfg)
    from_cells = profiles.gap_profile(cells, ["vx_mean"])
    np.testing.assert_allclose(from_cells["vx_mean"], from_dumps["vx_mean"], rtol=1e-12)


def test_velocity_profile_of_a_strip_by_hand(sheared_run, tiny_config):
    cfg = tiny_config["analysis"]
    meta = rundir.read_meta(sheared_run)
    n_y = max(1, round(meta["H"] / cfg["cell_width"]))
    frames = [af for af, _ in readers.iter_run_frames(sheared_run)]
    means, counts = [], []
    for win in RunMeta.read(sheared_run).layout(cfg).analysed:
        m, mv = 0.0, 0.0
        n = 0
        for f in win:
            af = frames[f]
            bottom = af.y[af.type == dumpformat.TYPE_BOTTOM].mean() + meta["d_wall"] / 2
            top = af.y[af.type == dumpformat.TYPE_TOP].mean() - meta["d_wall"] / 2
            flow = af.type == dumpformat.TYPE_FLOW
            strip = np.clip(np.floor((af.y - bottom) / (top - bottom) * n_y), 0, n_y - 1)
            mine = flow & (strip == n_y - 1)  # the strip at the moving wall
            m += af.mass[mine].sum()
            mv += (af.mass[mine] * af.vx[mine]).sum()
            n += mine.sum()
        means.append(mv / m)
        counts.append(n)
    expected = np.average(means, weights=counts)
    got = profiles.velocity_profile(sheared_run, cfg).set_index("cell").loc[n_y - 1, "vx_mean"]
    assert got == pytest.approx(expected, rel=1e-12)
