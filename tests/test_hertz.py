"""Hertz-Mindlin contacts (``contact.model: hertz``) against the analytic Hertz collision.

The fast tests check the parameter model (contact time, time step from the study's largest
impact speed), the contact law of the analysis and the elastic terms of the cell statistics
by hand.  The slow ones run the real ``lmp`` on a few disks with the project's own
``contact_law_hertz.lmp`` (``pair_style granular``, ``hertz/material``, ``mindlin``,
``damping coeff_restitution``) and a short sheared packing through the workflow's stages.
Numbers quoted in comments were measured with LAMMPS 22Jul2025.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import REPO_ROOT
from lammps_snippets import (
    Disk,
    Snippet,
    energy_budget_closure,
    head_on_pairs,
    hertz_law_lines,
    pair_box,
    read_atom_frames,
    read_final,
    read_local_frames,
)

from analysis.core import contact_law, rundir
from analysis.core.runmeta import RunMeta
from analysis.frame import energies
from simulation import config, params, runs
from simulation.lammps_runner import run_lammps

TEMPLATE_DIR = REPO_ROOT / "lammps_inputs"
N_PAIRS = 8


def hertz(impact_speed: float, **overrides) -> params.HertzContact:
    """The schema's Hertz contact (plus overrides) at a largest impact speed [d_m/tau]."""
    cfg = config.validate({"study": "hertz", "contact": {"model": "hertz", **overrides}})
    return params.HertzContact.from_config(cfg["contact"], impact_speed)


def mean_pair_prefactor(contact: params.HertzContact) -> float:
    """``K`` of two disks of diameter d_m."""
    return float(contact_law.hertz_prefactor(contact.e_eff, params.R_EFF_MEAN))


# ---------------------------------------------------------------------------
# the parameter model
# ---------------------------------------------------------------------------
def test_hertz_contact_time_is_the_integral_of_the_collision():
    """t_c = 2 int_0^x_max dx / sqrt(v^2 - (4K/5m) x^(5/2)), by quadrature."""
    K, m, v = 3.7e6, 0.5, 2.0
    x_max = params.hertz_max_overlap(K, m, v)
    # energy balance at the deepest point
    assert 0.4 * K * x_max**2.5 == pytest.approx(0.5 * m * v * v, rel=1e-12)
    u = 1.0 - np.linspace(0.0, 1.0, 400_001) ** 2  # x = x_max (1 - s^2) removes the singularity
    s = np.sqrt(1.0 - u)
    integrand = 2.0 * s / np.sqrt(np.maximum(1.0 - u**2.5, 1e-300))
    integrand[0] = 2.0 / math.sqrt(2.5)  # the limit s -> 0
    t_c = 2.0 * x_max / v * np.trapezoid(integrand, dx=1.0 / 400_000)
    assert params.hertz_contact_time(K, m, v) == pytest.approx(t_c, rel=1e-6)
    assert params.HERTZ_TC_FACTOR == pytest.approx(2.9432, abs=1e-4)


def test_hertz_time_step_follows_the_fastest_collision_of_the_study():
    slow, fast = hertz(1.0), hertz(32.0)
    assert slow.dt == pytest.approx(slow.t_c / 50.0, rel=1e-12)
    # t_c ~ v^(-1/5): 32x the speed, half the contact time
    assert fast.t_c == pytest.approx(slow.t_c / 2.0, rel=1e-12)
    cfg = config.validate(
        {
            "study": "hertz",
            "contact": {"model": "hertz"},
            "sweeps": [{"nu": 0.86, "v_wall": [0.1, 1.0, 40.0]}],
        }
    )
    assert config.impact_speed(cfg) == 40.0
    assert config.contact_model(cfg).dt == pytest.approx(hertz(40.0).dt, rel=1e-12)


def test_hertz_law_section_leaves_out_the_linear_springs_keys():
    cfg = config.validate({"study": "hertz", "contact": {"model": "hertz"}})
    assert "k_n" not in params.law_section(cfg["contact"])
    hooke = config.validate({"study": "hooke"})["contact"]
    assert set(hooke) - set(params.law_section(hooke)) == {"youngs_modulus", "poisson"}


@pytest.mark.parametrize(
    "key, value, text",
    [("poisson", 0.5, "contact.poisson"), ("youngs_modulus", 0.0, "contact.youngs_modulus")],
)
def test_bad_hertz_constants_are_refused(key, value, text):
    with pytest.raises(config.ConfigError, match=text):
        config.validate({"study": "hertz", "contact": {"model": "hertz", key: value}})


