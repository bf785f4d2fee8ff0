"""The benchmark's own machinery: LAMMPS log parsing, the scaling model, the analysis timing,
publishing blocks."""

from __future__ import annotations

import importlib.util
import json
import sys

import pytest
from conftest import REPO_ROOT, TINY_CONFIG

sys.path.insert(0, str(REPO_ROOT / "benchmarks"))
parallel = pytest.importorskip("parallel")
measure = pytest.importorskip("measure")
publish = pytest.importorskip("publish")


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
    doc = tmp_path / "perf.md"
    doc.write_text(
        "# notes\n<!-- begin generated: parallel -->\nold\n<!-- end generated: parallel -->\nkept\n"
    )
    publish.publish(doc, {"parallel": ["new 1", "new 2"]})
    assert doc.read_text() == (
        "# notes\n<!-- begin generated: parallel -->\nnew 1\nnew 2\n"
        "<!-- end generated: parallel -->\nkept\n"
    )
    with pytest.raises(SystemExit, match="analysis"):
        publish.publish(doc, {"analysis": ["x"]})


def test_a_busy_machine_is_not_published(tmp_path, monkeypatch, capsys):
    """Load above --max-load before the start: a warning, and the page stays as it was."""
    bench = _benchmark()
    doc = tmp_path / "perf.md"
    doc.write_text("<!-- begin generated: scheduling -->\n<!-- end generated: scheduling -->\n")
    monkeypatch.setattr(bench.tempfile, "tempdir", str(tmp_path))  # its scratch runs
    monkeypatch.setattr(bench.os, "getloadavg", lambda: (3.0, 2.0, 1.0))
    fake = {"cores1_s": 2.0, "cores2_s": 1.0, "speedup": 2.0}
    monkeypatch.setattr(bench.measure, "snakemake_cores", lambda work: fake)
    bench.main(["--sections", "scheduling", "--out", str(doc)])
    out = capsys.readouterr().out
    assert "WARNING" in out and "not published" in out
    assert "speedup" not in doc.read_text()
    monkeypatch.setattr(bench.os, "getloadavg", lambda: (0.1, 0.1, 0.1))
    bench.main(["--sections", "scheduling", "--out", str(doc)])
    text = doc.read_text()
    assert "speedup 2.00" in text and "load average 0.10 before" in text
    assert "busy" not in text


def test_a_busy_machine_published_on_request_says_so(tmp_path, monkeypatch):
    """With --max-load raised above the load, the block is written and its header says busy."""
    bench = _benchmark()
    doc = tmp_path / "perf.md"
    doc.write_text("<!-- begin generated: scheduling -->\n<!-- end generated: scheduling -->\n")
    monkeypatch.setattr(bench.tempfile, "tempdir", str(tmp_path))
    monkeypatch.setattr(bench.os, "getloadavg", lambda: (1.5, 1.0, 1.0))
    fake = {"cores1_s": 2.0, "cores2_s": 1.0, "speedup": 2.0}
    monkeypatch.setattr(bench.measure, "snakemake_cores", lambda work: fake)
    bench.main(["--sections", "scheduling", "--max-load", "2", "--out", str(doc)])
    text = doc.read_text()
    assert "speedup 2.00" in text
    assert f"The machine was busy (1-min load average above {bench.MAX_LOAD}" in text


def test_loop_seconds_add_every_run_of_the_log(tmp_path):
    (tmp_path / "log.lammps").write_text(
        "Loop time of 1e-06 on 1 procs for 0 steps with 232 atoms\n"
        "Loop time of 8.5 on 1 procs for 4545 steps with 232 atoms\n"
    )
    assert measure.loop_seconds(tmp_path) == pytest.approx(8.5 + 1e-6)


def _comparison(before: bool) -> dict:
    after = {"seconds": 1.0, "steps": {"analyze": 0.6, "snapshot": 0.4}}
    after.update(atom_passes=1, contact_passes=1, frames_read=101, share=0.01)
    row = {"config": "paper.yaml", "protocol": "steady", "n_flow": 2000, "nu": 0.86}
    row.update(v_wall=1.0, seed=1, frames=101, loop_s=100.0, after=after)
    if before:
        row["before"] = {**after, "seconds": 3.0, "atom_passes": 3, "contact_passes": 3}
        row.update(speedup=3.0, speedup_all=[2.5, 3.0, 3.5])
    return {"workflow": [row], "baseline": "abc1234", "repeats": 3}


def test_the_analysis_block_compares_with_the_baseline():
    lines = publish.report_workflow(_comparison(before=True))
    table = [line for line in lines if line.startswith("| `config/paper.yaml`")]
    assert table == [
        "| `config/paper.yaml` steady, 2000 disks, nu = 0.86, v = 1, seed 1 | 101 | 100.0 | 3.00 "
        "| 1.00 | 3.00x (2.50-3.50) | 3 (101 frames) | 1 (101 frames) | 1.0 % | 1.0 % |"
    ]
    assert "`abc1234`" in lines[0] and "median of 3 interleaved rounds" in lines[0]
    alone = publish.report_workflow(_comparison(before=False))
    assert "before" not in alone[2] and "abc1234" not in alone[0]


def test_the_workflow_analysis_reads_each_dump_once(sheared_run, tmp_path, monkeypatch):
    """The timed child of the analysis section: one pass over each dump, every result written
    into a copy of the run (the run itself is left as it was)."""
    files = sorted(p.name for p in sheared_run.iterdir())
    monkeypatch.setattr(measure, "study_config", lambda run_dir: str(TINY_CONFIG))
    (row,) = measure.compare_analysis(tmp_path, [sheared_run], None, 1)
    after = row["after"]
    assert (after["atom_passes"], after["contact_passes"]) == (1, 1)
    assert after["frames_read"] == row["frames"] and "before" not in row
    assert after["share"] == pytest.approx(after["seconds"] / measure.loop_seconds(sheared_run))
    assert sorted(p.name for p in sheared_run.iterdir()) == files
    assert (tmp_path / "out_0_after" / "snapshot.png").stat().st_size > 0


def test_a_workflow_run_names_its_config_by_its_study(sheared_run, tmp_path):
    meta = json.loads((sheared_run / "meta.json").read_text())
    meta["packing"] = "results/paper/prepare/nu~0.86/seed~1"
    (tmp_path / "meta.json").write_text(json.dumps(meta))
    assert measure.study_config(tmp_path) == "paper.yaml"
