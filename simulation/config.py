"""Study configuration: load, fill defaults from the schema, validate.

The schema ``workflow/schemas/config.schema.yaml`` is the single list of keys,
types, ranges and defaults.  :func:`load_config` applies it and then checks
the relations a schema cannot express (cell width against the gap, window
against the run length, ramp direction, templates present).  Every error is a
:class:`ConfigError` whose message starts with the offending key.
"""

from __future__ import annotations

import copy
import re
from pathlib import Path

import jsonschema
import yaml

from analysis.core.cells import LEES_EDWARDS, WALLS
from analysis.core.settings import AnalysisSettings, resolve

from . import params, plan_checks, study

#: Project root: run control belongs to this workflow and reads its schema and templates.
REPO_ROOT = Path(__file__).resolve().parent.parent
SCHEMA_PATH = REPO_ROOT / "workflow" / "schemas" / "config.schema.yaml"
#: The LAMMPS template of each stage, per geometry (``geometry`` in the config): frozen-disk
#: walls, or bulk shear in a periodic box (Lees-Edwards).
TEMPLATES = {
    WALLS: {"prepare": "in.prepare.lmp", "shear": "in.shear.lmp", "ramp": "in.ramp.lmp"},
    LEES_EDWARDS: {
        "prepare": "in.le_prepare.lmp",
        "shear": "in.le_shear.lmp",
        "ramp": "in.le_ramp.lmp",
        # the Einstein-relation response: bulk shear with a colour field (section response)
        "response": "in.le_response.lmp",
    },
}
#: Templates of the walls geometry (the default).
TEMPLATE_NAMES = tuple(TEMPLATES[WALLS].values())


#: Exponent numbers YAML 1.1 (PyYAML) leaves as strings: 2.0e5, 2e5, 2e+5 (only 2.0e+5 parses).
_YAML11_FLOAT_SLIP = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)[eE][+-]?\d+$")


class ConfigError(ValueError):
    """An invalid configuration value; the message names the key."""


def load_schema() -> dict:
    """The config JSON schema as a dict."""
    with open(SCHEMA_PATH) as fh:
        return yaml.safe_load(fh)


def _fill_defaults(instance, schema):
    """Insert schema defaults into ``instance`` recursively (objects and arrays of objects)."""
    if schema.get("type") == "object" and isinstance(instance, dict):
        for key, sub in schema.get("properties", {}).items():
            if key not in instance and "default" in sub:
                instance[key] = copy.deepcopy(sub["default"])
            if key in instance:
                _fill_defaults(instance[key], sub)
    elif schema.get("type") == "array" and isinstance(instance, list) and "items" in schema:
        for item in instance:
            _fill_defaults(item, schema["items"])


def _key_path(error: jsonschema.ValidationError) -> str:
    return ".".join(str(p) for p in error.absolute_path) or "<top level>"


def _hint(error: jsonschema.ValidationError) -> str:
    """Extra advice for the commonest YAML slip: 2.0e5 is a string in YAML 1.1."""
    if (
        error.validator == "type"
        and isinstance(error.instance, str)
        and _YAML11_FLOAT_SLIP.match(error.instance)
    ):
        return " (YAML reads '2.0e5' as text: write 2.0e+5 or 200000)"
    return ""


def validate(config: dict, check_templates: bool = True) -> dict:
    """Validate a config dict and return a copy with all defaults filled.

    Parameters
    ----------
    config : dict
        Raw configuration (e.g. parsed YAML).
    check_templates : bool
        Also require the LAMMPS templates to exist.

    Returns
    -------
    dict
        The completed configuration.

    Raises
    ------
    ConfigError
        On the first invalid value, naming its key and the allowed range.
    """
    if not isinstance(config, dict):
        raise ConfigError(f"<top level>: a mapping is required, got {type(config).__name__}")
    schema = load_schema()
    cfg = copy.deepcopy(config)
    _fill_defaults(cfg, schema)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        err = errors[0]
        raise ConfigError(f"{_key_path(err)}: {err.message}{_hint(err)}")
    _check_integers(cfg, schema, "")
    _check_relations(cfg, check_templates)
    plan_checks.check_plan(cfg, ConfigError)
    return cfg


