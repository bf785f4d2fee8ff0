"""Figures across studies: several studies' runs in one figure, e.g. two system sizes.

The workflow draws each study's figures from its own tables; to compare sizes or
geometries held in different studies at equal inertial number, draw
:func:`analysis.figures.flow.inertial_number_scaling` over all of them::

    python -m analysis.figures.across results/paper results/quick -o scaling.png

Each study's ``tables/steady_runs.csv`` and ``tables/sweep_runs.csv`` are read; the
figure tells the systems apart by their ``geometry`` and ``n_flow`` columns.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from matplotlib.figure import Figure

from ..study.studytables import finished_study
from . import figure_files, flow


def inertial_number_scaling(results) -> Figure:
    """:func:`analysis.figures.flow.inertial_number_scaling` of the runs of every study in
    ``results`` (directories ``results/<study>``)."""
    if not results:
        raise ValueError("inertial_number_scaling: give at least one results directory")
    studies = [finished_study(r) for r in results]
    first, *rest = studies
    others = [flow.runs_of(s.steady_runs, s.sweep_runs) for s in rest]
    return flow.inertial_number_scaling(first.steady_runs, first.sweep_runs, others=others)


def main(argv=None) -> None:
    """Draw the inertial-number scaling of several studies (module docstring)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+", help="results/<study> directories")
    ap.add_argument("-o", "--out", required=True, help="PNG file (a PDF beside it with --pdf)")
    ap.add_argument("--pdf", action="store_true", help="also write the PDF")
    args = ap.parse_args(argv)
    out = Path(args.out)
    figure_files.save(
        inertial_number_scaling(args.results), out, out.with_suffix(".pdf") if args.pdf else None
    )
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
