"""Run directories written by hand, as the shear stage leaves them: gzipped dumps and meta.json.

For analysis tests that need a whole run (``per_run.analyze_run``) but no LAMMPS: each test
module gives its own box, wall rows and dump columns; this module writes the files, and the
``meta.json`` through the schema's checked writer (:func:`meta_record`).
"""

from __future__ import annotations

import gzip
import math
from pathlib import Path

import numpy as np

from analysis.core import meta_schema, rundir


def dump_frame(kind: str, step: int, header: str, rows, box: str) -> str:
    """One frame of a LAMMPS text dump.

    Parameters
    ----------
    kind : {"ATOMS", "ENTRIES"}
        ``ATOMS`` for a custom atom dump, ``ENTRIES`` for a local (contact) dump.
    step : int
        The frame's time step.
    header : str
        The column names, space-separated.
    rows : sequence of sequences
        One row of values per atom or contact.
    box : str
        The ``ITEM: BOX BOUNDS ...`` block, its three bound lines included.
    """
    count = "ATOMS" if kind == "ATOMS" else "ENTRIES"

    def text(value):  # ids and types as integers (MDAnalysis parses them so)
        return str(value) if isinstance(value, (int, np.integer)) else repr(float(value))

    body = "".join(" ".join(text(v) for v in row) + "\n" for row in rows)
    head = f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF {count}\n{len(rows)}\n"
    return f"{head}{box}ITEM: {kind} {header}\n{body}"


#: What a required key of the schema holds where a test does not say (a value of its type that
#: no analysis under test reads: a number NaN, so that one read by mistake shows).
_PLACEHOLDERS = {
    float: math.nan,
    int: 0,
    str: "",
    bool: False,
    dict: {},
    list: [],
    type(None): None,
}


def meta_record(**given) -> dict:
    """A ``meta.json`` record that follows the schema (:mod:`analysis.core.meta_schema`):
    ``given`` (``protocol`` among them), and every other required key of that protocol and
    contact law as a placeholder of its type (:data:`_PLACEHOLDERS`)."""
    protocol, law = given["protocol"], given.get("contact_law", "hooke")
    record = dict(given)
    for key in meta_schema.KEYS:
        applies = protocol in key.protocols and (not key.laws or law in key.laws)
        if applies and key.default is meta_schema.REQUIRED and key.name not in record:
            record[key.name] = _PLACEHOLDERS[key.types[0]]
    return record


def walls_meta(L_x: float, H: float, k_n: float, **changes) -> dict:
    """``meta.json`` entries of a steady walls run at rest (box length ``L_x``, gap ``H``).

    ``changes`` override or add entries (e.g. ``dimension``, ``L_z``).
    """
    meta = {
        "protocol": "steady",
        "k_n": k_n,
        "d_wall": 1.0,
        "L_x": L_x,
        "H": H,
        "H_end": H,
        "nu": 0.1,
        "v_wall": 0.0,
        "vy_wall": 0.0,
        "dt": 0.01,
        "strain": 0.0,
        "seed": 1,
    }
    return meta | changes


def write_walls_run(
    run_dir: Path,
    flow_frames,
    contact_frames,
    *,
    wall_rows,
    atom_header: str,
    contact_header: str,
    box: str,
    meta: dict,
    every: int = 10,
) -> Path:
    """A walls run directory from per-frame flow rows and contact rows.

    Parameters
    ----------
    run_dir : Path
        Created here (must not exist).
    flow_frames : sequence
        Per frame, the flow particles' rows in ``atom_header`` order; their ``id`` column (the
        first) is filled here: flow particles first, ids 1, 2, ..., then the walls.
    contact_frames : sequence
        Per frame, the contact rows in ``contact_header`` order (ids as the flow rows get them).
    wall_rows : sequence
        The wall particles' rows, the same in every frame.
    atom_header, contact_header : str
        The dumps' column names.
    box : str
        The box block of every frame (see :func:`dump_frame`).
    meta : dict
        The run's ``meta.json`` entries other than those this function sets (``sample_every``,
        ``n_frames``, ``n_flow``, ``files``).
    every : int
        Time steps between frames.

    Returns
    -------
    Path
        ``run_dir``.
    """
    run_dir.mkdir(parents=True)
    with (
        gzip.open(run_dir / "atoms.dump.gz", "wt") as atoms,
        gzip.open(run_dir / "contacts.dump.gz", "wt") as contacts,
    ):
        for k, (flow, frame_contacts) in enumerate(zip(flow_frames, contact_frames)):
            rows = [list(r) for r in flow] + [list(r) for r in wall_rows]
            for n, row in enumerate(rows):
                row[0] = n + 1
            atoms.write(dump_frame("ATOMS", k * every, atom_header, rows, box))
            contacts.write(dump_frame("ENTRIES", k * every, contact_header, frame_contacts, box))
    written = {
        "sample_every": every,
        "n_frames": len(flow_frames),
        "n_flow": len(flow_frames[0]),
        "files": {"atoms": "atoms.dump.gz", "contacts": "contacts.dump.gz"},
    }
    rundir.write_meta(run_dir, meta_record(**(meta | written)))
    return run_dir
