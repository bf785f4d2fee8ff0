"""Bad input is refused before LAMMPS starts; LAMMPS errors surface with LAMMPS's own line."""

from __future__ import annotations

import copy
import re
from pathlib import Path

import pytest
import yaml

from simulation import config, runs
from simulation.config import ConfigError
from simulation.lammps_runner import LammpsError, build_command, run_lammps, template_variables

TESTS_DIR = Path(__file__).resolve().parent
REPO_ROOT = TESTS_DIR.parent


@pytest.fixture(scope="module")
def raw_tiny() -> dict:
    with open(TESTS_DIR / "configs" / "tiny.yaml") as fh:
        return yaml.safe_load(fh)


def _set(cfg: dict, path: str, value) -> dict:
    """Copy of ``cfg`` with the dotted ``path`` set (list indices as numbers); DELETE removes."""
    cfg = copy.deepcopy(cfg)
    *parents, last = path.split(".")
    node = cfg
    for key in parents:
        node = node[int(key)] if isinstance(node, list) else node.setdefault(key, {})
    if isinstance(node, list):
        last = int(last)
    if value is DELETE:
        del node[last]
    else:
        node[last] = value
    return cfg


DELETE = object()

# (path, bad value, key the message must start with, other text the message must hold)
BAD = [
    ("sweeps.0.min_time", 1e6, "sweeps.0.min_time", "max_time"),
    ("steady.min_time", 1e6, "steady.min_time", "max_time"),
    ("steady.nu", [0.95], "steady.nu.0", "0.92"),
    ("steady.nu", [0.0], "steady.nu.0", "minimum of 0"),
    ("sweeps.0.nu", 0.92, "sweeps.0.nu", "0.92"),
    ("ramp.nu_start", 1.2, "ramp.nu_start", "0.92"),
    ("steady.nu", [0.3], "steady.nu.0", "lattice_spacing"),  # below the lattice's own nu
    ("contact.e_n", 0.0, "contact.e_n", "minimum"),
    ("contact.e_n", 1.5, "contact.e_n", "maximum of 1"),
    ("contact.mu", -0.1, "contact.mu", "minimum of 0"),
    ("contact.mu", 1e9, "contact.mu", "maximum of 10"),  # no granular study means these
    ("system.n_flow", 10**9, "system.n_flow", "maximum of 10000000"),
    ("contact.k_n", 1e15, "contact.k_n", "maximum of 1000000000000"),
    ("system.wall_length", 1e9, "system.wall_length", "maximum of 100000"),
    ("system.initial_temperature", 1e9, "system.initial_temperature", "maximum"),
    ("contact.k_n", 0.0, "contact.k_n", "minimum"),
    ("contact.k_n", "2.0e5", "contact.k_n", "2.0e+5"),  # YAML 1.1 reads 2.0e5 as text
    ("contact.dt_per_tc", 0.2, "contact.dt_per_tc", "maximum of 0.1"),
    ("contact.damping_correction", "exact", "contact.damping_correction", "discrete"),
    ("system.n_flow", 0, "system.n_flow", "minimum of 1"),
    ("system.n_flow", "60", "system.n_flow", "integer"),
    ("system.n_flow", 60.5, "system.n_flow", "integer"),
    ("system.polydispersity", 0.6, "system.polydispersity", "maximum of 0.5"),
    ("system.size_distribution", "gaussian", "system.size_distribution", "bidisperse"),
    ("system.colour", "red", "system", "'colour' was unexpected"),
    ("stedy", {"nu": [0.8]}, "<top level>", "'stedy' was unexpected"),
    ("steady.v_wall", -1.0, "steady.v_wall", "minimum of 0"),
    ("steady.v_wall", 0.0, "steady.v_wall", "minimum of 0"),
    ("sweeps.0.v_wall", [0.0, 1.0], "sweeps.0.v_wall.0", "minimum of 0"),
    ("sweeps.0.v_wall", [1.0], "sweeps.0.v_wall", "too short"),
    ("ramp.v_wall", 0.0, "ramp.v_wall", "minimum of 0"),
    ("steady.v_wall", 1e6, "steady.v_wall", "of the skin"),  # 100 d_m per step
    ("sweeps.0.v_wall", [1.0, 500.0], "sweeps.0.v_wall.1", "of the skin"),
    ("ramp.v_wall", 300.0, "ramp.v_wall", "of the skin"),
    ("ramp.v_wall", [1.0, 300.0], "ramp.v_wall.1", "of the skin"),
    ("ramp.v_wall", [], "ramp.v_wall", "should be non-empty"),
    ("ramp.v_wall", [1.0, -1.0], "ramp.v_wall.1", "minimum of 0"),
    ("ramp.v_wall", [1.0, 1.0], "ramp.v_wall", "non-unique"),
    ("ramp.v_wall", [1.0, 1.0000001], "ramp.v_wall", "six significant digits"),
    ("ramp.v_wall", "fast", "ramp.v_wall", "not of type"),
    ("prepare.compression_speed", 1e3, "prepare.compression_speed", "of the skin"),
    ("steady.strain", -2.0, "steady.strain", "minimum of 0"),
    ("prepare.compression_speed", 0.0, "prepare.compression_speed", "minimum of 0"),
    ("analysis.cell_width", 100.0, "analysis.cell_width", "gap H"),
    ("analysis.window_frames", 50, "analysis.window_frames", "output.frames=12"),
    ("output.checkpoints", 20, "output.checkpoints", "output.frames=12"),
    ("output.frames", 1, "output.frames", "minimum of 2"),
    ("lammps.templates", "/nonexistent/templates", "lammps.templates", "does not exist"),
    ("ramp.nu_end", 0.70, "ramp.nu_end", "nu_start=0.7"),  # equal to nu_start
    ("ramp.nu_end", 0.60, "ramp.nu_end", "nu_start=0.7"),
    ("lammps.ranks", 4, "lammps.launcher", "{ranks}"),
    ("lammps.ranks", 0, "lammps.ranks", "minimum of 1"),
    ("seeds", [], "seeds", "should be non-empty"),
    ("seeds", [-1], "seeds.0", "minimum of 0"),
    ("study", "my study", "study", "does not match"),
    ("study", DELETE, "<top level>", "'study' is a required property"),
    ("dimension", 4, "dimension", "is not one of [2, 3]"),
    ("dimension", "3", "dimension", "is not one of [2, 3]"),
    ("system.box_depth", 1.0, "system.box_depth", "minimum of 2"),
    # the study as a whole (simulation/plan_checks.py)
    ("seeds", [1, 1], "seeds", "1 appear(s) more than once"),
    ("steady.nu", [0.80, 0.80], "steady.nu", "0.8 appear(s)"),
    ("steady.nu", [0.80, 0.8000000001], "steady.nu", "six significant digits"),
    ("sweeps.0.v_wall", [1.0, 1.0], "sweeps.0.v_wall", "1 appear(s)"),
    ("sweeps.0.seeds", [2, 2], "sweeps.0.seeds", "2 appear(s)"),
    (
        "sweeps",
        [{"nu": 0.86, "v_wall": [0.1, 1.0]}, {"nu": 0.86, "v_wall": [1.0, 10.0]}],
        "sweeps",
        "share the directory sweep/nu~0.86/v~1/seed~1",
    ),
    ("dimension", 2.0, "dimension", "must be an integer, got 2.0 (write 2)"),
    ("output.frames", 12.0, "output.frames", "must be an integer, got 12.0 (write 12)"),
    ("system.n_flow", 60.0, "system.n_flow", "(write 60)"),
    ("seeds", [1.0], "seeds.0", "(write 1)"),
    ("sweeps.0.max_time", 0.01, "sweeps.0.max_time", "too few for one window"),
    ("steady.max_time", 0.01, "steady.max_time", "too few for one window"),
    ("system.n_flow", 3, "system.n_flow", "less than 4 disk diameters"),
    ("ramp.nu_bins", [0.60, 0.75], "ramp.nu_bins.0", "outside the ramp"),
]


