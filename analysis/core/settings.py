"""Analysis settings: cells, windows, temperatures and fits, with their defaults.

The workflow's config schema (``workflow/schemas/config.schema.yaml``,
section ``analysis``) states the same keys and defaults for the pipeline; a
test checks that the two agree.  The analysis library takes either an
:class:`AnalysisSettings` or a plain (possibly partial) dict, e.g. from a
notebook: missing keys get the defaults below, unknown keys are refused.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..stats.stationarity import DEFAULT_MAX_CORRELATION, DEFAULT_POWER
from .dimension import INERTIA_DISK

#: Definitions of the energy fluctuation dU^2 (see :mod:`analysis.frame.energies`).
DU2_DEFINITIONS = ("comoving", "lab", "system")
#: Forms of the model temperature T_m (see :mod:`analysis.study.thermo`).
TM_FORMS = ("sqrt_ratio", "printed")


@dataclass(frozen=True)
class AnalysisSettings:
    """How a run is cut into cells and windows and how the sweep is fitted.

    Attributes
    ----------
    cell_width : float
        Width of the y-strips [d_m].
    x_bins : int
        Number of x-bins per strip.
    window_frames : int
        Frames per time window (N_t).
    transient_fraction : float
        Leading fraction of the frames of a steady or sweep run dropped as transient.
    beta : float
        Rotational weight in T_k; 1/2 makes ``(beta/4) m d^2 omega^2`` the
        rotational energy of a uniform disk (the paper prints 1/4).  A 2D setting: a 3D
        run takes the sphere's 2/5 and refuses any other value
        (:attr:`analysis.core.runmeta.RunLayout.beta`).
    du2 : str
        Definition of dU^2 and its matching U, one of :data:`DU2_DEFINITIONS`.
    tm_form : str
        Form of T_m, one of :data:`TM_FORMS`.
    fit_min_U : float
        Smallest U in the power-law fit [m_d (d_m/tau)^2].
    slow_fraction : float
        Fraction of the slowest speeds in the ln v fits.
    steady_only : bool
        Fit only the sweep points that pass the stationarity test.
    steady_sigma : float
        Drift (in standard errors) above which a run is not steady ...
    steady_tolerance : float
        ... unless the drift, relative over the analysed span, is at most this.
    steady_max_correlation : float
        Largest lag-1 correlation of successive windows the drift test is calibrated for
        (:mod:`analysis.stats.drift_null`).
    steady_power : float
        Probability with which the reported detectable drift is found.
    """

    cell_width: float = 2.0
    x_bins: int = 1
    window_frames: int = 10
    transient_fraction: float = 0.25
    beta: float = INERTIA_DISK
    du2: str = "comoving"
    tm_form: str = "sqrt_ratio"
    fit_min_U: float = 0.0
    slow_fraction: float = 0.5
    steady_only: bool = True
    steady_sigma: float = 3.0
    steady_tolerance: float = 0.1
    steady_max_correlation: float = DEFAULT_MAX_CORRELATION
    steady_power: float = DEFAULT_POWER

    def __post_init__(self):
        if self.cell_width <= 0:
            raise ValueError(f"analysis.cell_width: must be > 0, got {self.cell_width}")
        if self.x_bins < 1:
            raise ValueError(f"analysis.x_bins: must be >= 1, got {self.x_bins}")
        if self.window_frames < 1:
            raise ValueError(f"analysis.window_frames: must be >= 1, got {self.window_frames}")
        if not 0.0 <= self.transient_fraction < 1.0:
            raise ValueError(
                f"analysis.transient_fraction: must lie in [0, 1), got {self.transient_fraction}"
            )
        if self.du2 not in DU2_DEFINITIONS:
            raise ValueError(f"analysis.du2: must be one of {DU2_DEFINITIONS}, got {self.du2!r}")
        if self.tm_form not in TM_FORMS:
            raise ValueError(f"analysis.tm_form: must be one of {TM_FORMS}, got {self.tm_form!r}")
        if not 0.0 < self.slow_fraction <= 1.0:
            raise ValueError(
                f"analysis.slow_fraction: must lie in (0, 1], got {self.slow_fraction}"
            )
        if self.steady_sigma <= 0:
            raise ValueError(f"analysis.steady_sigma: must be > 0, got {self.steady_sigma}")
        if self.steady_tolerance < 0:
            raise ValueError(
                f"analysis.steady_tolerance: must be >= 0, got {self.steady_tolerance}"
            )
        if not 0.0 <= self.steady_max_correlation <= 0.99:
            raise ValueError(
                "analysis.steady_max_correlation: must lie in [0, 0.99], got "
                f"{self.steady_max_correlation}"
            )
        if not 0.5 <= self.steady_power < 1.0:
            raise ValueError(
                f"analysis.steady_power: must lie in [0.5, 1), got {self.steady_power}"
            )

    def replace(self, **changes) -> "AnalysisSettings":
        """A copy with some settings changed (e.g. another cell width for a re-analysis)."""
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict:
        """The settings as a plain dict."""
        return dataclasses.asdict(self)


def resolve(values: "AnalysisSettings | dict | None" = None) -> AnalysisSettings:
    """Settings from an :class:`AnalysisSettings`, a partial dict or None (all defaults).

    Raises
    ------
    ValueError
        For an unknown key (naming it) or a value out of range.
    """
    if isinstance(values, AnalysisSettings):
        return values
    values = dict(values or {})
    known = {f.name for f in dataclasses.fields(AnalysisSettings)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise ValueError(f"analysis: unknown setting(s) {unknown}; known: {sorted(known)}")
    return AnalysisSettings(**values)
