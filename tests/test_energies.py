"""Cell-window energies against hand-computed and analytic answers."""

from __future__ import annotations

import numpy as np
import pytest

from analysis.core import cells
from analysis.frame import energies


def stats(cell, m, r, vx, vy, w, inst_sample, inst_x, n_frames, n_cells, k_n=2.0, beta=0.5):
    return energies.cell_window_stats(
        cell,
        m,
        r,
        vx,
        vy,
        w,
        inst_sample,
        inst_x,
        n_frames=n_frames,
        n_cells=n_cells,
        law=k_n,
        beta=beta,
    )


def test_elastic_terms_hand_computed():
    """One cell, 3 disks x 2 frames, six collision instances with known compressions."""
    n = 6
    zeros = np.zeros(n)
    x = np.array([0.1, 0.1, 0.2, 0.3, 0.2, 0.1])
    owner = np.array([0, 0, 1, 3, 4, 4])
    s = stats(
        np.zeros(n, int), np.ones(n), np.full(n, 0.5), zeros, zeros, zeros, owner, x, 2, 1, k_n=2.0
    )
    # N = 6 samples, 6 instances: n_c = 1, <x> = 1/6, sum x^2 = 0.2
    assert s["n_particles"][0] == 3
    assert s["n_c"][0] == 1.0
    assert s["x_mean"][0] == pytest.approx(1 / 6)
    assert s["E_e"][0] == pytest.approx(0.2 / 6)  # (k_n/2) sum x^2 / N
    assert s["E_e_mean"][0] == pytest.approx(1 / 36)  # (k_n/2) n_c <x>^2
    assert s["T_e"][0] == pytest.approx(0.2 / 36)  # (k_n/2) n_c Var(x)
    assert s["T_e"][0] == pytest.approx(np.var(x))
    assert s["T_e"][0] == pytest.approx(s["E_e"][0] - s["E_e_mean"][0], rel=1e-13)
    # dU2: e_el per sample = (k_n/2) * sum of its x^2 = [0.02, 0.04, 0, 0.09, 0.05, 0]
    assert s["dU2_lab"][0] == pytest.approx(np.var([0.02, 0.04, 0, 0.09, 0.05, 0]))
    assert s["U"][0] == pytest.approx(1 / 36) and s["T_k"][0] == 0
    # at rest lab and comoving agree; their U is the mean of the same energy, E_e (not E_e_mean)
    assert s["dU2_comoving"][0] == pytest.approx(s["dU2_lab"][0])
    assert s["U_lab"][0] == pytest.approx(0.2 / 6) and s["U_comoving"][0] == pytest.approx(0.2 / 6)
    assert s["E_kin_comoving"][0] == 0


def test_elastic_terms_random_closed_form():
    rng = np.random.default_rng(3)
    n_cells, n_s = 4, 400
    cell = rng.integers(0, n_cells, n_s)
    owner = rng.integers(0, n_s, 1500)
    x = rng.uniform(0, 0.01, owner.size)
    k_n = 2e5
    s = stats(
        cell, np.ones(n_s), np.full(n_s, 0.5), *np.zeros((3, n_s)), owner, x, 5, n_cells, k_n=k_n
    )
    for c in range(n_cells):
        xs = x[cell[owner] == c]
        N = np.sum(cell == c)
        n_c = xs.size / N
        assert s["n_c"][c] == pytest.approx(n_c)
        assert s["E_e"][c] == pytest.approx(0.5 * k_n * np.sum(xs**2) / N)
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
    s = stats(
        cell, np.full(n, m), np.full(n, 0.5), vx, vy, np.zeros(n), empty, np.array([]), 1, n_cells
    )
    # within a strip of width w the mean flow still varies: + m gamma_dot^2 w^2 / 24
    w = H / n_cells
    expected = T + m * gamma_dot**2 * w**2 / 24
    np.testing.assert_allclose(s["T_k"], expected, rtol=0.02)
    # E_kin keeps the mean flow: Koenig's decomposition E_kin = T_k + m <u>^2/2 + m <v>^2/2, exactly
    for c in range(n_cells):
        sel = cell == c
        flow = 0.5 * m * (vx[sel].mean() ** 2 + vy[sel].mean() ** 2)
        assert s["E_kin"][c] == pytest.approx(s["T_k"][c] + flow, rel=1e-10)
        assert s["U_lab"][c] - s["U_comoving"][c] == pytest.approx(flow, rel=1e-10)
    np.testing.assert_allclose(s["E_kin_comoving"], s["T_k"], rtol=1e-12)  # beta = 1/2
    assert s["E_kin"][-1] > 40 * T  # near the moving wall the mean flow dominates
    np.testing.assert_array_equal(s["n_c"], 0)
    assert np.all(np.isnan(s["x_mean"])) and np.all(s["E_e"] == 0) and np.all(s["T_e"] == 0)


