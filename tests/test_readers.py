"""Dump readers: values, column order, gzip, and clear errors on bad input."""

from __future__ import annotations

import gzip
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from synthetic_runs import meta_record

from analysis.core import rundir
from analysis.dumps import dumpformat, readers
from analysis.runpass import per_run

ATOM_HEADER = "id type radius mass x y z vx vy vz omegaz"
CONTACT_HEADER = " ".join(dumpformat.CONTACT_COLUMNS)
EVERY = 10


def synthetic_frames(n_frames=4):
    """Eight atoms (2 bottom wall, 2 top wall, 4 flow) and a few contacts per frame."""
    rng = np.random.default_rng(0)
    frames = []
    for k in range(n_frames):
        atoms = np.array(
            [
                # id type radius mass x y z vx vy vz omegaz
                [1, 2, 0.5, 1.0, 0.5, 0.0, 0, 0, 0, 0, 0],
                [2, 2, 0.5, 1.0, 1.5, 0.0, 0, 0, 0, 0, 0],
                [3, 3, 0.5, 1.0, 0.5 + 0.1 * k, 3.0, 0, 1.0, 0, 0, 0],
                [4, 3, 0.5, 1.0, 1.5 + 0.1 * k, 3.0, 0, 1.0, 0, 0, 0],
                [5, 1, 0.55, 1.21, 0.45, 0.98, 0, *rng.normal(size=2), 0, rng.normal()],
                [6, 1, 0.45, 0.81, 1.4, 1.0, 0, *rng.normal(size=2), 0, rng.normal()],
                [7, 1, 0.5, 1.0, 0.5, 2.0, 0, *rng.normal(size=2), 0, rng.normal()],
                [8, 1, 0.5, 1.0, 1.5, 2.03, 0, *rng.normal(size=2), 0, rng.normal()],
            ]
        )
        contacts = np.array(
            [
                [5, 1, 0.97, 1.0, 0.1, 0.0, 1.0, 0.1, 0.0],
                [5, 6, 0.999, 0.2, 0.0, -0.2, 0.0, 0.0, 0.0],
                [7, 8, 0.99, 0.3, 0.01, 0.3, 0.0, 0.0, -0.01],
            ]
        )
        frames.append((k * EVERY, atoms, contacts))
    return frames


def _frame_text(step, kind, header, rows, order):
    count = "ATOMS" if kind == "ATOMS" else "ENTRIES"
    names = header.split()
    cols = [names[i] for i in order]
    lines = [
        f"ITEM: TIMESTEP\n{step}\n",
        f"ITEM: NUMBER OF {count}\n{len(rows)}\n",
        "ITEM: BOX BOUNDS pp ff pp\n0 2\n-1 4\n-0.5 0.5\n",
        f"ITEM: {kind} {' '.join(cols)}\n",
    ]
    lines += [
        " ".join(
            repr(float(v)) if names[i] not in ("id", "type", "id1", "id2") else str(int(v))
            for i, v in zip(order, row[order])
        )
        + " \n"
        for row in rows
    ]
    return "".join(lines)


def write_run(run_dir: Path, frames, atom_order=None, contact_order=None, gz=True) -> Path:
    """Write a synthetic run directory (meta.json + both dumps)."""
    run_dir.mkdir(parents=True, exist_ok=True)
    atom_order = np.arange(11) if atom_order is None else np.asarray(atom_order)
    contact_order = np.arange(9) if contact_order is None else np.asarray(contact_order)
    opener = gzip.open if gz else open
    names = {
        "atoms": "atoms.dump.gz" if gz else "atoms.dump",
        "contacts": "contacts.dump.gz" if gz else "contacts.dump",
    }
    with (
        opener(run_dir / names["atoms"], "wt") as fa,
        opener(run_dir / names["contacts"], "wt") as fc,
    ):
        for step, atoms, contacts in frames:
            fa.write(_frame_text(step, "ATOMS", ATOM_HEADER, atoms, atom_order))
            fc.write(_frame_text(step, "ENTRIES", CONTACT_HEADER, contacts, contact_order))
    meta = {
        "protocol": "steady",
        "k_n": 100.0,
        "d_wall": 1.0,
        "L_x": 2.0,
        "H": 2.0,
        "H_end": 2.0,
        "nu": 0.5,
        "v_wall": 1.0,
        "vy_wall": 0.0,
        "dt": 0.01,
        "sample_every": EVERY,
        "n_frames": len(frames),
        "strain": 0.15,
        "seed": 1,
        "n_flow": 9,
        "files": names,
    }
    rundir.write_meta(run_dir, meta_record(**meta))  # checked, as the stages write it
    return run_dir


