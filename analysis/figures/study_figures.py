"""Every study figure, in a fixed order: the paper's first, then the distributions, the
mechanics and the temperatures (the families registered with :func:`.registry.study_figure`)."""

from __future__ import annotations

from . import distributions, flow, paper, temperatures
from .registry import REGISTERED, StudyFigure

#: Every study figure by name (:class:`.registry.StudyFigure`), each family in definition
#: order.
STUDY_FIGURES: dict[str, StudyFigure] = {
    name: figure
    for family in (paper, distributions, flow, temperatures)
    for name, figure in REGISTERED.items()
    if figure.draw.__module__ == family.__name__
}
