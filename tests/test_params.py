"""The parameter model (simulation.params): formulas against hand-computed values."""

from __future__ import annotations

import math

import pytest

from simulation import config, params

K_N = 2.0e5


def default_contact(**overrides) -> params.ContactModel:
    cfg = config.validate({"study": "params", "contact": overrides})
    return params.ContactModel.from_config(cfg["contact"])


# ---------------------------------------------------------------------------
# units
# ---------------------------------------------------------------------------
def test_units_mean_disk_has_unit_mass():
    assert params.D_MEAN == 1.0
    assert params.DISK_DENSITY == pytest.approx(4.0 / math.pi, rel=1e-15)
    assert params.M_MEAN == pytest.approx(1.0, rel=1e-15)
    assert params.M_EFF_MEAN == pytest.approx(0.5, rel=1e-15)


# ---------------------------------------------------------------------------
# gamma_n, t_c, restitution
# ---------------------------------------------------------------------------
# hand computation, e.g. first row: w0 = sqrt(2e5/0.5) = 632.456, |ln 0.5| = 0.693147,
# gamma = 2 * 632.456 * 0.693147 / sqrt(pi^2 + 0.480453) = 876.769 / 3.217151 = 272.530;
# t_c = pi / sqrt(4e5 - 272.530^2/4) = pi / 617.602 = 5.08676e-3
HAND = [  # e_n, k_n, m_eff, gamma_n, t_c
    (0.5, 2.0e5, 0.5, 272.530, 5.08676e-3),
    (0.9, 2.0e5, 0.5, 42.3979, 4.97009e-3),
    (0.1, 1.0e4, 1.0, 118.231, 3.89506e-2),
]


@pytest.mark.parametrize("e_n, k_n, m_eff, gamma, t_c", HAND)
def test_gamma_n_and_contact_time_hand_values(e_n, k_n, m_eff, gamma, t_c):
    g = params.gamma_n_analytic(e_n, k_n, m_eff)
    assert g == pytest.approx(gamma, rel=2e-6)
    assert params.contact_time(k_n, g, m_eff) == pytest.approx(t_c, rel=2e-6)
    # and the definition it inverts: e = exp(-gamma t_c / 2)
    assert params.restitution_analytic(k_n, g, m_eff) == pytest.approx(e_n, rel=1e-12)


def test_elastic_limit_and_scaling():
    assert params.gamma_n_analytic(1.0, K_N) == 0.0
    assert params.contact_time(K_N, 0.0) == pytest.approx(math.pi / math.sqrt(K_N / 0.5))
    # gamma_n ~ sqrt(k_n / m_eff) at fixed e_n
    ratio = params.gamma_n_analytic(0.5, 4 * K_N) / params.gamma_n_analytic(0.5, K_N)
    assert ratio == pytest.approx(2.0, rel=1e-12)


@pytest.mark.parametrize("e_n", [0.0, -0.1, 1.0001, 2.0])
def test_restitution_out_of_range_refused(e_n):
    with pytest.raises(ValueError, match="e_n"):
        params.gamma_n_analytic(e_n, K_N)


def test_overdamped_contact_refused():
    with pytest.raises(ValueError, match="overdamped"):
        params.contact_time(K_N, 2.0 * math.sqrt(K_N / 0.5) * 1.0001)


def test_velocity_verlet_restitution_converges_to_continuous():
    g = params.gamma_n_analytic(0.5, K_N)
    t_c = params.contact_time(K_N, g)
    errors = [
        abs(params.restitution_phase_mean(K_N, g, 0.5, t_c * f) - 0.5) for f in (0.04, 0.02, 0.01)
    ]
    # first order in dt: halving dt halves the bias (0.0041, 0.0024, 0.0012)
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] / errors[2] == pytest.approx(2.0, rel=0.1)
    # first-order theory of the half-step damping: ln e_VV = (1 + gamma dt / 4) ln e
    assert 0.5 - errors[2] == pytest.approx(0.5 ** (1 + g * 0.01 * t_c / 4), rel=1e-4)


# ---------------------------------------------------------------------------
# ContactModel
# ---------------------------------------------------------------------------
def test_contact_model_defaults_and_dt_fraction():
    model = default_contact()
    t_c = params.contact_time(K_N, params.gamma_n_analytic(0.5, K_N))
    assert model.t_c == pytest.approx(t_c, rel=1e-15)
    assert model.dt == pytest.approx(0.02 * t_c, rel=1e-15)
    assert model.gamma_t == 0.5 * model.gamma_n
    assert model.v_star_unit == pytest.approx(math.sqrt(K_N), rel=1e-15)  # d_m sqrt(k_n/m_d)
    other = default_contact(dt_per_tc=0.01)
    assert other.dt == pytest.approx(0.01 * t_c, rel=1e-15)