@pytest.mark.parametrize(
    "path, value, key, text",
    BAD,
    ids=[f"{p}={v!r}" if v is not DELETE else f"{p}-missing" for p, v, _, _ in BAD],
)
def test_bad_config_refused_naming_the_key(raw_tiny, path, value, key, text):
    bad = _set(raw_tiny, path, value)
    with pytest.raises(ConfigError) as info:
        config.validate(bad)
    message = str(info.value)
    assert message.startswith(key + ":"), message
    assert text in message, message


def test_bad_config_file_refused(raw_tiny, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(_set(raw_tiny, "contact.e_n", 2.0)))
    with pytest.raises(ConfigError, match="^contact.e_n:"):
        config.load_config(path)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "the config file is empty"),
        ("- 1\n- 2\n", "a config file must be a mapping of keys, got a list"),
        ("study: a\nstudy: b\n", "line 2: the key 'study' is given twice"),
        ("steady:\n  nu: [0.8]\n  nu: [0.86]\n", "line 3: the key 'nu' is given twice"),
        ("study: [unclosed\n", "not valid YAML"),
    ],
)
def test_config_files_refused_naming_the_file(tmp_path, text, message):
    path = tmp_path / "study.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=f"^{re.escape(str(path))}: .*{re.escape(message)}"):
        config.load_config(path)
    with pytest.raises(ConfigError, match="no such config file"):
        config.read_config_file(tmp_path / "missing.yaml")


