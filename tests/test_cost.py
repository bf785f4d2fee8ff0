"""The cost model's schedule: chains of ladder rungs on a few cores, serial or on 2 ranks."""

from __future__ import annotations

import re

import pandas as pd
import pytest
from conftest import TINY_CONFIG, TINY_STUDY_OUTPUT, run_snakemake

from analysis.core import rundir
from simulation import cost, params, study
from simulation.config import load_config

RATE = 1.0  # atom-steps per second: a run's atom_steps are its seconds


def _costs(runs: list[tuple[str, str | None, float]]) -> pd.DataFrame:
    """Runs as (path, previous, seconds), a ladder's rungs fastest (first) first."""
    return pd.DataFrame([{"path": p, "previous": prev, "atom_steps": s} for p, prev, s in runs])


def test_two_chains_fill_two_cores():
    costs = _costs([("a1", None, 10.0), ("a2", "a1", 10.0), ("b1", None, 5.0)])
    assert cost.makespan(costs, RATE, cores=2) == pytest.approx(20.0)  # the chain a1 -> a2
    # both cores on every run: the work, at the 2-rank speed
    assert cost.makespan(costs, RATE, cores=2, ranks=2, speedup=1.5) == pytest.approx(25 / 1.5)


def test_work_bound_schedules_are_not_shortened_by_two_ranks():
    """Many independent runs on 2 cores: a 2-rank run at less than 2x loses."""
    costs = _costs([(f"r{i}", None, 10.0) for i in range(6)])
    serial = cost.makespan(costs, RATE, cores=2)
    assert serial == pytest.approx(30.0)
    assert cost.makespan(costs, RATE, cores=2, ranks=2, speedup=1.7) > serial


def test_the_longest_chain_starts_first():
    """A short independent run must not delay the long chain (a greedy critical-path order)."""
    costs = _costs([("s", None, 4.0), ("a1", None, 1.0), ("a2", "a1", 1.0), ("a3", "a2", 10.0)])
    assert cost.makespan(costs, RATE, cores=1) == pytest.approx(16.0)
    assert cost.makespan(costs, RATE, cores=2) == pytest.approx(12.0)


def test_ladder_rungs_name_the_run_they_continue(default_config):
    costs = cost.run_costs(default_config)
    ladder = costs[costs["start"] == "ladder"]
    assert not ladder.empty and ladder["previous"].isin(costs["path"]).all()
    assert costs.loc[costs["start"] == "rest", "previous"].isna().all()


def _runs(rows: list[tuple[float, float, float, float]]) -> pd.DataFrame:
    """Runs as (nu, atom_steps, frames, loop_s), 100 flow disks each."""
    return pd.DataFrame(
        [
            {"path": f"r{i}", "nu": nu, "atom_steps": a, "frames": f, "n_flow": 100, "loop_s": s}
            for i, (nu, a, f, s) in enumerate(rows)
        ]
    )


def test_throughput_interpolates_the_time_per_atom_step_and_adds_the_frames():
    tp = cost.Throughput({0.80: 2.0e7, 0.86: 1.0e7}, s_per_disk_frame=1e-5)
    runs = _runs([(0.80, 2e8, 0, 0), (0.83, 3e8, 50, 0), (0.90, 1e8, 0, 0), (0.70, 4e7, 0, 0)])
    # by hand: 2e8 / 2e7 = 10 s; at 0.83, halfway: (0.5e-7 + 1e-7) / 2 = 0.75e-7 s per
    # atom-step, 22.5 s, plus 50 frames * 100 disks * 1e-5 s = 0.05 s; beyond the ends the
    # nearest rate: 1e8 / 1e7 = 10 s and 4e7 / 2e7 = 2 s
    assert tp.seconds(runs).tolist() == pytest.approx([10.0, 22.55, 10.0, 2.0])
    assert cost.Throughput.uniform(4.0).seconds(runs).tolist() == pytest.approx(
        [5e7, 7.5e7, 2.5e7, 1e7]
    )
    with pytest.raises(ValueError, match="rate must be > 0"):
        cost.Throughput.uniform(0.0)