def test_discrete_damping_correction():
    disc, none = default_contact(), default_contact(damping_correction="none")
    assert none.gamma_n == pytest.approx(params.gamma_n_analytic(0.5, K_N), rel=1e-15)
    # less damping, to offset the velocity-Verlet loss (0.7% less at t_c/50)
    assert 0.99 * none.gamma_n < disc.gamma_n < 0.995 * none.gamma_n
    mean = params.restitution_phase_mean(K_N, disc.gamma_n, 0.5, disc.dt)
    # the phase mean has small steps in gamma_n; bisection lands within 1.2e-4
    assert mean == pytest.approx(0.5, abs=2e-4)
    assert params.gamma_n_discrete(1.0, K_N, disc.dt) == 0.0
    # the correction vanishes as dt -> 0
    fine = default_contact(dt_per_tc=0.001)
    assert fine.gamma_n == pytest.approx(none.gamma_n, rel=1e-3)


@pytest.mark.parametrize("key, value", [("k_n", 0.0), ("k_n", -1.0), ("mu", -0.1)])
def test_contact_model_refuses_bad_values(key, value):
    contact = {"k_n": K_N, "e_n": 0.5, "mu": 0.5, "dt_per_tc": 0.02, key: value}
    with pytest.raises(ValueError, match=key):
        params.ContactModel.from_config(contact)


# ---------------------------------------------------------------------------
# packing geometry
# ---------------------------------------------------------------------------
def test_mean_disk_area_and_bidisperse_sizes():
    assert params.mean_disk_area("uniform", 0.0, 1.4) == pytest.approx(math.pi / 4)
    # <d^2> of a uniform d in [0.9, 1.1] = 1 + 0.1^2/3
    assert params.mean_disk_area("uniform", 0.1, 1.4) == pytest.approx(math.pi / 4 * (1 + 0.01 / 3))
    d_s, d_l = params.bidisperse_diameters(1.4)
    assert (d_s + d_l) / 2 == pytest.approx(1.0) and d_l / d_s == pytest.approx(1.4)
    assert params.mean_disk_area("bidisperse", 0.1, 1.4) == pytest.approx(
        math.pi / 8 * (d_s**2 + d_l**2)
    )
    with pytest.raises(ValueError, match="size_distribution"):
        params.mean_disk_area("gaussian", 0.1, 1.4)


def test_packing_geometry():
    system = config.validate({"study": "p"})["system"]  # 300 disks, L_x = 20
    pk = params.packing(system, 0.8)
    assert (pk.n_flow, pk.L_x, pk.n_wall, pk.d_wall) == (300, 20.0, 20, 1.0)
    assert pk.lattice_a == pytest.approx(1.2 * 1.1)
    assert pk.n_col * pk.lattice_a <= pk.L_x and pk.n_col * pk.n_row >= pk.n_flow
    assert pk.H_nominal == pytest.approx(300 * math.pi / 4 * (1 + 0.01 / 3) / (0.8 * 20.0))


def test_mean_sphere_volume_and_density():
    assert params.mean_sphere_volume("uniform", 0.0, 1.4) == pytest.approx(math.pi / 6)
    # <d^3> of a uniform d in [0.9, 1.1] = ((1.1)^4 - (0.9)^4) / (4 * 0.2) = 1 + 0.1^2
    assert params.mean_sphere_volume("uniform", 0.1, 1.4) == pytest.approx(math.pi / 6 * 1.01)
    d_s, d_l = params.bidisperse_diameters(1.4)
    assert params.mean_sphere_volume("bidisperse", 0.1, 1.4) == pytest.approx(
        math.pi / 12 * (d_s**3 + d_l**3)
    )
    # a sphere of diameter 1 has the mass 1, as a disk does
    assert params.particle_density(3) * math.pi / 6 == pytest.approx(1.0, rel=1e-15)
    assert params.particle_density(2) == params.DISK_DENSITY
    with pytest.raises(ValueError, match="dimension must be one of"):
        params.particle_density(1)