def _check_integers(instance, schema: dict, key: str) -> None:
    """JSON Schema counts 2.0 as an integer; LAMMPS and the run paths do not: refuse a float
    wherever the schema says integer (``system.n_flow: 200.0`` -> write 200)."""
    integer = schema.get("type") == "integer" or (
        "enum" in schema and all(type(e) is int for e in schema["enum"])
    )
    if integer and isinstance(instance, float):
        hint = f" (write {int(instance)})" if instance.is_integer() else ""
        raise ConfigError(f"{key or '<top level>'}: must be an integer, got {instance!r}{hint}")
    if isinstance(instance, dict):
        for name, sub in schema.get("properties", {}).items():
            if name in instance:
                _check_integers(instance[name], sub, f"{key}.{name}" if key else name)
    elif isinstance(instance, list) and isinstance(schema.get("items"), dict):
        for i, item in enumerate(instance):
            _check_integers(item, schema["items"], f"{key}.{i}")


def section_defaults(section: str) -> dict:
    """Schema defaults of one config section (e.g. ``analysis``), for partial dicts in notebooks."""
    schema = load_schema()["properties"][section]
    filled: dict = {}
    _fill_defaults(filled, schema)
    return filled


def analysis_settings(cfg: dict) -> AnalysisSettings:
    """The :class:`analysis.core.settings.AnalysisSettings` of a validated config."""
    return resolve(cfg["analysis"])


def load_config(path: str | Path, *overlays: str | Path, check_templates: bool = True) -> dict:
    """Read a YAML config file (and overlays laid over it) and :func:`validate` it.

    Overlays merge as ``snakemake --configfile base.yaml overlay.yaml`` merges them: a
    mapping key by key, recursively, any other value (a list included) replaced whole.
    """
    raw: dict = {}
    for file in (path, *overlays):
        _lay_over(raw, read_config_file(file))
    return validate(raw, check_templates)


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key given twice in one mapping (PyYAML keeps the
    last value silently)."""


def _mapping_without_repeats(loader: yaml.SafeLoader, node, deep: bool = False) -> dict:
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise ConfigError(
                f"{loader.name}: line {key_node.start_mark.line + 1}: the key {key!r} is given "
                "twice in one mapping (YAML would keep the last value silently)"
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_repeats
)


def read_config_file(path: str | Path) -> dict:
    """One YAML config file as a mapping.

    Raises
    ------
    ConfigError
        Naming the file: missing, not YAML, empty, not a mapping, or a key given twice.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such config file")
    try:
        with open(path) as fh:
            data = yaml.load(fh, Loader=_UniqueKeyLoader)  # noqa: S506 (a SafeLoader)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {exc}") from None
    if data is None:
        raise ConfigError(f"{path}: the config file is empty")
    if not isinstance(data, dict):
        raise ConfigError(
            f"{path}: a config file must be a mapping of keys, got a {type(data).__name__}"
        )
    return data


def _lay_over(base: dict, overlay: dict) -> dict:
    """``overlay`` merged into ``base`` in place (nested mappings key by key)."""
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            _lay_over(base[key], value)
        else:
            base[key] = value
    return base


def _all_nu(cfg: dict) -> list[tuple[str, float]]:
    """Every volume fraction the study uses, with the key it comes from."""
    nus = [(f"steady.nu.{i}", nu) for i, nu in enumerate(cfg["steady"]["nu"])]
    nus += [(f"sweeps.{i}.nu", sw["nu"]) for i, sw in enumerate(cfg["sweeps"])]
    if cfg["ramp"]["enabled"]:
        nus += [("ramp.nu_start", cfg["ramp"]["nu_start"]), ("ramp.nu_end", cfg["ramp"]["nu_end"])]
    return nus


#: Largest fraction of the neighbour skin a wall disk may move in one time step: the lists
#: are checked every step and rebuilt after skin/2, and a wall that jumps a large part of the
#: skin per step would pass through flow disks between two checks.
MAX_WALL_STEP_PER_SKIN = 0.1


