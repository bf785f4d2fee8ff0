"""Reliability (issue 7): faults through Snakemake, kill and resume, determinism, energy check.

Everything runs for real (LAMMPS, Snakemake) on the tiny config.  Measured
numbers quoted in the comments are from LAMMPS 22 Jul 2025 (PyPI wheel),
serial; docs/reliability.md summarises them.
"""

from __future__ import annotations

import copy
import gzip
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import REPO_ROOT, TINY_CONFIG, run_snakemake, snakemake_command

from analysis.core import rundir, tables
from analysis.dumps import blocks, dumpformat, readers
from analysis.frame import budget, contacts, energies, mechanics
from analysis.runpass import per_run
from simulation import checkpoints, config, params, runs
from simulation.lammps_runner import LammpsError, run_lammps

pytestmark = pytest.mark.slow

#: A shear run long enough to be killed between checkpoints: 78648 steps (~0.5 s),
#: 24 frames (sample_every 3277), a checkpoint every 6 frames (19662 steps).
LONG = dict(v_wall=1.0, strain=100.0, max_time=8.0, protocol="steady")
QUANTITIES = ("T_k", "T_e", "E_e", "T_g", "U")


def _long_raw() -> dict:
    raw = yaml.safe_load(TINY_CONFIG.read_text())
    raw["output"].update(frames=24, checkpoints=4)
    return raw


@pytest.fixture(scope="module")
def long_cfg() -> dict:
    return config.validate(_long_raw())


@pytest.fixture(scope="module")
def reference(long_cfg, prepared_packing, tmp_path_factory) -> Path:
    """The uninterrupted run every resumed run is compared with."""
    run_dir = tmp_path_factory.mktemp("reference") / "run"
    runs.shear(long_cfg, prepared_packing, run_dir, **LONG)
    return run_dir


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------
def _start_shear(cfg: dict, packing: Path, run_dir: Path) -> subprocess.Popen:
    """simulation.runs.shear in its own process group (so LAMMPS dies with it)."""
    cfg_path = run_dir.parent / f"{run_dir.name}.cfg.json"
    cfg_path.write_text(json.dumps(cfg))
    code = (
        "import json, sys; from simulation import runs; "
        "runs.shear(json.load(open(sys.argv[1])), sys.argv[2], sys.argv[3], "
        "**json.loads(sys.argv[4]))"
    )
    return subprocess.Popen(
        [sys.executable, "-c", code, str(cfg_path), str(packing), str(run_dir), json.dumps(LONG)],
        start_new_session=True,
    )


def _kill_group_when(proc: subprocess.Popen, ready, timeout: float = 60.0) -> None:
    """SIGKILL the whole process group of ``proc`` as soon as ``ready()`` is true."""
    t0 = time.monotonic()
    while not ready():
        if proc.poll() is not None:
            raise AssertionError("the run ended before it could be killed")
        if time.monotonic() - t0 > timeout:
            raise AssertionError("timed out waiting to kill")
        time.sleep(0.002)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    for _ in range(500):  # wait until every member (python, lmp) is gone
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.01)
    raise AssertionError("processes of the killed group survive")


def _n_checkpoints(run_dir: Path) -> int:
    """Complete checkpoints (a kill the moment the file appears can leave it half-written)."""
    if not run_dir.exists():
        return 0
    return sum(checkpoints.is_complete_restart(p) for _, p in checkpoints.list_checkpoints(run_dir))


def _frames(path: Path) -> list[tuple[int, str]]:
    return list(blocks.iter_complete_frames(path))


def _assert_not_complete(run_dir: Path) -> None:
    """A failed or killed run never looks finished."""
    for name in (rundir.META, rundir.ATOMS_DUMP, rundir.CONTACTS_DUMP):
        assert not (run_dir / name).exists(), f"{run_dir / name} left behind"