def test_rotation_weight_beta_half_is_disk_rotational_energy():
    """Equipartition T/2 in rotation (I = m r^2/2): T_k = 3T/2 with beta = 1/2, E_kin likewise."""
    rng = np.random.default_rng(11)
    n, T = 200_000, 2.0
    m = rng.uniform(0.8, 1.2, n)
    r = np.sqrt(m) / 2  # m ~ d^2
    inertia = m * r**2 / 2
    vx, vy = rng.normal(0, np.sqrt(T / m)), rng.normal(0, np.sqrt(T / m))
    w = rng.normal(0, np.sqrt(T / inertia))
    empty = np.array([], int)
    s = stats(np.zeros(n, int), m, r, vx, vy, w, empty, np.array([]), 1, 1, beta=0.5)
    assert s["T_k"][0] == pytest.approx(1.5 * T, rel=0.01)
    assert s["E_kin"][0] == pytest.approx(1.5 * T, rel=0.01)
    # e_kin' uses the same inertia-weighted mean spin as T_k: <e_kin'> = T_k to rounding
    assert s["E_kin_comoving"][0] == pytest.approx(s["T_k"][0], rel=1e-12)
    s4 = stats(np.zeros(n, int), m, r, vx, vy, w, empty, np.array([]), 1, 1, beta=0.25)
    assert s4["T_k"][0] == pytest.approx(1.25 * T, rel=0.01)  # the paper's printed 1/4


def test_ideal_gas_variance_is_T_squared():
    rng = np.random.default_rng(5)
    n, T = 400_000, 3.0
    vx, vy = rng.normal(0, np.sqrt(T), (2, n))
    empty = np.array([], int)
    s = stats(
        np.zeros(n, int),
        np.ones(n),
        np.full(n, 0.5),
        vx,
        vy,
        np.zeros(n),
        empty,
        np.array([]),
        1,
        1,
    )
    assert s["T_k"][0] == pytest.approx(T, rel=0.01)
    assert s["U"][0] == pytest.approx(T, rel=0.01)
    assert s["dU2_lab"][0] == pytest.approx(T**2, rel=0.02)


