"""A real LAMMPS shear run analysed end to end, plus table I/O and window logic."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis.core import rundir, tables
from analysis.core.runmeta import RunMeta
from analysis.dumps import blocks, readers
from analysis.frame import contacts
from analysis.runpass import per_run, stream, summary

CELL_COLUMNS = [
    "window",
    "t_start",
    "t_end",
    "strain",
    "nu",
    "cell",
    "x_bin",
    "y_lo",
    "y_hi",
    "n_particles",
    "n_c",
    "x_mean",
    "T_k",
    "E_e",
    "E_e_mean",
    "T_e",
    "T_g",
    "E_kin",
    "U",
    "E_kin_comoving",
    "U_lab",
    "dU2_lab",
    "U_comoving",
    "dU2_comoving",
    "U_system",
    "dU2_system",
]
SYSTEM_ID = ["protocol", "nu", "v_wall", "seed", "strain", "n_windows"]


@pytest.fixture(scope="module")
def analysed(sheared_run, tiny_config):
    return per_run.analyze_run(sheared_run, tiny_config["analysis"])


def test_compressions_cross_checked_on_the_real_run(sheared_run):
    meta = rundir.read_meta(sheared_run)
    for af, cf in readers.iter_run_frames(sheared_run):
        assert contacts.check_compressions(af, cf, meta["L_x"]).ok(atol=1e-12)


def test_real_run_tables_are_sane(analysed, sheared_run, tiny_config):
    cells_df, system_df = analysed
    meta = rundir.read_meta(sheared_run)
    assert set(CELL_COLUMNS) <= set(cells_df.columns)
    full = cells_df[cells_df["n_particles"] > 0]
    assert (full["T_k"] > 0).all() and (full["E_e"] > 0).all() and (full["T_e"] >= 0).all()
    np.testing.assert_allclose(full["E_e"], full["T_e"] + full["E_e_mean"], rtol=1e-9)
    np.testing.assert_allclose(full["T_g"], full["T_k"] + full["T_e"], rtol=1e-12)
    np.testing.assert_allclose(full["U"], full["E_kin"] + full["E_e_mean"], rtol=1e-12)
    # every flow disk is in exactly one cell in every frame
    np.testing.assert_allclose(cells_df.groupby("window")["n_particles"].sum(), meta["n_flow"])
    n_y = max(1, round(meta["H"] / tiny_config["analysis"]["cell_width"]))
    assert cells_df["cell"].nunique() == n_y
    np.testing.assert_allclose(
        cells_df.groupby("window")["y_hi"].max(), cells_df.groupby("window")["H"].first()
    )
    assert (cells_df["t_end"] > cells_df["t_start"]).all()
    row = system_df.iloc[0]
    assert set(SYSTEM_ID) <= set(system_df.columns)
    for q in summary.SYSTEM_QUANTITIES:
        assert q + "_err" in system_df.columns
    assert 1.0 <= row["n_c"] <= 6.0
    assert row["T_k"] > 0 and row["E_e"] > 0 and row["T_e"] >= 0
    assert row["E_e"] == pytest.approx(row["T_e"] + row["E_e_mean"], rel=1e-9)
    assert row["protocol"] == "steady" and row["v_wall"] == 1.0 and row["nu"] == pytest.approx(0.82)
    assert row["nu_measured"] == pytest.approx(meta["nu"], rel=1e-6)
    assert 0 < row["strain_analysed"] < row["strain"]


def test_system_timeseries_matches_system_row(analysed):
    cells_df, system_df = analysed
    all_windows = summary.system_timeseries(cells_df)
    # cells.csv keeps the transient windows (flagged); the system row averages the others
    assert all_windows["transient"].tolist() == [True] + [False] * (len(all_windows) - 1)
    ts = all_windows[~all_windows["transient"]]
    assert len(ts) == system_df["n_windows"].iloc[0]
    for q in ("T_k", "E_e", "U", "dU2_comoving", "dU2_system", "U_system"):
        assert ts[q].mean() == pytest.approx(system_df[q].iloc[0], rel=1e-12)
    # the default du2 definition is the co-moving one, paired with its own U for c_v
    row = system_df.iloc[0]
    assert row["du2"] == "comoving"
    assert (row["dU2"], row["U_cv"]) == (row["dU2_comoving"], row["U_comoving"])
    # particle weighting by hand for window 0
    w0 = cells_df[cells_df["window"] == 0]
    assert all_windows["T_e"].iloc[0] == pytest.approx(
        np.average(w0["T_e"], weights=w0["n_particles"])
    )


def test_mdanalysis_backend_gives_identical_tables(analysed, sheared_run, tiny_config):
    cells_df, system_df = per_run.analyze_run(
        sheared_run, tiny_config["analysis"], backend="mdanalysis"
    )
    pd.testing.assert_frame_equal(cells_df, analysed[0])
    pd.testing.assert_frame_equal(system_df, analysed[1])


@pytest.fixture(scope="module")
def one_pass(sheared_run, tiny_config):
    """Every per-run result of the workflow's one pass, and how often each dump was opened."""
    opened = []
    original = blocks.open_dump

    def counting(path):
        opened.append(Path(path).name)
        return original(path)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(blocks, "open_dump", counting)
        results = per_run.analyze(sheared_run, tiny_config["analysis"])
    return results, opened


