"""Geometry per protocol: one study with walls and Lees-Edwards runs side by side."""

from __future__ import annotations

import copy
import json

import pytest
import yaml
from conftest import TINY_CONFIG, run_snakemake

from analysis.core import tables
from simulation import config, provenance, study
from simulation.config import ConfigError


@pytest.fixture
def raw():
    """The tiny config as written (before defaults)."""
    return yaml.safe_load(TINY_CONFIG.read_text())


def _mixed(raw: dict) -> dict:
    """Walls study (steady runs, one walls ladder) with a Lees-Edwards ladder beside it."""
    cfg = copy.deepcopy(raw)
    walls = cfg["sweeps"][0] | {"v_wall": [1.0, 10.0]}
    cfg["sweeps"] = [walls, walls | {"geometry": "lees_edwards"}]
    cfg["steady"]["nu"] = [0.86]
    cfg["ramp"] = {"enabled": False}
    return cfg


def test_a_run_in_the_other_geometry_names_it_in_its_directory(raw):
    cfg = config.validate(_mixed(raw))
    plan = study.plan(cfg)
    assert [r.path for r in plan.sweeps] == [
        "sweep/nu~0.86/v~10/seed~1",
        "sweep/nu~0.86/v~1/seed~1",
        "sweep-lees_edwards/nu~0.86/v~10/seed~1",
        "sweep-lees_edwards/nu~0.86/v~1/seed~1",
    ]
    bulk = plan.sweeps[2]
    assert bulk.geometry == "lees_edwards" and bulk.start_path == (
        "prepare-lees_edwards/nu~0.86/seed~1"
    )
    assert plan.sweeps[3].start_path == bulk.path  # the ladder stays in its geometry
    assert plan.packings() == [(0.86, 1, None), (0.86, 1, "lees_edwards")]
    assert study.run_config(cfg, bulk.geometry)["geometry"] == "lees_edwards"
    assert study.run_config(cfg, None) is cfg
    assert study.directory_geometry("sweep-lees_edwards") == "lees_edwards"
    assert study.directory_geometry("prepare") is None
    assert plan.find_shear("sweep-lees_edwards", "0.86", "1", "1") == plan.sweeps[3]
    assert study.geometries(cfg) == {"walls", "lees_edwards"}
    # the two geometries' packings differ in what they are made with
    walls_digest = provenance.prepare_inputs(cfg, 0.86, 1)
    bulk_digest = provenance.prepare_inputs(study.run_config(cfg, "lees_edwards"), 0.86, 1)
    assert walls_digest != bulk_digest


def test_the_study_geometry_set_per_protocol_changes_nothing(raw):
    """geometry: walls on a block of a walls study is the default: same paths, same digests."""
    plain = config.validate(raw)
    spelled = copy.deepcopy(raw)
    spelled["steady"]["geometry"] = "walls"
    spelled["sweeps"][0]["geometry"] = "walls"
    spelled["ramp"]["geometry"] = "walls"
    a, b = study.plan(plain), study.plan(config.validate(spelled))
    assert a == b
    assert [provenance.shear_inputs(plain, r) for r in a.shear_runs] == [
        provenance.shear_inputs(plain, r) for r in b.shear_runs
    ]


def test_response_needs_its_sources_in_bulk_shear(raw):
    """A walls study may continue a Lees-Edwards sweep with the colour field, not a walls one."""
    cfg = _mixed(raw)
    cfg["sweeps"] = [cfg["sweeps"][1]]
    cfg["response"] = {"enabled": True, "strain": 3.0}
    plan = study.plan(config.validate(cfg))
    assert plan.responses[0].path == "response-lees_edwards/nu~0.86/v~10/f~0.02/seed~1"
    cfg["sweeps"] = _mixed(raw)["sweeps"]
    with pytest.raises(ConfigError, match=r"^response.enabled: .* got geometry: walls"):
        config.validate(cfg)
    cfg["sweeps"][0]["geometry"] = "walls"
    with pytest.raises(ConfigError, match=r"got sweeps.0.geometry: walls"):
        config.validate(cfg)
    cfg["sweeps"][0]["geometry"] = "slab"
    with pytest.raises(ConfigError, match=r"^sweeps.0.geometry: 'slab' is not one of"):
        config.validate(cfg)


@pytest.mark.slow
def test_one_study_shears_both_geometries_and_tells_them_apart(raw, tmp_path):
    """The tiny mixed study end to end (tables only): each run made in its geometry (its
    meta.json), the sweep table with one sweep per geometry, the system rows labelled."""
    cfg = _mixed(raw)
    path = tmp_path / "mixed.yaml"
    path.write_text(yaml.safe_dump(cfg))
    results = tmp_path / "results" / cfg["study"]
    targets = [f"results/{cfg['study']}/tables/{t}.csv" for t in ("sweep", "sweep_runs")]
    proc = run_snakemake(tmp_path, *targets, "--cores", "2", "--configfile", str(path))
    assert "cost model, whole study: 5 shear runs" in proc.stdout + proc.stderr
    for run, geometry in (
        ("sweep/nu~0.86/v~1/seed~1", "walls"),
        ("sweep-lees_edwards/nu~0.86/v~1/seed~1", "lees_edwards"),
        ("prepare-lees_edwards/nu~0.86/seed~1", "lees_edwards"),
    ):
        assert json.loads((results / run / "meta.json").read_text())["geometry"] == geometry
    assert json.loads((results / "prepare/nu~0.86/seed~1/meta.json").read_text())["n_wall"] > 0
    runs = tables.read_table(results / "tables/sweep_runs.csv")
    assert sorted(runs["geometry"]) == ["lees_edwards"] * 2 + ["walls"] * 2
    sweep = tables.read_table(results / "tables/sweep.csv")
    by = sweep.groupby("geometry")["v_wall"].apply(sorted)
    assert by.to_dict() == {"lees_edwards": [1.0, 10.0], "walls": [1.0, 10.0]}
    # the two geometries give different states at the same nu and speed
    walls, bulk = (sweep[sweep["geometry"] == g] for g in ("walls", "lees_edwards"))
    assert not walls["T_k"].reset_index(drop=True).equals(bulk["T_k"].reset_index(drop=True))
