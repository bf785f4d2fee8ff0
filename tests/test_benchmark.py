"""The benchmark's own machinery: LAMMPS log parsing, the scaling model, publishing blocks."""

from __future__ import annotations

import importlib.util
import sys

import pytest
from conftest import REPO_ROOT

sys.path.insert(0, str(REPO_ROOT / "benchmarks"))
parallel = pytest.importorskip("parallel")


def _benchmark():
    spec = importlib.util.spec_from_file_location(
        "benchmark", REPO_ROOT / "benchmarks/benchmark.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_template_grid_is_read_from_the_template():
    assert parallel.TEMPLATE_GRID.split()[0] == "processors"
    assert parallel.TEMPLATE_GRID in (REPO_ROOT / "lammps_inputs/in.shear.lmp").read_text()


@pytest.mark.parametrize("ranks", [1, 2])
def test_bare_run_log_gives_loop_comm_and_counts(tiny_config, prepared_packing, tmp_path, ranks):
    if ranks > 1:
        try:
            parallel.resolve_executable("mpirun")
        except FileNotFoundError:
            pytest.skip("no mpirun (the MPI tests say how to get one)")
    stats = parallel.bare_run(
        tmp_path, tiny_config, prepared_packing, 300, ranks, before=parallel.TEMPLATE_GRID
    )
    assert (stats["procs"], stats["steps"]) == (ranks, 300)
    assert 0 <= stats["comm_pct"] <= 100 and stats["loop_s"] > 0
    assert stats["nlocal"]["ave"] * ranks == stats["atoms"]
    assert stats["nlocal"]["max"] <= 1.3 * stats["nlocal"]["min"]
    assert stats["ghost_cutoff"] > 1.0


def test_side_by_side_runs_two_copies_at_once(tiny_config, prepared_packing, tmp_path):
    stats = parallel.side_by_side(
        tmp_path, tiny_config, prepared_packing, 300, parallel.TEMPLATE_GRID
    )
    logs = [parallel.parse_log((tmp_path / n / "log.lammps").read_text()) for n in "ab"]
    assert [log["procs"] for log in logs] == [1, 1]
    assert stats["loop_s"] == pytest.approx((logs[0]["loop_s"] + logs[1]["loop_s"]) / 2)


def test_strong_scaling_model():
    """Calibrated on the 2-rank run; slabs thinner than the ghost cutoff are not estimated."""
    # 2 ranks at 1.6x, a sixth of the 2-rank loop in Comm
    mpi2 = {"loop_s_speedup": 1.6, "comm_pct": 100 / 6, "ghost_cutoff": 1.3}
    est = dict((p, s) for p, s, _ in parallel.strong_scaling(mpi2, 20.0, (2, 4, 32)))
    assert est[2] == pytest.approx(1.6)  # the measured speedup
    # 4 ranks: the computation (5/6 of the 2-rank loop) halves, the communication stays
    assert est[4] == pytest.approx(1.6 / (5 / 12 + 1 / 6))
    assert est[32] is None  # 20 / 32 < 1.3


def test_interleaved_rounds_rotate_and_pair_the_ratios():
    """Each round runs every variant once, in rotated order; a speedup pairs the same round."""
    calls = []
    # round r: the machine runs at speed 1/(r + 1); the variant is always 2x the reference
    loops = {"ref": [4.0, 8.0, 12.0], "fast": [2.0, 4.0, 6.0]}

    def run(label):
        def once():
            calls.append(label)
            loop = loops[label][sum(c == label for c in calls) - 1]
            return {"loop_s": loop, "steps": 10, "atoms": 5}

        return once

    out = parallel.interleaved(3, {"ref": run("ref"), "fast": run("fast")})
    assert calls == ["ref", "fast", "fast", "ref", "ref", "fast"]
    assert out["fast"]["loop_s_speedup_all"] == [2.0, 2.0, 2.0]
    assert out["fast"]["loop_s_speedup"] == 2.0
    assert out["fast"]["loop_s"] == 4.0 and out["ref"]["loop_s_all"] == [4.0, 8.0, 12.0]
    assert out["fast"]["loop_s_best_speedup"] == 4.0 / 2.0
    assert out["fast"]["atom_steps_per_s"] == pytest.approx(10 * 5 / 4.0)


def test_publish_replaces_only_its_block(tmp_path):
    bench = _benchmark()
    doc = tmp_path / "perf.md"
    doc.write_text(
        "# notes\n<!-- begin generated: parallel -->\nold\n<!-- end generated: parallel -->\nkept\n"
    )
    bench.publish(doc, {"parallel": ["new 1", "new 2"]})
    assert doc.read_text() == (
        "# notes\n<!-- begin generated: parallel -->\nnew 1\nnew 2\n"
        "<!-- end generated: parallel -->\nkept\n"
    )
    with pytest.raises(SystemExit, match="analysis"):
        bench.publish(doc, {"analysis": ["x"]})


def test_a_busy_machine_is_not_published(tmp_path, monkeypatch, capsys):
    """Load above --max-load before the start: a warning, and the page stays as it was."""
    bench = _benchmark()
    doc = tmp_path / "perf.md"
    doc.write_text("<!-- begin generated: scheduling -->\n<!-- end generated: scheduling -->\n")
    monkeypatch.setattr(bench.tempfile, "tempdir", str(tmp_path))  # its scratch runs
    monkeypatch.setattr(bench.os, "getloadavg", lambda: (3.0, 2.0, 1.0))
    fake = {"cores1_s": 2.0, "cores2_s": 1.0, "speedup": 2.0}
    monkeypatch.setattr(bench, "snakemake_cores", lambda work: fake)
    bench.main(["--sections", "scheduling", "--out", str(doc)])
    out = capsys.readouterr().out
    assert "WARNING" in out and "not published" in out
    assert "speedup" not in doc.read_text()
    monkeypatch.setattr(bench.os, "getloadavg", lambda: (0.1, 0.1, 0.1))
    bench.main(["--sections", "scheduling", "--out", str(doc)])
    text = doc.read_text()
    assert "speedup 2.00" in text and "load average 0.10 before" in text
