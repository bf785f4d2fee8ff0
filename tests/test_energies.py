"""Cell-window energies against hand-computed and analytic answers."""

from __future__ import annotations

import numpy as np
import pytest

from analysis import cells, energies


def stats(cell, m, r, vx, vy, w, inst_sample, inst_x, n_frames, n_cells, k_n=2.0, beta=0.5):
    return energies.cell_window_stats(cell, m, r, vx, vy, w, inst_sample, inst_x, n_frames=n_frames,
                                      n_cells=n_cells, k_n=k_n, beta=beta)


def test_elastic_terms_hand_computed():
    """One cell, 3 disks x 2 frames, six collision instances with known compressions."""
    n = 6
    zeros = np.zeros(n)
    x = np.array([0.1, 0.1, 0.2, 0.3, 0.2, 0.1])
    owner = np.array([0, 0, 1, 3, 4, 4])
    s = stats(np.zeros(n, int), np.ones(n), np.full(n, 0.5), zeros, zeros, zeros, owner, x, 2, 1, k_n=2.0)
    # N = 6 samples, 6 instances: n_c = 1, <x> = 1/6, sum x^2 = 0.2
    assert s["n_particles"][0] == 3
    assert s["n_c"][0] == 1.0
    assert s["x_mean"][0] == pytest.approx(1 / 6)
    assert s["E_e"][0] == pytest.approx(0.2 / 6)            # (k_n/2) sum x^2 / N
    assert s["E_e_mean"][0] == pytest.approx(1 / 36)        # (k_n/2) n_c <x>^2
    assert s["T_e"][0] == pytest.approx(0.2 / 36)           # (k_n/2) n_c Var(x)
    assert s["T_e"][0] == pytest.approx(np.var(x))
    assert s["T_e"][0] == pytest.approx(s["E_e"][0] - s["E_e_mean"][0], rel=1e-13)
    # dU2: e_el per sample = (k_n/2) * sum of its x^2 = [0.02, 0.04, 0, 0.09, 0.05, 0]
    assert s["dU2"][0] == pytest.approx(np.var([0.02, 0.04, 0, 0.09, 0.05, 0]))
    assert s["U"][0] == pytest.approx(1 / 36) and s["T_k"][0] == 0


def test_elastic_terms_random_closed_form():
    rng = np.random.default_rng(3)
    n_cells, n_s = 4, 400
    cell = rng.integers(0, n_cells, n_s)
    owner = rng.integers(0, n_s, 1500)
    x = rng.uniform(0, 0.01, owner.size)
    k_n = 2e5
    s = stats(cell, np.ones(n_s), np.full(n_s, 0.5), *np.zeros((3, n_s)), owner, x, 5, n_cells, k_n=k_n)
    for c in range(n_cells):
        xs = x[cell[owner] == c]
        N = np.sum(cell == c)
        n_c = xs.size / N
        assert s["n_c"][c] == pytest.approx(n_c)
        assert s["E_e"][c] == pytest.approx(0.5 * k_n * np.sum(xs ** 2) / N)
        assert s["E_e_mean"][c] == pytest.approx(0.5 * k_n * n_c * xs.mean() ** 2)
        assert s["T_e"][c] == pytest.approx(0.5 * k_n * n_c * np.var(xs))
        assert s["T_e"][c] == pytest.approx(s["E_e"][c] - s["E_e_mean"][c], rel=1e-10)


def test_shear_flow_plus_maxwellian_gives_noise_temperature():
    """u = gamma_dot * y + noise: T_k is the noise temperature (plus the small sub-cell shear)."""
    rng = np.random.default_rng(7)
    n, H, n_cells, T, gamma_dot = 400_000, 10.0, 10, 0.5, 1.0
    m = 1.0
    y = rng.uniform(0, H, n)
    cell = cells.CellGrid(n_cells, 1, 1.0).assign(y / H, np.zeros(n))
    sigma = np.sqrt(T / m)
    vx = gamma_dot * y + rng.normal(0, sigma, n)
    vy = rng.normal(0, sigma, n)
    empty = np.array([], int)
    s = stats(cell, np.full(n, m), np.full(n, 0.5), vx, vy, np.zeros(n), empty, np.array([]), 1, n_cells)
    # within a strip of width w the mean flow still varies: + m gamma_dot^2 w^2 / 24
    w = H / n_cells
    expected = T + m * gamma_dot ** 2 * w ** 2 / 24
    np.testing.assert_allclose(s["T_k"], expected, rtol=0.02)
    # E_kin keeps the mean flow: Koenig's decomposition E_kin = T_k + m <u>^2/2 + m <v>^2/2, exactly
    for c in range(n_cells):
        sel = cell == c
        flow = 0.5 * m * (vx[sel].mean() ** 2 + vy[sel].mean() ** 2)
        assert s["E_kin"][c] == pytest.approx(s["T_k"][c] + flow, rel=1e-10)
    assert s["E_kin"][-1] > 40 * T  # near the moving wall the mean flow dominates
    np.testing.assert_array_equal(s["n_c"], 0)
    assert np.all(np.isnan(s["x_mean"])) and np.all(s["E_e"] == 0) and np.all(s["T_e"] == 0)


