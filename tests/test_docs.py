"""The project's documentation stands alone.

No doc, docstring, template or workflow file refers to a design document
outside the project ("DESIGN ..."), to a sibling checkout ("../shared") or to
an absolute path of the machine it was written on; and every relative link in
the Markdown docs points to a file of the project.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent


def _machine_paths() -> dict[str, str]:
    """Patterns of this machine's own absolute paths: the checkout's parent directory, the
    home directory and the test runs' temporary tree, taken from the machine itself so that
    the check holds wherever the project is cloned."""
    prefixes = {
        f"{REPO_ROOT.parent}/": "absolute path of this machine",
        f"{Path.home()}/": "absolute path of this machine",
        str(Path(tempfile.gettempdir()) / "pytest"): "absolute path of a test run",
    }
    # the file system's root would match every path
    return {re.escape(p): why for p, why in prefixes.items() if p != "/"}


#: Patterns a self-contained doc must not contain, with why.
FORBIDDEN = {
    r"\bDESIGN\b": "reference to an external design document",
    r"\.\./shared": "reference to a sibling checkout",
    **_machine_paths(),
}

_LINK_RE = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
_IMAGE_RE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def _text_files() -> list[Path]:
    """README.md, docs/*.md, config/*.md, analysis/**/*.py, simulation/*.py,
    lammps_inputs/*, workflow/** -- the text files among them."""
    candidates = [REPO_ROOT / "README.md"]
    for pattern in (
        "docs/*.md",
        "config/*.md",
        "analysis/**/*.py",
        "simulation/*.py",
        "lammps_inputs/*",
        "workflow/**/*",
    ):
        candidates += sorted(REPO_ROOT.glob(pattern))
    files = []
    for path in candidates:
        if not path.is_file() or "__pycache__" in path.parts:
            continue
        data = path.read_bytes()
        if b"\0" in data:
            continue
        try:
            data.decode("utf-8")
        except UnicodeDecodeError:
            continue
        files.append(path)
    return files


def _markdown_docs() -> list[Path]:
    return [REPO_ROOT / "README.md", *sorted((REPO_ROOT / "docs").glob("*.md"))]


def test_the_scan_covers_the_docs_and_code():
    names = {p.relative_to(REPO_ROOT).as_posix() for p in _text_files()}
    for expected in (
        "README.md",
        "docs/analysis.md",
        "docs/reproduction.md",
        "analysis/core/settings.py",
        "simulation/runs.py",
        "lammps_inputs/in.shear.lmp",
        "workflow/schemas/config.schema.yaml",
    ):
        assert expected in names


@pytest.mark.parametrize("pattern", list(FORBIDDEN))
def test_no_outside_references(pattern):
    regex = re.compile(pattern)
    hits = []
    for path in _text_files():
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            if regex.search(line):
                hits.append(f"{path.relative_to(REPO_ROOT)}:{number}: {line.strip()[:120]}")
    assert hits == [], f"{FORBIDDEN[pattern]}:\n" + "\n".join(hits)


def _link_targets(path: Path) -> list[tuple[int, str]]:
    """``(line, target)`` of every Markdown link and image outside code spans and blocks."""
    targets = []
    in_fence = False
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if line.lstrip().startswith(("```", "~~~")):
            in_fence = not in_fence
            continue
        if in_fence:
            continue
        line = re.sub(r"`[^`]*`", "", line)
        targets += [(number, m.group(1)) for m in _LINK_RE.finditer(line)]
        targets += [(number, m.group(1)) for m in _IMAGE_RE.finditer(line)]
    return targets


def _is_relative(target: str) -> bool:
    return not (re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", target) or target.startswith(("#", "/")))


def test_relative_markdown_links_resolve():
    # (the docs currently have no relative links; this guards the ones added later)
    broken = []
    for doc in _markdown_docs():
        for number, target in _link_targets(doc):
            if not _is_relative(target):
                continue
            file_part = target.split("#", 1)[0].split("?", 1)[0]
            if not (doc.parent / file_part).exists():
                broken.append(f"{doc.relative_to(REPO_ROOT)}:{number}: {target}")
    assert broken == [], "broken relative links:\n" + "\n".join(broken)


def test_link_parser(tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text(
        "[a](docs/x.md) ![b](fig.png) [c](https://e.org) [d](#anchor) `[e](no.md)`\n"
        '```\n[f](in_fence.md)\n```\n[g](y.md#sec "title")\n'
    )
    assert _link_targets(doc) == [
        (1, "docs/x.md"),
        (1, "https://e.org"),
        (1, "#anchor"),
        (1, "fig.png"),
        (5, "y.md#sec"),
    ]
    assert [_is_relative(t) for t in ("docs/x.md", "https://e.org", "#anchor", "/abs")] == [
        True,
        False,
        False,
        False,
    ]
