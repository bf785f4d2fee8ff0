"""The schema of meta.json: what the writer is refused, and the defaults the reader takes."""

from __future__ import annotations

import json
import math

import pytest

from analysis.core import meta_schema, rundir
from analysis.core.runmeta import RunMeta


def _shear_record(**changes) -> dict:
    """A complete record of a sweep run between walls with the linear law."""
    record = {
        "protocol": "sweep", "contact_law": "hooke", "k_n": 2e5, "gamma_n": 1.0, "gamma_t": 0.5,
        "mu": 0.5, "e_n": 0.5, "dt": 1e-4, "t_c": 5e-3, "v_star_unit": 447.2,
        "n_flow": 200, "n_wall": 40, "d_wall": 1.0, "geometry": "walls", "dimension": 2,
        "L_x": 16.0, "L_z": 1.0, "H": 12.0, "nu": 0.86, "A_flow": 160.0, "seed": 1,
        "size_distribution": "uniform", "polydispersity": 0.1, "lammps_version": "x",
        "files": {"atoms": "atoms.dump.gz", "contacts": "contacts.dump.gz"},
        "lammps_variables": {}, "nu_end": 0.86, "H_end": 12.0, "v_wall": 1.0, "vy_wall": 0.0,
        "v_star": 1 / 447.2, "n_steps": 1000, "sample_every": 100, "n_frames": 11,
        "strain": 1.0, "time": 0.1, "capped_by_time": False, "strain_requested": 1.0,
        "max_time": 100.0, "min_time": 0.0, "start": "rest", "predecessor": None,
        "strain_before": 0.0, "packing": "prepare/nu~0.86/seed~1", "checkpoint_every": 100,
        "resumed_at_steps": [], "ranks": 1,
    }  # fmt: skip
    record.update(changes)
    return record


def test_a_complete_record_is_written_and_read_back(tmp_path):
    written = rundir.write_meta(tmp_path, _shear_record())
    assert json.loads((tmp_path / rundir.META).read_text()) == written
    assert RunMeta.read(tmp_path).v_wall == 1.0


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"v_wal": 1.0}, "'v_wal' is not in the schema"),
        ({"n_steps": 1000.5}, "'n_steps' is float, not int"),
        ({"capped_by_time": 1}, "'capped_by_time' is int, not bool"),
        ({"n_flow": True}, "'n_flow' is bool, not int"),
        ({"E_eff": 1e5}, "'E_eff' is not a key of a sweep run with the hooke law"),
        ({"nu_target": 0.86}, "'nu_target' is not a key of a sweep run"),
        ({"protocol": "shear"}, "protocol 'shear' is none of"),
    ],
)
def test_the_writer_is_refused_a_record_off_the_schema(tmp_path, changes, message):
    with pytest.raises(ValueError, match=message):
        rundir.write_meta(tmp_path, _shear_record(**changes))
    assert not (tmp_path / rundir.META).exists()  # nothing half-right is written


def test_a_missing_required_key_is_named():
    record = _shear_record()
    del record["strain"], record["packing"]
    with pytest.raises(ValueError, match="'strain' is missing; 'packing' is missing"):
        meta_schema.check(record)


def test_the_reader_takes_the_schemas_defaults_for_older_files():
    record = _shear_record()
    for key in ("geometry", "dimension", "H_end", "vy_wall", "v_star", "start", "strain_before"):
        del record[key]
    meta = RunMeta.from_dict(record, "run")
    assert (meta.geometry, meta.dimension, meta.start) == ("walls", 2, "rest")
    assert meta.H_end == meta.H == 12.0  # a gap that did not change
    assert (meta.vy_wall, meta.strain_before) == (0.0, 0.0) and math.isnan(meta.v_star)
    with pytest.raises(KeyError):
        meta_schema.default("strain", {})


def test_every_key_the_reader_uses_is_in_the_schema():
    """RunMeta reads nothing the schema does not describe (its source, keys in quotes)."""
    import inspect
    import re

    source = inspect.getsource(RunMeta.from_dict)
    used = set(re.findall(r'meta\["(\w+)"\]', source)) | set(
        re.findall(r'meta_schema\.default\("(\w+)"', source)
    )
    assert used and used <= set(meta_schema.BY_NAME)
