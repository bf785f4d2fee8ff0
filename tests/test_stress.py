"""Stress, wall loads, contact virial and energy budget: hand values and real LAMMPS runs."""

from __future__ import annotations

import re
import shutil

import numpy as np
import pytest
from conftest import REPO_ROOT

from analysis.core import cells, estimates, rundir
from analysis.core.runmeta import RunMeta
from analysis.dumps import blocks, readers
from analysis.frame import budget, gap, mechanics, stress
from simulation.lammps_runner import included_templates, run_lammps

SHEAR_TEMPLATE = REPO_ROOT / "lammps_inputs" / "in.shear.lmp"


# --------------------------------------------------------------------------
# hand-computed values
# --------------------------------------------------------------------------
def test_branch_fractions_split_at_strip_boundaries():
    grid = cells.CellGrid(n_y=4, n_x=1, L_x=10.0)
    # branch 0 from s = 0.2 to 0.3 crosses s = 0.25 at its middle; branch 1 lies in strip 2;
    # branch 2 (a wall contact) runs from s = -0.1 to 0.1: half of it is in the wall row
    s_j = np.array([0.2, 0.6, -0.1])
    ds = np.array([0.1, 0.05, 0.2])
    contact, cell, frac = stress.branch_cell_fractions(s_j, ds, np.zeros(3), np.zeros(3), grid)
    got = {(int(c), int(k)): float(f) for c, k, f in zip(contact, cell, frac)}
    assert got.keys() == {(0, 0), (0, 1), (1, 2), (2, 0)}
    assert got[(0, 0)] == pytest.approx(0.5)
    assert got[(0, 1)] == pytest.approx(0.5)
    assert got[(1, 2)] == pytest.approx(1.0)
    assert got[(2, 0)] == pytest.approx(0.5)


def test_branch_fractions_split_at_x_bins_across_the_periodic_boundary():
    grid = cells.CellGrid(n_y=1, n_x=4, L_x=8.0)  # bins of width 2
    # from x = 7.5 over the periodic boundary to x = 8.5 (= 0.5): half in bin 3, half in bin 0;
    # a branch from x = 1 to 4 spends 1/3 in bin 0, 2/3 in bin 1
    contact, cell, frac = stress.branch_cell_fractions(
        np.array([0.5, 0.5]), np.zeros(2), np.array([7.5, 1.0]), np.array([1.0, 3.0]), grid
    )
    got = {(int(c), int(k)): float(f) for c, k, f in zip(contact, cell, frac)}
    assert got == pytest.approx({(0, 3): 0.5, (0, 0): 0.5, (1, 0): 1 / 3, (1, 1): 2 / 3})


def _two_disk_mechanics(force, d):
    n = len(force)
    return mechanics.ContactMechanics(
        i=np.arange(n),
        j=np.arange(n) + n,
        flow_i=np.ones(n, bool),
        flow_j=np.ones(n, bool),
        d=np.asarray(d, float),
        force=np.asarray(force, float),
        force_t=np.zeros((n, 2)),
        x=np.zeros(n),
        v_n=np.zeros(n),
        du=np.zeros((n, 2)),
        power_normal=np.zeros(n),
        power_friction=np.zeros(n),
    )


def test_contact_virial_by_hand():
    # force on i (3, 4) with branch (0.6, 0.8): F_a d_b
    mech = _two_disk_mechanics([[3.0, 4.0]], [[0.6, 0.8]])
    np.testing.assert_allclose(stress.contact_virial(mech), [1.8, 3.2, 2.4, 2.4])
    # a tangential push: F = (1, 0) on the upper disk of a vertical branch: only F_x d_y
    mech = _two_disk_mechanics([[1.0, 0.0]], [[0.0, 1.0]])
    np.testing.assert_allclose(stress.contact_virial(mech), [0.0, 0.0, 1.0, 0.0])


def test_kinetic_stress_by_hand():
    # two disks of mass 2 in one cell moving at (+1, +1) and (-1, -1) about the mean
    sums = stress.kinetic_stress_sums(
        np.array([0, 0]), np.array([2.0, 2.0]), np.array([1.0, -1.0]), np.array([1.0, -1.0]), 1
    )
    np.testing.assert_allclose(sums, [[4.0, 4.0, 4.0, 4.0]])


def test_derived_quantities_by_hand():
    assert stress.pressure(3.0, 5.0) == 4.0
    assert stress.effective_friction(-1.0, 4.0) == 0.25
    assert np.isnan(stress.effective_friction(1.0, 0.0))
    # I = 2 * 1 / sqrt(4 / 1) = 1
    assert stress.inertial_number(-2.0, 4.0, 1.0) == pytest.approx(1.0)
    # R_E = (P d)^2 / (k_n m v^2) = 100 / (1e4 * 1 * 0.01) = 1
    assert estimates.elastic_kinetic_ratio_linear(10.0, 1e4, 1.0, 0.1) == pytest.approx(1.0)