def test_ideal_gas_in_uniform_flow_comoving_vs_lab():
    """2D ideal gas moving at a uniform V: comoving dU2 = T^2, lab dU2 = T^2 + m V^2 T.

    Per particle e = m |V + w|^2 / 2 with w ~ N(0, T/m) per component, so
    e = m V^2/2 + m V.w + m w^2/2.  Comoving: e' = m w'^2/2 is exponential with mean T
    (two quadratic degrees of freedom), so <e'> = T and Var e' = T^2.  Lab: Var e =
    Var(m V.w) + Var(m w^2/2) + 2 Cov(m V.w, m w^2/2); the first is m^2 V^2 (T/m) = m V^2 T,
    the second T^2, and the covariance is 0 (odd in w).  Hence dU2_lab = T^2 + m V^2 T and
    U_lab = m V^2/2 + T.  Sampling error of a population variance: sqrt((mu_4 - sigma^4)/N);
    for e' mu_4 = 9 T^4, and for e (same Gaussian algebra, a = w_parallel, b = w_perp)
    mu_4 - sigma^4 = 2 m^2 V^4 T^2 + 16 m V^2 T^3 + 8 T^4 (8 T^4 at V = 0; 2 sigma^4, the
    Gaussian value, for m V^2 >> T).
    """
    rng = np.random.default_rng(2024)
    n, T, m = 200_000, 0.5, 1.0
    V = np.array([3.0, 4.0])
    V2 = V @ V  # 25
    w = rng.normal(0, np.sqrt(T / m), (2, n))
    empty = np.array([], int)
    args = (np.zeros(n, int), np.full(n, m), np.full(n, 0.5))
    s = stats(*args, V[0] + w[0], V[1] + w[1], np.zeros(n), empty, np.array([]), 1, 1)
    s0 = stats(*args, w[0], w[1], np.zeros(n), empty, np.array([]), 1, 1)
    # comoving: U = T, dU2 = T^2, so T_m = sqrt(dU2 / c_v) with c_v = 1 equals T_k
    se_u, se_du2 = T / np.sqrt(n), np.sqrt(8 / n) * T**2
    assert abs(s["U_comoving"][0] - T) < 4 * se_u
    assert abs(s["dU2_comoving"][0] - T**2) < 4 * se_du2
    t_m = np.sqrt(s["dU2_comoving"][0])
    assert abs(t_m - s["T_k"][0]) < 4 * (np.sqrt(2 / n) * T + T / np.sqrt(n))
    assert s["E_kin_comoving"][0] == pytest.approx(s["T_k"][0], rel=1e-12)
    # the uniform flow is removed exactly: same numbers as the gas at rest
    assert s["dU2_comoving"][0] == pytest.approx(s0["dU2_comoving"][0], rel=1e-9)
    assert s["U_comoving"][0] == pytest.approx(s0["U_comoving"][0], rel=1e-9)
    # lab: the cross term m V.w adds m V^2 T = 12.5 to T^2 = 0.25
    lab = T**2 + m * V2 * T
    se_lab = np.sqrt((2 * m**2 * V2**2 * T**2 + 16 * m * V2 * T**3 + 8 * T**4) / n)
    assert abs(s["dU2_lab"][0] - lab) < 4 * se_lab
    assert abs(s["U_lab"][0] - (0.5 * m * V2 + T)) < 4 * np.sqrt(lab / n)
    assert s["dU2_lab"][0] == s["dU2_lab"][0]
    assert s["U"][0] == s["E_kin"][0] + s["E_e_mean"][0]
    # a lab-frame T_m overshoots by sqrt(1 + m V^2 / T) = sqrt(51) ~ 7.1
    ratio = np.sqrt(s["dU2_lab"][0]) / s["T_k"][0]
    assert ratio == pytest.approx(np.sqrt(1 + m * V2 / T), rel=0.01)


def _independent_frames(rng, n_frames, temps, flows, per_cell, k_n):
    """Samples of disks redrawn in every frame; particle p stays in cell p // per_cell."""
    n_cells = len(temps)
    n_p = n_cells * per_cell
    pcell = np.repeat(np.arange(n_cells), per_cell)
    pmass = rng.uniform(0.8, 1.2, n_p)
    prad = np.sqrt(pmass) / 2
    frame = np.repeat(np.arange(n_frames), n_p)
    cell, m, r = np.tile(pcell, n_frames), np.tile(pmass, n_frames), np.tile(prad, n_frames)
    T, flow = np.asarray(temps)[cell], np.asarray(flows)[cell]
    vx = flow[:, 0] + rng.normal(0, np.sqrt(T / m))
    vy = flow[:, 1] + rng.normal(0, np.sqrt(T / m))
    omega = rng.normal(0, np.sqrt(T / (m * r**2 / 2)))
    n_inst = rng.poisson(1.0, frame.size)
    inst_sample = np.repeat(np.arange(frame.size), n_inst)
    inst_x = rng.uniform(0, 0.01, inst_sample.size)
    return dict(
        frame=frame,
        cell=cell,
        mass=m,
        radius=r,
        vx=vx,
        vy=vy,
        omegaz=omega,
        inst_sample=inst_sample,
        inst_x=inst_x,
        n_frames=n_frames,
        n_cells=n_cells,
        law=k_n,
    )


