"""Heat flux of fluctuation energy: a gas at rest, a hand-built contact, a real steady run."""

from __future__ import annotations

import json

import numpy as np
import pytest
from synthetic_runs import walls_meta, write_walls_run

from analysis.core.runmeta import RunMeta
from analysis.dumps import dumpformat
from analysis.frame import heat
from analysis.runpass import per_run, stream

ATOM_HEADER = " ".join(("id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "omegaz"))
CONTACT_HEADER = " ".join(dumpformat.CONTACT_COLUMNS)
L_X, Y_TOP = 10.0, 11.0  # box length; the top wall row's centre height (bottom row at 0)
BOX = f"ITEM: BOX BOUNDS pp ff pp\n0 {L_X}\n-1 {Y_TOP + 1}\n-0.5 0.5\n"
META = walls_meta(L_X, Y_TOP - 1.0, k_n=1000.0)


def _walls():
    """Two rows of wall disks (diameter 1) at y = 0 and y = Y_TOP, at rest."""
    rows = []
    for k in range(int(L_X)):
        rows.append([0, 2, 0.5, 1.0, k + 0.5, 0.0, 0, 0, 0, 0, 0])
        rows.append([0, 3, 0.5, 1.0, k + 0.5, Y_TOP, 0, 0, 0, 0, 0])
    return rows


def write_run(run_dir, flow_frames, contact_frames, every=10):
    """A run directory from per-frame flow-disk rows and contact rows (ids assigned there)."""
    return write_walls_run(
        run_dir,
        flow_frames,
        contact_frames,
        wall_rows=_walls(),
        atom_header=ATOM_HEADER,
        contact_header=CONTACT_HEADER,
        box=BOX,
        meta=META,
        every=every,
    )


def test_gas_at_rest_has_no_flux(tmp_path):
    rng = np.random.default_rng(7)
    n_flow, n_frames = 200, 60
    frames = []
    for _ in range(n_frames):
        x = rng.uniform(0, L_X, n_flow)
        y = rng.uniform(1.0, Y_TOP - 1.0, n_flow)
        v = rng.normal(size=(n_flow, 2))
        w = rng.normal(size=n_flow)
        frames.append(
            [[0, 1, 0.5, 1.0, x[i], y[i], 0, v[i, 0], v[i, 1], 0, w[i]] for i in range(n_flow)]
        )
    run = write_run(tmp_path / "gas", frames, [[] for _ in frames])
    settings = {"cell_width": 2.0, "window_frames": 5, "transient_fraction": 0.0}
    cells, system = per_run.analyze_run(run, settings)
    assert (cells["q_y_coll"] == 0).all() and (cells["q_y_pot"] == 0).all()
    profile = heat.strip_profile(cells)
    # zero within errors in every strip (4 standard errors), and errors that are real
    assert (profile["q_y_err"] > 0).all()
    assert (np.abs(profile["q_y"]) < 4 * profile["q_y_err"]).all()
    # a drift upwards (every disk's v_y shifted) is mean flow, not heat: the flux is unchanged
    shifted = [[r[:8] + [r[8] + 3.0] + r[9:] for r in f] for f in frames]
    cells_s, _ = per_run.analyze_run(
        write_run(tmp_path / "drift", shifted, [[] for _ in frames]), settings
    )
    np.testing.assert_allclose(cells_s["q_y_kin"], cells["q_y_kin"], atol=1e-9)


def test_hand_built_contact_gives_the_hand_computed_collisional_flux(tmp_path):
    # disk 2 sits on disk 1 (branch d = r_1 - r_2 ... ids below): i = id 1 above, j = id 2 below
    dist = 0.99
    flow = [
        [0, 1, 0.5, 1.0, 5.0, 5.0 + dist, 0, 1.0, 0.0, 0, 2.0],  # i: v = (1, 0), spin 2
        [0, 1, 0.5, 1.0, 5.0, 5.0, 0, 0.5, 0.0, 0, 0.0],  # j: v = (0.5, 0), at rest
    ]
    # force on id 1 due to id 2: normal (0, 3) plus tangential (2, 0)
    contact = [[1, 2, dist, 3.0, 2.0, 0.0, 3.0, 2.0, 0.0]]
    run = write_run(tmp_path / "pair", [flow], [contact])
    settings = {"cell_width": 100.0, "window_frames": 1, "transient_fraction": 0.0}
    layout = RunMeta.read(run).layout(settings)
    (window,) = list(stream.iter_windows(layout))
    grid = layout.grid
    assert grid.n_cells == 1
    q = heat.window_fluxes(window, 1000.0)
    # one strip: mean flow V = (0.75, 0), mean spin 1 (equal inertia); n = (0, 1), z x n = (-1, 0)
    # u'_i = (0.25, 0) - 0.5 * (2 - 1) * (-1, 0) = (0.75, 0)
    # u'_j = (-0.25, 0) + 0.5 * (0 - 1) * (-1, 0) = (0.25, 0)
    # F . (u'_i + u'_j) / 2 = (2, 3) . (0.5, 0) = 1, times d_y = 0.99, over the area L_x * H
    area = L_X * (Y_TOP - 1.0)
    assert q["q_y_coll"][0] == pytest.approx(1.0 * dist / area, rel=1e-12)
    assert q["q_y_kin"][0] == pytest.approx(0.0, abs=1e-15)  # no vertical motion
    # each disk carries half the spring energy k_n x^2 / 2, but nothing moves vertically
    assert q["q_y_pot"][0] == pytest.approx(0.0, abs=1e-15)


def test_steady_run_strip_dissipation_balances_the_wall_power(mechanics_tables, mechanics_run):
    cells, system = mechanics_tables
    row = system.iloc[0]
    profile = heat.strip_profile(cells)
    meta = json.loads((mechanics_run / "meta.json").read_text())
    strip_area = float(meta["L_x"]) * (profile["y"].iloc[1] - profile["y"].iloc[0])
    # the strips' dissipation adds up to the system's, which the walls' power feeds
    assert profile["Gamma"].sum() * strip_area == pytest.approx(row["D_rate"], rel=0.01)
    assert abs(row["energy_closure"]) < 0.05
    # the production by the mean shear carries the wall's power into the bulk, up to the slip
    produced = profile["production"].sum() * strip_area
    assert 0.8 * row["P_in"] < produced < 1.1 * row["P_in"]
    # and the local balance closes to the reported closure
    assert row["heat_balance_closure"] == pytest.approx(heat.balance_closure(profile))
    assert row["heat_balance_closure"] < 0.3
    for name in ("T_g", "T_k"):
        assert 0.0 <= row[f"fourier_share_{name}"] <= 1.0