def _wall_speeds(cfg: dict) -> list[tuple[str, float]]:
    """Every wall speed of the study [d_m/tau], with the key it comes from."""
    speeds = [
        ("prepare.compression_speed", cfg["prepare"]["compression_speed"]),
        ("steady.v_wall", cfg["steady"]["v_wall"]),
    ]
    speeds += [
        (f"sweeps.{i}.v_wall.{k}", v)
        for i, sw in enumerate(cfg["sweeps"])
        for k, v in enumerate(sw["v_wall"])
    ]
    if cfg["ramp"]["enabled"]:
        ramp = study.ramp_speeds(cfg)
        keys = [f"ramp.v_wall.{k}" for k in range(len(ramp))]
        speeds += zip(keys if isinstance(cfg["ramp"]["v_wall"], list) else ["ramp.v_wall"], ramp)
    return speeds


def impact_speed(cfg: dict) -> float:
    """Largest relative impact speed of two disks in the study [d_m/tau].

    The fastest wall (a flow disk hit by a wall disk moving at that speed), or three times
    the rms relative speed ``sqrt(4 T/m_d)`` of two disks at the initial temperature of the
    preparation, whichever is larger.  It sets the Hertz time step, whose contact time
    shrinks as ``v^(-1/5)``.
    """
    thermal = 3.0 * (4.0 * cfg["system"]["initial_temperature"] / params.M_MEAN) ** 0.5
    return max([v for _, v in _wall_speeds(cfg)] + [thermal])


def contact_model(cfg: dict):
    """The study's contact law (:func:`simulation.params.contact_model`): linear springs, or
    Hertz-Mindlin with the time step of the study's :func:`impact_speed`."""
    return params.contact_model(cfg["contact"], impact_speed(cfg))