def test_the_per_step_cost_is_paid_per_step_whatever_the_size():
    runs = _runs([(0.86, 2e8, 0, 0)]).assign(n_flow=[200])  # 1e6 steps of 200 disks
    # by hand: 2e8 / 4e7 = 5 s of disks plus 1e6 steps * 2e-6 s = 2 s
    assert cost.Throughput.uniform(4e7, s_per_step=2e-6).seconds(runs).tolist() == [7.0]
    with pytest.raises(ValueError, match="per-step cost must be >= 0"):
        cost.Throughput.uniform(1e7, s_per_step=-1.0)


def test_the_default_throughput_gives_the_measured_step_rates_of_both_sizes():
    """docs/performance.md: Lees-Edwards boxes of 2000 disks at 6.4e3 steps/s (the bulk
    plateau study) and of 200 at 2.2e4 (a robustness study's rungs); between walls, in
    proportion to the disks (1.2e7 atom-steps/s)."""
    walls = load_config(TINY_CONFIG)  # linear springs, 2D, between walls
    bulk = walls | {"geometry": "lees_edwards"}
    runs = _runs([(0.86, 2000 * 1e6, 0, 0), (0.86, 200 * 1e6, 0, 0)]).assign(n_flow=[2000, 200])
    steps_per_s = 1e6 / cost.default_throughput(bulk).seconds(runs)
    assert steps_per_s.tolist() == pytest.approx([6.4e3, 2.2e4], rel=0.02)
    steps_per_s = 1e6 / cost.default_throughput(walls).seconds(runs)
    assert steps_per_s.tolist() == pytest.approx([6.0e3, 6.0e4])


def test_calibration_recovers_the_rates_and_the_frame_cost():
    true = cost.Throughput({0.80: 2.5e7, 0.86: 1.2e7}, s_per_disk_frame=2e-5)
    runs = _runs(
        [(0.80, 1e9, 100, 0), (0.80, 1e8, 100, 0), (0.86, 5e8, 100, 0), (0.86, 5e7, 50, 0)]
    )
    runs["loop_s"] = true.seconds(runs)
    fit = cost.calibrate(runs)
    assert fit.rate_by_nu == pytest.approx(true.rate_by_nu, rel=1e-9)
    assert fit.s_per_disk_frame == pytest.approx(2e-5, rel=1e-9)


def test_calibration_without_a_frame_signal_takes_each_fraction_s_runs_together():
    """Every run dumps at the same interval: the frame cost cannot be told from the steps."""
    runs = _runs([(0.80, 1e9, 100, 60.0), (0.80, 2e9, 200, 100.0), (0.86, 1e9, 100, 80.0)])
    fit = cost.calibrate(runs)
    assert fit.s_per_disk_frame == 0.0
    assert fit.rate_by_nu == pytest.approx({0.80: 3e9 / 160.0, 0.86: 1e9 / 80.0})
    with pytest.raises(ValueError, match="no finished serial shear runs"):
        cost.calibrate(runs.iloc[:0])


def test_a_finished_study_calibrates_the_model_of_its_own_config(tiny_study, capsys):
    """The runs found are the plan's shear runs, with the steps their meta.json records."""
    cfg = load_config(TINY_CONFIG)
    results = tiny_study / "results" / cfg["study"]
    measured = cost.measured_runs(results)
    assert set(measured["path"]) == set(cost.run_costs(cfg)["path"])
    for row in measured.itertuples():
        meta = rundir.read_meta(results / row.path)
        assert row.steps == meta["n_steps"] and row.frames == meta["n_frames"]
        assert row.atom_steps == row.steps * meta["n_flow"] and row.loop_s > 0
    cost.main([str(TINY_CONFIG), "--calibrate", str(results)])
    out = capsys.readouterr().out
    assert f"calibrated on {len(measured)} serial shear runs" in out
    assert "at the calibrated rates" in out
    with pytest.raises(FileNotFoundError, match="no results directory"):
        cost.measured_runs(tiny_study / "no_such_results")


def test_chain_seconds_are_a_run_and_the_longest_chain_behind_it():
    costs = _costs([("a1", None, 1.0), ("a2", "a1", 2.0), ("a3", "a2", 10.0), ("b1", None, 4.0)])
    # by hand: a3 10, a2 2 + 10, a1 1 + 12; b1 has no successor
    assert cost.chain_seconds(costs, RATE).to_dict() == {
        "a1": 13.0,
        "a2": 12.0,
        "a3": 10.0,
        "b1": 4.0,
    }


