"""Property-based: any overlay of values on a shipped config plans or is refused naming a key.

Hypothesis lays random values (valid and invalid: numbers of every size and sign, integers
written as floats, strings, lists, mappings, None) on random keys of the schema over the
shipped configs; every result must either validate (and plan) or raise a ``ConfigError``
whose message starts with a key, never another exception.
"""

from __future__ import annotations

import copy
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from simulation import config, study
from simulation.config import ConfigError

REPO_ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted(
    p for p in (REPO_ROOT / "config").glob("*.yaml")
)  # whole studies; the overlays of config/robustness and config/sensitivity lay over them
BASES = {p.name: config.read_config_file(p) for p in SHIPPED}
#: A message that names what is wrong starts with a key path (or the top level) and a colon.
KEY_RE = re.compile(r"^(<top level>|[A-Za-z_][\w]*(\.[\w]+)*):")


def _leaf_paths(schema: dict, prefix: str = "") -> list[str]:
    """Dotted paths of the schema's properties (the first item of arrays of objects)."""
    paths = []
    for name, sub in schema.get("properties", {}).items():
        path = f"{prefix}{name}"
        paths.append(path)
        if sub.get("type") == "object":
            paths += _leaf_paths(sub, path + ".")
        elif sub.get("type") == "array" and isinstance(sub.get("items"), dict):
            paths += _leaf_paths(sub["items"], path + ".0.")
    return paths


PATHS = _leaf_paths(config.load_schema())

values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**12), max_value=10**12),
    st.floats(allow_nan=False, allow_infinity=False, width=64),
    st.integers(min_value=-5, max_value=5000).map(float),  # integers written as floats
    st.sampled_from(["", "2.0e5", "lees_edwards", "walls", "hooke", "spring", "x y"]),
    st.lists(st.floats(min_value=-1, max_value=50, allow_nan=False), max_size=4),
    st.lists(st.integers(min_value=-2, max_value=5), max_size=4),
    st.dictionaries(st.sampled_from(["nu", "v_wall", "strain", "x"]), st.floats(0, 2), max_size=2),
)


def _overlay(base: dict, path: str, value) -> dict:
    """``base`` with ``path`` set to ``value``; a path through a list goes through its first
    item (a mapping is put there, or in place of a value that is not a container)."""
    cfg = copy.deepcopy(base)
    node = cfg
    *parents, last = path.split(".")
    for key in parents:
        if isinstance(node, list):
            if not node or not isinstance(node[0], dict):
                node[:1] = [{}]
            node = node[0]
            continue
        if not isinstance(node.get(key), (dict, list)):
            node[key] = [] if key == "sweeps" else {}
        node = node[key]
    if isinstance(node, list):
        if not node or not isinstance(node[0], dict):
            node[:1] = [{}]
        node = node[0]
    node[last] = value
    return cfg


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
@settings(
    max_examples=80,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,  # the same examples on every run: a failure reproduces
)
@given(
    base=st.sampled_from(sorted(BASES)),
    changes=st.lists(st.tuples(st.sampled_from(PATHS), values), min_size=1, max_size=3),
)
def test_overlays_plan_or_are_refused_naming_a_key(base, changes):
    cfg = BASES[base]
    for path, value in changes:
        cfg = _overlay(cfg, path, value)
    try:
        validated = config.validate(cfg)
    except ConfigError as exc:
        assert KEY_RE.match(str(exc)), f"message names no key: {exc}"
        return
    study.plan(validated)  # a config that validates also plans
