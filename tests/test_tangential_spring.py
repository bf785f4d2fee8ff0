"""The tangential spring (``contact.tangential: spring``) against the viscous law, real LAMMPS.

A unit disk rests on a frozen one, pressed onto it by a constant load F_n, and is pulled
along the contact plane by a constant force F_x; it translates only (``fix nve``: no roll),
so the contact point moves with it.  Below the Coulomb cap (F_x < mu F_n) the spring holds
the disk: its displacement stays of order F_x / k_t; the viscous force of the paper's law
vanishes with the sliding speed, so the disk creeps at v = F_x / (m_eff gamma_t).  Above the
cap both slide, accelerating at (F_x - mu F_n) / m.  A head-on collision has no tangential
motion, so its restitution is the normal law's, to the last digit.
"""

from __future__ import annotations

import numpy as np
import pytest
from lammps_snippets import (
    CONTACT_COLUMNS,
    Disk,
    Snippet,
    _f,
    read_atom_frames,
    read_final,
    read_local_frames,
)

from analysis.core import contact_law
from simulation import config, params

pytestmark = pytest.mark.slow

LOAD = 100.0  # normal load [m_d d_m / tau^2]: overlap LOAD / k_n = 5e-4 d_m
STEPS = 2000  # 0.2 tau at the default time step: 40 contact times


def model(tangential: str) -> params.ContactModel:
    cfg = config.validate({"study": "spring", "contact": {"tangential": tangential}})
    return params.ContactModel.from_config(cfg["contact"])


def law_lines(m: params.ContactModel) -> list[str]:
    """The project's linear law (contact_law_hooke.lmp's two branches) for a snippet."""
    if m.tangential == "spring":
        style = f"gran/hooke/history {_f(m.k_n)} {_f(m.k_t)} {_f(m.gamma_n)} NULL {_f(m.mu)} 1"
    else:
        style = f"gran/hooke {_f(m.k_n)} NULL {_f(m.gamma_n)} NULL {_f(m.mu)} 1"
    return [f"pair_style {style}", "pair_coeff * *"]


def pressed_disk(tmp_path, m: params.ContactModel, drive: list[str], steps: int, every: int):
    """Run the mobile disk (atom 2) pressed by LOAD onto the frozen atom 1 and driven along
    the contact by the LAMMPS commands ``drive``; translation only (``fix nve``: no roll, so
    the contact point moves with the disk).  Returns the run directory."""
    disks = [Disk(0.0, 0.0, frozen=True), Disk(0.0, 1.0 - LOAD / m.k_n)]
    return Snippet(
        disks,
        m.k_n,
        m.gamma_n,
        m.mu,
        m.dt,
        steps,
        every=every,
        law_lines=law_lines(m),
        extra=["unfix integrate", "fix integrate mobile nve", *drive],
    ).run(tmp_path)


def pulled(tmp_path, m: params.ContactModel, f_x: float, steps: int = STEPS, ft=False):
    """t, x(t), vx(t) and the contact's tilt angle theta(t) from y of the pulled disk (atom 2)
    resting on the frozen atom 1 (and, with ``ft``, the dumped tangential force |F_t|(t))."""
    pull = [f"fix pull mobile addforce {_f(f_x)} {_f(-LOAD)} 0.0"]
    run = pressed_disk(tmp_path, m, pull, steps, every=10)
    frames = read_atom_frames(run / "atoms.dump")
    t = np.array([s for s, _ in frames]) * m.dt
    x = np.array([a["x"][1] for _, a in frames])
    vx = np.array([a["vx"][1] for _, a in frames])
    theta = np.arctan2(x, np.array([a["y"][1] for _, a in frames]))
    if ft:
        column = CONTACT_COLUMNS.index("ft")
        contacts = read_local_frames(run / "contacts.dump")
        return t, x, vx, theta, np.array([rows[0, column] for _, rows in contacts])
    return t, x, vx, theta


def test_spring_holds_below_the_cap_where_the_viscous_law_creeps(tmp_path):
    f_x = 0.4 * model("spring").mu * LOAD  # 40 % of the cap
    spring = model("spring")
    t, x, vx, _, ft = pulled(tmp_path / "spring", spring, f_x, ft=True)
    static = f_x / spring.k_t  # the spring's stretch at rest
    late = t > 0.5 * t[-1]
    assert np.max(np.abs(x)) < 3.0 * static  # bounded (overshoot of the start included)
    assert np.mean(x[late]) == pytest.approx(static, rel=0.25)
    assert np.max(np.abs(vx[late])) < 0.05 * f_x / (spring.gamma_t * 1.0)
    # the energy of the held spring (the contact at rest: the dumped |F_t| is the spring's
    # force, no dashpot part) is the work the pull did on it, k_t xi^2 / 2 with xi = F_x / k_t
    law = contact_law.from_meta(
        {"k_n": spring.k_n, "tangential": "spring", "k_t": spring.k_t, "gamma_t": spring.gamma_t}
    )
    stored = law.tangential_energy(ft[late], np.zeros(late.sum()))
    np.testing.assert_allclose(stored, 0.5 * spring.k_t * static**2, rtol=0.02)
    viscous_law = contact_law.from_meta({"k_n": spring.k_n})
    assert not np.any(viscous_law.tangential_energy(ft[late], np.zeros(late.sum())))

    viscous = model("viscous")
    t, x, vx, theta = pulled(tmp_path / "viscous", viscous, f_x)
    # the frozen disk makes m_eff the moving disk's mass (1): creep at the tangential drive
    # over gamma_t; as the disk moves the contact tilts by theta and the load adds to the
    # drive (F_x cos theta + F_n sin theta), while the velocity's tangential part is vx cos
    drive = f_x * np.cos(theta) + LOAD * np.sin(theta)
    creep = drive / viscous.gamma_t / np.cos(theta)
    np.testing.assert_allclose(vx[late], creep[late], rtol=0.03)
    assert x[-1] > 20 * static


