"""The registry of a study's figures: each figure declares its input tables where it is defined.

:func:`study_figure` registers a drawing function under its name with the aggregate tables
it is drawn from (basenames under ``results/<study>/tables/``, handed to it as positional
arguments in that order).  :data:`REGISTERED` fills as the family modules of :mod:`analysis.figures`
are imported; the workflow's ``figure`` rule, the ``all`` target and the figure tests read
``analysis.figures.study_figures.STUDY_FIGURES``, the same figures with the families in a
fixed order.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from matplotlib.figure import Figure


@dataclass(frozen=True)
class StudyFigure:
    """One figure of a study: its ``name`` (the file stem), its ``draw`` function and the
    ``tables`` it is drawn from."""

    name: str
    draw: Callable[..., Figure]
    tables: tuple[str, ...]


#: Every registered figure by name, in the order of registration.
REGISTERED: dict[str, StudyFigure] = {}


def study_figure(*tables: str) -> Callable[[Callable[..., Figure]], Callable[..., Figure]]:
    """Register the decorated function as a study figure drawn from ``tables``.

    Parameters
    ----------
    *tables : str
        Aggregate table basenames, in the order of the function's positional arguments.

    Raises
    ------
    ValueError
        If no table is given, or a figure of that name is registered already.
    """
    if not tables:
        raise ValueError("a study figure is drawn from at least one table")

    def register(draw: Callable[..., Figure]) -> Callable[..., Figure]:
        name = draw.__name__
        if name in REGISTERED:
            raise ValueError(f"study figure {name!r} is registered twice")
        REGISTERED[name] = StudyFigure(name, draw, tuple(tables))
        return draw

    return register
