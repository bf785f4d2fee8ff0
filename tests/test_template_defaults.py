"""The defaults at the top of the LAMMPS templates give the physics their comments state.

Every template input is an ``index`` variable (``variable NAME index VALUE  # comment``).
The workflow always passes every one of them with ``-var``, so the defaults
only matter to a user who runs a template by hand, e.g.
``lmp -in lammps_inputs/in.shear.lmp -var restart_file prepared.restart``.
These tests check that such a run gets the workflow's physics: the defaults
of in.prepare.lmp are the workflow's values for the schema defaults at
nu = 0.80, the contact model of in.shear.lmp and in.ramp.lmp (which includes
in.shear.lmp) is the schema's, and a real LAMMPS collision with each
template's own defaults has the restitution e_n = 0.5 the comments state.
"""

from __future__ import annotations

import math
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from lammps_snippets import Snippet, head_on_pairs, read_final

from simulation import config, params, runs
from simulation.lammps_runner import included_templates, resolve_executable, template_variables

TEMPLATE_DIR = Path(__file__).resolve().parent.parent / "lammps_inputs"
TEMPLATES = (
    "in.prepare.lmp",
    "in.shear.lmp",
    "in.ramp.lmp",
    "in.le_prepare.lmp",
    "in.le_shear.lmp",
    "in.le_ramp.lmp",
)
#: Variables that name files or directories; their defaults are names for a hand run, not physics.
FILE_VARIABLES = {"restart_file", "snapshot_file", "summary_file", "template_dir"}
CONTACT_VARIABLES = ("k_n", "gamma_n", "mu", "dt", "skin")

_VARIABLE_RE = re.compile(r"^\s*variable\s+(\S+)\s+index\s+(\S+)")
_INCLUDE_RE = re.compile(r"^\s*include\s+\$\{template_dir\}/(\S+)")


def _index_lines(template: Path, known: dict | None = None) -> list[tuple[str, str, str]]:
    """``(name, value, line)`` of every index variable, includes expanded in place; a
    variable in an included file's name takes the value defined before it (``known``, the
    first definition), as LAMMPS does."""
    found, known = [], {} if known is None else known
    for line in template.read_text().splitlines():
        if match := _VARIABLE_RE.match(line):
            found.append((match.group(1), match.group(2), line))
            known.setdefault(match.group(1), match.group(2))
        elif match := _INCLUDE_RE.match(line):
            name = re.sub(r"\$\{(\w+)\}", lambda m: known[m.group(1)], match.group(1))
            found += _index_lines(template.parent / name, known)
    return found


def index_defaults(template: str | Path) -> dict[str, str]:
    """Effective default of each index variable of a template (as text).

    LAMMPS skips an ``index`` variable that is already defined, so the first
    definition wins; an ``include ${template_dir}/<file>`` is followed where it
    stands.  So in.ramp.lmp's own defaults (set before its include) override
    in.shear.lmp's, and every other default is in.shear.lmp's.
    """
    defaults: dict[str, str] = {}
    for name, value, _ in _index_lines(Path(template)):
        defaults.setdefault(name, value)
    return defaults


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _schema_contact() -> tuple[params.ContactModel, float]:
    contact = config.section_defaults("contact")
    return params.ContactModel.from_config(contact), float(contact["skin"])


# ---------------------------------------------------------------------------
# the parser reads what LAMMPS reads
# ---------------------------------------------------------------------------
def test_parser_finds_every_template_variable():
    for name in TEMPLATES:
        defaults = index_defaults(TEMPLATE_DIR / name)
        law = {"contact_law": defaults["contact_law"]}
        assert list(defaults) == template_variables(TEMPLATE_DIR / name, law)


