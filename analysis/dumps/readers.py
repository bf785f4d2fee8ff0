"""Streaming readers of the LAMMPS dumps a shear run writes: per-atom and per-contact frames,
and a run's frames paired.

The files and their columns are described in :mod:`analysis.dumps.dumpformat`; the text
is scanned by :mod:`analysis.dumps.blocks`.

Both are read one frame at a time, so memory does not depend on the run
length, and columns are found by *name* (a dump with its columns in another
order gives identical results; a missing column is an error).  Units are
LAMMPS ``lj`` with ``d_m = 1``, mean-disk mass 1, time ``tau``.

Two per-atom back ends give identical numbers:

``"numpy"`` (default)
    A plain-text parser (pandas' C parser on the rows of several frames at a
    time), several times faster than the MDAnalysis reader (docs/analysis.md).
``"mdanalysis"``
    :class:`MDAnalysis.coordinates.LAMMPS.DumpReader`.  Its ``ts.positions``
    and ``ts.velocities`` are float32 and shifted to the box origin; 17-digit
    positions lose the overlaps (``x ~ 1e-6 d_m`` and below) in float32, so
    every column is taken from ``ts.data`` through ``additional_columns``,
    which MDAnalysis fills in float64 from the raw text.

Every inconsistency raises :class:`DumpError` naming the file and the
timestep (frame) where it was found: a truncated or corrupt gzip stream, a
frame cut short, a timestep out of sequence or missing, atom and contact
timesteps that do not match, contact ids that are not atoms.
"""

from __future__ import annotations

import itertools
import zlib
from pathlib import Path
from typing import Iterator

import numpy as np

from ..core.runmeta import RunMeta
from .blocks import (
    HEADER_LINES,
    box_and_tilt,
    column_index,
    iter_dump_blocks,
    open_dump,
    position_after,
)
from .dumpformat import (
    ATOM_COLUMNS,
    ATOM_COLUMNS_3D,
    CONTACT_COLUMNS,
    CONTACT_COLUMNS_3D,
    CONTACT_FLOAT_COLUMNS,
    MARK_3D,
    TRACER_COLUMNS,
    AtomFrame,
    ContactFrame,
    DumpError,
)


# --------------------------------------------------------------------------
# per-atom frames
# --------------------------------------------------------------------------
def _atom_frame(path, step, box, cols, table, tilt: float = 0.0) -> AtomFrame:
    get = {c: table[:, cols[c]] for c in ATOM_COLUMNS}
    ids = get["id"].astype(np.int64)
    order = np.argsort(ids, kind="stable")
    if np.any(np.diff(ids[order]) == 0):
        raise DumpError(f"{path}: timestep {step}: duplicate atom ids")
    tracer = {
        name: table[order, cols[c]].astype(np.int64)
        for name, c in zip(("iy", "colour"), TRACER_COLUMNS)
        if c in cols
    }
    three_d = {
        c: np.ascontiguousarray(table[order, cols[c]])
        for c in _required_set(path, step, cols, ATOM_COLUMNS_3D, MARK_3D)
    }
    return AtomFrame(
        timestep=step,
        box=box,
        id=ids[order],
        type=get["type"][order].astype(np.int64),
        **{c: np.ascontiguousarray(get[c][order]) for c in ATOM_COLUMNS[2:]},
        tilt=tilt,
        **tracer,
        **three_d,
    )


def _required_set(path, step, cols, group, mark) -> tuple[str, ...]:
    """The columns of ``group`` if the dump has the column ``mark`` (then it must have all of
    them), else none: a 3D dump is recognised by ``mark`` and read whole."""
    if mark not in cols:
        return ()
    missing = [c for c in group if c not in cols]
    if missing:
        raise DumpError(
            f"{path}: timestep {step}: a 3D dump (it has {mark!r}) lacks the column(s) {missing}"
        )
    return group


