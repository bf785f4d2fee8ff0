"""Checkpointed runs: dump segments, the checkpoint to resume from, and the final merge.

A shear or ramp run writes its dumps as segments ``atoms.part<k>.dump.gz`` and
``contacts.part<k>.dump.gz`` (k = 0 for the fresh start, 1, 2, ... for each
resume) and restart checkpoints ``checkpoint.<step>.restart``.  Only when LAMMPS
has finished are the segments merged into ``atoms.dump.gz`` and
``contacts.dump.gz``: Snakemake deletes the declared outputs of a failed job,
so keeping the partial data under other names is what lets a killed run resume
without losing the frames it had already written.

Merging keeps, from segment k, the frames before the first step of segment
k + 1 (the resumed run re-dumps the frame at its checkpoint step), and stops
at a truncated frame of a killed segment.

A checkpoint is only resumed from if it is complete (LAMMPS ends a restart
file with its magic string; a kill while it is written leaves it short), if
the run's key (every LAMMPS variable of the run, the template text and the
packing's restart, see :func:`write_run_key`) is the one it was written
under, so a run whose config or template changed after a crash starts afresh
instead of continuing another run's trajectory, and an attempt that died
before writing a complete frame is dropped, so it does not cost the earlier
segments.
"""

from __future__ import annotations

import gzip
import json
import os
import re
import shutil
from pathlib import Path

from analysis.core.rundir import atomic_write
from analysis.dumps.blocks import iter_complete_frames

SEGMENTS_FILE = "segments.json"
RUN_KEY_FILE = "run_key.json"
#: The last step of the chunk of strain a run continued to a power target is running
#: (:func:`write_target_steps`); absent for a run of one chunk.
TARGET_FILE = "target_steps.json"
#: LAMMPS writes this at the start and at the end of every restart file.
RESTART_MAGIC = b"LammpS RestartT\x00"
_CHECKPOINT_RE = re.compile(r"^checkpoint\.(\d+)\.restart$")


def checkpoint_pattern() -> str:
    """LAMMPS ``restart`` file name; ``*`` is replaced by the step."""
    return "checkpoint.*.restart"


def list_checkpoints(run_dir: str | Path) -> list[tuple[int, Path]]:
    """Checkpoints in ``run_dir`` as ``(step, path)``, oldest first."""
    found = []
    for path in Path(run_dir).glob("checkpoint.*.restart"):
        match = _CHECKPOINT_RE.match(path.name)
        if match:
            found.append((int(match.group(1)), path))
    return sorted(found)


def is_complete_restart(path: str | Path) -> bool:
    """True if a LAMMPS restart file ends with the magic string (it was written to the end)."""
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            if fh.tell() < 2 * len(RESTART_MAGIC):
                return False
            fh.seek(-len(RESTART_MAGIC), os.SEEK_END)
            return fh.read() == RESTART_MAGIC
    except OSError:
        return False


def write_run_key(run_dir: str | Path, key: dict) -> None:
    """Record what the run is (written at a fresh start; checked before resuming)."""
    with atomic_write(Path(run_dir) / RUN_KEY_FILE) as fh:
        fh.write(json.dumps(key, sort_keys=True))


def read_run_key(run_dir: str | Path) -> dict | None:
    """The recorded run key, or None."""
    path = Path(run_dir) / RUN_KEY_FILE
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def segment_name(kind: str, index: int) -> str:
    """File name of dump segment ``index`` of ``kind`` (``atoms`` or ``contacts``).

    Segments are plain text: compressing inside LAMMPS's time loop (dump custom/gz)
    cost more than the dynamics at the workflow's sampling (docs/performance.md), so
    :func:`merge` compresses once the run has finished.
    """
    return f"{kind}.part{index}.dump"


def series_segment_name(index: int) -> str:
    """File name of stress-series segment ``index`` (plain text, as LAMMPS writes it)."""
    return f"stress.part{index}.txt"


def _series_rows(path: Path):
    """``(step, line)`` of every complete data row of a ``fix ave/time`` file (comment lines
    and a row cut short by a kill are skipped)."""
    try:
        fh = open(path, "rb")
    except FileNotFoundError:
        return
    with fh:
        for line in fh:
            if line.startswith(b"#") or not line.endswith(b"\n"):
                continue
            fields = line.split()
            if fields:
                yield int(fields[0]), line


def merge_series(run_dir: str | Path, out_name: str, keep: bool = False) -> None:
    """Merge the stress-series segments into the gzip file ``out_name`` (atomically), as
    :func:`merge` does the dumps: from segment k the rows before the first step of segment
    k + 1 (the resumed run writes the rows after its checkpoint again), the header comment of
    the first segment once.  The segments are deleted unless ``keep``."""
    run_dir = Path(run_dir)
    segments = read_segments(run_dir)
    paths = [run_dir / series_segment_name(s["index"]) for s in segments]

    def write(dst) -> None:
        with open(paths[0], "rb") as first:
            for line in first:
                if not line.startswith(b"#"):
                    break
                dst.write(line)
        for nxt, path in zip(segments[1:] + [None], paths):
            stop = nxt["start"] if nxt else None
            for step, line in _series_rows(path):
                if stop is not None and step > stop:
                    break
                dst.write(line)

    _write_merged(run_dir / out_name, paths, write, keep)


def _write_merged(out: Path, paths: list[Path], write, keep: bool) -> None:
    """Write merged segments into the gzip file ``out`` atomically (``write(dst)`` fills the
    stream), then delete the segment files ``paths`` unless ``keep``."""
    with (
        atomic_write(out, "wb") as raw,
        gzip.GzipFile(
            filename="", fileobj=raw, mode="wb", compresslevel=MERGE_GZIP_LEVEL, mtime=0
        ) as dst,
    ):
        write(dst)
    if keep:
        return
    for path in paths:
        path.unlink(missing_ok=True)