@pytest.fixture
def synthetic_run(tmp_path):
    return write_run(tmp_path / "run", synthetic_frames())


def test_values_round_trip(synthetic_run):
    frames = synthetic_frames()
    got = list(readers.iter_run_frames(synthetic_run))
    assert len(got) == len(frames)
    for (step, atoms, contacts), (af, cf) in zip(frames, got):
        assert af.timestep == cf.timestep == step
        for i, c in enumerate(ATOM_HEADER.split()):
            if c in dumpformat.ATOM_COLUMNS:
                np.testing.assert_array_equal(getattr(af, c), atoms[:, i])
        np.testing.assert_array_equal(cf.dist, contacts[:, 2])
        np.testing.assert_array_equal(cf.id2, contacts[:, 1].astype(int))
        assert af.L_x == 2.0


@pytest.mark.parametrize("backend", ["numpy", "mdanalysis"])
def test_reordered_columns_and_plain_text_give_identical_frames(tmp_path, backend):
    frames = synthetic_frames()
    ref = list(readers.iter_run_frames(write_run(tmp_path / "a", frames), backend))
    perm = write_run(
        tmp_path / "b",
        frames,
        atom_order=[5, 0, 9, 1, 4, 10, 3, 2, 8, 6, 7],
        contact_order=[4, 8, 2, 0, 6, 3, 5, 1, 7],
        gz=False,
    )
    for (a1, c1), (a2, c2) in zip(ref, readers.iter_run_frames(perm, backend)):
        for c in dumpformat.ATOM_COLUMNS:
            np.testing.assert_array_equal(getattr(a1, c), getattr(a2, c))
        for c in dumpformat.CONTACT_COLUMNS:
            np.testing.assert_array_equal(getattr(c1, c), getattr(c2, c))


def test_mdanalysis_backend_matches_numpy_in_float64(synthetic_run):
    for (a1, _), (a2, _) in zip(
        readers.iter_run_frames(synthetic_run, "numpy"),
        readers.iter_run_frames(synthetic_run, "mdanalysis"),
    ):
        for c in dumpformat.ATOM_COLUMNS:
            assert getattr(a2, c).dtype == getattr(a1, c).dtype
            np.testing.assert_array_equal(getattr(a1, c), getattr(a2, c))


def test_unsorted_atoms_are_sorted_by_id(tmp_path):
    frames = [(s, a[::-1], c) for s, a, c in synthetic_frames()]
    af, _ = next(readers.iter_run_frames(write_run(tmp_path / "r", frames)))
    np.testing.assert_array_equal(af.id, np.arange(1, 9))
    assert af.radius[4] == 0.55


def test_missing_column_is_an_error(tmp_path):
    run = write_run(tmp_path / "r", synthetic_frames())
    path = run / "atoms.dump.gz"
    text = gzip.open(path, "rt").read().replace(" omegaz", " omegax")
    with gzip.open(path, "wt") as fh:
        fh.write(text)
    with pytest.raises(
        dumpformat.DumpError, match=r"atoms\.dump\.gz: timestep 0: column\(s\) \['omegaz'\] missing"
    ):
        list(readers.iter_atom_frames(path))
    with pytest.raises(dumpformat.DumpError, match="omegaz"):
        list(readers.iter_atom_frames(path, "mdanalysis"))


@pytest.mark.parametrize("backend", ["numpy", "mdanalysis"])
def test_truncated_gzip_names_file_and_last_good_timestep(tmp_path, backend):
    run = write_run(tmp_path / "r", synthetic_frames(20))
    path = run / "atoms.dump.gz"
    data = path.read_bytes()
    path.write_bytes(data[: int(0.6 * len(data))])
    with pytest.raises(dumpformat.DumpError, match=r"atoms\.dump\.gz.*(truncated|timestep)"):
        list(readers.iter_run_frames(run, backend))


def test_frame_cut_short_in_plain_text(tmp_path):
    run = write_run(tmp_path / "r", synthetic_frames(), gz=False)
    path = run / "contacts.dump"
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:-1]))  # last frame loses its last row
    with pytest.raises(
        dumpformat.DumpError, match=r"contacts\.dump: timestep 30: file ends after 2 of 3 rows"
    ):
        list(readers.iter_contact_frames(path))