# ---------------------------------------------------------------------------
# the contact law of the analysis
# ---------------------------------------------------------------------------
def test_hertz_spring_force_energy_and_pair_factor_by_hand():
    law = contact_law.HertzSpring(e_eff=3.0)
    r_i, r_j = np.array([0.5, 0.6]), np.array([0.5, 0.4])
    K = law.pair_factor(r_i, r_j)
    np.testing.assert_allclose(K, 4.0 / 3.0 * 3.0 * np.sqrt([0.25, 0.24]), rtol=1e-15)
    x = np.array([0.01, 0.04])
    np.testing.assert_allclose(law.force(x, K), K * x**1.5, rtol=1e-15)
    # (2/5) F x, the integral of the force
    np.testing.assert_allclose(law.energy(x, K), 0.4 * law.force(x, K) * x, rtol=1e-15)
    with pytest.raises(ValueError, match="pair factor"):
        law.energy(x, None)
    sums = law.energy_sums(np.array([1, 1]), x, K, 3)
    assert sums[0] == 0 and sums[2] == 0
    assert sums[1] == pytest.approx(law.total_energy(x, K), rel=1e-15)


def test_mindlin_spring_energy_estimate_by_hand():
    """|F_t|^2 / (2 k_t a), k_t = 8 G*, a = sqrt(R_eff x); none for linear springs."""
    e_y, nu = 1.0e7, 0.3
    model = hertz(1.0, youngs_modulus=e_y, poisson=nu)
    law = contact_law.from_meta(model.meta())
    g_eff = e_y / (4 * (2 - nu) * (1 + nu))
    assert law.g_eff == pytest.approx(g_eff, rel=1e-15)
    r_i, r_j, x, ft = 0.5, 0.6, 0.01, 30.0
    a = math.sqrt(r_i * r_j / (r_i + r_j) * x)
    expected = ft**2 / (2 * 8 * g_eff * a)
    got = law.tangential_energy(np.array([ft]), np.array([x]), law.pair_factor(r_i, r_j))
    assert got[0] == pytest.approx(expected, rel=1e-12)
    assert contact_law.LinearSpring(2e5).tangential_energy(np.array([ft]), np.array([x]))[0] == 0


def test_contact_law_from_meta():
    assert contact_law.from_meta({"k_n": 2e5}) == contact_law.LinearSpring(2e5)
    recorded = {"k_n": 2e5, "tangential": "spring", "k_t": 4e4, "gamma_t": 100.0}
    spring = contact_law.from_meta(recorded)
    assert spring.gamma_t == 100.0
    # |F_s|^2 / (2 k_t): 30^2 / 8e4
    assert spring.tangential_energy(np.array([30.0]), np.array([0.01]))[0] == 900.0 / 8e4
    with pytest.raises(ValueError, match="k_t"):
        contact_law.from_meta(recorded | {"k_t": 0.0})
    with pytest.raises(ValueError, match="gamma_t"):
        contact_law.from_meta(recorded | {"gamma_t": -1.0})
    assert contact_law.from_meta({"contact_law": "hertz", "E_eff": 5.0}).e_eff == 5.0
    with pytest.raises(ValueError, match="contact_law"):
        contact_law.from_meta({"contact_law": "jkr"})


def test_hertz_cell_energies_by_hand():
    """One cell, two samples; collisions x = 0.01, 0.03 (sample 0) and 0.02 (sample 1),
    pair factors K = 100, 200, 300."""
    law = contact_law.HertzSpring(e_eff=1.0)
    x = np.array([0.01, 0.03, 0.02])
    K = np.array([100.0, 200.0, 300.0])
    zeros = np.zeros(2)
    s = energies.cell_window_stats(
        np.zeros(2, int), np.ones(2), np.full(2, 0.5), zeros, zeros, zeros,
        np.array([0, 0, 1]), x, n_frames=1, n_cells=1, law=law, inst_pair=K,
    )  # fmt: skip
    e_el = 0.4 * K * x**2.5
    assert s["E_e"][0] == pytest.approx(e_el.sum() / 2, rel=1e-12)
    # every collision at the mean compression 0.02 with the mean factor 200; n_c = 3/2
    assert s["E_e_mean"][0] == pytest.approx(1.5 * 0.4 * 200.0 * 0.02**2.5, rel=1e-12)
    assert s["T_e"][0] == pytest.approx(s["E_e"][0] - s["E_e_mean"][0], rel=1e-12)
    # small spread: T_e is eq. 4 with the stiffness (3/2) K x^(1/2) at the mean load
    x_small = 0.02 + np.array([-1e-4, 1e-4, 0.0])
    K_same = np.full(3, 200.0)
    s = energies.cell_window_stats(
        np.zeros(2, int), np.ones(2), np.full(2, 0.5), zeros, zeros, zeros,
        np.array([0, 0, 1]), x_small, n_frames=1, n_cells=1, law=law, inst_pair=K_same,
    )  # fmt: skip
    harmonic = 0.5 * 1.5 * 200.0 * math.sqrt(0.02) * 1.5 * np.var(x_small)
    assert s["T_e"][0] == pytest.approx(harmonic, rel=1e-3)