def iter_atom_frames(path: str | Path, backend: str = "numpy") -> Iterator[AtomFrame]:
    """Stream the frames of a per-atom dump.

    Parameters
    ----------
    path : path
        ``dump custom`` file (gzip or plain) with at least the columns
        :data:`ATOM_COLUMNS`, in any order.
    backend : {"numpy", "mdanalysis"}
        Parser; both give identical float64 values.

    Yields
    ------
    AtomFrame
        Rows sorted by atom id.

    Raises
    ------
    DumpError
        Truncated or corrupt file, missing column, changing atom count.
    """
    if backend == "numpy":
        optional = TRACER_COLUMNS + ATOM_COLUMNS_3D
        for step, box, cols, table in iter_dump_blocks(path, "ATOMS", ATOM_COLUMNS, optional):
            edges, tilt = box_and_tilt(box)
            yield _atom_frame(path, step, edges, cols, table, tilt)
    elif backend == "mdanalysis":
        yield from _iter_atom_frames_mda(path)
    else:
        raise ValueError(f"backend must be 'numpy' or 'mdanalysis', got {backend!r}")


def _iter_atom_frames_mda(path: str | Path) -> Iterator[AtomFrame]:
    from MDAnalysis.coordinates.LAMMPS import DumpReader

    last = None
    path = str(path)
    with open_dump(path) as fh:  # MDAnalysis warns and skips absent columns; we refuse
        for _ in range(HEADER_LINES - 1):
            fh.readline()
        first = column_index(
            path, "first", fh.readline().decode(), "ATOMS", ATOM_COLUMNS, ATOM_COLUMNS_3D
        )
    columns = ATOM_COLUMNS + _required_set(path, "first", first, ATOM_COLUMNS_3D, MARK_3D)
    try:
        # dt=1 only silences MDAnalysis's "no dt" warning: times come from timesteps
        reader = DumpReader(path, additional_columns=list(columns), dt=1.0)
        with reader:
            for ts in reader:
                d = ts.data
                step = int(d["step"])
                # MDAnalysis keeps box lengths only, so this box is [0, L]; the
                # analysis uses lengths (L_x), never the lower bounds
                box, tilt = np.column_stack([np.zeros(3), ts.dimensions[:3]]), 0.0
                if ts.dimensions[5] != 90.0:  # triclinic: b = (xy, L_y), at angle gamma to x
                    b_len, gamma = ts.dimensions[1], np.radians(ts.dimensions[5])
                    box[1, 1], tilt = b_len * np.sin(gamma), float(b_len * np.cos(gamma))
                table = np.column_stack([d[c] for c in columns])
                cols = {c: i for i, c in enumerate(columns)}
                last = step
                yield _atom_frame(path, step, box, cols, table, tilt)
    except DumpError:
        raise
    except (EOFError, OSError, zlib.error, ValueError, IndexError) as exc:
        raise DumpError(
            f"{path}: truncated, corrupt or inconsistent dump {position_after(last)} "
            f"(MDAnalysis: {type(exc).__name__}: {exc})"
        ) from None


# --------------------------------------------------------------------------
# per-contact frames
# --------------------------------------------------------------------------
def iter_contact_frames(path: str | Path) -> Iterator[ContactFrame]:
    """Stream the frames of a per-contact ``dump local`` file.

    Parameters
    ----------
    path : path
        Dump with at least the columns :data:`CONTACT_COLUMNS`, in any order; with
        :data:`CONTACT_COLUMNS_3D` too (both or neither), a 3D dump.

    Yields
    ------
    ContactFrame

    Raises
    ------
    DumpError
        Truncated or corrupt file, missing column.
    """
    blocks = iter_dump_blocks(path, "ENTRIES", CONTACT_COLUMNS, CONTACT_COLUMNS_3D)
    for step, _box, cols, table in blocks:
        floats = CONTACT_FLOAT_COLUMNS + _required_set(
            path, step, cols, CONTACT_COLUMNS_3D, CONTACT_COLUMNS_3D[0]
        )
        yield ContactFrame(
            timestep=step,
            id1=table[:, cols["id1"]].astype(np.int64),
            id2=table[:, cols["id2"]].astype(np.int64),
            **{c: np.ascontiguousarray(table[:, cols[c]]) for c in floats},
        )