@pytest.mark.slow
@pytest.mark.parametrize("name", TEMPLATES)
def test_lammps_sees_the_parsed_defaults(tmp_path, name):
    """LAMMPS itself, given the templates' variable lines in include order, prints the same values.

    This checks the first-definition-wins rule across in.ramp.lmp's include
    and that the trailing comments are not part of any value.
    """
    defaults = index_defaults(TEMPLATE_DIR / name)
    lines = [line for _, _, line in _index_lines(TEMPLATE_DIR / name)]
    lines += [f'print "DEFAULT {var}=${{{var}}}"' for var in defaults]
    (tmp_path / "in.defaults").write_text("\n".join(lines) + "\n")
    # plain lmp without any -var (run_lammps would pass template_dir)
    proc = subprocess.run(
        [resolve_executable("lmp"), "-in", "in.defaults", "-log", "none", "-nocite"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=True,
    )
    printed = dict(
        line.split(" ", 1)[1].split("=", 1)
        for line in proc.stdout.splitlines()
        if line.startswith("DEFAULT ")
    )
    assert printed == defaults


# ---------------------------------------------------------------------------
# (a) in.prepare.lmp: the workflow's values for the schema defaults at nu = 0.80
# ---------------------------------------------------------------------------
def test_prepare_defaults_are_the_workflows_values():
    variables, _, _ = runs.prepare_variables(config.validate({"study": "x"}), 0.80, 12345)
    defaults = index_defaults(TEMPLATE_DIR / "in.prepare.lmp")
    # the workflow passes every template input but the spring law's (viscous: their
    # defaults), and nothing else
    assert set(defaults) - set(params.SPRING_VARIABLES) == set(variables)
    # ... whose defaults are the viscous law and the spring the spring law would pass
    assert defaults["tangential"] == "viscous"
    k_t = params.TANGENTIAL_SPRING_RATIO * variables["k_n"]
    assert _number(defaults["k_t"]) == pytest.approx(k_t, rel=1e-12, abs=0.0)
    compared = 0
    for var in sorted(set(variables) - FILE_VARIABLES):
        expected, text = variables[var], defaults[var]
        if isinstance(expected, (int, float)) and not isinstance(expected, bool):
            value = _number(text)
            assert value is not None, f"{var}: default {text!r} is not a number"
            assert value == pytest.approx(float(expected), rel=1e-12, abs=0.0), (
                f"in.prepare.lmp default {var} = {text}, workflow passes {expected!r}"
            )
            if isinstance(expected, int):
                assert re.fullmatch(r"[+-]?\d+", text), f"{var}: integer default written as {text}"
            compared += 1
        else:
            assert text == str(expected), (
                f"in.prepare.lmp default {var} = {text}, workflow passes {expected!r}"
            )
    assert compared >= 20


def test_le_prepare_defaults_are_the_workflows_values():
    """in.le_prepare.lmp: the workflow's values for the schema defaults at nu = 0.80."""
    cfg = config.validate({"study": "x", "geometry": "lees_edwards", "ramp": {"enabled": False}})
    variables, _, _ = runs.prepare_variables(cfg, 0.80, 12345)
    defaults = index_defaults(TEMPLATE_DIR / "in.le_prepare.lmp")
    assert set(defaults) - set(params.SPRING_VARIABLES) == set(variables)
    for var in sorted(set(variables) - FILE_VARIABLES):
        expected, text = variables[var], defaults[var]
        if isinstance(expected, (int, float)):
            assert _number(text) == pytest.approx(float(expected), rel=1e-12, abs=0.0), var
        else:
            assert text == str(expected), var
    # the same packing recipe as the walls geometry, without the wall rows
    walls = index_defaults(TEMPLATE_DIR / "in.prepare.lmp")
    assert {k: v for k, v in walls.items() if k != "n_wall"} == defaults


def test_le_shear_defaults_are_the_schemas_protocol():
    """in.le_shear.lmp: v_wall (= gamma_dot L_y) is the schema's steady speed, from rest."""
    defaults = index_defaults(TEMPLATE_DIR / "in.le_shear.lmp")
    assert float(defaults["v_wall"]) == config.section_defaults("steady")["v_wall"]
    assert float(defaults["v_start"]) == 0.0
    shear = index_defaults(TEMPLATE_DIR / "in.shear.lmp")
    # the same run control and outputs as in.shear.lmp, the start profile's speed, and the
    # switch of the colour field (off: in.le_response.lmp turns it on)
    assert set(defaults) - {"v_start", "colour_field"} == set(shear)
    assert int(defaults["colour_field"]) == 0
    assert float(defaults["vy_wall"]) == 0.0


# ---------------------------------------------------------------------------
# (b) in.shear.lmp and in.ramp.lmp: the schema's contact model
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", TEMPLATES)
def test_contact_defaults_are_the_schemas(name):
    model, skin = _schema_contact()
    expected = {
        "k_n": model.k_n,
        "gamma_n": model.gamma_n,
        "mu": model.mu,
        "dt": model.dt,
        "skin": skin,
    }
    defaults = index_defaults(TEMPLATE_DIR / name)
    for var in CONTACT_VARIABLES:
        value = _number(defaults[var])
        assert value == pytest.approx(expected[var], rel=1e-12, abs=0.0), (
            f"{name}: default {var} = {defaults[var]}, schema's contact model {expected[var]!r}"
        )


def test_hertz_law_defaults_are_the_schemas():
    """contact_law_hertz.lmp's own defaults are the schema's Hertz constants, and its header
    states the time step the workflow passes for them (t_c/50 at v = 10)."""
    contact = config.section_defaults("contact")
    law_file = TEMPLATE_DIR / "contact_law_hertz.lmp"
    defaults = {n: v for n, v, _ in _index_lines(law_file)}
    assert float(defaults["youngs_modulus"]) == contact["youngs_modulus"]
    assert float(defaults["poisson"]) == contact["poisson"]
    assert float(defaults["e_n"]) == contact["e_n"]
    assert float(defaults["tangential_damping"]) == params.TANGENTIAL_DAMPING_RATIO
    model = params.HertzContact.from_config({**contact, "model": "hertz"}, 10.0)
    header = law_file.read_text()
    assert f"t_c = {model.t_c:.3g} tau" in header and f"dt = {model.dt:.2g} tau" in header


@pytest.mark.parametrize(
    "ramp_name, shear_name",
    [("in.ramp.lmp", "in.shear.lmp"), ("in.le_ramp.lmp", "in.le_shear.lmp")],
)
def test_ramp_takes_its_contact_model_from_the_included_shear_template(ramp_name, shear_name):
    own_text = (TEMPLATE_DIR / ramp_name).read_text()
    own = [m.group(1) for line in own_text.splitlines() if (m := _VARIABLE_RE.match(line))]
    # the shear template first, then the files it includes in turn
    shear_path = TEMPLATE_DIR / shear_name
    assert included_templates(TEMPLATE_DIR / ramp_name) == [
        shear_path,
        *included_templates(shear_path),
    ]
    # the ramp sets only its protocol, before the include; the contact model is the shear's
    assert set(own) == {"vy_wall", "n_steps", "template_dir"}
    ramp = index_defaults(TEMPLATE_DIR / ramp_name)
    shear = index_defaults(TEMPLATE_DIR / shear_name)
    for var in CONTACT_VARIABLES:
        assert ramp[var] == shear[var]
    # ... while the ramp's own protocol defaults do override the shear's
    assert float(ramp["vy_wall"]) < 0.0
    assert float(shear["vy_wall"]) == 0.0


# ---------------------------------------------------------------------------
# (c) a real collision with each template's own defaults: e_n = 0.5
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", TEMPLATES)
def test_template_defaults_are_underdamped(name):
    defaults = index_defaults(TEMPLATE_DIR / name)
    k_n, gamma_n = float(defaults["k_n"]), float(defaults["gamma_n"])
    m_eff = params.M_EFF_MEAN
    assert m_eff == 0.5
    # gran/hooke: m_eff x'' = -k_n x - m_eff gamma_n x'; critical damping at 2 sqrt(k_n/m_eff)
    assert 0.0 < gamma_n < 2.0 * math.sqrt(k_n / m_eff)


@pytest.mark.slow
@pytest.mark.parametrize("name", TEMPLATES)
def test_template_defaults_give_the_stated_restitution(tmp_path, name):
    """Two unit disks (m = 1, m_eff = 1/2) head-on at v_rel = 1, contact phase 1/2.

    Measured with LAMMPS 22Jul2025: e = 0.494989 for all three templates (-1.0%;
    the single-phase band at t_c/50 is -1.1% ... +1.9%, the phase mean is 0.5),
    equal to the velocity-Verlet recursion of simulation.params to 3e-15.
    """
    defaults = index_defaults(TEMPLATE_DIR / name)
    k_n, gamma_n, mu, dt = (float(defaults[v]) for v in ("k_n", "gamma_n", "mu", "dt"))
    v_rel = 1.0
    disks, phases = head_on_pairs((1.0, 1.0), 1, v_rel, dt)
    assert [d.mass for d in disks] == pytest.approx([1.0, 1.0], rel=1e-12)
    m_eff = disks[0].mass * disks[1].mass / (disks[0].mass + disks[1].mass)
    t_c = params.contact_time(k_n, gamma_n, m_eff)
    n_steps = int(5 + 2 * t_c / dt)
    final = read_final(
        Snippet(disks, k_n, gamma_n, mu, dt, n_steps, box=(-5.0, 5.0, -5.0, 5.0)).run(tmp_path)
    )
    # head-on: no motion off the x axis, and the disks have come apart
    assert np.all(np.abs(final["vy"]) < 1e-12) and np.all(np.abs(final["omegaz"]) < 1e-12)
    assert final["x"][1] - final["x"][0] > 1.0
    e = (final["vx"][1] - final["vx"][0]) / v_rel
    assert e == pytest.approx(0.5, rel=0.02)
    assert e == pytest.approx(
        params.restitution_velocity_verlet(k_n, gamma_n, m_eff, dt, phases[0]), abs=1e-9
    )
    # the centre of mass stays at rest
    assert abs(final["vx"][0] + final["vx"][1]) < 1e-12