def test_one_pass_reads_each_dump_once(one_pass):
    _, opened = one_pass
    assert sorted(opened) == sorted([rundir.ATOMS_DUMP, rundir.CONTACTS_DUMP])


def test_one_pass_tables_equal_the_cell_table_alone(one_pass, analysed):
    """The observers do not disturb each other: the cell table and system row of the full
    pass are those of a pass with the cell table alone, to the last digit."""
    results, _ = one_pass
    pd.testing.assert_frame_equal(results["cells"], analysed[0], check_exact=True)
    pd.testing.assert_frame_equal(results["system"], analysed[1], check_exact=True)


def test_one_pass_writes_every_result_atomically(one_pass, tmp_path):
    results, _ = one_pass
    paths = per_run.write_results(results, tmp_path)
    # the files every observer declares; einstein.csv belongs to colour-field runs only
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == sorted(per_run.output_files("steady").values())
    assert rundir.EINSTEIN_TABLE not in written
    assert rundir.EINSTEIN_TABLE in per_run.output_files("response").values()
    pd.testing.assert_frame_equal(
        tables.read_table(paths["histograms"]), results["histograms"], check_exact=True
    )


def test_distribution_means_equal_table_values(one_pass, analysed, sheared_run, tiny_config):
    """Mean fluctuating kinetic energy per disk is T_k (beta = 1/2); mean e_el is E_e."""
    results, _ = one_pass
    hist, mom = results["histograms"], results["moments"]
    mom = mom.set_index("quantity")
    sys_row = analysed[1].iloc[0]
    assert mom.loc["e_kin", "mean"] == pytest.approx(sys_row["T_k"], rel=1e-9)
    assert mom.loc["e_el", "mean"] == pytest.approx(sys_row["E_e"], rel=1e-9)
    n = mom.loc["e_kin", "n"]
    assert (
        n
        == sys_row["n_windows"]
        * tiny_config["analysis"]["window_frames"]
        * rundir.read_meta(sheared_run)["n_flow"]
    )
    kin = hist[hist["quantity"] == "e_kin"]
    assert kin["count"].sum() + mom.loc["e_kin", "underflow"] + mom.loc["e_kin", "overflow"] == n
    assert np.isfinite(mom["excess_kurtosis"]).all()


def test_write_read_round_trip_is_exact_and_atomic(analysed, tmp_path):
    cells_df, system_df = analysed
    path = tmp_path / "out" / "cells.csv"
    tables.write_table(cells_df, path)
    pd.testing.assert_frame_equal(tables.read_table(path), cells_df, check_exact=True)
    assert [p.name for p in path.parent.iterdir()] == ["cells.csv"]  # no temporary left

    class Boom(pd.DataFrame):
        def to_csv(self, *a, **k):
            raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        tables.write_table(Boom(system_df), tmp_path / "out" / "system.csv")
    assert [p.name for p in path.parent.iterdir()] == ["cells.csv"]


def test_ramp_keeps_all_frames_and_cells_from_smallest_gap(sheared_run):
    meta = RunMeta.read(sheared_run).replace(protocol="ramp", n_frames=12, H=20.0, H_end=12.2)
    cfg = {"cell_width": 2.0, "window_frames": 3, "transient_fraction": 0.25, "x_bins": 2}
    assert meta.layout(cfg).analysed[0].start == 0
    grid = meta.layout(cfg).grid
    assert (grid.n_y, grid.n_x) == (6, 2)
    steady = meta.replace(protocol="steady")
    assert steady.layout(cfg).n_transient == 1
    assert steady.layout(cfg).analysed[0].start == 3


def test_run_meta_names_a_missing_key(sheared_run, tmp_path):
    raw = rundir.read_meta(sheared_run)
    del raw["k_n"]
    with pytest.raises(ValueError, match=r"meta.json: no key 'k_n'"):
        RunMeta.from_dict(raw, tmp_path)
    with pytest.raises(ValueError, match="not a shear run"):
        RunMeta.from_dict(dict(raw, protocol="prepare"), tmp_path)


def test_run_pass_skips_transient_windows_unless_asked(sheared_run, tiny_config):
    """An observer of the analysed windows alone gets exactly those (and no transient frame is
    sampled when no observer wants one)."""

    class Seen:
        def __init__(self, transient):
            self.transient, self.seen = transient, []
            self.name = f"seen_{transient}"

        def observe(self, window):
            self.seen.append(window.index)

        def result(self):
            return self.seen

    layout = RunMeta.read(sheared_run).layout(tiny_config["analysis"])
    every = list(range(len(layout.windows)))
    assert stream.run_pass(layout, [Seen(False)]) == {"seen_False": every[layout.n_transient :]}
    assert stream.run_pass(layout, [Seen(True), Seen(False)]) == {
        "seen_True": every,
        "seen_False": every[layout.n_transient :],
    }
    with pytest.raises(ValueError, match="distinct names"):
        stream.run_pass(layout, [Seen(True), Seen(True)])


def test_written_tables_honour_the_umask(tmp_path):
    """Results are readable by the group on a shared cluster: no private temporary-file modes."""
    import os
    import stat

    old = os.umask(0o022)
    try:
        tables.write_table(pd.DataFrame({"a": [1]}), tmp_path / "t.csv")
        rundir.write_json(tmp_path / "m.json", {"a": 1})
    finally:
        os.umask(old)
    for name in ("t.csv", "m.json"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == 0o644
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.json", "t.csv"]  # no leftovers
