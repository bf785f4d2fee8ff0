"""Streaming readers of the LAMMPS dumps a shear run writes.

Two files per run (named in its ``meta.json``, see :mod:`analysis.core.rundir`):

``atoms.dump.gz``
    ``dump custom``: ``id type radius mass x y z vx vy vz omegaz`` per atom,
    sorted by id, 17 significant digits; a 3D run (spheres) adds ``omegax omegay``,
    and the column ``omegax`` is what marks a dump as 3D (:data:`ATOM_COLUMNS_3D`).
``contacts.dump.gz``
    ``dump local``: ``id1 id2 dist fn ft fnx fny ftx fty``, one row per
    touching pair; ``(fnx + ftx, fny + fty)`` is the full contact force on
    ``id1`` due to ``id2``.  A 3D run adds ``fnz ftz`` (:data:`CONTACT_COLUMNS_3D`).
    ``dist`` has 17 significant digits, the forces 10 (dumps written before the forces
    were shortened have 17: both read alike).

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

import gzip
import io
import itertools
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np
import pandas as pd

from ..core.runmeta import RunMeta

#: Columns the analysis needs from the per-atom dump (z, vz are ignored in 2D).
ATOM_COLUMNS = ("id", "type", "radius", "mass", "x", "y", "vx", "vy", "omegaz")
#: Per-atom columns of a colour-field run (the Einstein relation): the image flag along y and
#: the colour; read where a dump has them (:attr:`AtomFrame.iy`, :attr:`AtomFrame.colour`).
TRACER_COLUMNS = ("iy", "v_colour")
#: Per-atom columns of a 3D dump (spheres) besides :data:`ATOM_COLUMNS`; ``omegax`` marks a
#: dump as 3D (a 2D dump has ``z`` and ``vz`` too, constant, and they are not read there).
ATOM_COLUMNS_3D = ("z", "vz", "omegax", "omegay")
#: The column whose presence makes a per-atom dump a 3D one.
MARK_3D = "omegax"
#: Columns the analysis needs from the per-contact dump.
CONTACT_COLUMNS = ("id1", "id2", "dist", "fn", "ft", "fnx", "fny", "ftx", "fty")
#: Per-contact columns of a 3D dump: the z components of the normal and tangential force.
CONTACT_COLUMNS_3D = ("fnz", "ftz")
#: Float columns of a contact frame (every column but the ids).
CONTACT_FLOAT_COLUMNS = CONTACT_COLUMNS[2:]
#: Atom types written by the templates.
TYPE_FLOW, TYPE_BOTTOM, TYPE_TOP = 1, 2, 3
#: Lines of a dump frame before its rows: TIMESTEP x2, NUMBER x2, BOX BOUNDS x4, header.
_HEADER_LINES = 9


class DumpError(ValueError):
    """A dump is truncated, corrupt or inconsistent; the message names file and timestep."""


@dataclass
class AtomFrame:
    """One frame of the per-atom dump, rows sorted by id.

    Attributes
    ----------
    timestep : int
        LAMMPS step of the frame.
    box : ndarray, shape (3, 2)
        ``[[xlo, xhi], [ylo, yhi], [zlo, zhi]]`` [d_m]: the box's own edges, also for a
        triclinic box (whose dump header holds the bounds of its bounding box, from
        which the edges are recovered).
    id, type : ndarray of int64
        Atom ids and types (1 flow, 2 bottom wall, 3 top wall).
    radius, mass : ndarray of float64
        [d_m] and [m_d].
    x, y : ndarray of float64
        Positions as LAMMPS writes them (x wrapped into the box) [d_m].
    vx, vy : ndarray of float64
        Velocities [d_m/tau].
    omegaz : ndarray of float64
        Angular velocity about z [1/tau].
    tilt : float
        Tilt factor ``xy`` of a triclinic box [d_m] (the Lees-Edwards shear: the periodic
        image above the box is shifted by ``tilt`` along x); 0 for an orthogonal box.
    z, vz : ndarray of float64 or None
        3D runs: position (z wrapped into the box) [d_m] and velocity along z [d_m/tau];
        None for a 2D dump.
    omegax, omegay : ndarray of float64 or None
        3D runs: angular velocity about x and y [1/tau]; None for a 2D dump.
    iy : ndarray of int64 or None
        Image flag along y (the unwrapped height is ``y + iy L_y``), where the dump has it
        (the colour-field runs, :data:`TRACER_COLUMNS`).
    colour : ndarray of int64 or None
        Colour of each atom in a colour-field run (+1, -1; 0 for none), where the dump has it.
    """

    timestep: int
    box: np.ndarray
    id: np.ndarray
    type: np.ndarray
    radius: np.ndarray
    mass: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    omegaz: np.ndarray
    tilt: float = 0.0
    iy: np.ndarray | None = None
    colour: np.ndarray | None = None
    z: np.ndarray | None = None
    vz: np.ndarray | None = None
    omegax: np.ndarray | None = None
    omegay: np.ndarray | None = None

    @property
    def dimension(self) -> int:
        """3 for a dump of spheres (it has ``omegax``), 2 for disks."""
        return 2 if self.omegax is None else 3

    @property
    def n_atoms(self) -> int:
        """Number of atoms in the frame."""
        return len(self.id)

    @property
    def L_x(self) -> float:
        """Periodic box length in x [d_m]."""
        return float(self.box[0, 1] - self.box[0, 0])

    @property
    def L_y(self) -> float:
        """Box height in y [d_m]."""
        return float(self.box[1, 1] - self.box[1, 0])

    @property
    def L_z(self) -> float:
        """Box depth in z [d_m]: periodic in a 3D run (1 for the 2D box from -0.5 to 0.5)."""
        return float(self.box[2, 1] - self.box[2, 0])


@dataclass
class ContactFrame:
    """One frame of the per-contact dump (one row per touching pair).

    Attributes
    ----------
    timestep : int
        LAMMPS step of the frame.
    id1, id2 : ndarray of int64
        Atom ids of the pair.
    dist : ndarray of float64
        Centre distance [d_m].
    fn, ft : ndarray of float64
        Signed normal force (> 0 repulsive; damping can make it negative) and
        the magnitude of the tangential force [m_d d_m / tau^2].
    fnx, fny, ftx, fty : ndarray of float64
        Normal and tangential force vectors on ``id1`` due to ``id2``
        [m_d d_m / tau^2]; the force on ``id2`` is their opposite.
    fnz, ftz : ndarray of float64 or None
        3D runs: their z components [m_d d_m / tau^2]; None for a 2D dump.
    """

    timestep: int
    id1: np.ndarray
    id2: np.ndarray
    dist: np.ndarray
    fn: np.ndarray
    ft: np.ndarray
    fnx: np.ndarray
    fny: np.ndarray
    ftx: np.ndarray
    fty: np.ndarray
    fnz: np.ndarray | None = None
    ftz: np.ndarray | None = None

    @property
    def dimension(self) -> int:
        """3 for a dump with the z components of the forces, else 2."""
        return 2 if self.fnz is None else 3

    @property
    def force_x(self) -> np.ndarray:
        """x component of the full contact force on ``id1`` [m_d d_m / tau^2]."""
        return self.fnx + self.ftx

    @property
    def force_y(self) -> np.ndarray:
        """y component of the full contact force on ``id1`` [m_d d_m / tau^2]."""
        return self.fny + self.fty

    @property
    def force_z(self) -> np.ndarray:
        """z component of the full contact force on ``id1`` (3D dumps only).

        Raises
        ------
        ValueError
            For a 2D dump (no ``fnz``, ``ftz``).
        """
        if self.fnz is None:
            raise ValueError(f"timestep {self.timestep}: a 2D contact dump has no fnz, ftz")
        return self.fnz + self.ftz

    @property
    def n_contacts(self) -> int:
        """Number of touching pairs."""
        return len(self.id1)


# --------------------------------------------------------------------------
# low level: frames of text
# --------------------------------------------------------------------------
def open_dump(path: str | Path):
    """Open a dump for binary reading, gzip or plain (decided by the magic bytes)."""
    path = Path(path)
    with open(path, "rb") as fh:
        magic = fh.read(2)
    if magic == b"\x1f\x8b":
        return gzip.open(path, "rb")
    return open(path, "rb")


def _column_index(path, timestep, header: str, item: str, needed, optional=()) -> dict[str, int]:
    """Positions of ``needed`` columns (and of those of ``optional`` the dump has) in an
    ``ITEM: ATOMS ...`` / ``ITEM: ENTRIES ...`` line."""
    words = header.split()
    if words[:2] != ["ITEM:", item]:
        raise DumpError(
            f"{path}: timestep {timestep}: expected 'ITEM: {item} ...', got {header.strip()!r}"
        )
    cols = words[2:]
    missing = [c for c in needed if c not in cols]
    if missing:
        raise DumpError(
            f"{path}: timestep {timestep}: column(s) {missing} missing; the dump has {cols}"
        )
    present = [c for c in optional if c in cols]
    return {c: cols.index(c) for c in (*needed, *present)} | {"_n": len(cols)}


#: Text parsed per call: pandas' C parser has a fixed cost per call, so rows of
#: several frames are parsed together (bounded: memory stays O(this), not O(run)).
BATCH_BYTES = 1 << 20
#: Read buffer over the gzip stream (C-level readline instead of gzip.py's).
READ_BUFFER = 1 << 20


def _parse_rows(path, frames, n_cols) -> list[np.ndarray]:
    """Parse the row text of a batch of frames ``(step, n_rows, body)`` into float64 tables."""
    total = sum(n for _, n, _ in frames)
    if total == 0:
        return [np.empty((0, n_cols)) for _ in frames]
    try:
        table = pd.read_csv(
            io.BytesIO(b"".join(b for _, _, b in frames)),
            sep=r"\s+",
            header=None,
            names=range(n_cols),
            dtype=np.float64,
            engine="c",
        ).to_numpy()
    except (ValueError, pd.errors.ParserError) as exc:
        steps = [f[0] for f in frames]
        raise DumpError(
            f"{path}: malformed rows in timesteps {steps[0]}..{steps[-1]}: {exc}"
        ) from None
    bounds = np.cumsum([0] + [n for _, n, _ in frames])
    bad = np.isnan(table).any(axis=1) if table.shape[0] == total else None
    if bad is None or bad.any():
        first = 0 if bad is None else int(np.argmax(bad))
        k = int(np.searchsorted(bounds, first, side="right") - 1)
        raise DumpError(f"{path}: timestep {frames[k][0]}: a row has missing or non-numeric values")
    return [table[bounds[k] : bounds[k + 1]] for k in range(len(frames))]


def iter_raw_frames(path: str | Path) -> Iterator[tuple[int, list[bytes], int, bytes]]:
    """Yield ``(timestep, header_lines, n_rows, row_bytes)`` for each frame of a text dump.

    The one dump scanner of the project: :func:`iter_dump_blocks` parses its
    frames, :func:`iter_complete_frames` recovers the frames of a killed run.
    Works for ``dump custom`` (``ITEM: NUMBER OF ATOMS``) and ``dump local``
    (``ITEM: NUMBER OF ENTRIES``), gzip or plain.

    Raises
    ------
    DumpError
        On a truncated or corrupt gzip stream, a frame cut short or a malformed header.
    """
    last = None
    try:
        with io.BufferedReader(open_dump(path), buffer_size=READ_BUFFER) as fh:
            while True:
                head = list(itertools.islice(fh, _HEADER_LINES))
                if not head:
                    break
                step, n_rows = _frame_size(path, last, head)
                body = b"".join(itertools.islice(fh, n_rows))
                n_lines = body.count(b"\n")
                if n_lines != n_rows:
                    raise DumpError(
                        f"{path}: timestep {step}: file ends after {n_lines} "
                        f"of {n_rows} rows (truncated)"
                    )
                last = step
                yield step, head, n_rows, body
    except (EOFError, OSError, zlib.error) as exc:
        raise DumpError(
            f"{path}: truncated or corrupt gzip stream {_after(last)}: {exc}"
        ) from None


def iter_complete_frames(path: str | Path) -> Iterator[tuple[int, bytes]]:
    """Yield ``(timestep, frame_bytes)`` of every frame up to the first damaged one.

    The lenient form of :func:`iter_raw_frames`, for recovering the dump of a
    killed run: iteration ends silently at a truncated frame or gzip stream
    (or if the file does not exist), where the analysis readers raise instead.
    """
    try:
        for step, head, _, body in iter_raw_frames(path):
            yield step, b"".join(head) + body
    except (DumpError, FileNotFoundError):
        return


def iter_dump_blocks(
    path: str | Path, item: str, needed, optional=()
) -> Iterator[tuple[int, np.ndarray, dict, np.ndarray]]:
    """Yield ``(timestep, box, column_index, table)`` for each frame of a dump.

    Parameters
    ----------
    path : path
        Dump file, gzip or plain.
    item : str
        ``"ATOMS"`` (dump custom) or ``"ENTRIES"`` (dump local).
    needed : sequence of str
        Column names that must be present.
    optional : sequence of str
        Column names taken where the dump has them.

    Yields
    ------
    timestep : int
    box : ndarray, shape (3, 2)
    column_index : dict
        Column name -> position in ``table``'s second axis.
    table : ndarray of float64, shape (n_rows, n_columns)

    Raises
    ------
    DumpError
        On a truncated/corrupt gzip stream or a frame with the wrong layout.
    """
    batch, batch_bytes, batch_cols = [], 0, None  # frames read, not yet parsed

    def flush():
        parsed = _parse_rows(path, [(st, n, body) for st, _, _, n, body in batch], batch_cols["_n"])
        out = [(st, box, cols, tab) for (st, box, cols, _, _), tab in zip(batch, parsed)]
        batch.clear()
        return out

    for step, head, n_rows, body in iter_raw_frames(path):
        box, cols = _frame_layout(path, step, head, item, needed, optional)
        if batch and cols != batch_cols:  # columns changed: parse what we have first
            yield from flush()
            batch_bytes = 0
        batch.append((step, box, cols, n_rows, body))
        batch_cols = cols
        batch_bytes += len(body)
        if batch_bytes >= BATCH_BYTES:
            yield from flush()
            batch_bytes = 0
    if batch:
        yield from flush()


def _after(last: int | None) -> str:
    """Where in a dump an error is: after the last complete frame, or at its start."""
    return "at the first frame" if last is None else f"after timestep {last}"


def _frame_size(path, last, head) -> tuple[int, int]:
    """Timestep and row count of a frame from its 9 header lines."""
    if not head[0].startswith(b"ITEM: TIMESTEP"):
        raise DumpError(
            f"{path}: {_after(last)}: expected 'ITEM: TIMESTEP', got {head[0][:60]!r}"
        )
    where = f"{path}: timestep {head[1].strip().decode() if len(head) > 1 else '?'}"
    if len(head) < _HEADER_LINES:
        raise DumpError(f"{where}: file ends inside the frame header (truncated)")
    try:
        return int(head[1]), int(head[3])
    except ValueError as exc:
        raise DumpError(f"{where}: malformed frame header ({exc})") from None


def _frame_layout(path, step, head, item, needed, optional=()) -> tuple[np.ndarray, dict[str, int]]:
    """Box and column index of a frame of kind ``item`` from its header lines.

    The box is ``(3, 2)`` for an orthogonal box and ``(3, 3)`` (third column the tilt
    factors ``xy, xz, yz``, the bounds those of the bounding box) for a triclinic one,
    whose header is ``ITEM: BOX BOUNDS xy xz yz ...``.
    """
    where = f"{path}: timestep {step}"
    n_box = 3 if head[4].split()[3:4] == [b"xy"] else 2
    try:
        box = np.array([line.split()[:n_box] for line in head[5:8]], dtype=float)
    except ValueError as exc:
        raise DumpError(f"{where}: malformed frame header ({exc})") from None
    if box.shape != (3, n_box):
        raise DumpError(f"{where}: malformed frame header (box bounds {box.tolist()})")
    if not head[2].startswith(b"ITEM: NUMBER OF " + item.encode()):
        raise DumpError(f"{where}: expected 'ITEM: NUMBER OF {item}', got {head[2].strip()!r}")
    return box, _column_index(path, step, head[8].decode(), item, needed, optional)


def box_and_tilt(bounds: np.ndarray) -> tuple[np.ndarray, float]:
    """The box edges ``[[xlo, xhi], [ylo, yhi], [zlo, zhi]]`` and the tilt ``xy`` of a dump's
    box bounds.

    Parameters
    ----------
    bounds : ndarray, shape (3, 2) or (3, 3)
        As :func:`iter_dump_blocks` yields them: orthogonal (returned as they are, tilt 0)
        or triclinic, where LAMMPS writes the bounding box ``xlo + min(0, xy, xz, xy + xz)``
        ... ``xhi + max(0, xy, xz, xy + xz)`` and ``ylo + min(0, yz)`` ... in the first two
        columns and ``xy, xz, yz`` in the third.
    """
    if bounds.shape[1] == 2:
        return bounds, 0.0
    xy, xz, yz = bounds[:, 2]
    box = bounds[:, :2].copy()
    box[0] -= (min(0.0, xy, xz, xy + xz), max(0.0, xy, xz, xy + xz))
    box[1] -= (min(0.0, yz), max(0.0, yz))
    return box, float(xy)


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
        for _ in range(_HEADER_LINES - 1):
            fh.readline()
        first = _column_index(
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
            f"{path}: truncated, corrupt or inconsistent dump {_after(last)} "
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
