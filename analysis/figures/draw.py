"""Draw a study's figures from its tables, without the workflow:
``python -m analysis.figures STUDY_DIR OUT_DIR [NAME ...]``.

``STUDY_DIR`` is a ``results/<study>`` or a shipped ``docs/results/<study>`` directory; every
registered figure (:data:`analysis.figures.study_figures.STUDY_FIGURES`) whose tables are
all there, or the ones named, is written to ``OUT_DIR`` as PNG and PDF.  The geometry and
dimension that some figures label by come from the study's ``config.json`` where it has one.
"""

from __future__ import annotations

import argparse
import inspect
import json
from pathlib import Path

from ..core.tables import read_table
from .figure_files import save
from .study_figures import STUDY_FIGURES


def study_options(study_dir: Path) -> dict:
    """``geometry`` and ``dimension`` of the study's ``config.json`` (empty without one)."""
    path = Path(study_dir) / "config.json"
    if not path.exists():
        return {}
    config = json.loads(path.read_text())
    return {k: config[k] for k in ("geometry", "dimension") if k in config}


def drawable(study_dir) -> list[str]:
    """The registered figures whose tables are all in ``study_dir/tables``."""
    tables_dir = Path(study_dir) / "tables"
    return [
        name
        for name, figure in STUDY_FIGURES.items()
        if all((tables_dir / f"{t}.csv").exists() for t in figure.tables)
    ]


def draw_study(study_dir, out_dir, names=None) -> list[Path]:
    """Write the figures of ``names`` (default: every one whose tables exist) of the study in
    ``study_dir`` to ``out_dir``; returns the PNG files written.

    Raises
    ------
    KeyError
        If a name is not a registered figure.
    FileNotFoundError
        If a named figure's table is missing.
    """
    tables_dir = Path(study_dir) / "tables"
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    options = study_options(Path(study_dir))
    chosen = drawable(study_dir) if names is None else list(names)
    written = []
    for name in chosen:
        figure = STUDY_FIGURES[name]
        paths = [tables_dir / f"{t}.csv" for t in figure.tables]
        missing = [p for p in paths if not p.exists()]
        if missing:
            raise FileNotFoundError(f"{missing[0]}: figure {name!r} is drawn from it")
        accepted = inspect.signature(figure.draw).parameters
        kwargs = {k: v for k, v in options.items() if k in accepted}
        fig = figure.draw(*(read_table(p) for p in paths), **kwargs)
        png = out_dir / f"{name}.png"
        save(fig, png, out_dir / f"{name}.pdf")
        written.append(png)
    return written


def main(argv: list[str] | None = None) -> int:
    """Parse the command line and draw."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study_dir", type=Path)
    ap.add_argument("out_dir", type=Path)
    ap.add_argument("names", nargs="*", help="figures to draw (default: all the tables allow)")
    args = ap.parse_args(argv)
    for png in draw_study(args.study_dir, args.out_dir, args.names or None):
        print(png)
    return 0
