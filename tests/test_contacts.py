"""Compressions, attribution of collisions to disks, and the check against positions."""

from __future__ import annotations

import numpy as np

from analysis.core import rundir
from analysis.dumps import dumpformat, readers
from analysis.dumps.dumpformat import AtomFrame, ContactFrame
from analysis.frame import contacts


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
