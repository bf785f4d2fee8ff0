"""The contact model in LAMMPS against the analytic spring-dashpot (issue 2).

Every test runs the real ``lmp`` on a few disks with the project's contact law
(``pair_style gran/hooke k_n NULL gamma_n NULL mu 1``, ``fix nve/sphere disc``,
``fix enforce2d``, ``set density/disc 4/pi``) and the default contact model of
the schema (k_n = 2e5, e_n = 0.5, mu = 0.5, dt = t_c/50, discrete damping
correction).  Numbers quoted in comments were measured with LAMMPS 22Jul2025.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from lammps_snippets import (
    Disk,
    Snippet,
    applied_forces,
    head_on_pairs,
    pair_box,
    read_atom_frames,
    read_final,
    read_local_frames,
)

from simulation import config, params

N_PAIRS = 32


def contact_model(**overrides) -> params.ContactModel:
    """The project's contact model from the schema defaults (plus overrides)."""
    cfg = config.validate({"study": "contact", "contact": overrides})
    return params.ContactModel.from_config(cfg["contact"])


def collide_pairs(
    tmp_path,
    model: params.ContactModel,
    diameters=(1.0, 1.0),
    n_pairs: int = N_PAIRS,
    every: int = 1,
):
    """Run ``n_pairs`` head-on collisions at contact phases (i + 1/2)/n_pairs.

    Returns
    -------
    e : ndarray
        Measured restitution of each pair (separation / approach speed).
    phases : ndarray
        Contact phase of each pair.
    steps_in_contact : ndarray
        Number of dumped steps at which each pair overlapped.
    m_eff : float
        Reduced mass of the pairs.
    """
    v_rel = 1.0
    disks, phases = head_on_pairs(diameters, n_pairs, v_rel, model.dt)
    m1, m2 = disks[0].mass, disks[1].mass
    m_eff = m1 * m2 / (m1 + m2)
    t_c = params.contact_time(model.k_n, model.gamma_n, m_eff)
    n_steps = int(5 + 2 * t_c / model.dt)
    run = Snippet(
        disks,
        model.k_n,
        model.gamma_n,
        model.mu,
        model.dt,
        n_steps,
        box=pair_box(n_pairs),
        every=every,
    ).run(tmp_path)
    final = read_final(run)
    # no other motion than along x, and each pair has separated
    assert np.all(np.abs(final["vy"]) < 1e-12) and np.all(np.abs(final["omegaz"]) < 1e-12)
    e = (final["vx"][1::2] - final["vx"][0::2]) / v_rel
    steps_in_contact = np.zeros(n_pairs)
    for step, rows in read_local_frames(run / "contacts.dump"):
        for row in rows:
            steps_in_contact[(int(row[0]) - 1) // 2] += 1
    assert read_local_frames(run / "contacts.dump")[-1][1].shape[0] == 0, "still in contact"
    return e, phases, steps_in_contact, m_eff


# ---------------------------------------------------------------------------
# 1. head-on restitution and contact time
# ---------------------------------------------------------------------------
def test_default_model_is_the_documented_one():
    model = contact_model()
    assert (model.k_n, model.e_n, model.mu) == (2.0e5, 0.5, 0.5)
    assert model.dt == pytest.approx(model.t_c / 50.0, rel=1e-12)
    # discrete correction: slightly less damping than the continuous formula
    assert model.gamma_n == pytest.approx(270.634, rel=1e-5)
    assert params.gamma_n_analytic(0.5, 2.0e5) == pytest.approx(272.530, rel=1e-5)


@pytest.mark.slow
def test_equal_pair_phase_averaged_restitution_is_e_n(tmp_path):
    """Mean of 32 contact phases: e = 0.49994 (target 0.5); phases spread 0.4949..0.5094."""
    model = contact_model()
    e, phases, steps, m_eff = collide_pairs(tmp_path, model)
    assert m_eff == pytest.approx(params.M_EFF_MEAN, rel=1e-12)
    assert e.mean() == pytest.approx(model.e_n, rel=0.01)
    # measured: |mean - e_n| = 1.2e-4 (the bisection of gamma_n_discrete stops on
    # one of the small steps of the phase mean); well inside 1%
    assert abs(e.mean() - model.e_n) < 5e-4
    # every single collision lies in the documented phase band [-1.1%, +1.9%] at t_c/50
    assert np.all(e > 0.989 * model.e_n) and np.all(e < 1.02 * model.e_n)
    # ... and the band is real: the phase dependence exceeds 1% peak to peak
    assert e.max() - e.min() > 0.01 * model.e_n
    # LAMMPS is exactly the velocity-Verlet recursion of simulation.params, phase by phase
    predicted = [
        params.restitution_velocity_verlet(model.k_n, model.gamma_n, m_eff, model.dt, p)
        for p in phases
    ]
    np.testing.assert_allclose(e, predicted, rtol=0, atol=1e-9)


@pytest.mark.slow
def test_equal_pair_contact_time(tmp_path):
    """Phase-averaged number of overlapping steps x dt = t_c (1 - gamma_n dt / 4).

    Velocity Verlet evaluates the damping with the half-step velocity,
    v(t - dt/2) = v - a dt/2, which adds a stiffness m_eff gamma_n (dt/2) w0^2 x:
    the discrete contact is shorter by the factor (1 - gamma_n dt/4) (0.68% at
    t_c/50; measured 0.65%).  Averaging over 32 phases resolves 1/32 step.
    """
    model = contact_model()
    _, _, steps, _ = collide_pairs(tmp_path, model)
    t_c = model.t_c
    assert set(np.unique(steps)) <= {math.floor(t_c / model.dt) - 1, math.floor(t_c / model.dt)}
    measured = steps.mean() * model.dt
    assert measured == pytest.approx(t_c, rel=0.01)
    assert measured == pytest.approx(t_c * (1 - model.gamma_n * model.dt / 4), abs=model.dt / 32)


@pytest.mark.slow
def test_uncorrected_damping_is_biased(tmp_path):
    """'none' (continuous gamma_n): mean e = 0.49759, 0.48% low; 'discrete' is 40x closer.

    First-order theory of the half-step damping: ln e_VV = (1 + gamma_n dt/4) ln e_n,
    i.e. e_VV = 0.49765 at t_c/50.
    """
    none = contact_model(damping_correction="none")
    assert none.gamma_n == pytest.approx(params.gamma_n_analytic(0.5, 2.0e5), rel=1e-12)
    e_none, _, _, m_eff = collide_pairs(tmp_path / "none", none)
    e_disc, _, _, _ = collide_pairs(tmp_path / "discrete", contact_model())
    bias_none = e_none.mean() - 0.5
    bias_disc = e_disc.mean() - 0.5
    assert bias_none < -0.002  # measured -0.0024
    assert abs(bias_none) > 10 * abs(bias_disc)  # measured 0.0024 vs 0.00006
    first_order = 0.5 ** (1 + none.gamma_n * none.dt / 4)
    assert e_none.mean() == pytest.approx(first_order, rel=5e-4)
    assert e_none.mean() == pytest.approx(
        params.restitution_phase_mean(none.k_n, none.gamma_n, m_eff, none.dt), abs=1e-9
    )


@pytest.mark.slow
@pytest.mark.parametrize("dt_per_tc", [0.04, 0.01])
def test_discrete_correction_other_time_steps(tmp_path, dt_per_tc):
    """The correction holds at t_c/25 and t_c/100 too (measured |mean - 0.5| < 1e-12)."""
    model = contact_model(dt_per_tc=dt_per_tc)
    e, _, _, _ = collide_pairs(tmp_path, model)
    assert e.mean() == pytest.approx(0.5, abs=5e-4)


@pytest.mark.slow
def test_unequal_pair_matches_spring_dashpot(tmp_path):
    """d = 0.9 and 1.1 (m = 0.81, 1.21, m_eff = 0.4852): e = 0.50544, t_c = 0.0050057.

    gran/hooke uses the pair's own m_eff in both spring and damping, so e
    depends on the masses (as in the paper).  Against the continuous formula
    exp(-gamma_n t_c/2) = 0.50796 the measured mean is 0.50% low: this is the
    velocity-Verlet bias (0.48% for the mean pair, which the discrete gamma_n
    removes only for m_eff = 1/2), hence the 1% tolerance.  Against the
    phase-averaged velocity-Verlet formula it agrees to round-off, and the
    ratio to the mean pair's restitution matches the continuous formula to
    0.02%, because the bias is common to both.
    """
    model = contact_model()
    e, phases, steps, m_eff = collide_pairs(tmp_path / "unequal", model, diameters=(0.9, 1.1))
    assert m_eff == pytest.approx(0.81 * 1.21 / 2.02, rel=1e-12)
    e_cont = params.restitution_analytic(model.k_n, model.gamma_n, m_eff)
    e_vv = params.restitution_phase_mean(model.k_n, model.gamma_n, m_eff, model.dt)
    assert e.mean() == pytest.approx(e_cont, rel=0.01)
    assert e.mean() == pytest.approx(e_vv, abs=1e-9)
    assert e.mean() > 0.5 + 0.004  # lighter pair, larger e (measured 0.5054)

    e_eq, _, _, _ = collide_pairs(tmp_path / "equal", model)
    ratio_cont = e_cont / params.restitution_analytic(model.k_n, model.gamma_n, params.M_EFF_MEAN)
    assert e.mean() / e_eq.mean() == pytest.approx(ratio_cont, rel=1e-3)

    t_c = params.contact_time(model.k_n, model.gamma_n, m_eff)
    measured = steps.mean() * model.dt
    assert measured == pytest.approx(t_c * (1 - model.gamma_n * model.dt / 4), abs=model.dt / 32)
    # the contact is shorter than the mean pair's by the sqrt(m_eff) factor
    assert measured < model.t_c * (1 - model.gamma_n * model.dt / 4) - 0.5 * model.dt


# ---------------------------------------------------------------------------
# 2. tangential force: Coulomb cap and viscous branch
# ---------------------------------------------------------------------------
def slide_on_frozen_disk(tmp_path, model, v_t, limit_damping=False):
    """A unit disk hits a frozen unit disk at v_n = 1 with tangential speed v_t.

    Returns the atom frames, the contact frames and the final state; atom 1
    is the frozen disk at the origin, atom 2 the moving one.
    """
    disks = [
        Disk(0.0, 0.0, 1.0, frozen=True),
        Disk(1.0 + 2.5 * model.dt, 0.0, 1.0, vx=-1.0, vy=v_t),
    ]
    run = Snippet(
        disks,
        model.k_n,
        model.gamma_n,
        model.mu,
        model.dt,
        120,
        box=(-10.0, 10.0, -10.0, 10.0),
        every=1,
        limit_damping=limit_damping,
    ).run(tmp_path)
    return (
        read_atom_frames(run / "atoms.dump"),
        read_local_frames(run / "contacts.dump"),
        read_final(run),
    )


def contact_geometry(atoms):
    """Unit normal (frozen -> moving), tangent z x n and overlap at one frame."""
    dx = atoms["x"][1] - atoms["x"][0]
    dy = atoms["y"][1] - atoms["y"][0]
    r = math.hypot(dx, dy)
    n = np.array([dx, dy]) / r
    return n, np.array([-n[1], n[0]]), atoms["radius"].sum() - r


@pytest.mark.slow
@pytest.mark.parametrize("v_t", [5.0, 0.5])
def test_dumped_tangential_force_is_min_of_cap_and_viscous(tmp_path, v_t):
    """compute pair/local p4 = min(mu |F_n|, m_eff gamma_t |v_t,rel|), both branches.

    v_t = 5: every contact step sliding (69 steps, 14 of them with tensile F_n < 0,
    capped at mu |F_n| > 0: no clamp without limit_damping).  v_t = 0.5: 69 viscous
    steps and 3 capped ones at the ends of the contact.  Agreement 1e-15 relative.
    v_t,rel includes the contact-point rotation r_i w_i + r_j w_j (vt in p8, p9 does not).
    """
    model = contact_model()
    frames, contacts, _ = slide_on_frozen_disk(tmp_path, model, v_t)
    atoms = dict(frames)
    m_eff = atoms[0]["mass"][1]  # frozen partner: m_eff = mass of the mover
    n_slide = n_visc = n_tensile = 0
    for step, rows in contacts:
        if rows.shape[0] == 0:
            continue
        assert rows.shape[0] == 1
        i, j, dist, fn, fs1, fs2, ft, vn1, vn2, vt1, vt2 = rows[0]
        a = atoms[step]
        ii, jj = int(i) - 1, int(j) - 1
        dx, dy = a["x"][ii] - a["x"][jj], a["y"][ii] - a["y"][jj]
        assert dist == pytest.approx(math.hypot(dx, dy), rel=1e-14)
        wr = (a["radius"][ii] * a["omegaz"][ii] + a["radius"][jj] * a["omegaz"][jj]) / dist
        vtr = np.array([vt1 + dy * wr, vt2 - dx * wr])
        cap, viscous = model.mu * abs(fn), m_eff * model.gamma_t * np.linalg.norm(vtr)
        assert ft == pytest.approx(min(cap, viscous), rel=1e-9, abs=1e-12)
        assert ft == pytest.approx(math.hypot(fs1, fs2), rel=1e-12)
        # opposes the relative tangential velocity
        assert np.dot([fs1, fs2], vtr) == pytest.approx(-ft * np.linalg.norm(vtr), rel=1e-9)
        if cap < viscous:
            n_slide += 1
            n_tensile += fn < 0
        else:
            n_visc += 1
    if v_t == 5.0:
        assert n_visc == 0 and n_slide > 40
        assert n_tensile > 5  # capped with |F_n| where F_n < 0
    else:
        assert n_visc > 40 and n_slide >= 2


@pytest.mark.slow
def test_applied_tangential_force_capped_by_abs_normal_force(tmp_path):
    """The forces LAMMPS actually integrated (recovered from the velocities).

    Sliding (v_t = 5): F_n = k_n x - m_eff gamma_n v_n (half-step velocity) and
    |F_t| = mu |F_n| at every contact step, including the tensile end of the
    contact, so the tangential impulse is mu * integral |F_n| dt, which exceeds
    mu * (normal impulse) by 12% (measured 1.124).  With limit_damping F_n >= 0 and the
    two coincide.
    """
    model = contact_model()
    results = {}
    for limit in (False, True):
        frames, _, _ = slide_on_frozen_disk(tmp_path / f"limit{limit}", model, 5.0, limit)
        f = applied_forces(frames, 1, model.dt)
        m = frames[0][1]["mass"][1]
        F_n, F_t = [], []
        for k, (step, a) in enumerate(frames):
            n, t, overlap = contact_geometry(a)
            if overlap <= 0:
                assert np.linalg.norm(f[k]) < 1e-6
                continue
            v_half = np.array([a["vx"][1], a["vy"][1]]) - 0.5 * model.dt * f[k] / m
            fn = f[k] @ n
            law = model.k_n * overlap - m * model.gamma_n * (v_half @ n)
            assert fn == pytest.approx(max(law, 0.0) if limit else law, abs=1e-7 * model.k_n * 2e-3)
            F_n.append(fn)
            F_t.append(f[k] @ t)
        F_n, F_t = np.array(F_n), np.array(F_t)
        np.testing.assert_allclose(np.abs(F_t), model.mu * np.abs(F_n), rtol=0, atol=1e-6)
        assert np.all(F_t[np.abs(F_n) > 1e-9] < 0)  # opposes the sliding direction v_t > 0
        results[limit] = (np.abs(F_t).sum() * model.dt, F_n.sum() * model.dt, F_n.min())
    J_t, J_n, fmin = results[False]
    assert fmin < 0  # tensile normal force, no clamp
    print(f"J_t / (mu J_n) = {J_t / (model.mu * J_n):.4f}")
    assert J_t > 1.05 * model.mu * J_n  # cap uses |F_n|, not max(F_n, 0)
    J_t, J_n, fmin = results[True]
    assert fmin > -1e-9  # clamped (round-off of the recovery)
    assert J_t == pytest.approx(model.mu * J_n, rel=1e-9)


@pytest.mark.slow
def test_applied_viscous_branch_below_cap(tmp_path):
    """v_t = 0.5: mid-contact |F_t| = m_eff gamma_t |v_t,rel| < mu |F_n| (applied forces).

    The half-step spin needs the disk inertia I = m r^2/2 (verified below).
    """
    model = contact_model()
    frames, _, _ = slide_on_frozen_disk(tmp_path, model, 0.5)
    f = applied_forces(frames, 1, model.dt)
    a0 = frames[0][1]
    m, r = a0["mass"][1], a0["radius"][1]
    inertia = 0.5 * m * r**2
    n_visc = n_cap = 0
    for k, (step, a) in enumerate(frames):
        n, t, overlap = contact_geometry(a)
        if overlap <= 0:
            continue
        F_n, F_t = f[k] @ n, f[k] @ t
        v_half = np.array([a["vx"][1], a["vy"][1]]) - 0.5 * model.dt * f[k] / m
        w_half = a["omegaz"][1] + 0.5 * model.dt * r * F_t / inertia  # torque = -r F_t
        v_rel_t = v_half @ t - r * w_half  # contact point at -r n moves at -r w t
        viscous = m * model.gamma_t * abs(v_rel_t)
        cap = model.mu * abs(F_n)
        assert abs(F_t) == pytest.approx(min(viscous, cap), rel=1e-7, abs=1e-7)
        if viscous < cap:
            n_visc += 1
        else:
            n_cap += 1
    assert n_visc > 40 and n_cap >= 2


# ---------------------------------------------------------------------------
# 3. disk inertia
# ---------------------------------------------------------------------------
@pytest.mark.slow
def test_nve_sphere_disc_uses_disk_inertia(tmp_path):
    """A disk spinning at w0 = 20 hits a frozen disk head-on; friction turns spin into v_t.

    Angular impulse I dw = -r J_t (torque arm exactly radius_i in gran/hooke),
    linear impulse m dv_t = J_t  =>  I/(m r^2) = -dv_t/(r dw).  With the applied
    tangential forces projected on the (slowly turning) contact tangent the
    ratio is 0.5 to round-off; with the lab-frame dv_y it is 0.5 within 0.3%
    (measured 0.50036).  A sphere would give 0.4.
    """
    model = contact_model()
    disks = [
        Disk(0.0, 0.0, 1.0, frozen=True),
        Disk(1.0 + 2.5 * model.dt, 0.0, 1.0, vx=-1.0, omega=20.0),
    ]
    run = Snippet(
        disks,
        model.k_n,
        model.gamma_n,
        model.mu,
        model.dt,
        120,
        box=(-10.0, 10.0, -10.0, 10.0),
        every=1,
    ).run(tmp_path)
    frames = read_atom_frames(run / "atoms.dump")
    f = applied_forces(frames, 1, model.dt)
    J_t = sum(f[k] @ contact_geometry(a)[1] for k, (_, a) in enumerate(frames)) * model.dt
    final = read_final(run)
    m, r = final["mass"][1], final["radius"][1]
    assert m == pytest.approx(1.0, rel=1e-12)  # density/disc 4/pi: m(d=1) = 1
    d_omega = final["omegaz"][1] - 20.0
    assert d_omega < -1.0  # friction really acted
    assert -J_t / (m * r * d_omega) == pytest.approx(0.5, rel=1e-8)
    dv_t = final["vy"][1]
    assert -dv_t / (r * d_omega) == pytest.approx(0.5, rel=3e-3)


@pytest.mark.slow
def test_erotate_sphere_reports_sphere_value(tmp_path):
    """compute erotate/sphere = (1/5) m r^2 w^2 per disk; a disk has (1/4) m r^2 w^2."""
    disks = [
        Disk(-3.0, 0.0, 1.0, omega=3.0),
        Disk(0.0, 0.0, 0.9, omega=-7.0),
        Disk(3.0, 0.0, 1.1, omega=0.5),
    ]
    extra = [
        "compute erot all erotate/sphere",
        "compute spin all property/atom omegaz",
        "variable e_disk atom 0.25*mass*radius*radius*c_spin*c_spin",
        "compute edisk all reduce sum v_e_disk",
        "thermo_style custom step c_erot c_edisk",
        "thermo_modify norm no",
    ]
    snip = Snippet(disks, 2.0e5, 0.0, 0.0, 1e-4, 0, box=(-6.0, 6.0, -3.0, 3.0), extra=extra)
    run = snip.run(tmp_path)
    log = (run / "log.lammps").read_text().splitlines()
    k = next(i for i, ln in enumerate(log) if ln.split()[:3] == ["Step", "c_erot", "c_edisk"])
    _, erot, edisk = map(float, log[k + 1].split())
    masses = [d.mass for d in disks]
    disk_value = sum(0.25 * m * (d.d / 2) ** 2 * d.omega**2 for m, d in zip(masses, disks))
    assert edisk == pytest.approx(disk_value, rel=1e-5)
    assert erot == pytest.approx(0.8 * disk_value, rel=1e-5)  # 2/5 instead of 1/2