def test_row_with_a_missing_value_names_its_timestep(tmp_path):
    run = write_run(tmp_path / "r", synthetic_frames(), gz=False)
    path = run / "atoms.dump"
    lines = path.read_text().splitlines(keepends=True)
    k = [i for i, ln in enumerate(lines) if ln.startswith("ITEM: TIMESTEP")][2] + 12
    lines[k] = " ".join(lines[k].split()[:-1]) + "\n"  # a row of frame 2 loses omegaz
    path.write_text("".join(lines))
    with pytest.raises(dumpformat.DumpError, match=r"atoms\.dump: timestep 20: a row has missing"):
        list(readers.iter_atom_frames(path))


def test_missing_frame_is_detected(tmp_path):
    frames = synthetic_frames(5)
    run = write_run(tmp_path / "r", frames[:2] + frames[3:])
    rundir.write_meta(run, rundir.read_meta(run) | {"n_frames": 5})
    with pytest.raises(dumpformat.DumpError, match=r"frame 2 is timestep 30, expected 20.*missing"):
        list(readers.iter_run_frames(run))


def test_fewer_frames_than_meta_announces(tmp_path):
    run = write_run(tmp_path / "r", synthetic_frames(3))
    rundir.write_meta(run, rundir.read_meta(run) | {"n_frames": 4})
    with pytest.raises(dumpformat.DumpError, match="3 frames, meta.json announces n_frames=4"):
        list(readers.iter_run_frames(run))


def test_mismatched_timesteps_between_dumps(tmp_path):
    frames = synthetic_frames()
    run = write_run(tmp_path / "r", frames)
    other = write_run(tmp_path / "o", [(s + (5 if s == 20 else 0), a, c) for s, a, c in frames])
    shutil.copy(other / "contacts.dump.gz", run / "contacts.dump.gz")
    with pytest.raises(
        dumpformat.DumpError, match=r"contacts\.dump\.gz: frame 2 is timestep 25 but .*timestep 20"
    ):
        list(readers.iter_run_frames(run))


def test_one_dump_shorter_than_the_other(tmp_path):
    frames = synthetic_frames()
    run = write_run(tmp_path / "r", frames)
    shutil.copy(
        write_run(tmp_path / "o", frames[:3]) / "contacts.dump.gz", run / "contacts.dump.gz"
    )
    with pytest.raises(dumpformat.DumpError, match=r"contacts\.dump\.gz: ends before timestep 30"):
        list(readers.iter_run_frames(run))


def test_contact_id_not_an_atom(tmp_path):
    frames = synthetic_frames()
    frames[1][2][1, 1] = 99
    run = write_run(tmp_path / "r", frames)
    with pytest.raises(
        dumpformat.DumpError, match=r"contacts\.dump\.gz: timestep 10: contact id\(s\) \[99\]"
    ):
        list(readers.iter_run_frames(run))


# --------------------------------------------------------------------------
# the real LAMMPS dump
# --------------------------------------------------------------------------
def _permute_dump(src: Path, dst: Path, kind: str, order) -> None:
    """Rewrite a real dump with its columns permuted (values untouched, as text)."""
    header_re = re.compile(rf"^ITEM: {kind} (.*)$")
    with gzip.open(src, "rt") as fin, gzip.open(dst, "wt") as fout:
        in_rows = 0
        for line in fin:
            m = header_re.match(line.rstrip("\n"))
            if m:
                cols = m.group(1).split()
                fout.write(f"ITEM: {kind} " + " ".join(cols[i] for i in order) + "\n")
                in_rows = 1
            elif line.startswith("ITEM:"):
                in_rows = 0
                fout.write(line)
            elif in_rows:
                f = line.split()
                fout.write(" ".join(f[i] for i in order) + "\n")
            else:
                fout.write(line)


def test_real_dump_with_columns_reordered_gives_identical_tables(
    sheared_run, tiny_config, tmp_path
):
    run = tmp_path / "permuted"
    shutil.copytree(sheared_run, run)
    _permute_dump(
        sheared_run / "atoms.dump.gz",
        run / "atoms.dump.gz",
        "ATOMS",
        [10, 4, 5, 0, 1, 2, 3, 6, 7, 8, 9],
    )
    _permute_dump(
        sheared_run / "contacts.dump.gz",
        run / "contacts.dump.gz",
        "ENTRIES",
        [2, 1, 8, 4, 0, 6, 3, 7, 5],
    )
    ref_cells, ref_sys = per_run.analyze_run(sheared_run, tiny_config["analysis"])
    cells, sys_ = per_run.analyze_run(run, tiny_config["analysis"])
    assert cells.equals(ref_cells)
    assert sys_.equals(ref_sys)