def _check_relations(cfg: dict, check_templates: bool) -> None:
    system = cfg["system"]
    try:
        contact = contact_model(cfg)
    except ValueError as exc:
        raise ConfigError(f"contact: {exc}") from None
    skin = cfg["contact"]["skin"]
    v_max = MAX_WALL_STEP_PER_SKIN * skin / contact.dt
    for key, v in _wall_speeds(cfg):
        if v > v_max:
            raise ConfigError(
                f"{key}: must be <= {v_max:.4g} d_m/tau (a wall disk may move at "
                f"most {MAX_WALL_STEP_PER_SKIN} of the skin {skin} d_m per step "
                f"dt = {contact.dt:.4g} tau), got {v}"
            )
    runs = [("steady", cfg["steady"])] + [(f"sweeps.{i}", sw) for i, sw in enumerate(cfg["sweeps"])]
    for key, section in runs:
        if section["min_time"] > section["max_time"]:
            raise ConfigError(
                f"{key}.min_time: must be <= {key}.max_time={section['max_time']}, "
                f"got {section['min_time']}"
            )
        if ("power" in section) != ("max_strain" in section):
            given, missing = ("power", "max_strain")
            if "max_strain" in section:
                given, missing = missing, given
            raise ConfigError(
                f"{key}.{missing}: needed with {key}.{given} (a run continued to a power "
                f"target needs a cap on its strain, and a cap a target)"
            )
        if "max_strain" in section and section["max_strain"] < section["strain"]:
            raise ConfigError(
                f"{key}.max_strain: must be >= {key}.strain={section['strain']} (the first "
                f"chunk), got {section['max_strain']}"
            )
    ramp = cfg["ramp"]
    if ramp["enabled"] and ramp["nu_end"] <= ramp["nu_start"]:
        raise ConfigError(
            f"ramp.nu_end: must be > ramp.nu_start={ramp['nu_start']}, got {ramp['nu_end']}"
        )
    # every packing must be reachable from the lattice, and its gap must hold a cell
    for key, nu in _all_nu(cfg):
        try:
            pk = params.packing(system, nu, cfg["dimension"])
        except ValueError as exc:
            raise ConfigError(f"{key}: {exc}") from None
        if pk.H_nominal < plan_checks.MIN_GAP_DIAMETERS * params.D_MEAN:
            raise ConfigError(
                f"system.n_flow: the gap at {key}={nu} is {pk.H_nominal:.3g} d_m, less than "
                f"{plan_checks.MIN_GAP_DIAMETERS:g} disk diameters: raise system.n_flow or "
                "lower system.wall_length"
            )
        if cfg["analysis"]["cell_width"] > pk.H_nominal:
            raise ConfigError(
                f"analysis.cell_width: must be <= the gap H={pk.H_nominal:.3g} d_m "
                f"at nu={nu}, got {cfg['analysis']['cell_width']}"
            )
    if cfg["analysis"]["window_frames"] > cfg["output"]["frames"]:
        raise ConfigError(
            f"analysis.window_frames: must be <= output.frames="
            f"{cfg['output']['frames']}, got {cfg['analysis']['window_frames']}"
        )
    if cfg["output"]["checkpoints"] > cfg["output"]["frames"]:
        raise ConfigError(
            f"output.checkpoints: must be <= output.frames="
            f"{cfg['output']['frames']}, got {cfg['output']['checkpoints']}"
        )
    response = cfg["response"]
    if response["enabled"] and cfg["dimension"] != 2:
        raise ConfigError(
            f"response.enabled: the colour-field response (the Einstein relation) is "
            f"implemented for 2D runs only, got dimension: {cfg['dimension']}"
        )
    if response["enabled"]:
        # the runs a response run continues, each in its own geometry (the study's by default)
        sources = (
            [("steady.geometry", cfg["steady"])]
            if response["source"] == "steady"
            else [(f"sweeps.{i}.geometry", sw) for i, sw in enumerate(cfg["sweeps"])]
        )
        for key, section in sources:
            geometry = section.get("geometry") or cfg["geometry"]
            if geometry != LEES_EDWARDS:
                where = key if "geometry" in section else "geometry"
                raise ConfigError(
                    f"response.enabled: needs geometry: {LEES_EDWARDS} for the runs it "
                    f"continues (a colour field along y pushes the disks into the walls), "
                    f"got {where}: {geometry}"
                )
    positive = [f for f in response["force"] if f > 0]
    if response["enabled"] and len(positive) < 2:
        raise ConfigError(
            f"response.force: needs at least two positive amplitudes (the linear-response "
            f"check), got {response['force']}"
        )
    if response["enabled"] and len(set(response["force"])) < len(response["force"]):
        raise ConfigError(f"response.force: amplitudes must differ, got {response['force']}")
    if response["enabled"] and response["fit_from_strain"] >= response["max_lag_strain"]:
        raise ConfigError(
            f"response.fit_from_strain: must be < response.max_lag_strain="
            f"{response['max_lag_strain']}, got {response['fit_from_strain']}"
        )
    if response["enabled"] and response["max_lag_strain"] >= response["strain"]:
        raise ConfigError(
            f"response.max_lag_strain: must be < response.strain={response['strain']}, "
            f"got {response['max_lag_strain']}"
        )
    lm = cfg["lammps"]
    if lm["ranks"] > 1 and "{ranks}" not in lm["launcher"]:
        raise ConfigError(
            f"lammps.launcher: must contain {{ranks}} when lammps.ranks > 1, got {lm['launcher']!r}"
        )
    if check_templates:
        tdir = template_dir(cfg)
        for name in (n for g in sorted(study.geometries(cfg)) for n in TEMPLATES[g].values()):
            if not (tdir / name).is_file():
                raise ConfigError(f"lammps.templates: {tdir / name} does not exist")


def template_name(cfg: dict, stage: str) -> str:
    """File name of the template of ``stage`` (prepare, shear, ramp) for the config's geometry."""
    return TEMPLATES[cfg["geometry"]][stage]


def template_dir(cfg: dict) -> Path:
    """Absolute directory of the LAMMPS templates (relative paths from the repo root)."""
    tdir = Path(cfg["lammps"]["templates"])
    return tdir if tdir.is_absolute() else REPO_ROOT / tdir