# ---------------------------------------------------------------------------
# two-disk collisions in LAMMPS
# ---------------------------------------------------------------------------
def collide(tmp_path, contact: params.HertzContact, v_rel: float, n_steps_per_tc: int = 3):
    """``N_PAIRS`` head-on collisions at ``v_rel`` over the contact phases, dumped every step.

    Returns
    -------
    e : ndarray
        Restitution of each pair.
    duration : ndarray
        Time each pair overlapped [tau] (dumped steps x dt).
    frames : list
        The contact dump's frames.
    """
    disks, _ = head_on_pairs((1.0, 1.0), N_PAIRS, v_rel, contact.dt)
    K = mean_pair_prefactor(contact)
    t_c = params.hertz_contact_time(K, params.M_EFF_MEAN, v_rel)
    run = Snippet(
        disks, 0.0, 0.0, contact.mu, contact.dt, int(5 + n_steps_per_tc * t_c / contact.dt),
        box=pair_box(N_PAIRS), every=1, law_lines=hertz_law_lines(contact, TEMPLATE_DIR),
    ).run(tmp_path)  # fmt: skip
    final = read_final(run)
    e = (final["vx"][1::2] - final["vx"][0::2]) / v_rel
    frames = read_local_frames(run / "contacts.dump")
    steps = np.zeros(N_PAIRS)
    for _, rows in frames:
        for row in rows:
            steps[(int(row[0]) - 1) // 2] += 1
    assert frames[-1][1].shape[0] == 0, "still in contact"
    return e, steps * contact.dt, frames


@pytest.mark.slow
@pytest.mark.parametrize("v_rel", [0.5, 5.0])
def test_elastic_hertz_collision_has_the_analytic_time_and_depth(tmp_path, v_rel):
    """Damping off (e_n = 1): contact time 2.943 x_max / v and depth x_max at two speeds
    (time step t_c/50 of the faster one); measured within 0.1 %."""
    contact = hertz(5.0, e_n=1.0)
    e, duration, frames = collide(tmp_path, contact, v_rel)
    K = mean_pair_prefactor(contact)
    t_c = params.hertz_contact_time(K, params.M_EFF_MEAN, v_rel)
    # one dumped step per overlapping step: the phase average resolves dt / N_PAIRS
    assert duration.mean() == pytest.approx(t_c, rel=0.01)
    depth = max(float(np.max(1.0 - rows[:, 2])) for _, rows in frames if len(rows))
    assert depth == pytest.approx(params.hertz_max_overlap(K, params.M_EFF_MEAN, v_rel), rel=2e-3)
    np.testing.assert_allclose(e, 1.0, atol=1e-4)


@pytest.mark.slow
def test_hertz_restitution_is_e_n_at_every_impact_speed(tmp_path):
    """coeff_restitution damping: e = 0.5 at speeds a factor 30 apart (measured 0.498-0.500);
    the damping lengthens the collision by a speed-independent factor (measured 1.09)."""
    contact = hertz(3.0)
    results = {}
    for v_rel in (0.1, 3.0):
        e, duration, _ = collide(tmp_path / f"v{v_rel}", contact, v_rel)
        t_c = params.hertz_contact_time(mean_pair_prefactor(contact), params.M_EFF_MEAN, v_rel)
        results[v_rel] = (e.mean(), duration.mean() / t_c)
        assert e.mean() == pytest.approx(contact.e_n, abs=0.005)
    (e0, s0), (e1, s1) = results.values()
    assert abs(e0 - e1) < 0.005 and s0 == pytest.approx(s1, rel=0.01) and s0 > 1.05


@pytest.mark.slow
def test_hertz_restitution_against_a_frozen_wall_disk(tmp_path):
    """A flow disk on a frozen (``fix freeze``) wall disk of equal mass: LAMMPS's m_eff is
    m/2 for the pair, as for two free disks, and the restitution is still e_n."""
    contact = hertz(1.0)
    gap = 2.5 * contact.dt
    disks = [Disk(-0.5 - gap, 0.0, vx=1.0), Disk(0.5, 0.0, frozen=True)]
    run = Snippet(
        disks, 0.0, 0.0, contact.mu, contact.dt, 400, every=0,
        law_lines=hertz_law_lines(contact, TEMPLATE_DIR),
    ).run(tmp_path)  # fmt: skip
    assert -read_final(run)["vx"][0] == pytest.approx(contact.e_n, abs=0.005)


@pytest.mark.slow
def test_hertz_energy_is_conserved_without_damping(tmp_path):
    """KE + sum (2/5) K x^(5/2) is constant through an elastic collision up to O(dt^2): the
    analysis's energy is the one LAMMPS integrates, and the dumped force is K x^(3/2)."""
    drifts = []
    for factor in (1, 2):
        contact = hertz(2.0, e_n=1.0, dt_per_tc=0.02 / factor)
        disks, _ = head_on_pairs((1.0, 1.2), 1, 2.0, contact.dt)
        run = Snippet(
            disks, 0.0, 0.0, contact.mu, contact.dt, int(3 * contact.t_c / contact.dt) + 10,
            every=1, law_lines=hertz_law_lines(contact, TEMPLATE_DIR),
        ).run(tmp_path / f"dt{factor}")  # fmt: skip
        law = contact_law.HertzSpring(contact.e_eff)
        atoms = read_atom_frames(run / "atoms.dump")
        contacts = read_local_frames(run / "contacts.dump")
        K = law.pair_factor(0.5, 0.6)
        energy, forces = [], []
        for (_, a), (_, c) in zip(atoms, contacts):
            kinetic = energies.kinetic_energy(a["mass"], a["radius"], a["vx"], a["vy"], a["omegaz"])
            x = 1.1 - c[:, 2]
            energy.append(kinetic.sum() + law.total_energy(x, K))
            forces += list(zip(x, c[:, 3]))
        energy = np.asarray(energy)
        drifts.append(np.abs(energy - energy[0]).max() / energy[0])
        x, f = np.asarray(forces).T
        np.testing.assert_allclose(f, law.force(x, K), rtol=1e-9)
    # measured 2.3e-4 and 5.8e-5: second order in dt
    assert drifts[0] < 1e-3 and drifts[0] / drifts[1] > 3.0


@pytest.mark.slow
def test_mindlin_friction_is_capped_at_mu_f_n(tmp_path):
    """An oblique collision with a large sliding speed: |F_t| <= mu F_n at every step, and at
    the cap while the contact slides (the dump's pair/local re-evaluates the tangential damping
    with the end-of-step velocities: measured 0.994-0.998 of mu F_n, median 0.995)."""
    contact = hertz(2.0)
    disks = [Disk(-0.5 - 0.01, 0.0, vx=0.5, vy=2.0), Disk(0.5 + 0.01, 0.0, vx=-0.5, vy=-2.0)]
    run = Snippet(
        disks, 0.0, 0.0, contact.mu, contact.dt, 3000, every=1,
        law_lines=hertz_law_lines(contact, TEMPLATE_DIR),
    ).run(tmp_path)  # fmt: skip
    rows = np.concatenate([r for _, r in read_local_frames(run / "contacts.dump") if len(r)])
    fn, ft = rows[:, 3], rows[:, 6]
    loaded = fn > 0
    assert loaded.sum() > 20
    assert np.all(ft[loaded] <= contact.mu * fn[loaded] * (1 + 1e-9))
    assert np.median(ft[loaded] / (contact.mu * fn[loaded])) > 0.99


# ---------------------------------------------------------------------------
# a sheared Hertz packing through the workflow's stages
# ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def hertz_run(tiny_config, tmp_path_factory):
    """The tiny study's packing at nu = 0.86 with Hertz contacts, sheared at v = 1 and dumped
    every few steps."""
    cfg = config.validate(
        {
            **{k: v for k, v in tiny_config.items() if k in ("study", "system", "analysis")},
            "contact": {"model": "hertz"},
            "output": {"frames": 1600, "min_sample_tc": 0.05},
            "steady": {"nu": [0.86], "v_wall": 1.0, "strain": 0.05, "max_time": 0.5},
        }
    )
    base = tmp_path_factory.mktemp("hertz")
    runs.prepare(cfg, 0.86, 1, base / "packing")
    runs.shear(cfg, base / "packing", base / "run", v_wall=1.0, strain=0.05, max_time=0.5,
               protocol="steady")  # fmt: skip
    return cfg, base / "run"


@pytest.mark.slow
def test_hertz_run_records_its_law(hertz_run):
    cfg, run = hertz_run
    meta = RunMeta.read(run)
    model = config.contact_model(cfg)
    assert meta.contact == contact_law.HertzSpring(model.e_eff, model.g_eff)
    raw = rundir.read_meta(run)
    assert raw["contact_law"] == "hertz" and raw["lammps_variables"]["contact_law"] == "hertz"
    assert "k_n" not in raw["lammps_variables"]


@pytest.mark.slow
def test_hertz_energy_budget_closes_at_dense_sampling(hertz_run):
    """dE = int (P_in - D) dt over a dense run, E with the Hertz energy (2/5) K x^(5/2): the
    analysis's elastic energy is the one LAMMPS's forces store, and the tangential force acts
    at pair granular's lever ``r - x/2`` (measured: 6e-4 of the work and dissipation; 1.4e-2
    with the radius as the lever)."""
    _, run = hertz_run
    closure, _ = energy_budget_closure(RunMeta.read(run))
    assert abs(closure) < 3e-3


# ---------------------------------------------------------------------------
# the same law file for spheres (3D)
# ---------------------------------------------------------------------------
#: Density that gives a sphere of diameter d_m the mass 1 (``set density``, 3D: m = rho pi d^3/6).
SPHERE_DENSITY = params.SPHERE_DENSITY


def sphere_collision(tmp_path, contact: params.HertzContact, v1, v2, steps: int) -> dict:
    """Two unit spheres (d = 1, m = 1) in 3D with the project's Hertz law: sphere 1 at -x
    with velocity ``v1``, sphere 2 at +x with ``v2``, just apart; dumped every step.

    Returns the final ``vx vy vz omegax omegay omegaz`` per sphere and the contact rows."""
    gap = 2.0 * contact.dt * abs(v1[0] - v2[0])
    lines = [
        "dimension 3", "units lj", "atom_style sphere", "atom_modify map array",
        "boundary p p p", "comm_modify vel yes",
        "region box block -5 5 -5 5 -5 5 units box", "create_box 1 box",
        f"create_atoms 1 single {-0.5 - gap / 2!r} 0.0 0.0 units box",
        f"create_atoms 1 single {0.5 + gap / 2!r} 0.0 0.0 units box",
        "set group all diameter 1.0", f"set group all density {SPHERE_DENSITY!r}",
        f"set atom 1 vx {v1[0]!r} vy {v1[1]!r} vz {v1[2]!r}",
        f"set atom 2 vx {v2[0]!r} vy {v2[1]!r} vz {v2[2]!r}",
        *hertz_law_lines(contact, TEMPLATE_DIR),
        "neighbor 0.3 bin", "neigh_modify delay 0 every 1 check yes",
        f"timestep {contact.dt!r}",
        "fix integrate all nve/sphere",
        "compute cpair all pair/local dist force cutoff radius",
        "dump contacts all local 1 contacts.dump c_cpair[1] c_cpair[2]",
        "dump_modify contacts format float %.17g",
        "dump atoms all custom 1 atoms.dump id mass radius vx vy vz omegax omegay omegaz",
        "dump_modify atoms sort id format float %.17g",
        f"run {steps}",
        "write_dump all custom final.dump id mass vx vy vz omegax omegay omegaz "
        "modify sort id format float %.17g",
    ]  # fmt: skip
    (tmp_path / "in.spheres").parent.mkdir(parents=True, exist_ok=True)
    (tmp_path / "in.spheres").write_text("\n".join(lines) + "\n")
    run_lammps(tmp_path / "in.spheres", {}, tmp_path)
    final = read_atom_frames(tmp_path / "final.dump")[0][1]
    rows = read_local_frames(tmp_path / "contacts.dump", columns=("dist", "fn"))
    return {"final": final, "rows": rows, "atoms": read_atom_frames(tmp_path / "atoms.dump")}


@pytest.mark.slow
def test_hertz_sphere_energy_is_conserved_without_damping(tmp_path):
    """Spheres in 3D, e_n = 1 and no friction (mu = 1e-9: the Mindlin force, which would
    dissipate by sliding, vanishes): through an oblique collision out of every coordinate
    plane, the kinetic energy plus (2/5) K x^(5/2) is constant to O(dt^2), at two time steps."""
    drifts = []
    for factor in (1, 2):
        contact = hertz(2.0, e_n=1.0, mu=1e-9, dt_per_tc=0.02 / factor)
        K = mean_pair_prefactor(contact)
        t_c = params.hertz_contact_time(K, params.M_EFF_MEAN, 2.0)
        out = sphere_collision(
            tmp_path / f"dt{factor}", contact, (1.0, 0.3, -0.2), (-1.0, -0.3, 0.2),
            int(3 * t_c / contact.dt),
        )  # fmt: skip
        law = contact_law.HertzSpring(contact.e_eff)
        energy = []
        for (_, a), (_, c) in zip(out["atoms"], out["rows"]):
            kinetic = energies.kinetic_energy(
                a["mass"], a["radius"], a["vx"], a["vy"], a["omegaz"],
                vz=a["vz"], omegax=a["omegax"], omegay=a["omegay"],
            )  # fmt: skip
            energy.append(kinetic.sum() + law.total_energy(1.0 - c[:, 0], K))
        energy = np.asarray(energy)
        assert len(energy) > 100
        drifts.append(np.abs(energy - energy[0]).max() / energy[0])
    # measured 4.7e-4 and 1.2e-4: second order in dt
    assert drifts[0] < 1e-3 and drifts[0] / drifts[1] > 3.0, drifts


@pytest.mark.slow
@pytest.mark.parametrize("v_rel", [0.5, 5.0])
def test_hertz_sphere_collision_time_and_restitution(tmp_path, v_rel):
    """Spheres: the same law file gives the analytic elastic contact time (damping off) and
    the configured restitution (e_n = 0.5) at two impact speeds."""
    K = None
    for e_n in (1.0, 0.5):
        contact = hertz(5.0, e_n=e_n)
        K = mean_pair_prefactor(contact)
        t_c = params.hertz_contact_time(K, params.M_EFF_MEAN, v_rel)
        out = sphere_collision(
            tmp_path / f"e{e_n}", contact, (v_rel / 2, 0, 0), (-v_rel / 2, 0, 0),
            int(4 * t_c / contact.dt),
        )  # fmt: skip
        final = out["final"]
        assert final["mass"] == pytest.approx([1.0, 1.0], rel=1e-12)
        e = (final["vx"][1] - final["vx"][0]) / v_rel
        assert e == pytest.approx(e_n, abs=0.005)
        if e_n == 1.0:
            steps_in_contact = sum(1 for _, rows in out["rows"] if len(rows))
            # a single phase: within one step of the analytic time
            assert abs(steps_in_contact * contact.dt - t_c) <= 1.5 * contact.dt


@pytest.mark.slow
def test_sliding_sphere_spins_up_with_sphere_inertia(tmp_path):
    """An oblique, sliding collision of two spheres: the spin each gains is set by the
    tangential impulse and the sphere's inertia I = (2/5) m r^2 (a disk's, 1/2 m r^2, would
    give 20 % less spin), at the lever r - x/2 of pair granular (x/2r = 0.15 % here).
    Measured: 1.011; the 1 % is the contact normal's tilt while the spheres slide past each
    other (the normal force then has a part along y)."""
    contact = hertz(3.0)
    out = sphere_collision(tmp_path, contact, (0.5, 1.5, 0.0), (-0.5, -1.5, 0.0), 2000)
    final = out["final"]
    dv_t = final["vy"][0] - 1.5  # the tangential impulse over the mass, sphere 1 (m = 1)
    omega = final["omegaz"][0]
    assert abs(dv_t) > 0.1 and abs(omega) > 0.1
    # torque impulse r J_t = I d(omega): omega = (5/2) dv_t / r with r = 1/2, sign by n x F_t
    ratio = abs(omega) / (2.5 * abs(dv_t) / 0.5)
    assert ratio == pytest.approx(1.0, abs=0.02)
    assert np.all(np.abs(final["omegax"]) < 1e-12) and np.all(np.abs(final["omegay"]) < 1e-12)