def test_packing_geometry_3d():
    system = config.validate({"study": "p", "system": {"wall_length": 8.0, "box_depth": 6.0}})[
        "system"
    ]
    pk = params.packing(system, 0.6, 3)
    assert (pk.dimension, pk.L_z, pk.d_wall) == (3, 6.0, 1.0)
    a = 1.2 * 1.1
    assert (pk.n_col, pk.n_lay) == (int(8.0 // a), int(6.0 // a)) == (6, 4)
    assert pk.n_row == -(-300 // 24) == 13  # 300 spheres on 6 x 4 sites per row
    assert pk.H_nominal == pytest.approx(300 * math.pi / 6 * 1.01 / (0.6 * 8.0 * 6.0))
    # a 2D packing is one layer in a box 1 thick, whatever box_depth says
    pk2 = params.packing(system, 0.8)
    assert (pk2.dimension, pk2.L_z, pk2.n_lay) == (2, 1.0, 1)


@pytest.mark.parametrize("nu, match", [(0.0, "nu"), (0.92, "nu"), (-0.5, "nu"), (0.3, "lattice")])
def test_packing_refuses(nu, match):
    system = config.validate({"study": "p"})["system"]
    with pytest.raises(ValueError, match=match):
        params.packing(system, nu)


def test_packing_refuses_no_disks():
    system = dict(config.validate({"study": "p"})["system"], n_flow=0)
    with pytest.raises(ValueError, match="n_flow"):
        params.packing(system, 0.8)


# ---------------------------------------------------------------------------
# run length and sampling
# ---------------------------------------------------------------------------
RUNS = [  # v_wall, H, strain, max_time, frames, min_sample_tc
    (1.0, 10.0, 2.0, 100.0, 100, 5.0),  # strain-limited
    (1.0, 10.0, 2.0, 5.0, 100, 5.0),  # time-capped
    (1e-4, 10.0, 2.0, 50.0, 100, 5.0),  # slow: capped far below the strain
    (1.0, 10.0, 0.01, 100.0, 100, 5.0),  # short: fewer frames than asked
    (1.0, 10.0, 0.02, 100.0, 100, 0.0),  # short, no minimum interval (was 2x frames)
    (10.0, 7.0, 3.0, 100.0, 7, 1.0),
]


@pytest.mark.parametrize("v_wall, H, strain, max_time, frames, min_sample_tc", RUNS)
def test_run_length(v_wall, H, strain, max_time, frames, min_sample_tc):
    model = default_contact()
    rl = params.run_length(model, v_wall, H, strain, max_time, frames, min_sample_tc)
    t_strain = strain * H / v_wall
    t_target = min(t_strain, max_time)
    # sampling divides the run, frames as asked or fewer, never closer than min_sample_tc
    assert rl.n_steps % rl.sample_every == 0
    assert rl.n_frames == rl.n_steps // rl.sample_every
    assert 1 <= rl.n_frames <= frames
    assert rl.sample_every * model.dt >= min_sample_tc * model.t_c * (1 - 1e-12)
    assert rl.capped == (t_strain > max_time)
    # the run covers the target time to within half a sampling interval (plus one step)
    assert abs(rl.n_steps * model.dt - t_target) <= (0.5 * rl.sample_every + 1) * model.dt
    # the strain reported is the one actually covered
    assert rl.strain == pytest.approx(v_wall * rl.n_steps * model.dt / H, rel=1e-12)
    if rl.capped:
        assert rl.strain < strain
    n_total = t_target / model.dt
    if n_total > 2 * frames**2 and n_total / frames > min_sample_tc * model.t_c / model.dt:
        assert rl.n_frames == frames  # long runs give exactly the frames asked


def test_run_length_short_run_respects_min_sample():
    model = default_contact()
    rl = params.run_length(model, 1.0, 10.0, 0.01, 100.0, 100, 5.0)  # 0.1 tau = 19.7 t_c
    assert rl.sample_every == math.ceil(5.0 * model.t_c / model.dt)  # 250 steps
    assert rl.n_frames == round(0.1 / model.dt / rl.sample_every)  # 4 frames, not 100


@pytest.mark.parametrize(
    "v_wall, frames, match", [(0.0, 10, "speed"), (-1.0, 10, "speed"), (1.0, 0, "frames")]
)
def test_run_length_refuses(v_wall, frames, match):
    with pytest.raises(ValueError, match=match):
        params.run_length(default_contact(), v_wall, 10.0, 1.0, 10.0, frames, 1.0)


def test_ramp_wall_speed():
    # A = 40, L_x = 10: H(nu=0.8) = 5; from H = 6 in 2 tau: -0.5 d_m/tau
    assert params.ramp_wall_speed(40.0, 10.0, 6.0, 0.8, 2.0) == pytest.approx(-0.5)
    with pytest.raises(ValueError, match="nu_end"):
        params.ramp_wall_speed(40.0, 10.0, 6.0, 0.95, 2.0)


def test_run_length_min_time_floor():
    """A fast run is lengthened to min_time (and covers more strain); a slow one is unaffected."""
    contact = default_contact()
    fast = params.run_length(contact, 40.0, 10.0, 0.5, 100.0, 50, 5.0, min_time=5.0)
    assert fast.n_steps * contact.dt >= 5.0 - fast.sample_every * contact.dt
    assert fast.strain == pytest.approx(40.0 * fast.n_steps * contact.dt / 10.0)
    assert fast.strain > 0.5
    slow = params.run_length(contact, 0.1, 10.0, 0.5, 100.0, 50, 5.0, min_time=5.0)
    assert slow.n_steps == params.run_length(contact, 0.1, 10.0, 0.5, 100.0, 50, 5.0).n_steps
    with pytest.raises(ValueError, match="min_time"):
        params.run_length(contact, 1.0, 10.0, 0.5, 1.0, 50, 5.0, min_time=2.0)