def _cells_of(d):
    kw = {k: d[k] for k in ("n_frames", "n_cells", "law")}
    return energies.cell_window_stats(
        d["cell"],
        d["mass"],
        d["radius"],
        d["vx"],
        d["vy"],
        d["omegaz"],
        d["inst_sample"],
        d["inst_x"],
        **kw,
    )


def _system_of(d):
    return energies.system_window_stats(**d)


def test_independent_frames_system_variance_equals_per_particle_variance():
    """Frames drawn independently: Var_t E(t) / N = mean over particles of Var(e'), 2000 x 500."""
    rng = np.random.default_rng(17)
    n_frames, per_cell = 2000, 250
    d = _independent_frames(
        rng, n_frames, temps=[0.5, 2.0], flows=[[3.0, 0.0], [-2.0, 2.0]], per_cell=per_cell, k_n=2e4
    )
    s, sy = _cells_of(d), _system_of(d)
    assert set(sy) == set(energies.SYSTEM_STAT_KEYS)
    assert all(isinstance(v, float) for v in sy.values())
    # independent particles: the per-frame total's variance is the sum of the particles' variances,
    # i.e. N times the particle-weighted mean of the cells' dU2_comoving (not the pooled variance)
    n_p = s["n_particles"]
    expected = float(np.sum(n_p * s["dU2_comoving"]) / np.sum(n_p))
    se = np.sqrt(2 / n_frames) * expected  # E(t) is a sum of 500 terms, ~Gaussian
    assert abs(sy["dU2_system"] - expected) < 4 * se
    # U_system is the particle-weighted U_comoving exactly
    u_mean = float(np.sum(n_p * s["U_comoving"]) / np.sum(n_p))
    assert sy["U_system"] == pytest.approx(u_mean, rel=1e-12)
    # the test discriminates: pooling the cells, or the lab frame, would be far outside tolerance
    e_c = energies.comoving_kinetic_energy(
        d["cell"], d["mass"], d["radius"], d["vx"], d["vy"], d["omegaz"], n_cells=2
    ) + energies.sample_elastic_energy(d["inst_sample"], d["inst_x"], d["cell"].size, d["law"])
    assert abs(np.var(e_c) - expected) > 8 * se
    assert abs(float(np.sum(n_p * s["dU2_lab"]) / np.sum(n_p)) - expected) > 8 * se
    # correlated particles: every disk twice in each frame doubles Var_t E(t) / N, exactly,
    # while the per-particle (cell) variance does not change
    dup = dict(d)
    for k in ("frame", "cell", "mass", "radius", "vx", "vy", "omegaz", "inst_x"):
        dup[k] = np.concatenate([d[k], d[k]])
    dup["inst_sample"] = np.concatenate([d["inst_sample"], d["inst_sample"] + d["cell"].size])
    sd, syd = _cells_of(dup), _system_of(dup)
    assert syd["dU2_system"] == pytest.approx(2 * sy["dU2_system"], rel=1e-9)
    assert syd["U_system"] == pytest.approx(sy["U_system"], rel=1e-12)
    np.testing.assert_allclose(sd["dU2_comoving"], s["dU2_comoving"], rtol=1e-9)


