"""The figures of a study, drawn from its aggregate tables (matplotlib, no pyplot).

Each figure function takes tidy DataFrames (as the workflow's aggregate rules write them) and
returns a :class:`matplotlib.figure.Figure`; :func:`analysis.figure_files.save` writes it.
Energies are per particle in ``m_d (d_m/tau)^2``; Figs. 1 and 2 scale them by ``v^2`` as the
paper does (the mean disk mass is 1, so the paper's further scaling by the mean mass is
implicit).  The figures are plain ``Figure`` objects: importing these modules sets no
backend and registers nothing with pyplot, so a notebook's matplotlib setup is left alone.
The tables of 3D runs (spheres) have the same columns, so every figure draws them alike.

By family, one module each: :mod:`.paper` (the paper's Figs. 1-4 and the band width),
:mod:`.distributions`, :mod:`.flow` (E_e/T_k against R_E, the rheology, the
inertial-number scaling, the heat profiles) and :mod:`.temperatures` (the effective
temperatures); :mod:`.common` holds what they share.  Each study figure declares its tables
with :func:`.registry.study_figure`; :data:`STUDY_FIGURES` lists them.
"""

from . import distributions, flow, paper, temperatures
from .distributions import (
    energy_distributions,
    force_distributions,
    scaled_energy_distributions,
    velocity_distributions,
)
from .flow import (
    elastic_kinetic_ratio,
    heat_profiles,
    inertial_number_scaling,
    rheology,
    runs_of,
)
from .paper import band_width, fig1_profiles, fig2_timeseries, fig3_tg_vs_u, fig4_temperatures
from .registry import REGISTERED
from .temperatures import effective_temperatures, temperature_comparison

#: Every study figure by name (:class:`.registry.StudyFigure`): the paper's first, then the
#: distributions, the mechanics and the temperatures, each family in definition order.
STUDY_FIGURES = {
    name: figure
    for family in (paper, distributions, flow, temperatures)
    for name, figure in REGISTERED.items()
    if figure.draw.__module__ == family.__name__
}

__all__ = [
    "STUDY_FIGURES",
    "band_width",
    "effective_temperatures",
    "elastic_kinetic_ratio",
    "energy_distributions",
    "fig1_profiles",
    "fig2_timeseries",
    "fig3_tg_vs_u",
    "fig4_temperatures",
    "force_distributions",
    "heat_profiles",
    "inertial_number_scaling",
    "rheology",
    "runs_of",
    "scaled_energy_distributions",
    "temperature_comparison",
    "velocity_distributions",
]