# --------------------------------------------------------------------------
# a real steady run of the quick study's packing at nu = 0.86 (conftest.mechanics_run)
# --------------------------------------------------------------------------
def test_momentum_balance_stress_uniform_and_equal_to_wall_loads(mechanics_tables):
    cells_df, system = mechanics_tables
    row = system.iloc[0]
    strips = cells_df[~cells_df["transient"]].groupby("cell")[["sigma_yy", "sigma_xy"]].mean()
    assert len(strips) >= 4
    # the flow pushes the top wall up and drags it back; the bottom wall feels the opposite
    assert row["f_top_y"] > 0 and row["f_top_x"] < 0
    assert row["f_bottom_y"] == pytest.approx(-row["f_top_y"], rel=0.02)
    assert row["f_bottom_x"] == pytest.approx(-row["f_top_x"], rel=0.02)
    np.testing.assert_allclose(strips["sigma_yy"], row["f_top_y"], rtol=0.02)
    np.testing.assert_allclose(strips["sigma_xy"], row["f_top_x"], rtol=0.03)
    assert 0.0 < row["mu_eff"] < 0.5  # below the contact friction coefficient
    assert row["I"] > 0 and row["P"] > 0


def test_system_contact_virial_equals_lammps_compute_pressure(mechanics_run):
    meta = rundir.read_meta(mechanics_run)
    thermo = _thermo_rows(mechanics_run / "log.lammps")
    compared = 0
    for af, cf in readers.iter_run_frames(mechanics_run):
        if af.timestep not in thermo:
            continue
        row = thermo[af.timestep]
        w = stress.contact_virial(mechanics.contact_mechanics(af, cf, float(meta["k_n"])))
        lammps = (
            np.array([row["c_cvirial[1]"], row["c_cvirial[2]"], row["c_cvirial[4]"]])
            * row["Volume"]
        )
        mine = np.array([w[0], w[1], w[3]])  # LAMMPS's pxy is sum d_x F_y: our yx
        np.testing.assert_allclose(mine, lammps, rtol=0, atol=1e-3 * np.abs(lammps).max())
        compared += 1
    assert compared >= 10


def _first_frame(run, analysis_settings):
    """The run's first frame: (meta, grid, atoms, mechanics, normalised height of every atom)."""
    meta = rundir.read_meta(run)
    grid = RunMeta.read(run).layout(analysis_settings).grid
    af, cf = next(readers.iter_run_frames(run))
    mech = mechanics.contact_mechanics(af, cf, float(meta["k_n"]))
    bottom, top = gap.wall_edges(af, float(meta["d_wall"]))
    return meta, grid, af, mech, (af.y - bottom) / (top - bottom)


def test_strip_virials_and_wall_rows_sum_to_the_system_virial(mechanics_run, default_config):
    _, grid, af, mech, s = _first_frame(mechanics_run, default_config["analysis"])
    per_cell = stress.cell_contact_virial(mech, s, af.x, grid)
    # the wall-row part of each wall contact's branch: the part with s < 0 or s >= 1
    s_i, s_j = s[mech.i], s[mech.j]
    lo, hi = np.minimum(s_i, s_j), np.maximum(s_i, s_j)
    span = np.where(hi > lo, hi - lo, 1.0)
    outside = (np.clip(-lo, 0, None) - np.clip(-hi, 0, None)) / span
    outside += (np.clip(hi - 1, 0, None) - np.clip(lo - 1, 0, None)) / span
    assert mech.wall.any() and (outside[mech.wall] > 0).all() and (outside[~mech.wall] == 0).all()
    rest = np.array(
        [
            np.sum(mech.force[:, a] * mech.d[:, b] * outside)
            for a, b in ((0, 0), (1, 1), (0, 1), (1, 0))
        ]
    )
    np.testing.assert_allclose(per_cell.sum(axis=0) + rest, stress.contact_virial(mech), rtol=1e-12)


def _thermo_rows(log_path) -> dict[int, dict[str, float]]:
    """Thermo rows of a LAMMPS log by step (every run section with a ``Step`` header)."""
    rows, header = {}, None
    for line in log_path.read_text().splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            header = words
            continue
        if header is None:
            continue
        try:
            values = [float(w) for w in words]
        except ValueError:
            header = None
            continue
        if len(values) == len(header):
            rows[int(values[0])] = dict(zip(header, values))
    return rows


# --------------------------------------------------------------------------
# densely sampled continuation of the run: force vectors and the energy budget
# --------------------------------------------------------------------------
DENSE_EVERY = 5
DENSE_STEPS = 1500


#: Significant digits of the dumped contact forces (the template's ``format float``).
FORCE_DIGITS = int(
    re.search(
        r"contacts format float %\.(\d+)g",
        "".join(p.read_text() for p in [SHEAR_TEMPLATE, *included_templates(SHEAR_TEMPLATE)]),
    ).group(1)
)