def test_response_with_nothing_to_continue_and_too_short_responses(raw_tiny):
    le = _set(raw_tiny, "geometry", "lees_edwards")
    response = {"enabled": True, "source": "steady", "force": [0.02, 0.04], "strain": 30.0}
    bad = _set(_set(le, "response", response), "steady.nu", [])
    with pytest.raises(ConfigError, match=r"^response.enabled: no steady run to continue"):
        config.validate(bad)
    same = _set(le, "response", {**response, "force": [0.05, 0.0500000001]})
    with pytest.raises(ConfigError, match=r"^response.force: values must differ in the run paths"):
        config.validate(same)
    short = _set(_set(le, "response", {**response, "max_time": 0.5}), "ramp.enabled", False)
    with pytest.raises(ConfigError, match=r"^response.max_time: the response run .* covers strain"):
        config.validate(short)


def test_non_mapping_refused():
    with pytest.raises(ConfigError, match="mapping"):
        config.validate([1, 2, 3])


def test_good_configs_pass_and_fill_defaults(raw_tiny):
    cfg = config.validate(raw_tiny)
    assert cfg["contact"] == {
        "model": "hooke",
        "k_n": 2.0e5,
        "tangential": "viscous",
        "youngs_modulus": 1.0e7,
        "poisson": 0.3,
        "e_n": 0.5,
        "mu": 0.5,
        "dt_per_tc": 0.02,
        "damping_correction": "discrete",
        "skin": 0.2,
    }
    assert raw_tiny.get("contact") is None  # the input is not modified
    for name in ("config.yaml", "paper.yaml"):
        path = REPO_ROOT / "config" / name
        if path.exists():
            config.load_config(path)


def test_ranks_with_launcher_accepted(raw_tiny):
    cfg = _set(_set(raw_tiny, "lammps.ranks", 2), "lammps.launcher", "mpirun -np {ranks}")
    assert config.validate(cfg)["lammps"]["ranks"] == 2


def test_refused_config_never_reaches_lammps(raw_tiny, tmp_path, monkeypatch):
    """The stages only ever see validated configs; validation itself starts no process."""
    import subprocess

    def no_process(*args, **kwargs):
        raise AssertionError("a process was started during validation")

    monkeypatch.setattr(subprocess, "run", no_process)
    monkeypatch.setattr(subprocess, "Popen", no_process)
    with pytest.raises(ConfigError):
        config.validate(_set(raw_tiny, "contact.mu", -1.0))


# ---------------------------------------------------------------------------
# LAMMPS errors
# ---------------------------------------------------------------------------
@pytest.mark.slow
def test_lammps_error_quotes_the_error_line(tmp_path):
    template = tmp_path / "in.typo.lmp"
    template.write_text(
        "variable n index 3\nunits lj\natom_style sphere\n"
        "dimension 2\npair_styel gran/hooke 2e5 NULL 100 NULL 0.5 1\n"
    )
    run_dir = tmp_path / "run"
    with pytest.raises(LammpsError) as info:
        run_lammps(template, {"n": 4}, run_dir)
    log_errors = [
        ln.strip()
        for ln in (run_dir / "log.lammps").read_text().splitlines()
        if ln.startswith("ERROR")
    ]
    assert log_errors and "pair_styel" in log_errors[0]
    assert log_errors[0] in str(info.value)
    assert str(run_dir / "log.lammps") in str(info.value)


@pytest.mark.slow
def test_lammps_error_from_a_real_template(tiny_config, tmp_path):
    """in.shear.lmp with a missing restart: LAMMPS's own complaint reaches the caller."""
    template = config.template_dir(tiny_config) / "in.shear.lmp"
    with pytest.raises(LammpsError, match="ERROR.*(restart|open)"):
        run_lammps(template, {"restart_file": str(tmp_path / "missing.restart")}, tmp_path / "run")


