"""Command line: print a study's reproduction numbers (:func:`analysis.study.reproduction.report`).

``python -m simulation.reproduce results/paper [--compare results/other ...]
[--robustness results/variant ...] [--reanalyze config/paper.yaml]``.  It lives here, not
in ``analysis``, because ``--reanalyze`` reads the study's YAML config for its analysis settings.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from analysis.study import reproduction

from .config import analysis_settings, load_config


def main(argv=None) -> None:
    """Parse the command line and print the report as Markdown."""
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("results", type=Path, help="results/<study> directory")
    ap.add_argument(
        "--compare", type=Path, nargs="*", default=(), help="other results/<study> directories"
    )
    ap.add_argument(
        "--robustness",
        type=Path,
        nargs="*",
        default=(),
        metavar="VARIANT",
        help="variant studies (another force law or parameter) compared with this one, the "
        "baseline: per observable the ratio, z and the verdict on 'only details'",
    )
    ap.add_argument(
        "--reanalyze",
        type=Path,
        metavar="CONFIG",
        help="also re-analyse the steady runs with other cell widths and windows "
        "(CONFIG: the study's config file, for its analysis settings)",
    )
    args = ap.parse_args(argv)
    for results in (args.results, *args.compare, *args.robustness):
        problem = reproduction.missing_tables(results)
        if problem:
            print(f"simulation.reproduce: {problem}", file=sys.stderr)
            raise SystemExit(1)
    print(reproduction.report(args.results, args.compare))
    if args.robustness:
        print(reproduction.robustness_report(args.robustness, args.results))
    if args.reanalyze:
        settings = analysis_settings(load_config(args.reanalyze))
        print("## Sensitivity to the cell width and the window length (steady runs)\n")
        print(
            reproduction.markdown_table(reproduction.analysis_sensitivity(args.results, settings))
        )


if __name__ == "__main__":
    main()