def test_job_priorities_put_the_longest_chain_first(default_config):
    """Every rung outranks the slower rungs after it; the ramp is a chain of one run."""
    priorities = cost.job_priorities(default_config)
    costs = cost.run_costs(default_config)
    plan = study.plan(default_config)
    packings = {study.packing_path(*packing) for packing in plan.packings()}
    assert set(priorities) == set(costs["path"]) | {r.path for r in plan.ramps} | packings
    for row in costs.dropna(subset=["previous"]).itertuples():
        assert priorities[row.previous] > priorities[row.path]
    # a packing ranks with the most urgent run it starts, which waits for it
    for run in plan.shear_runs:
        assert priorities[study.packing_path(run.nu, run.seed)] >= priorities[run.path]
    first_rungs = costs.loc[costs["previous"].isna(), "path"]
    longest = max(first_rungs, key=priorities.get)
    chain = costs.loc[costs["chain"] == longest]
    assert priorities[longest] == pytest.approx(chain["atom_steps"].sum() / cost.PRIORITY_UNIT)
    ramp = plan.ramps[0]
    contact = params.ContactModel.from_config(default_config["contact"])
    steps = default_config["ramp"]["time"] / contact.dt
    assert priorities[ramp.path] * cost.PRIORITY_UNIT == pytest.approx(
        steps * default_config["system"]["n_flow"], rel=1e-3
    )


@pytest.mark.slow
def test_the_workflow_gives_its_lammps_jobs_these_priorities(tmp_path):
    """Snakemake's dry run lists the priority of every packing, shear and ramp job."""
    proc = run_snakemake(tmp_path, "-n", "--cores", "2", "--configfile", str(TINY_CONFIG))
    shown = {}
    for block in proc.stdout.split("\n\n"):
        out = re.search(r"output: results/[^/]+/(\S+)/meta\.json", block)
        prio = re.search(r"priority: (\S+)", block)
        if re.search(r"^(?:local)?rule (prepare|shear|ramp):", block, re.MULTILINE) and out:
            shown[out.group(1)] = float(prio.group(1)) if prio else 0.0
    expected = cost.job_priorities(load_config(TINY_CONFIG))
    assert shown.keys() == expected.keys()
    for path, value in expected.items():
        assert shown[path] == pytest.approx(value, rel=1e-3)


def test_the_workflow_prints_the_cost_model_when_a_study_starts(tiny_study):
    """Before the first job: the whole study's core-minutes, longest chain and wall time on
    the --cores given, the same line as the cost model of the config."""
    printed = (tiny_study / TINY_STUDY_OUTPUT).read_text()
    cfg = load_config(TINY_CONFIG)
    line = cost.estimate_text(cost.run_costs(cfg), cost.default_throughput(cfg), cores=2)
    assert f"cost model, whole study: {line}" in printed, printed[:3000]
    assert printed.index("cost model") < printed.index("rule ")  # before any job


def test_the_estimate_without_a_core_count_gives_no_wall_time():
    costs = cost.run_costs(load_config(TINY_CONFIG))
    with_cores, without = cost.estimate_text(costs, cores=2), cost.estimate_text(costs, cores=None)
    assert "on 2 cores" in with_cores and "cores" not in without
    assert re.search(r"\d+ shear runs, [\d.]+ core-minutes", without)


def test_hertz_and_spheres_cost_their_measured_factor_more():
    """The default rate follows the contact law and the dimension (RELATIVE_RATE): the same
    runs cost 1/RELATIVE_RATE times the linear-spring disks' core-minutes."""
    base = load_config(TINY_CONFIG)
    assert cost.default_rate(base) == cost.DEFAULT_RATE
    costs = cost.run_costs(base)
    for law, dimension in cost.RELATIVE_RATE:
        cfg = {**base, "contact": {**base["contact"], "model": law}, "dimension": dimension}
        factor = cost.RELATIVE_RATE[(law, dimension)]
        assert cost.default_rate(cfg) == pytest.approx(cost.DEFAULT_RATE * factor)
        slower = cost.summary(costs, cost.default_rate(cfg))["core_seconds"]
        assert slower == pytest.approx(cost.summary(costs)["core_seconds"] / factor)