#: gzip level of the merged dumps: level 1 is several times faster than the default 6
#: on these digit-heavy files and compresses them almost as well.
MERGE_GZIP_LEVEL = 1


def read_segments(run_dir: str | Path) -> list[dict]:
    """Segments started so far: ``[{"index": k, "start": step}, ...]`` (empty if none)."""
    path = Path(run_dir) / SEGMENTS_FILE
    if not path.exists():
        return []
    with open(path) as fh:
        return json.load(fh)


def kept_segments(run_dir: str | Path) -> list[dict]:
    """:func:`read_segments` without trailing attempts that wrote no complete frame.

    Such an attempt (killed or failed at start-up) holds no data; dropping it
    lets the run resume from the checkpoint that attempt had started from.
    """
    run_dir = Path(run_dir)
    segments = read_segments(run_dir)
    while len(segments) > 1 and any(
        last_complete_step(run_dir / segment_name(kind, segments[-1]["index"])) is None
        for kind in ("atoms", "contacts")
    ):
        segments.pop()
    return segments


def write_segments(run_dir: str | Path, segments: list[dict]) -> None:
    """Record the segments (atomically)."""
    with atomic_write(Path(run_dir) / SEGMENTS_FILE) as fh:
        fh.write(json.dumps(segments))


def last_complete_step(path: str | Path) -> int | None:
    """Step of the last complete frame in a dump, or None."""
    last = None
    for step, _ in iter_complete_frames(path):
        last = step
    return last


def merge(run_dir: str | Path, kind: str, out_name: str, keep: bool = False) -> None:
    """Merge the segments of ``kind`` into the gzip file ``out_name`` (atomically); delete them
    unless ``keep`` (a run continued to a power target merges after each chunk of strain).

    A run that was never resumed has one complete segment, which is compressed as it is.
    """
    run_dir = Path(run_dir)
    segments = read_segments(run_dir)
    paths = [run_dir / segment_name(kind, s["index"]) for s in segments]

    def write(dst) -> None:
        if len(paths) == 1:
            with open(paths[0], "rb") as src:
                shutil.copyfileobj(src, dst, 1 << 20)
            return
        for nxt, path in zip(segments[1:] + [None], paths):
            stop = nxt["start"] if nxt else None
            for step, text in iter_complete_frames(path):
                if stop is not None and step >= stop:
                    break
                dst.write(text)

    _write_merged(run_dir / out_name, paths, write, keep)


def choose_resume(
    run_dir: str | Path, sample_every: int, run_key: dict | None = None
) -> tuple[int, Path] | None:
    """The checkpoint to resume a killed run from, or None to start afresh.

    The newest complete checkpoint at step S qualifies if the current segment
    (the last of :func:`kept_segments`) holds every frame before S in both
    dumps (its last complete frame is at least S - sample_every) and S lies
    after the segment's start.  With ``run_key`` given, nothing qualifies
    unless the run directory was started under the same key.
    """
    if run_key is not None and read_run_key(run_dir) != json.loads(
        json.dumps(run_key, sort_keys=True)
    ):
        return None
    segments = kept_segments(run_dir)
    checkpoints = [(s, p) for s, p in list_checkpoints(run_dir) if is_complete_restart(p)]
    if not segments or not checkpoints:
        return None
    current = segments[-1]
    run_dir = Path(run_dir)
    last = [
        last_complete_step(run_dir / segment_name(kind, current["index"]))
        for kind in ("atoms", "contacts")
    ]
    if any(step is None for step in last):
        return None
    reach = min(last) + sample_every
    # s == start: the current attempt was killed before its first checkpoint; resuming from the
    # checkpoint it started from again costs nothing (its frames are re-dumped by the next one)
    usable = [(s, p) for s, p in checkpoints if current["start"] <= s <= reach and s > 0]
    return usable[-1] if usable else None


def write_target_steps(run_dir: str | Path, n_steps: int, checks: list[dict]) -> None:
    """Record the last step of the chunk being run and the power checks of the chunks before
    it (read back when a killed chunk resumes)."""
    with atomic_write(Path(run_dir) / TARGET_FILE) as fh:
        fh.write(json.dumps({"n_steps": int(n_steps), "checks": checks}))


def read_target_steps(run_dir: str | Path) -> tuple[int, list[dict]] | None:
    """The recorded last step of the current chunk and the checks before it, or None."""
    try:
        record = json.loads((Path(run_dir) / TARGET_FILE).read_text())
        return int(record["n_steps"]), list(record["checks"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def continuation_checkpoint(run_dir: str | Path, final_restart: str, step: int) -> Path:
    """Copy a finished chunk's final state to ``checkpoint.<step>.restart``, the checkpoint
    the next chunk (and a resume of it) continues from."""
    run_dir = Path(run_dir)
    path = run_dir / checkpoint_pattern().replace("*", str(int(step)))
    shutil.copyfile(run_dir / final_restart, path)
    return path


def clean(run_dir: str | Path) -> None:
    """Remove segments, checkpoints and the segment record (fresh start or after merging)."""
    run_dir = Path(run_dir)
    for pattern in (
        "atoms.part*.dump",
        "contacts.part*.dump",
        "stress.part*.txt",
        "checkpoint.*.restart",
    ):
        for path in run_dir.glob(pattern):
            path.unlink()
    (run_dir / SEGMENTS_FILE).unlink(missing_ok=True)
    (run_dir / RUN_KEY_FILE).unlink(missing_ok=True)
    (run_dir / TARGET_FILE).unlink(missing_ok=True)
