"""The one scanner of a dump's text: frames as header lines and row bytes, parsed in batches.

:func:`iter_raw_frames` splits a dump (gzip or plain, ``dump custom`` or ``dump local``)
into frames and checks each is whole; :func:`iter_dump_blocks` parses their rows into
float64 tables (pandas' C parser on the rows of several frames at a time, its fixed cost
per call spread), and :func:`iter_complete_frames` recovers the frames of a killed run
(the checkpoints of :mod:`simulation.checkpoints`).  A damaged stream or frame raises
:class:`analysis.dumps.dumpformat.DumpError` naming the file and the timestep.
"""

from __future__ import annotations

import gzip
import io
import itertools
import zlib
from pathlib import Path
from typing import Iterator

import numpy as np
import pandas as pd

from .dumpformat import DumpError

#: Lines of a dump frame before its rows: TIMESTEP x2, NUMBER x2, BOX BOUNDS x4, header.
HEADER_LINES = 9


def open_dump(path: str | Path):
    """Open a dump for binary reading, gzip or plain (decided by the magic bytes)."""
    path = Path(path)
    with open(path, "rb") as fh:
        magic = fh.read(2)
    if magic == b"\x1f\x8b":
        return gzip.open(path, "rb")
    return open(path, "rb")


def column_index(path, timestep, header: str, item: str, needed, optional=()) -> dict[str, int]:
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
                head = list(itertools.islice(fh, HEADER_LINES))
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
            f"{path}: truncated or corrupt gzip stream {position_after(last)}: {exc}"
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


def position_after(last: int | None) -> str:
    """Where in a dump an error is: after the last complete frame, or at its start."""
    return "at the first frame" if last is None else f"after timestep {last}"


def _frame_size(path, last, head) -> tuple[int, int]:
    """Timestep and row count of a frame from its 9 header lines."""
    if not head[0].startswith(b"ITEM: TIMESTEP"):
        raise DumpError(
            f"{path}: {position_after(last)}: expected 'ITEM: TIMESTEP', got {head[0][:60]!r}"
        )
    where = f"{path}: timestep {head[1].strip().decode() if len(head) > 1 else '?'}"
    if len(head) < HEADER_LINES:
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
    return box, column_index(path, step, head[8].decode(), item, needed, optional)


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
