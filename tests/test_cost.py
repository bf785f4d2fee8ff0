"""The cost model's schedule: chains of ladder rungs on a few cores, serial or on 2 ranks."""

from __future__ import annotations

import pandas as pd
import pytest

from simulation import cost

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