def test_both_laws_slide_above_the_cap(tmp_path):
    for tangential in ("spring", "viscous"):
        m = model(tangential)
        f_x = 1.6 * m.mu * LOAD
        t, x, vx, _ = pulled(tmp_path / tangential, m, f_x, steps=250)
        # after the first contact times the friction is mu F_n: a = (F_x - mu F_n) / m
        a = (f_x - m.mu * LOAD) / 1.0
        late = t > 0.005  # a few contact times in; short, so the contact barely tilts
        slope = np.polyfit(t[late], vx[late], 1)[0]
        assert slope == pytest.approx(a, rel=0.1), tangential


def test_head_on_restitution_is_the_normal_laws(tmp_path):
    """Two disks colliding head-on: no tangential motion, so the history spring never
    stretches and the final velocities are gran/hooke's, to the last digit."""
    out = {}
    for tangential in ("spring", "viscous"):
        m = model(tangential)
        disks = [Disk(-0.5 - 2.5 * m.dt, 0.0, vx=0.5), Disk(0.5 + 2.5 * m.dt, 0.0, vx=-0.5)]
        run = Snippet(disks, m.k_n, m.gamma_n, m.mu, m.dt, 200, law_lines=law_lines(m)).run(
            tmp_path / tangential
        )
        out[tangential] = read_final(run)["vx"]
    np.testing.assert_array_equal(out["spring"], out["viscous"])
    e = (out["viscous"][1] - out["viscous"][0]) / 1.0
    assert e == pytest.approx(model("viscous").e_n, abs=0.02)


def test_the_spring_energy_is_exact_while_the_contact_moves(tmp_path):
    """The held contact driven by F_x = A sin(w t) at the spring's frequency w = sqrt(k_t/m),
    where the tangential dashpot's force m_eff gamma_t u_t is about half the spring's: the
    energy from the dumped force less its dashpot part is k_t xi^2 / 2 of the disk's
    displacement xi (translation only, the partner frozen: the stretch is the displacement),
    while the dumped |F_t| alone misses it."""
    m = model("spring")
    omega = np.sqrt(m.k_t / 1.0)  # the mobile disk's mass is 1, the frozen one counts infinite
    amplitude = 0.3 * m.mu * LOAD  # F_t stays below mu F_n (no sliding: xi is x)
    drive = [
        f"variable fx equal {_f(amplitude)}*sin({_f(omega)}*time)",
        f"fix pull mobile addforce v_fx {_f(-LOAD)} 0.0",
    ]
    run = pressed_disk(tmp_path, m, drive, STEPS, every=5)
    atoms = read_atom_frames(run / "atoms.dump")
    rows = np.array([r[0] for _, r in read_local_frames(run / "contacts.dump")])
    col = {name: k for k, name in enumerate(CONTACT_COLUMNS)}
    # pair/local's i is atom 1 (the frozen one): the force on the mobile disk is -F_t, the
    # velocity of its contact point relative to the frozen one's is -vt; the spring's part
    # F_t + m_eff gamma_t u_t has the same magnitude either way
    force_t = rows[:, [col["fs1"], col["fs2"]]]
    slip = rows[:, [col["vt1"], col["vt2"]]]  # no spin: vt is the contact points' velocity
    law = contact_law.from_meta(
        {"k_n": m.k_n, "tangential": "spring", "k_t": m.k_t, "gamma_t": m.gamma_t}
    )
    m_eff = np.array([a["mass"][1] for _, a in atoms])
    spring = law.tangential_spring_force(rows[:, col["ft"]], force_t, slip, m_eff)
    exact = law.tangential_energy(spring, None)
    xi = np.array([a["x"][1] for _, a in atoms])
    stored = 0.5 * m.k_t * xi**2
    dashpot = m.gamma_t * m_eff * np.hypot(slip[:, 0], slip[:, 1])
    assert np.max(dashpot) > 0.4 * np.max(np.hypot(force_t[:, 0], force_t[:, 1]))
    np.testing.assert_allclose(exact, stored, rtol=0, atol=1e-5 * stored.max())
    dumped = law.tangential_energy(rows[:, col["ft"]], None)
    assert np.max(np.abs(dumped - stored)) > 0.2 * stored.max()