@pytest.fixture(scope="module")
def dense_run(mechanics_run, default_config, tmp_path_factory):
    """The template with a per-atom force dump added, from the steady run's final state."""
    out = tmp_path_factory.mktemp("dense")
    text = SHEAR_TEMPLATE.read_text()
    marker = "run            ${n_steps} upto"
    assert marker in text
    forces = (
        f"dump           forces flow custom {DENSE_EVERY} forces.dump id fx fy\n"
        "dump_modify    forces format float %.17g\n"
    )
    (out / "in.shear_forces.lmp").write_text(text.replace(marker, forces + marker))
    for included in included_templates(SHEAR_TEMPLATE):
        shutil.copy(included, out / included.name)
    meta = rundir.read_meta(mechanics_run)
    run_lammps(
        out / "in.shear_forces.lmp",
        {
            "restart_file": str(mechanics_run / rundir.FINAL_RESTART),
            "v_wall": 1.0,
            "n_steps": DENSE_STEPS,
            "sample_every": DENSE_EVERY,
            "thermo_every": DENSE_STEPS,
            "k_n": meta["k_n"],
            "gamma_n": meta["gamma_n"],
            "mu": meta["mu"],
            "dt": meta["dt"],
        },
        out,
    )
    return out, meta


def _force_frames(path):
    for step, _box, cols, table in blocks.iter_dump_blocks(path, "ATOMS", ("id", "fx", "fy")):
        order = np.argsort(table[:, cols["id"]])
        yield step, table[order][:, [cols["id"], cols["fx"], cols["fy"]]]


def test_dumped_contact_forces_sum_to_the_per_atom_forces(dense_run):
    out, meta = dense_run
    pairs = zip(
        readers.iter_atom_frames(out / "atoms.dump"),
        readers.iter_contact_frames(out / "contacts.dump"),
        _force_frames(out / "forces.dump"),
    )
    for k, (af, cf, (step, f_atoms)) in enumerate(pairs):
        if k % 50:
            continue
        assert af.timestep == cf.timestep == step
        i, j = readers.contact_atom_index(af, cf)
        rows = np.searchsorted(af.id, f_atoms[:, 0].astype(np.int64))
        full = np.zeros((af.n_atoms, 2))
        normal = np.zeros((af.n_atoms, 2))
        for arr, fx, fy in ((full, cf.force_x, cf.force_y), (normal, cf.fnx, cf.fny)):
            np.add.at(arr, i, np.column_stack((fx, fy)))
            np.add.at(arr, j, -np.column_stack((fx, fy)))
        scale = np.abs(f_atoms[:, 1:]).max()
        if k == 0:
            # at the run's first step both use the same velocities: equal to the rounding of
            # the dumped forces, half a unit of their last digit for each of a disk's contacts
            contact_force = np.abs(np.column_stack((cf.force_x, cf.force_y))).max()
            most_contacts = np.bincount(np.concatenate([i, j])).max()
            atol = most_contacts * 0.5 * 10.0 ** (1 - FORCE_DIGITS) * contact_force
        else:
            # later, pair/local re-evaluates the damping with the end-of-step velocities, while
            # the integrated force used the half-step ones: O(gamma_n dt / 2) of each contact's
            # force apart, which add up over a disk's contacts (measured: up to 3 % of the
            # largest force)
            atol = 2.0 * float(meta["gamma_n"]) * float(meta["dt"]) * scale
        np.testing.assert_allclose(full[rows], f_atoms[:, 1:], rtol=0, atol=atol)
        # the normal part alone does not balance: the tangential columns carry real force
        assert np.abs(normal[rows] - f_atoms[:, 1:]).max() > 0.1 * scale


def test_energy_budget_closes_at_dense_sampling(dense_run):
    out, meta = dense_run
    k_n, dt = float(meta["k_n"]), float(meta["dt"])
    t, p_in, d_rate, energy = [], [], [], []
    for af, cf in zip(
        readers.iter_atom_frames(out / "atoms.dump"),
        readers.iter_contact_frames(out / "contacts.dump"),
    ):
        b = budget.frame_budget(af, mechanics.contact_mechanics(af, cf, k_n), k_n)
        t.append(af.timestep * dt)
        p_in.append(b["P_in"])
        d_rate.append(b["D_rate"])
        energy.append(b["E_total"])
    t, p_in, d_rate = map(np.asarray, (t, p_in, d_rate))
    work_in = np.trapezoid(p_in, t)
    assert work_in > 0 and np.all(np.asarray(d_rate) > 0)
    # dE = int (P_in - D) dt: to 0.2 % of the injected work at this sampling (5 steps)
    assert energy[-1] - energy[0] == pytest.approx(
        np.trapezoid(p_in - d_rate, t), abs=2e-3 * work_in
    )


def test_cell_dissipation_sums_to_the_frame_dissipation(mechanics_run, default_config):
    meta, grid, af, mech, s = _first_frame(mechanics_run, default_config["analysis"])
    atom_cell = grid.assign(s, af.x)
    per_cell = budget.cell_dissipation(mech, atom_cell, grid.n_cells)
    frame = budget.frame_budget(af, mech, float(meta["k_n"]))
    assert per_cell.sum() == pytest.approx(frame["D_rate"], rel=1e-12)
    assert frame["D_rate_normal"] >= 0


def test_energy_closure_of_the_steady_run(mechanics_tables):
    row = mechanics_tables[1].iloc[0]
    assert row["P_in"] == pytest.approx(row["P_in_top"])  # the bottom wall is at rest
    assert abs(row["energy_closure"]) < 0.05