def test_undeclared_variable_refused_before_lammps(tmp_path):
    template = tmp_path / "in.small.lmp"
    template.write_text("variable a index 1\nprint 'a = ${a}'\n")
    assert template_variables(template) == ["a"]
    with pytest.raises(ValueError, match=r"\['b'\].*not declared"):
        build_command(template, {"a": 1, "b": 2})
    with pytest.raises(ValueError, match="not declared"):
        run_lammps(template, {"b": 2}, tmp_path / "run")
    assert not (tmp_path / "run" / "log.lammps").exists()


def test_prepare_with_unreachable_nu_refused_before_lammps(tiny_config, tmp_path):
    with pytest.raises(ValueError, match="nu"):
        runs.prepare(tiny_config, 0.92, 1, tmp_path / "run")
    assert not (tmp_path / "run" / "log.lammps").exists()


@pytest.mark.parametrize(
    "geometry, response, text",
    [
        ("walls", {"enabled": True}, "response.enabled: needs geometry: lees_edwards"),
        (
            "lees_edwards",
            {"enabled": True, "strain": 2.0, "max_lag_strain": 2.0},
            "response.max_lag_strain: must be < response.strain",
        ),
        (
            "lees_edwards",
            {"enabled": True, "force": [0.0, 0.05]},
            "response.force: needs at least two positive amplitudes",
        ),
        (
            "lees_edwards",
            {"enabled": True, "force": [0.05, 0.05, 0.1]},
            "response.force: amplitudes must differ",
        ),
        (
            "lees_edwards",
            {"enabled": True, "fit_from_strain": 3.0},
            "response.fit_from_strain: must be < response.max_lag_strain",
        ),
        ("lees_edwards", {"force": [0.05]}, "response.force"),
    ],
)
def test_bad_response_block_refused(raw_tiny, geometry, response, text):
    raw = dict(raw_tiny, geometry=geometry, response=response)
    with pytest.raises(ConfigError, match=text):
        config.validate(raw)


def _raw_tiny_3d() -> dict:
    with open(TESTS_DIR / "configs" / "tiny3d.yaml") as fh:
        return yaml.safe_load(fh)


def test_tiny_3d_config_passes():
    cfg = config.validate(_raw_tiny_3d())
    assert cfg["dimension"] == 3 and cfg["system"]["box_depth"] == 4.0


def test_response_refused_in_3d():
    raw = dict(_raw_tiny_3d(), geometry="lees_edwards", response={"enabled": True})
    with pytest.raises(ConfigError, match="^response.enabled: .* 2D runs only, got dimension: 3"):
        config.validate(raw)


@pytest.mark.parametrize(
    "system, text",
    [
        ({"box_depth": 4.5}, "box_depth=4.5 must be a whole number of wall-sphere diameters"),
        ({"box_depth": 2.0, "lattice_spacing": 2.0}, "shorter than one lattice spacing"),
    ],
)
def test_3d_box_refused_naming_the_key(system, text):
    raw = _raw_tiny_3d()
    raw["system"].update(system)
    with pytest.raises(ConfigError, match=text):
        config.validate(raw)


def test_3d_volume_fraction_bound_names_the_dimension():
    raw = _raw_tiny_3d()
    raw["steady"]["nu"] = [0.80]
    with pytest.raises(ConfigError, match=r"^steady.nu.0: nu must lie in \(0, 0.75\) in 3D"):
        config.validate(raw)


def test_response_block_off_by_default(raw_tiny):
    cfg = config.validate(dict(raw_tiny))
    assert cfg["response"]["enabled"] is False


def test_overlays_merge_as_snakemake_lays_configfiles_over_each_other():
    """load_config(base, overlay) is the config the workflow runs with --configfile base
    overlay: mappings merged key by key, lists replaced whole."""
    from snakemake.utils import update_config

    base, overlay = REPO_ROOT / "config" / "paper.yaml", REPO_ROOT / "config" / "paper_bulk.yaml"
    merged = config.load_config(base, overlay)
    raw = yaml.safe_load(base.read_text())
    update_config(raw, yaml.safe_load(overlay.read_text()))
    assert merged == config.validate(raw)
    assert merged["study"] == "paper_bulk" and merged["geometry"] == "lees_edwards"
    assert merged["system"]["n_flow"] == 2000  # from the base
    assert merged["steady"]["nu"] == [] and merged["steady"]["strain"] == 3.0  # one key replaced
    assert [sw["nu"] for sw in merged["sweeps"]] == [0.80, 0.86]