def _compare_with_reference(reference: Path, resumed: Path, cfg: dict, resume_step: int) -> dict:
    """Same timesteps; frames before the checkpoint byte-identical; tables within statistics."""
    every = rundir.read_meta(reference)["sample_every"]
    for kind in ("atoms", "contacts"):
        ref = _frames(reference / f"{kind}.dump.gz")
        res = _frames(resumed / f"{kind}.dump.gz")
        assert [s for s, _ in res] == [s for s, _ in ref]
        # the atoms frame at the checkpoint step is identical too (state read back bit for bit);
        # the contacts frame there is not: LAMMPS recomputes the damping forces at setup from
        # the full-step velocities (the continuous run used half-step ones)
        last_same = resume_step if kind == "atoms" else resume_step - every
        for (step, a), (_, b) in zip(ref, res):
            if step <= last_same:
                assert a == b, f"{kind} frame at step {step} differs"
    # the contacts at the checkpoint step: same pairs and distances, forces slightly different
    ref_c = {f.timestep: f for f in readers.iter_contact_frames(reference / "contacts.dump.gz")}
    res_c = {f.timestep: f for f in readers.iter_contact_frames(resumed / "contacts.dump.gz")}
    a, b = ref_c[resume_step], res_c[resume_step]
    np.testing.assert_array_equal(a.id1, b.id1)
    np.testing.assert_array_equal(a.dist, b.dist)
    fn_diff = float(np.abs(a.fn - b.fn).max() / np.abs(a.fn).max())
    assert fn_diff < 0.02  # measured 1.9e-3 (only the velocity-dependent part changes)
    # one frame after the checkpoint the trajectories still agree closely ...
    ref_a = {f.timestep: f for f in readers.iter_atom_frames(reference / "atoms.dump.gz")}
    res_a = {f.timestep: f for f in readers.iter_atom_frames(resumed / "atoms.dump.gz")}
    nxt = resume_step + every
    dx = float(np.abs(ref_a[nxt].y - res_a[nxt].y).max())
    assert dx < 1e-3  # measured 2e-5 d_m (kill after checkpoint 1)
    # ... then chaos makes them independent samples: the tables agree within statistics
    _, sa = per_run.analyze_run(reference, cfg["analysis"])
    _, sb = per_run.analyze_run(resumed, cfg["analysis"])
    out = {"fn_diff": fn_diff, "dy_next_frame": dx}
    for q in QUANTITIES:
        x, y = float(sa[q].iloc[0]), float(sb[q].iloc[0])
        sigma = float(np.hypot(sa[q + "_err"].iloc[0], sb[q + "_err"].iloc[0]))
        out[q] = (abs(y - x) / abs(x), abs(y - x) / sigma)
        # |difference| / combined block error, measured <= 0.81 (T_k after checkpoint 1)
        assert abs(y - x) <= 4.0 * sigma, (q, x, y, sigma)
    return out


# --------------------------------------------------------------------------
# 1. LAMMPS faults through Snakemake
# --------------------------------------------------------------------------
RUN = "results/rel/steady/nu~0.82/v~1/seed~1"


def _study_config(path: Path, templates: Path | None = None, **overrides) -> Path:
    raw = {
        "study": "rel",
        "seeds": [1],
        "system": {"n_flow": 60, "wall_length": 10.0},
        "output": {"frames": 24, "min_sample_tc": 2.0, "checkpoints": 4},
        "steady": {"nu": [0.82], "v_wall": 1.0, "strain": 100.0, "max_time": 8.0},
        "sweeps": [],
        "ramp": {"enabled": False},
        "analysis": {"cell_width": 1.5, "window_frames": 3},
    }
    if templates is not None:
        raw["lammps"] = {"templates": str(templates)}
    for key, value in overrides.items():
        raw[key].update(value)
    path.write_text(yaml.safe_dump(raw))
    return path


def _edit_template(templates: Path, old: str, new: str) -> None:
    """Make one edit in the copy's in.shear.lmp (on its original text: one edit at a time)."""
    text = (REPO_ROOT / "lammps_inputs" / "in.shear.lmp").read_text()
    assert text.count(old) == 1
    (templates / "in.shear.lmp").write_text(text.replace(old, new))