def test_system_window_stats_hand_computed():
    """2 frames x 2 disks (m = 1, r = 1/2), one disk per cell, samples not in frame order."""
    # sample: (frame, cell, vx, omega); k_n = 200, compressions 0.1 on s0 and 0.1, 0.2 on s3
    frame = np.array([0, 1, 0, 1])
    cell = np.array([0, 0, 1, 1])
    vx = np.array([1.0, 3.0, 0.0, 6.0])
    omega = np.array([4.0, 0.0, 0.0, 0.0])
    inst_sample, inst_x = np.array([0, 3, 3]), np.array([0.1, 0.1, 0.2])
    args = (cell, np.ones(4), np.full(4, 0.5), vx, np.zeros(4), omega, inst_sample, inst_x)
    kw = dict(n_cells=2, law=200.0)
    # cell 0: mean vx 2, mean omega 2 -> e_kin' = 1/2 (1)^2 + (1/8)(2)^2/2 = 0.5 + 0.25 = 0.75 each
    # cell 1: mean vx 3 -> e_kin' = 1/2 (3)^2 = 4.5 each
    # e_el = 100 * sum x^2: s0 1.0, s3 100 * (0.01 + 0.04) = 5.0
    # u = e_kin' + e_el: s0 1.75, s1 0.75, s2 4.5, s3 9.5
    # E(frame 0) = 1.75 + 4.5 = 6.25, E(frame 1) = 0.75 + 9.5 = 10.25; mean 8.25, Var 4; N = 2
    sy = energies.system_window_stats(frame, *args, n_frames=2, **kw)
    assert sy["U_system"] == pytest.approx(8.25 / 2)
    assert sy["dU2_system"] == pytest.approx(4.0 / 2)
    # per cell: cell 0 u = [1.75, 0.75], cell 1 u = [4.5, 9.5]
    s = energies.cell_window_stats(*args, n_frames=2, **kw)
    np.testing.assert_allclose(s["E_kin_comoving"], [0.75, 4.5])
    np.testing.assert_allclose(s["U_comoving"], [1.25, 7.0])
    np.testing.assert_allclose(s["dU2_comoving"], [0.25, 6.25])
    # lab, cell 0: e_kin = 1/2 + (1/8) 16/2 = 1.5 and 4.5, u = [2.5, 4.5]
    np.testing.assert_allclose(s["U_lab"][0], 3.5)
    np.testing.assert_allclose(s["dU2_lab"][0], 1.0)
    # the sample order is not the frame order: frames are taken from `frame`
    by_position = energies.system_window_stats(np.array([0, 0, 1, 1]), *args, n_frames=2, **kw)
    assert by_position["dU2_system"] != pytest.approx(sy["dU2_system"])
    with pytest.raises(ValueError, match="frame"):
        energies.system_window_stats(frame, *args, n_frames=1, **kw)
    with pytest.raises(ValueError, match="frame"):
        energies.system_window_stats(frame[:3], *args, n_frames=2, **kw)


def test_comoving_means_are_mass_and_inertia_weighted():
    """e_kin' about the centre-of-mass velocity and the m d^2-weighted spin, by hand."""
    # cell 0: m = 1, 3 with vx = 0, 4 -> centre of mass 3, u' = -3, 1, e' = 4.5, 1.5
    # cell 1: m = 1, r = 1/2, 1 (m d^2 = 1, 4), omega = 0, 3 -> mean 12/5, omega' = -2.4, 0.6,
    #         e' = (m r^2/2) omega'^2/2 = 0.125 * 5.76/2, 0.5 * 0.36/2 = 0.36, 0.09
    m, r = np.array([1.0, 3.0, 1.0, 1.0]), np.array([0.5, 0.5, 0.5, 1.0])
    s = stats(
        np.array([0, 0, 1, 1]),
        m,
        r,
        np.array([0.0, 4.0, 0.0, 0.0]),
        np.zeros(4),
        np.array([0.0, 0.0, 0.0, 3.0]),
        np.array([], int),
        np.array([]),
        1,
        2,
    )
    np.testing.assert_allclose(s["E_kin_comoving"], [3.0, 0.225])
    np.testing.assert_allclose(s["T_k"], [3.0, 0.225])
    np.testing.assert_allclose(s["dU2_comoving"], [1.5**2, 0.135**2])
    np.testing.assert_allclose(s["U_comoving"], [3.0, 0.225])


def test_empty_cell_is_nan_and_cells_are_independent():
    s = stats(
        np.array([0, 0, 2]),
        np.ones(3),
        np.full(3, 0.5),
        np.array([1.0, 3.0, 5.0]),
        np.zeros(3),
        np.zeros(3),
        np.array([], int),
        np.array([]),
        1,
        3,
    )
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