# --------------------------------------------------------------------------
# a run: paired frames with consistency checks
# --------------------------------------------------------------------------
def contact_atom_index(
    atoms: AtomFrame, contacts: ContactFrame, path="contacts"
) -> tuple[np.ndarray, np.ndarray]:
    """Row indices into ``atoms`` of both partners of every contact.

    The lookup is done once per pair of frames: the (read-only) result is kept on
    ``contacts`` with the atom frame it belongs to, so the dump check of
    :func:`iter_run_frames` and every analysis of the frame share it.

    Raises
    ------
    DumpError
        If a contact names an id that is not an atom of the frame.
    """
    cached = contacts.__dict__.get("_atom_rows")
    if cached is not None and cached[0] is atoms:
        return cached[1], cached[2]
    i = np.searchsorted(atoms.id, contacts.id1)
    j = np.searchsorted(atoms.id, contacts.id2)
    n = atoms.n_atoms
    ok_i = (i < n) & (atoms.id[np.minimum(i, n - 1)] == contacts.id1)
    ok_j = (j < n) & (atoms.id[np.minimum(j, n - 1)] == contacts.id2)
    if not (ok_i.all() and ok_j.all()):
        bad = np.concatenate([contacts.id1[~ok_i], contacts.id2[~ok_j]])
        raise DumpError(
            f"{path}: timestep {contacts.timestep}: contact id(s) "
            f"{sorted(set(bad.tolist()))[:10]} are not atoms of the atoms dump"
        )
    i.flags.writeable = j.flags.writeable = False  # shared by every caller
    contacts.__dict__["_atom_rows"] = (atoms, i, j)
    return i, j


def iter_run_frames(run, backend: str = "numpy") -> Iterator[tuple[AtomFrame, ContactFrame]]:
    """Paired ``(AtomFrame, ContactFrame)`` of a finished run, checked frame by frame.

    Checks: both dumps have the same timesteps; timesteps are ``0, s, 2s, ...``
    with ``s = meta.sample_every`` (a missing frame is an error); the
    number of frames equals ``meta.n_frames``; the atom count is constant;
    every contact id is an atom.

    Parameters
    ----------
    run : analysis.core.runmeta.RunMeta or path
        The run (its ``meta.json`` is read if a directory is given).
    backend : {"numpy", "mdanalysis"}
        Per-atom parser.

    Raises
    ------
    DumpError
        On the first inconsistency, naming the file and timestep.
    """
    meta = run if isinstance(run, RunMeta) else RunMeta.read(run)
    a_path, c_path = meta.atoms_path, meta.contacts_path
    every, n_expected = meta.sample_every, meta.n_frames
    n_atoms = None
    k = -1
    pairs = itertools.zip_longest(iter_atom_frames(a_path, backend), iter_contact_frames(c_path))
    for k, (af, cf) in enumerate(pairs):
        if af is None or cf is None:
            short, other = (a_path, cf) if af is None else (c_path, af)
            raise DumpError(
                f"{short}: ends before timestep {other.timestep} "
                f"(frame {k}) that the other dump has"
            )
        if af.timestep != cf.timestep:
            raise DumpError(
                f"{c_path}: frame {k} is timestep {cf.timestep} but {a_path} has "
                f"timestep {af.timestep}"
            )
        if af.timestep != k * every:
            raise DumpError(
                f"{a_path}: frame {k} is timestep {af.timestep}, expected {k * every} "
                f"(sample_every={every}): a frame is missing or out of order"
            )
        if n_atoms is None:
            n_atoms = af.n_atoms
        elif af.n_atoms != n_atoms:
            raise DumpError(
                f"{a_path}: timestep {af.timestep}: {af.n_atoms} atoms, "
                f"the first frame had {n_atoms}"
            )
        contact_atom_index(af, cf, c_path)
        yield af, cf
    if k + 1 != n_expected:
        raise DumpError(
            f"{a_path}: {k + 1} frames, meta.json announces n_frames={n_expected} (truncated run?)"
        )