def test_rotation_weight_beta_half_is_disk_rotational_energy():
    """Equipartition T/2 in rotation (I = m r^2/2): T_k = 3T/2 with beta = 1/2, E_kin likewise."""
    rng = np.random.default_rng(11)
    n, T = 200_000, 2.0
    m = rng.uniform(0.8, 1.2, n)
    r = np.sqrt(m) / 2  # m ~ d^2
    inertia = m * r ** 2 / 2
    vx, vy = rng.normal(0, np.sqrt(T / m)), rng.normal(0, np.sqrt(T / m))
    w = rng.normal(0, np.sqrt(T / inertia))
    empty = np.array([], int)
    s = stats(np.zeros(n, int), m, r, vx, vy, w, empty, np.array([]), 1, 1, beta=0.5)
    assert s["T_k"][0] == pytest.approx(1.5 * T, rel=0.01)
    assert s["E_kin"][0] == pytest.approx(1.5 * T, rel=0.01)
    s4 = stats(np.zeros(n, int), m, r, vx, vy, w, empty, np.array([]), 1, 1, beta=0.25)
    assert s4["T_k"][0] == pytest.approx(1.25 * T, rel=0.01)  # the paper's printed 1/4


def test_ideal_gas_variance_is_T_squared():
    rng = np.random.default_rng(5)
    n, T = 400_000, 3.0
    vx, vy = rng.normal(0, np.sqrt(T), (2, n))
    empty = np.array([], int)
    s = stats(np.zeros(n, int), np.ones(n), np.full(n, 0.5), vx, vy, np.zeros(n), empty, np.array([]), 1, 1)
    assert s["T_k"][0] == pytest.approx(T, rel=0.01)
    assert s["U"][0] == pytest.approx(T, rel=0.01)
    assert s["dU2"][0] == pytest.approx(T ** 2, rel=0.02)


def test_empty_cell_is_nan_and_cells_are_independent():
    s = stats(np.array([0, 0, 2]), np.ones(3), np.full(3, 0.5), np.array([1.0, 3.0, 5.0]), np.zeros(3),
              np.zeros(3), np.array([], int), np.array([]), 1, 3)
    assert s["T_k"][0] == pytest.approx(0.5 * ((1 - 2) ** 2 + (3 - 2) ** 2) / 2)
    assert s["T_k"][2] == 0.0 and s["E_kin"][2] == 12.5
    assert all(np.isnan(s[k][1]) for k in energies.STAT_COLUMNS if k != "n_particles")
    assert s["n_particles"][1] == 0


def test_cell_assignment_and_windows():
    grid = cells.CellGrid(n_y=3, n_x=2, L_x=4.0)
    flat = grid.assign(np.array([-0.01, 0.5, 0.999, 1.02]), np.array([0.1, 2.5, -0.1, 4.2]))
    np.testing.assert_array_equal(flat, [0, 3, 5, 4])
    assert cells.n_strips(5.4, 2.0) == 3 and cells.n_strips(0.5, 2.0) == 1
    lo, hi = grid.y_bounds(6.0)
    np.testing.assert_allclose(lo, [0, 2, 4]) and np.testing.assert_allclose(hi, [2, 4, 6])
    w = cells.windows(13, cells.n_transient(13, 0.25), 3)
    assert [list(r) for r in w] == [[3, 4, 5], [6, 7, 8], [9, 10, 11]]
    with pytest.raises(ValueError, match="no complete window"):
        cells.windows(5, 3, 3)
