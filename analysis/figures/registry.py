"""The registry of a study's figures: each figure declares its input tables where it is defined.

:func:`study_figure` registers a drawing function under its name with the aggregate tables
it is drawn from (basenames under ``results/<study>/tables/``, handed to it as positional
arguments in that order).  :data:`REGISTERED` fills as the family modules of :mod:`analysis.figures`
are imported; the workflow's ``figure`` rule, the ``all`` target and the figure tests read
``analysis.figures.study_figures.STUDY_FIGURES``, the same figures with the families in a
fixed order.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Callable

from matplotlib.figure import Figure

from .common import tidy_log_ticks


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

    The registered (and returned) function is the drawing function with its log axes tidied
    (:func:`.common.tidy_log_ticks`).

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

        @functools.wraps(draw)
        def tidied(*args, **kwargs) -> Figure:
            # every study figure's log axes labelled the one way (no overprinted minor labels)
            return tidy_log_ticks(draw(*args, **kwargs))

        REGISTERED[name] = StudyFigure(name, tidied, tuple(tables))
        return tidied

    return register