def test_lammps_errors_fail_the_rule_with_lammps_error_line(tmp_path):
    templates = tmp_path / "lammps_inputs"
    shutil.copytree(REPO_ROOT / "lammps_inputs", templates)
    cfgfile = _study_config(tmp_path / "cfg.yaml", templates)
    work = tmp_path / "work"
    work.mkdir()
    target = f"{RUN}/meta.json"

    # (a) a typo in a fix style
    _edit_template(templates, "flow ${integrator}", "flow nve/sphre disc")
    proc = run_snakemake(work, "--configfile", str(cfgfile), "--cores", "1", target, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "Error in rule shear" in out
    assert "ERROR: Unrecognized fix style 'nve/sphre'" in out
    _assert_not_complete(work / RUN)
    assert (work / "results/rel/logs/steady/nu~0.82_v~1_seed~1.log").read_text().count("nve/sphre")
    assert (work / RUN / "log.lammps").exists()

    # (b) a 50x time step: disks are shot through the fixed y boundary
    # (set after the contact model the shear template includes, which sets the step: the
    # prepare template includes it too, and its packing must stay intact)
    include = "include        ${template_dir}/contact_model.lmp"
    _edit_template(templates, include, include + "\ntimestep       $(50*v_dt)")
    proc = run_snakemake(work, "--configfile", str(cfgfile), "--cores", "1", target, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "ERROR: Lost atoms: original 80 current" in out
    _assert_not_complete(work / RUN)
    assert [p.name for p in work.glob(f"{RUN}/atoms.part*.dump")]  # the partial data is kept aside


# --------------------------------------------------------------------------
# 2. checkpoints: kill and resume
# --------------------------------------------------------------------------
@pytest.mark.parametrize("after", [1, 2])
def test_killed_run_resumes_from_newest_checkpoint(
    after, long_cfg, prepared_packing, reference, tmp_path
):
    run_dir = tmp_path / "run"
    proc = _start_shear(long_cfg, prepared_packing, run_dir)
    _kill_group_when(proc, lambda: _n_checkpoints(run_dir) >= after)
    _assert_not_complete(run_dir)
    with pytest.raises(FileNotFoundError, match="no meta.json"):  # never taken as a result
        per_run.analyze_run(run_dir, long_cfg["analysis"])
    newest = checkpoints.list_checkpoints(run_dir)[-1][0]

    meta = runs.shear(long_cfg, prepared_packing, run_dir, **LONG)
    assert meta["resumed_at_steps"] == [newest] == [after * meta["checkpoint_every"]]
    assert (
        sorted(p.name for p in run_dir.iterdir() if "part" in p.name and "log" not in p.name) == []
    )
    assert not checkpoints.list_checkpoints(run_dir)
    result = _compare_with_reference(reference, run_dir, long_cfg, newest)
    print(f"kill after checkpoint {after} (step {newest}):", result)


def test_resume_survives_a_second_kill_and_a_failed_attempt(
    long_cfg, prepared_packing, reference, tmp_path
):
    """Before the fix, a resumed attempt killed before its own first checkpoint made the next
    call start the whole run afresh."""
    run_dir = tmp_path / "run"
    _kill_group_when(
        _start_shear(long_cfg, prepared_packing, run_dir), lambda: _n_checkpoints(run_dir) >= 1
    )
    step = checkpoints.list_checkpoints(run_dir)[-1][0]
    every = rundir.read_meta(reference)["sample_every"]
    # an attempt that dies at start-up (no frame written)
    broken = copy.deepcopy(long_cfg)
    broken["lammps"]["executable"] = "false"
    with pytest.raises(LammpsError, match="exit code 1"):
        runs.shear(broken, prepared_packing, run_dir, **LONG)
    # an attempt killed after two frames of its own, before its first checkpoint
    part1 = run_dir / checkpoints.segment_name("atoms", 1)
    _kill_group_when(
        _start_shear(long_cfg, prepared_packing, run_dir),
        lambda: part1.exists() and (checkpoints.last_complete_step(part1) or 0) >= step + every,
    )
    assert _n_checkpoints(run_dir) == 1
    meta = runs.shear(long_cfg, prepared_packing, run_dir, **LONG)
    assert meta["resumed_at_steps"] == [step, step]
    _compare_with_reference(reference, run_dir, long_cfg, step)


def test_truncated_checkpoint_is_skipped(long_cfg, prepared_packing, tmp_path):
    """A checkpoint cut short (killed while LAMMPS wrote it) is not resumed from."""
    run_dir = tmp_path / "run"
    _kill_group_when(
        _start_shear(long_cfg, prepared_packing, run_dir), lambda: _n_checkpoints(run_dir) >= 2
    )
    (first, _), (_, newest) = checkpoints.list_checkpoints(run_dir)[:2]
    data = newest.read_bytes()
    newest.write_bytes(data[: len(data) // 2])
    assert not checkpoints.is_complete_restart(newest)
    meta = runs.shear(long_cfg, prepared_packing, run_dir, **LONG)
    assert meta["resumed_at_steps"] == [first]


@pytest.mark.parametrize("change", ["mu", "template"])
def test_changed_config_or_template_after_a_kill_starts_afresh(
    change, long_cfg, prepared_packing, tmp_path
):
    """A run whose config (here mu) or template changed after a crash never continues the old
    trajectory (before the fix it did, under the new meta.json)."""
    run_dir = tmp_path / "run"
    _kill_group_when(
        _start_shear(long_cfg, prepared_packing, run_dir), lambda: _n_checkpoints(run_dir) >= 1
    )
    changed = copy.deepcopy(long_cfg)
    if change == "mu":
        changed["contact"]["mu"] = 0.3
    else:
        templates = tmp_path / "lammps_inputs"
        shutil.copytree(REPO_ROOT / "lammps_inputs", templates)
        with open(templates / "in.shear.lmp", "a") as fh:
            fh.write("# edited after the crash\n")
        changed["lammps"]["templates"] = str(templates)
    meta = runs.shear(changed, prepared_packing, run_dir, **LONG)
    assert meta["resumed_at_steps"] == []
    assert meta["lammps_variables"]["mu"] == changed["contact"]["mu"]


def test_snakemake_killed_during_shear_resumes_after_unlock(tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    cfgfile = _study_config(tmp_path / "cfg.yaml")
    run_dir = work / RUN
    cmd, env = snakemake_command(
        work, "--configfile", str(cfgfile), "--cores", "1", f"{RUN}/meta.json"
    )
    log = open(tmp_path / "killed.out", "w")
    proc = subprocess.Popen(
        cmd, cwd=REPO_ROOT, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
    )
    _kill_group_when(proc, lambda: _n_checkpoints(run_dir) >= 1)
    log.close()
    _assert_not_complete(run_dir)
    step = checkpoints.list_checkpoints(run_dir)[-1][0]

    # Snakemake's lock outlives a SIGKILL: the next call refuses until --unlock
    proc = run_snakemake(
        work, "--configfile", str(cfgfile), "--cores", "1", f"{RUN}/meta.json", check=False
    )
    assert proc.returncode != 0
    assert "Directory cannot be locked" in proc.stdout + proc.stderr
    run_snakemake(work, "--unlock", "--configfile", str(cfgfile))
    # no --rerun-incomplete needed: the shear rule's declared outputs never existed
    run_snakemake(work, "--configfile", str(cfgfile), "--cores", "1", f"{RUN}/meta.json")
    assert rundir.read_meta(run_dir)["resumed_at_steps"] == [step]


# --------------------------------------------------------------------------
# 3. determinism at the shear + tables level
# --------------------------------------------------------------------------
def _gunzip(path: Path) -> bytes:
    with gzip.open(path, "rb") as fh:
        return fh.read()


def test_same_seed_same_dumps_and_tables_other_seed_differs(tiny_config, sheared_run, tmp_path):
    shear_args = dict(
        v_wall=1.0, strain=0.5, max_time=2.0, protocol="steady"
    )  # as the sheared_run fixture
    out = {}
    for seed in (1, 2):
        runs.prepare(tiny_config, 0.82, seed, tmp_path / f"p{seed}")
        runs.shear(tiny_config, tmp_path / f"p{seed}", tmp_path / f"s{seed}", **shear_args)
        cells_df, system_df = per_run.analyze_run(tmp_path / f"s{seed}", tiny_config["analysis"])
        tables.write_table(cells_df, tmp_path / f"s{seed}" / "cells.csv")
        tables.write_table(system_df, tmp_path / f"s{seed}" / "system.csv")
        out[seed] = tmp_path / f"s{seed}"
    ref_cells, ref_system = per_run.analyze_run(sheared_run, tiny_config["analysis"])
    tables.write_table(ref_cells, tmp_path / "ref_cells.csv")
    tables.write_table(ref_system, tmp_path / "ref_system.csv")
    for name in (rundir.ATOMS_DUMP, rundir.CONTACTS_DUMP):
        assert _gunzip(out[1] / name) == _gunzip(sheared_run / name)
        assert _gunzip(out[2] / name) != _gunzip(sheared_run / name)
    assert (out[1] / "cells.csv").read_bytes() == (tmp_path / "ref_cells.csv").read_bytes()
    assert (out[1] / "system.csv").read_bytes() == (tmp_path / "ref_system.csv").read_bytes()
    assert (out[2] / "system.csv").read_bytes() != (tmp_path / "ref_system.csv").read_bytes()
    first = [next(readers.iter_atom_frames(out[s] / rundir.ATOMS_DUMP)) for s in (1, 2)]
    assert not np.array_equal(
        first[0].radius, first[1].radius
    )  # another packing, not only other velocities


# --------------------------------------------------------------------------
# 4. physics sanity net: energy conservation without damping and friction
# --------------------------------------------------------------------------
ENERGY_SCRIPT = """\
read_restart   {restart}
reset_timestep 0
comm_modify    vel yes
group          flow type 1
group          walls type 2 3
pair_style     gran/hooke {k_n!r} NULL {gamma_n!r} NULL {mu!r} 1
pair_coeff     * *
neighbor       0.2 bin
neigh_modify   delay 0 every 1 check yes exclude type 2 2 exclude type 3 3 exclude type 2 3
timestep       {dt!r}
velocity       flow create 1.0 4928 dist gaussian
velocity       walls set 0.0 0.0 0.0
fix            freeze walls freeze
fix            integrate flow nve/sphere disc
fix            twod all enforce2d
compute        cprop all property/local patom1 patom2 cutoff radius
compute        cpair all pair/local dist force p4 fx fy p1 p2 cutoff radius
dump           atoms all custom {every} atoms.dump id type radius mass x y z vx vy vz omegaz
dump_modify    atoms sort id format float %.17g
dump           contacts all local {every} contacts.dump c_cprop[1] c_cprop[2] &
               c_cpair[1] c_cpair[2] c_cpair[3] c_cpair[4] c_cpair[5] c_cpair[6] c_cpair[7]
dump_modify    contacts format float %.17g colname 1 id1 colname 2 id2 colname 3 dist &
               colname 4 fn colname 5 ft colname 6 fnx colname 7 fny colname 8 ftx colname 9 fty
thermo_modify  lost error
thermo         {every}
run            {n_steps}
"""


def test_energy_is_conserved_without_damping_and_friction(tiny_config, prepared_packing, tmp_path):
    """e_n = 1 (gamma_n = 0), mu = 0, walls at rest: total energy is constant.

    The total energy is E_kin (disk inertia) + sum (k_n/2) x^2.
    The prepared packing (60 disks, nu = 0.82, closed by two frozen walls and periodic in x)
    gets Gaussian velocities at T = 1 and runs 10 tau (~100000 steps at dt = t_c/50).
    Measured max |E(t) - E(0)| / E(0): 8.0e-4 (end drift -5.3e-4);
    at t_c/25: 7.3e-3; at t_c/100: 6.2e-4.  Tolerance 3e-3 (4x the measured value at t_c/50).
    """
    contact = params.ContactModel.from_config({**tiny_config["contact"], "e_n": 1.0, "mu": 0.0})
    assert contact.gamma_n == 0.0 and contact.gamma_t == 0.0
    n_steps = int(round(10.0 / contact.dt))
    script = tmp_path / "in.energy.lmp"
    script.write_text(
        ENERGY_SCRIPT.format(
            restart=(prepared_packing / rundir.PACKING_RESTART).resolve(),
            k_n=contact.k_n,
            gamma_n=contact.gamma_n,
            mu=contact.mu,
            dt=contact.dt,
            every=n_steps // 50,
            n_steps=n_steps,
        )
    )
    run_lammps(script, {}, tmp_path)
    energy, elastic = [], []
    for af, cf in zip(
        readers.iter_atom_frames(tmp_path / "atoms.dump"),
        readers.iter_contact_frames(tmp_path / "contacts.dump"),
    ):
        assert af.timestep == cf.timestep
        moving = af.type == dumpformat.TYPE_FLOW
        e_kin = energies.kinetic_energy(
            af.mass[moving], af.radius[moving], af.vx[moving], af.vy[moving], af.omegaz[moving]
        ).sum()
        x = contacts.compressions(af, cf)
        np.testing.assert_allclose(cf.fn, contact.k_n * x, rtol=1e-9, atol=1e-12)  # undamped spring
        e_el = float(0.5 * contact.k_n * np.sum(x**2))
        frame = budget.frame_budget(
            af, mechanics.contact_mechanics(af, cf, contact.k_n), contact.k_n
        )
        assert frame["D_rate"] == pytest.approx(0.0, abs=1e-9 * max(1.0, e_kin))
        assert frame["E_total"] == pytest.approx(e_kin + e_el, rel=1e-12)
        energy.append(e_kin + e_el)
        elastic.append(e_el)
    energy = np.array(energy)
    assert len(energy) == 51
    assert max(elastic) > 0.1 * energy[0]  # a real test: a sizeable share of the energy is elastic
    deviation = float(np.abs(energy - energy[0]).max() / energy[0])
    print(
        f"dt = t_c/50, 10 tau: max |dE|/E0 = {deviation:.2e}, "
        f"end drift {(energy[-1] - energy[0]) / energy[0]:.2e}"
    )
    assert deviation < 3e-3


# --------------------------------------------------------------------------
# damaged real dumps (the synthetic cases are in test_readers.py)
# --------------------------------------------------------------------------
def test_damaged_real_dumps_are_refused_naming_file_and_frame(tiny_config, sheared_run, tmp_path):
    truncated = tmp_path / "truncated"
    shutil.copytree(sheared_run, truncated)
    data = (truncated / rundir.ATOMS_DUMP).read_bytes()
    (truncated / rundir.ATOMS_DUMP).write_bytes(data[: int(0.7 * len(data))])
    with pytest.raises(dumpformat.DumpError, match=r"atoms\.dump\.gz"):
        per_run.analyze_run(truncated, tiny_config["analysis"])

    dropped = tmp_path / "dropped"
    shutil.copytree(sheared_run, dropped)
    for name in (rundir.ATOMS_DUMP, rundir.CONTACTS_DUMP):
        frames = _frames(sheared_run / name)
        with gzip.open(dropped / name, "wb") as fh:
            fh.write(b"".join(text for k, (_, text) in enumerate(frames) if k != 3))
    with pytest.raises(dumpformat.DumpError, match=r"frame 3 .*missing"):
        per_run.analyze_run(dropped, tiny_config["analysis"])


def test_editing_a_template_during_a_run_does_not_touch_the_run(
    long_cfg, prepared_packing, reference, tmp_path
):
    """LAMMPS reads its input while it runs; the runner runs a staged copy, so an edit of the
    template in the middle of a run (a user changing the study) leaves the run intact."""
    templates = tmp_path / "templates"
    shutil.copytree(REPO_ROOT / "lammps_inputs", templates)
    cfg = copy.deepcopy(long_cfg)
    cfg["lammps"]["templates"] = str(templates)
    run_dir = tmp_path / "run"
    proc = _start_shear(cfg, prepared_packing, run_dir)
    t0 = time.monotonic()
    while _n_checkpoints(run_dir) < 1:
        assert proc.poll() is None, "the run ended before the edit"
        assert time.monotonic() - t0 < 60
        time.sleep(0.005)
    # rewrite the live template: shift every line, as an edit near the top would
    live = templates / "in.shear.lmp"
    live.write_text("# an edit made while a run uses this template\n" * 40 + live.read_text())
    assert proc.wait(timeout=120) == 0
    meta = rundir.read_meta(run_dir)
    assert meta["n_steps"] == rundir.read_meta(reference)["n_steps"]
    staged = run_dir / "inputs" / "in.shear.lmp"
    assert staged.read_text() == (REPO_ROOT / "lammps_inputs" / "in.shear.lmp").read_text()
    # same trajectory as the run that nobody disturbed
    assert _frames(run_dir / rundir.ATOMS_DUMP) == _frames(reference / rundir.ATOMS_DUMP)
