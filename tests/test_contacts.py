"""Compressions, attribution of collisions to disks, and the check against positions."""

from __future__ import annotations

import numpy as np
import pytest

from analysis.core import contact_law, rundir
from analysis.dumps import dumpformat, readers
from analysis.dumps.dumpformat import AtomFrame, ContactFrame
from analysis.frame import contacts, mechanics


def frame(x, y, r, types):
    n = len(x)
    z = np.zeros(n)
    return AtomFrame(
        timestep=0,
        box=np.array([[0, 4.0], [-1, 4], [-0.5, 0.5]]),
        id=np.arange(1, n + 1),
        type=np.asarray(types),
        radius=np.asarray(r, float),
        mass=np.ones(n),
        x=np.asarray(x, float),
        y=np.asarray(y, float),
        vx=z,
        vy=z,
        omegaz=z,
    )


def cframe(pairs, dist):
    pairs = np.asarray(pairs)
    d = np.asarray(dist, float)
    zeros = [np.zeros(len(d)) for _ in range(6)]
    return ContactFrame(0, pairs[:, 0], pairs[:, 1], d, *zeros)


# atoms: 1 bottom wall, 2 and 3 flow, 4 top wall; flow disk 3 sits across the periodic boundary
ATOMS = frame(
    x=[0.5, 0.6, 3.7, 0.6], y=[0.0, 0.95, 1.0, 1.9], r=[0.5, 0.5, 0.45, 0.5], types=[2, 1, 1, 3]
)


def test_compression_is_radii_minus_distance():
    cf = cframe([[2, 1], [2, 3]], [0.9, 0.85])
    np.testing.assert_allclose(contacts.compressions(ATOMS, cf), [0.1, 0.1])


def test_flow_flow_counts_for_both_disks_flow_wall_for_the_flow_disk():
    cf = cframe([[2, 1], [2, 3], [4, 2]], [0.9, 0.85, 0.97])
    inst = contacts.contact_instances(ATOMS, cf)
    # rows: atom 2 -> row 1, atom 3 -> row 2
    assert sorted(zip(inst.owner.tolist(), np.round(inst.x, 12).tolist())) == [
        (1, 0.03),
        (1, 0.1),
        (1, 0.1),
        (2, 0.1),
    ]
    np.testing.assert_array_equal(contacts.contact_counts(ATOMS, cf), [1, 3, 1, 1])
    n, sx, sx2 = contacts.per_particle_sums(inst, ATOMS.n_atoms)
    np.testing.assert_array_equal(n, [0, 3, 1, 0])
    np.testing.assert_allclose(sx2, [0, 0.01 + 0.01 + 0.0009, 0.01, 0])


def test_recompute_uses_minimum_image_and_skips_wall_wall():
    id1, id2, x = contacts.recompute_contacts(ATOMS, L_x=4.0, chunk=2)
    pairs = list(zip(id1.tolist(), id2.tolist()))
    # 2-3 touch only through the periodic boundary (|dx| = 0.9); 1-4 would be wall-wall
    assert pairs == [(1, 2), (2, 3), (2, 4)]
    dist23 = np.hypot(0.9, 0.05)
    np.testing.assert_allclose(x[1], 0.95 - dist23)
    walls = frame(x=[0.5, 1.3, 3.9], y=[0.0, 0.0, 0.0], r=[0.5, 0.5, 0.5], types=[2, 3, 1])
    id1, id2, _ = contacts.recompute_contacts(walls, L_x=4.0)
    assert list(zip(id1.tolist(), id2.tolist())) == [(1, 3)]  # 1-2 overlap but are both walls


