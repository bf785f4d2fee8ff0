"""The templates share their common blocks through included files, nested includes too.

Every template reads its shared blocks (contact model, dumps, start state, ...) with
``include ${template_dir}/<file>``; in.ramp.lmp includes in.shear.lmp, which includes
more.  These tests check that the runner finds and stages every included file, that the
rerun digests cover them all, and that a template runs by hand from the project root with
no extra variable and from any other directory with ``-var template_dir``.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import REPO_ROOT

from simulation import config, provenance, runs
from simulation.lammps_runner import included_templates, resolve_executable, stage_inputs

TEMPLATE_DIR = REPO_ROOT / "lammps_inputs"
#: The top-level templates, every stage of every geometry.
TEMPLATES = sorted({name for stages in config.TEMPLATES.values() for name in stages.values()})
_INDEX_RE = re.compile(r"^\s*variable\s+(\S+)\s+index\s+(\S+)", re.MULTILINE)


def _included_files() -> list[Path]:
    """Every file some template includes that is not itself a top-level template."""
    found = {p for name in TEMPLATES for p in included_templates(TEMPLATE_DIR / name)}
    return sorted(p for p in found if p.name not in TEMPLATES)


def test_every_template_declares_template_dir_for_a_run_from_the_project_root():
    for name in TEMPLATES:
        own = dict(_INDEX_RE.findall((TEMPLATE_DIR / name).read_text()))
        assert REPO_ROOT / own["template_dir"] == TEMPLATE_DIR, name
        assert "-var template_dir" in (TEMPLATE_DIR / name).read_text(), name


def test_included_files_hold_no_defaults():
    """The defaults (with their units) stay at the top of the templates; an included file
    only says, in its header, which of them it expects.  A contact-law file
    (``contact_law_<law>.lmp``, chosen by ``contact_law``) is the exception: it declares the
    variables only its law reads, each with a comment, so that a law is one file."""
    included = _included_files()
    assert {p.name for p in included} >= {
        "contact_model.lmp",
        "contact_law_hooke.lmp",
        "contact_law_hertz.lmp",
        "shear_dumps.lmp",
    }
    for path in included:
        text = path.read_text()
        assert text.startswith(f"# {'-' * 75}\n# {path.name} -- "), path.name
        if path.name.startswith("contact_law_"):
            lines = [ln for ln in text.splitlines() if _INDEX_RE.match(ln)]
            assert lines and all("#" in ln for ln in lines), path.name
        elif path.name == "contact_model.lmp":
            assert _INDEX_RE.findall(text) == [("contact_law", "hooke")]
            assert "# Expects" in text
        else:
            assert _INDEX_RE.findall(text) == [], path.name
            assert "# Expects" in text, path.name


def test_included_templates_follows_nested_includes(tmp_path):
    shear = TEMPLATE_DIR / "in.shear.lmp"
    assert included_templates(TEMPLATE_DIR / "in.ramp.lmp") == [
        shear,
        *(
            TEMPLATE_DIR / n
            for n in (
                "start_or_resume.lmp",
                "dimension_2d.lmp",  # dimension_${dimension}d.lmp: every file it can name
                "dimension_3d.lmp",
                "contact_model.lmp",
                "contact_law_hertz.lmp",  # a variable file name: every file it can name
                "contact_law_hooke.lmp",
                "shear_dumps.lmp",
            )
        ),
    ]
    assert TEMPLATE_DIR / "contact_law_hertz.lmp" not in included_templates(
        TEMPLATE_DIR / "in.ramp.lmp", {"contact_law": "hooke"}
    )
    # an include in a subdirectory that includes again (once listed, however often included)
    (tmp_path / "sub").mkdir()
    (tmp_path / "in.top.lmp").write_text("include ${template_dir}/b.lmp\n")
    (tmp_path / "b.lmp").write_text("include ${template_dir}/sub/c.lmp\n")
    (tmp_path / "sub" / "c.lmp").write_text("include ${template_dir}/b.lmp\nprint c\n")
    assert included_templates(tmp_path / "in.top.lmp") == [
        tmp_path / "b.lmp",
        tmp_path / "sub/c.lmp",
    ]
    staged = stage_inputs(tmp_path / "in.top.lmp", tmp_path / "run")
    for name in ("in.top.lmp", "b.lmp", "sub/c.lmp"):
        assert (staged.parent / name).read_text() == (tmp_path / name).read_text()


def test_digests_cover_nested_includes(tmp_path):
    """Editing a file that in.shear.lmp includes changes the digest of in.ramp.lmp (which
    includes in.shear.lmp) and the checkpoint key of a ramp run."""
    templates = tmp_path / "lammps_inputs"
    shutil.copytree(TEMPLATE_DIR, templates)
    cfg = config.validate({"study": "x", "lammps": {"templates": str(templates)}})
    start = tmp_path / "start.restart"
    start.write_bytes(b"a start state")

    def digests() -> dict:
        return {
            **{name: provenance.template_digest(cfg, name) for name in TEMPLATES},
            "ramp key": runs.run_key(templates / "in.ramp.lmp", {}, start),
        }

    before = digests()
    with open(templates / "shear_dumps.lmp", "a") as fh:
        fh.write("# an edit\n")
    dumps_edited = digests()
    changed = {k for k in before if dumps_edited[k] != before[k]}
    assert changed == {
        "in.shear.lmp",
        "in.ramp.lmp",
        "in.le_shear.lmp",
        "in.le_ramp.lmp",
        "in.le_response.lmp",
        "ramp key",
    }
    with open(templates / "contact_model.lmp", "a") as fh:
        fh.write("# an edit\n")
    contact_edited = digests()
    assert all(contact_edited[k] != dumps_edited[k] for k in before)


def test_packing_digest_does_not_depend_on_where_the_templates_are(tmp_path):
    digests = []
    for where in ("a", "b"):
        shutil.copytree(TEMPLATE_DIR, tmp_path / where)
        cfg = config.validate({"study": "x", "lammps": {"templates": str(tmp_path / where)}})
        digests.append(provenance.prepare_inputs(cfg, 0.8, 1))
    assert digests[0] == digests[1]


def _lmp(
    cwd: Path, template: Path | str, variables: dict, log: Path
) -> subprocess.CompletedProcess:
    cmd = [resolve_executable("lmp"), "-in", str(template), "-log", str(log), "-nocite"]
    for name, value in variables.items():
        cmd += ["-var", name, str(value)]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)


@pytest.mark.slow
def test_hand_run_from_the_project_root_and_from_elsewhere(tmp_path):
    """A packing by hand from the project root (no template_dir), then the ramp (nested
    includes) by hand from a run directory, which needs ``-var template_dir``."""
    packing = {
        "n_flow": 20,
        "L_x": 6.0,
        "n_wall": 6,
        "n_col": 4,
        "n_row": 5,
        "nu": 0.6,
        "v_compress": 5.0,
        "relax_steps": 500,
        "thermo_every": 500,
        "restart_file": tmp_path / "prepared.restart",
        "snapshot_file": tmp_path / "prepared.atoms.gz",
        "summary_file": tmp_path / "prepare_summary.txt",
    }
    # every output (the log too) goes to tmp_path: nothing is written in the project root
    proc = _lmp(REPO_ROOT, "lammps_inputs/in.prepare.lmp", packing, tmp_path / "log.prepare")
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert "n_flow_final 20" in (tmp_path / "prepare_summary.txt").read_text()

    run_dir = tmp_path / "run"
    run_dir.mkdir()
    ramp = {"restart_file": tmp_path / "prepared.restart", "n_steps": 400, "sample_every": 200}
    # the default template_dir is relative to the project root
    failed = _lmp(run_dir, TEMPLATE_DIR / "in.ramp.lmp", ramp, run_dir / "log.failed")
    assert failed.returncode != 0
    assert "Cannot open input script lammps_inputs/in.shear.lmp" in failed.stdout + failed.stderr
    ramp["template_dir"] = TEMPLATE_DIR
    done = _lmp(run_dir, TEMPLATE_DIR / "in.ramp.lmp", ramp, run_dir / "log.lammps")
    assert done.returncode == 0, done.stdout[-2000:]
    assert "n_steps 400" in (run_dir / "shear_summary.txt").read_text()
    assert (run_dir / "atoms.dump").read_text().count("ITEM: TIMESTEP") == 3
    assert (run_dir / "contacts.dump").read_text().count("ITEM: TIMESTEP") == 3
