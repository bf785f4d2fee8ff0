"""The schema of a run's ``meta.json``: every key the simulation stages write, its type, the
protocols that have it, and the default the analysis reads for a file written before the key
existed.

One table for both sides: the simulation checks each record against it before writing
(:func:`check`, called by ``simulation.runs``), and :class:`analysis.core.runmeta.RunMeta`
takes its defaults from it (:func:`default`).  A key written but not listed here, a listed
key of the wrong type, or a required key missing is refused on write, naming the key, so the
writer and the reader cannot drift apart.

Units: lengths in d_m, times in tau, masses in m_d (LAMMPS ``lj`` with ``d_m = 1``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from .cells import WALLS

#: Protocols of a run: the packing, and the shear-like runs (those of
#: :data:`analysis.core.runmeta.SHEAR_PROTOCOLS`).
PREPARE = ("prepare",)
SHEAR = ("steady", "sweep", "ramp", "response")
ALL = PREPARE + SHEAR

#: A required key has no default; the reader raises if it is missing.
REQUIRED = object()


@dataclass(frozen=True)
class Key:
    """One key of ``meta.json``.

    Attributes
    ----------
    name : str
    types : tuple of type
        The JSON types its value may have (``None`` allowed where ``type(None)`` is listed).
    protocols : tuple of str
        The protocols whose record holds it.
    default : object
        What the reader takes where a file lacks it (:data:`REQUIRED`: the key must be there;
        a callable: computed from the rest of the record).
    laws : tuple of str
        The contact laws whose record holds it (empty: every law).
    """

    name: str
    types: tuple[type, ...]
    protocols: tuple[str, ...] = ALL
    default: Any = REQUIRED
    laws: tuple[str, ...] = ()


NUMBER = (float, int)
#: The optional keys of the spring law and of the records of later features: written where
#: they apply, absent otherwise.
OPTIONAL = None

KEYS: tuple[Key, ...] = (
    Key("protocol", (str,)),
    # the contact law (simulation.params: ContactModel.meta, HertzContact.meta)
    Key("contact_law", (str,), default="hooke"),
    Key("k_n", NUMBER, laws=("hooke",)),
    Key("gamma_n", NUMBER, laws=("hooke",)),
    Key("gamma_t", NUMBER, laws=("hooke",)),
    Key("tangential", (str,), default="viscous", laws=("hooke",)),
    Key("k_t", NUMBER, default=OPTIONAL, laws=("hooke",)),
    Key("youngs_modulus", NUMBER, laws=("hertz",)),
    Key("poisson", NUMBER, laws=("hertz",)),
    Key("E_eff", NUMBER, laws=("hertz",)),
    Key("G_eff", NUMBER, default=math.nan, laws=("hertz",)),
    Key("impact_speed", NUMBER, laws=("hertz",)),
    Key("mu", NUMBER),
    Key("e_n", NUMBER),
    Key("dt", NUMBER),
    Key("t_c", NUMBER),
    Key("v_star_unit", NUMBER),
    # the packing (every record: a shear run inherits it)
    Key("n_flow", (int,)),
    Key("n_wall", (int,)),
    Key("d_wall", NUMBER),
    Key("geometry", (str,), default=WALLS),
    Key("L_y", NUMBER, default=OPTIONAL),  # Lees-Edwards only: the box height
    Key("dimension", (int,), default=2),
    Key("L_x", NUMBER),
    Key("L_z", NUMBER, default=1.0),  # the depth of a 3D box; 1 in 2D
    Key("H", NUMBER),
    Key("nu", NUMBER),
    Key("A_flow", NUMBER),
    Key("seed", (int,)),
    Key("size_distribution", (str,)),
    Key("polydispersity", NUMBER),
    Key("lammps_version", (str,)),
    Key("files", (dict,)),
    Key("lammps_variables", (dict,)),
    # the packing's own
    Key("nu_target", NUMBER, PREPARE),
    Key("y_bottom", NUMBER, PREPARE),
    Key("y_top", NUMBER, PREPARE),
    Key("n_compress_steps", (int,), PREPARE),
    Key("relax_steps", (int,), PREPARE),
    # a shear-like run (simulation.runs.shear_meta)
    Key("nu_end", NUMBER, SHEAR),
    Key("H_end", NUMBER, SHEAR, default=lambda meta: meta["H"]),
    Key("v_wall", NUMBER, SHEAR),
    Key("vy_wall", NUMBER, SHEAR, default=0.0),
    Key("gamma_dot", NUMBER, SHEAR, default=OPTIONAL),  # Lees-Edwards only
    Key("v_star", NUMBER, SHEAR, default=math.nan),
    Key("n_steps", (int,), SHEAR),
    Key("sample_every", (int,), SHEAR),
    Key("n_frames", (int,), SHEAR),
    Key("strain", NUMBER, SHEAR),
    Key("time", NUMBER, SHEAR),
    Key("capped_by_time", (bool,), SHEAR),
    Key("strain_requested", NUMBER, SHEAR),
    Key("max_time", NUMBER, SHEAR),
    Key("min_time", NUMBER, SHEAR),
    Key("start", (str,), SHEAR, default="rest"),
    Key("predecessor", (str, type(None)), SHEAR),
    Key("strain_before", NUMBER, SHEAR, default=0.0),
    Key("packing", (str,), SHEAR),
    Key("checkpoint_every", (int,), SHEAR),
    Key("resumed_at_steps", (list,), SHEAR),
    Key("ranks", (int,), SHEAR),
    Key("power", (dict,), SHEAR, default=OPTIONAL),  # a run continued to a power target
    Key("response", (dict,), ("response",)),  # the colour field (runmeta.ResponseRecord)
)

#: Every key by name.
BY_NAME: dict[str, Key] = {key.name: key for key in KEYS}


def default(name: str, meta: Mapping) -> Any:
    """The value of ``name`` in ``meta``, or the schema's default for a file without it.

    Raises
    ------
    KeyError
        If the key is required (or not in the schema) and ``meta`` lacks it.
    """
    if name in meta:
        return meta[name]
    key = BY_NAME.get(name)
    if key is None or key.default is REQUIRED:
        raise KeyError(name)
    return key.default(meta) if callable(key.default) else key.default


def check(meta: Mapping, where: str = "meta.json") -> None:
    """Refuse a record that does not follow the schema: a key not in :data:`KEYS` or not of
    the record's protocol or contact law, a value of the wrong type, a required key missing.

    Raises
    ------
    ValueError
        Naming ``where`` and every offending key.
    """
    protocol = meta.get("protocol")
    if protocol not in ALL:
        raise ValueError(f"{where}: protocol {protocol!r} is none of {ALL}")
    law = meta.get("contact_law", "hooke")
    problems = []
    for name, value in meta.items():
        key = BY_NAME.get(name)
        if key is None:
            problems.append(f"{name!r} is not in the schema")
        elif protocol not in key.protocols or (key.laws and law not in key.laws):
            problems.append(f"{name!r} is not a key of a {protocol} run with the {law} law")
        elif not isinstance(value, key.types) or (type(value) is bool and bool not in key.types):
            kinds = "/".join(t.__name__ for t in key.types)
            problems.append(f"{name!r} is {type(value).__name__}, not {kinds}")
    for key in KEYS:
        applies = protocol in key.protocols and (not key.laws or law in key.laws)
        if applies and key.default is REQUIRED and key.name not in meta:
            problems.append(f"{key.name!r} is missing")
    if problems:
        raise ValueError(f"{where}: " + "; ".join(problems))