def test_check_flags_a_wrong_compression():
    id1, id2, x = contacts.recompute_contacts(ATOMS, 4.0)
    r = ATOMS.radius
    dist = r[id1 - 1] + r[id2 - 1] - x
    good = contacts.check_compressions(ATOMS, cframe(np.column_stack([id2, id1]), dist), 4.0)
    assert good.ok() and good.n_dump == 3
    bad = contacts.check_compressions(
        ATOMS, cframe(np.column_stack([id1, id2])[:2], dist[:2] + [0, 1e-6]), 4.0
    )
    assert not bad.ok()
    assert bad.n_only_positions == 1 and bad.max_abs_diff > 5e-7


def test_real_lammps_contacts_agree_with_positions(sheared_run):
    """Every frame of a real run: same pairs, compressions equal to float64 rounding."""
    meta = rundir.read_meta(sheared_run)
    n_frames = 0
    for af, cf in readers.iter_run_frames(sheared_run):
        check = contacts.check_compressions(af, cf, meta["L_x"])
        assert check.ok(atol=1e-12), (af.timestep, check)
        n_frames += 1
        # wall contacts are in the dump
        types = af.type[np.searchsorted(af.id, np.concatenate([cf.id1, cf.id2]))]
        if n_frames == meta["n_frames"]:
            assert np.any(types != dumpformat.TYPE_FLOW)
    assert n_frames == meta["n_frames"]


def test_slip_and_effective_mass_of_the_spring_force_by_hand():
    """Disk 2 (mass 2) at (1, 0) touches disk 1 (mass 1) at the origin and wall disk 3 at
    (1, 1): d = r_1 - r_2 = (-1, 0) for the first contact, n = (-1, 0), z x n = (0, -1).
    Disk 1 moves at (0.3, 0.5) and spins at 2, disk 2 at rest: du = (0.3, 0.5) - 0.5 * 2 *
    (0, -1) = (0.3, 1.5), whose tangential part (along y) is (0, 1.5).  m_eff = 2/3, and the
    wall contact's is disk 2's mass."""
    af = AtomFrame(
        timestep=0,
        box=np.array([[-5.0, 5.0], [-5.0, 5.0], [-0.5, 0.5]]),
        id=np.array([1, 2, 3]),
        type=np.array([dumpformat.TYPE_FLOW, dumpformat.TYPE_FLOW, dumpformat.TYPE_TOP]),
        radius=np.full(3, 0.5),
        mass=np.array([1.0, 2.0, 1.0]),
        x=np.array([0.0, 1.0, 1.0]),
        y=np.array([0.0, 0.0, 1.0]),
        vx=np.array([0.3, 0.0, 0.0]),
        vy=np.array([0.5, 0.0, 0.0]),
        omegaz=np.array([2.0, 0.0, 0.0]),
    )
    one = np.ones(2)
    ft = np.array([[0.0, 4.0], [1.0, 0.0]])  # tangential forces on id1 (y for the first)
    cf = ContactFrame(
        0, np.array([1, 2]), np.array([2, 3]), one, one, np.hypot(*ft.T), 0 * one, 0 * one,
        ft[:, 0], ft[:, 1],
    )  # fmt: skip
    mech = mechanics.contact_mechanics(af, cf, 1.0)
    np.testing.assert_allclose(mech.slip[0], [0.0, 1.5], atol=1e-12)
    np.testing.assert_allclose(mech.effective_mass(af), [2.0 / 3.0, 2.0])
    law = contact_law.LinearSpring(k_n=10.0, k_t=4.0, gamma_t=3.0)
    # spring part F_t + m_eff gamma_t u_t = (0, 4 + 2/3 * 3 * 1.5) = (0, 7): energy 49 / 8
    spring = mech.tangential_spring_force(af, cf, law)
    assert spring[0] == pytest.approx(7.0)
    assert law.tangential_energy(spring, None)[0] == pytest.approx(49.0 / 8.0)
    assert not np.any(mech.tangential_spring_force(af, cf, 1.0))  # the viscous law: no spring
    hertz = contact_law.HertzSpring(e_eff=1.0, g_eff=1.0)
    np.testing.assert_array_equal(mech.tangential_spring_force(af, cf, hertz), cf.ft)
