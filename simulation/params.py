"""The parameter model: one place where every derived number is computed.

Units are LAMMPS ``lj`` units with the mean flow-disk diameter ``d_m = 1`` and
the mass of a disk (or, in 3D, a sphere) of diameter ``d_m`` equal to 1 (areal density
``4/pi``, volume density ``6/pi``).
Times are in the LAMMPS time unit ``tau``; speeds in ``d_m / tau``.

The config (validated by :mod:`simulation.config`) holds only independent inputs
(``k_n``, ``e_n``, ``mu``, ``nu``, wall speed, run lengths, ...).  Everything
that follows from them -- the damping ``gamma_n`` for the requested
restitution, the binary contact time ``t_c``, the time step, the lattice, the
number of steps and the sampling interval -- is computed here and handed to
LAMMPS as ``-var`` values, then recorded in each run's ``meta.json``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import asdict, dataclass

# the analysis's Hertz law, so that the time step and the energies use one K
from analysis.core.contact_law import hertz_prefactor

# the analysis's list of dimensions and its check (the templates build both)
from analysis.core.dimension import check as check_dimension

#: Areal density that gives a disk of diameter 1 the mass 1 (``set density/disc``).
DISK_DENSITY = 4.0 / math.pi
#: Volume density that gives a sphere of diameter 1 the mass 1 (``set density``).
SPHERE_DENSITY = 6.0 / math.pi
#: Mean flow-disk diameter, the length unit.
D_MEAN = 1.0
#: Mass of a disk of the mean diameter, the mass unit.
M_MEAN = DISK_DENSITY * math.pi * D_MEAN**2 / 4.0
#: Reduced mass of the mean pair (two mean disks), used to define gamma_n and t_c.
M_EFF_MEAN = M_MEAN / 2.0


# --------------------------------------------------------------------------
# contact model
# --------------------------------------------------------------------------
def gamma_n_analytic(e_n: float, k_n: float, m_eff: float = M_EFF_MEAN) -> float:
    """Normal damping of the linear spring-dashpot for a restitution ``e_n``.

    For ``m_eff x'' = -k_n x - m_eff gamma_n x'`` (LAMMPS ``gran/hooke``) the
    restitution is ``exp(-gamma_n t_c / 2)`` with
    ``t_c = pi / sqrt(k_n/m_eff - gamma_n^2/4)``, hence
    ``gamma_n = 2 w0 |ln e| / sqrt(pi^2 + ln^2 e)``, ``w0 = sqrt(k_n/m_eff)``.

    Parameters
    ----------
    e_n : float
        Normal coefficient of restitution, in (0, 1].
    k_n : float
        Normal spring constant [m_d / tau^2].
    m_eff : float
        Reduced mass of the pair [m_d].

    Returns
    -------
    float
        ``gamma_n`` [1/tau].
    """
    _check_restitution(e_n)
    w0 = math.sqrt(k_n / m_eff)
    ln_e = math.log(e_n)
    return 2.0 * w0 * abs(ln_e) / math.sqrt(math.pi**2 + ln_e**2)


def contact_time(k_n: float, gamma_n: float, m_eff: float = M_EFF_MEAN) -> float:
    """Duration of a binary collision of the linear spring-dashpot [tau].

    Parameters
    ----------
    k_n : float
        Normal spring constant [m_d / tau^2].
    gamma_n : float
        Normal damping [1/tau].
    m_eff : float
        Reduced mass [m_d].
    """
    w_sq = k_n / m_eff - 0.25 * gamma_n**2
    if w_sq <= 0:
        raise ValueError(f"overdamped contact: gamma_n={gamma_n} >= 2 sqrt(k_n/m_eff)")
    return math.pi / math.sqrt(w_sq)


def restitution_analytic(k_n: float, gamma_n: float, m_eff: float) -> float:
    """Continuous-time restitution ``exp(-gamma_n t_c / 2)`` of a pair."""
    return math.exp(-0.5 * gamma_n * contact_time(k_n, gamma_n, m_eff))


def restitution_velocity_verlet(
    k_n: float, gamma_n: float, m_eff: float, dt: float, phase: float = 0.5
) -> float:
    """Restitution of one head-on collision integrated as LAMMPS does it.

    LAMMPS's ``fix nve/sphere`` is velocity Verlet: half kick, drift, force
    evaluation with the *half-step* velocity, half kick.  The restitution it
    produces differs from the continuous one by an amount of first order in
    ``dt`` that depends on where, within a step, the contact starts and ends.
    This function integrates the relative coordinate exactly that way.

    Parameters
    ----------
    k_n, gamma_n, m_eff, dt : float
        Spring constant, damping, reduced mass, time step.
    phase : float
        Fraction of a step, in (0, 1], by which the pair already overlaps at
        the first step of the contact.

    Returns
    -------
    float
        Ratio of separation to approach speed.
    """
    x, v, f = -(1.0 - phase) * dt, 1.0, 0.0  # overlap, its rate, force per m_eff
    max_steps = int(20.0 * contact_time(k_n, gamma_n, m_eff) / dt) + 10
    for _ in range(max_steps):
        v += 0.5 * dt * f
        x += dt * v
        f = -(k_n / m_eff) * x - gamma_n * v if x > 0.0 else 0.0
        v += 0.5 * dt * f
        if x <= 0.0 and v < 0.0:
            return -v
    raise RuntimeError("collision did not end; check k_n, gamma_n and dt")


#: Contact phases over which the discrete restitution is averaged (midpoints).
N_PHASES = 32


def restitution_phase_mean(k_n: float, gamma_n: float, m_eff: float, dt: float) -> float:
    """Restitution of :func:`restitution_velocity_verlet` averaged over contact phases.

    In a packing, contacts start at random points within a step, so this mean
    is the restitution the system actually sees.
    """
    phases = [(i + 0.5) / N_PHASES for i in range(N_PHASES)]
    return sum(restitution_velocity_verlet(k_n, gamma_n, m_eff, dt, p) for p in phases) / N_PHASES


def gamma_n_discrete(e_n: float, k_n: float, dt: float, m_eff: float = M_EFF_MEAN) -> float:
    """Damping for which the phase-averaged velocity-Verlet restitution equals ``e_n``.

    Solved by bisection on :func:`restitution_phase_mean`.  For ``e_n = 1``
    the answer is 0.

    Parameters
    ----------
    e_n, k_n, dt, m_eff : float
        Target restitution, spring constant, time step, reduced mass.
    """
    _check_restitution(e_n)
    if e_n == 1.0:
        return 0.0
    lo, hi = 0.0, 2.0 * gamma_n_analytic(e_n, k_n, m_eff)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if restitution_phase_mean(k_n, mid, m_eff, dt) > e_n:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _check_restitution(e_n: float) -> None:
    if not 0.0 < e_n <= 1.0:
        raise ValueError(f"e_n must lie in (0, 1], got {e_n}")


#: Tangential forces of the linear law (``contact.tangential``).
TANGENTIAL_LAWS = ("viscous", "spring")
#: Variables of ``contact_law_hooke.lmp`` passed only for the spring law (the viscous law
#: runs with their defaults, ``viscous`` and an unused k_t).
SPRING_VARIABLES = ("tangential", "k_t")
#: ``k_t / k_n`` of the tangential spring: 2/7, the common choice since Silbert et al. (PRE 64,
#: 051302, 2001).  For disks (I = m r^2/2) a sliding contact's effective mass is a third of
#: the normal one, so the tangential frequency sqrt(3 k_t / m_eff) is 0.93 of the normal one: the
#: time step of the normal spring resolves both.
TANGENTIAL_SPRING_RATIO = 2.0 / 7.0


@dataclass(frozen=True)
class ContactModel:
    """Derived constants of the ``gran/hooke`` contact law.

    Attributes
    ----------
    k_n : float
        Normal spring constant [m_d/tau^2].
    e_n : float
        Target restitution of the mean pair.
    mu : float
        Coulomb friction coefficient.
    gamma_n : float
        Normal damping used in LAMMPS [1/tau]; ``gamma_t = gamma_n / 2``.
    t_c : float
        Binary contact time of the mean pair [tau].
    dt : float
        Integration time step [tau].
    tangential : str
        ``viscous`` (the paper's ``gran/hooke``: no tangential spring) or ``spring`` (a history
        spring ``k_t`` beside the same damping, ``gran/hooke/history``).
    """

    k_n: float
    e_n: float
    mu: float
    gamma_n: float
    t_c: float
    dt: float
    tangential: str = "viscous"

    @property
    def gamma_t(self) -> float:
        """Tangential damping [1/tau], ``gamma_n / 2`` as in the paper."""
        return 0.5 * self.gamma_n

    law = "hooke"

    @property
    def k_t(self) -> float:
        """Tangential spring [m_d/tau^2], ``TANGENTIAL_SPRING_RATIO k_n`` (used by the
        ``spring`` law only)."""
        return TANGENTIAL_SPRING_RATIO * self.k_n

    @property
    def v_star_unit(self) -> float:
        """Speed unit ``d_m sqrt(k_n / m_d)`` for the dimensionless speed ``v*``."""
        return D_MEAN * math.sqrt(self.k_n / M_MEAN)

    def lammps_variables(self) -> dict:
        """The ``-var`` values of the contact law (``contact_law_hooke.lmp``)."""
        variables = {
            "contact_law": self.law,
            "k_n": self.k_n,
            "gamma_n": self.gamma_n,
            "mu": self.mu,
            "dt": self.dt,
        }
        # the viscous law leaves SPRING_VARIABLES at the template's defaults: its variables,
        # and so every packing's and run's digest, stay what they were before the spring law
        if self.tangential == "spring":
            variables |= {"tangential": self.tangential, "k_t": self.k_t}
        return variables

    def meta(self) -> dict:
        """What a run's ``meta.json`` records of the law (the analysis reads it back)."""
        return {
            "contact_law": self.law,
            "k_n": self.k_n,
            "gamma_n": self.gamma_n,
            "gamma_t": self.gamma_t,
            "mu": self.mu,
            "e_n": self.e_n,
            "dt": self.dt,
            "t_c": self.t_c,
            "v_star_unit": self.v_star_unit,
        } | (
            {"tangential": self.tangential, "k_t": self.k_t} if self.tangential == "spring" else {}
        )

    @classmethod
    def from_config(cls, contact: dict) -> "ContactModel":
        """Build from the ``contact`` section of a validated config.

        The time step is ``dt_per_tc * t_c`` with ``t_c`` from the analytic
        damping; with ``damping_correction: discrete`` gamma_n is then
        re-solved so the velocity-Verlet restitution equals ``e_n`` at that dt.
        """
        k_n, e_n, mu = float(contact["k_n"]), float(contact["e_n"]), float(contact["mu"])
        if k_n <= 0:
            raise ValueError(f"contact.k_n must be > 0, got {k_n}")
        if mu < 0:
            raise ValueError(f"contact.mu must be >= 0, got {mu}")
        gamma0 = gamma_n_analytic(e_n, k_n)
        t_c = contact_time(k_n, gamma0)
        dt = float(contact["dt_per_tc"]) * t_c
        if contact.get("damping_correction", "discrete") == "discrete":
            gamma = gamma_n_discrete(e_n, k_n, dt)
        else:
            gamma = gamma0
        tangential = contact.get("tangential", "viscous")
        if tangential not in TANGENTIAL_LAWS:
            raise ValueError(
                f"contact.tangential must be one of {TANGENTIAL_LAWS}, got {tangential!r}"
            )
        return cls(k_n=k_n, e_n=e_n, mu=mu, gamma_n=gamma, t_c=t_c, dt=dt, tangential=tangential)


#: Contact laws of ``contact.model``: linear springs (``gran/hooke``) or Hertz-Mindlin
#: (``pair_style granular``, ``hertz/material`` with ``mindlin``).
CONTACT_LAWS = ("hooke", "hertz")
#: Effective radius of the mean pair (two disks of diameter d_m) [d_m].
R_EFF_MEAN = D_MEAN / 4.0
#: Tangential damping of either law as a fraction of the normal damping (gamma_t = gamma_n/2,
#: the paper's ratio; LAMMPS ``pair_style granular``'s ``x_gamma_t``).
TANGENTIAL_DAMPING_RATIO = 0.5


def effective_modulus(youngs_modulus: float, poisson: float) -> float:
    """Contact modulus ``E* = E / (2 (1 - nu^2))`` of two bodies of one material [m_d/(tau^2 d_m)].

    LAMMPS's ``hertz/material`` mixes ``1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j``.
    """
    return youngs_modulus / (2.0 * (1.0 - poisson * poisson))


#: ``t_c = HERTZ_TC_FACTOR x_max / v`` for an elastic Hertz collision:
#: ``2 int_0^1 du / sqrt(1 - u^(5/2)) = (4/5) B(2/5, 1/2)`` (about 2.943).
HERTZ_TC_FACTOR = 0.8 * math.gamma(0.4) * math.gamma(0.5) / math.gamma(0.9)


def hertz_max_overlap(prefactor: float, m_eff: float, v_impact: float) -> float:
    """Largest overlap of an elastic head-on Hertz collision [d_m]:
    ``x_max = (5 m_eff v^2 / (4 K))^(2/5)`` (kinetic energy = ``(2/5) K x_max^(5/2)``)."""
    return (5.0 * m_eff * v_impact * v_impact / (4.0 * prefactor)) ** 0.4


def hertz_contact_time(prefactor: float, m_eff: float, v_impact: float) -> float:
    """Duration of an elastic head-on Hertz collision at impact speed ``v_impact`` [tau].

    ``t_c = 2.943 x_max / v``; it falls as ``v^(-1/5)``, so the fastest collision of a study
    sets its time step.  Damping lengthens a collision, so this is the shortest one.
    """
    if v_impact <= 0:
        raise ValueError(f"impact speed must be > 0, got {v_impact}")
    return HERTZ_TC_FACTOR * hertz_max_overlap(prefactor, m_eff, v_impact) / v_impact


@dataclass(frozen=True)
class HertzContact:
    """Derived constants of the Hertz-Mindlin contact law (``pair_style granular``).

    Normal force ``F_n = K x^(3/2) - eta_n v_n`` with ``K = (4/3) E* sqrt(R_eff)``; the
    damping ``eta_n`` is LAMMPS's ``coeff_restitution`` form, proportional to
    ``sqrt(m_eff dF/dx)``,
    which gives a restitution independent of the impact speed; tangential Mindlin spring
    ``k_t a`` with ``k_t = 8 G*`` and ``a = sqrt(R_eff x)``, capped at ``mu F_n``, damped with
    ``TANGENTIAL_DAMPING_RATIO`` of the normal damping (docs/physics.md).

    Attributes
    ----------
    youngs_modulus : float
        Young's modulus of the disks [m_d/(tau^2 d_m)].
    poisson : float
        Poisson's ratio.
    e_n : float
        Normal restitution (the same at every impact speed).
    mu : float
        Coulomb friction coefficient.
    impact_speed : float
        Largest relative impact speed of the study [d_m/tau]: sets ``t_c``.
    t_c : float
        Elastic contact time of the mean pair at ``impact_speed`` [tau].
    dt : float
        Integration time step [tau].
    """

    youngs_modulus: float
    poisson: float
    e_n: float
    mu: float
    impact_speed: float
    t_c: float
    dt: float

    law = "hertz"

    @property
    def e_eff(self) -> float:
        """Contact modulus ``E*`` of two disks [m_d/(tau^2 d_m)]."""
        return effective_modulus(self.youngs_modulus, self.poisson)

    @property
    def g_eff(self) -> float:
        """Shear modulus of the contact ``G* = E / (4 (2 - nu) (1 + nu))`` [m_d/(tau^2 d_m)]:
        LAMMPS's Mindlin stiffness (``NULL``) is ``8 G* a``."""
        return self.youngs_modulus / (4.0 * (2.0 - self.poisson) * (1.0 + self.poisson))

    @property
    def v_star_unit(self) -> float:
        """Speed unit ``d_m sqrt(E* d_m / m_d)`` for the dimensionless speed ``v*``."""
        return D_MEAN * math.sqrt(self.e_eff * D_MEAN / M_MEAN)

    def lammps_variables(self) -> dict:
        """The ``-var`` values of the contact law (``contact_law_hertz.lmp``)."""
        return {
            "contact_law": self.law,
            "youngs_modulus": self.youngs_modulus,
            "poisson": self.poisson,
            "e_n": self.e_n,
            "mu": self.mu,
            "tangential_damping": TANGENTIAL_DAMPING_RATIO,
            "dt": self.dt,
        }

    def meta(self) -> dict:
        """What a run's ``meta.json`` records of the law (the analysis reads it back)."""
        return {
            "contact_law": self.law,
            "youngs_modulus": self.youngs_modulus,
            "poisson": self.poisson,
            "E_eff": self.e_eff,
            "G_eff": self.g_eff,
            "mu": self.mu,
            "e_n": self.e_n,
            "impact_speed": self.impact_speed,
            "dt": self.dt,
            "t_c": self.t_c,
            "v_star_unit": self.v_star_unit,
        }

    @classmethod
    def from_config(cls, contact: dict, impact_speed: float) -> "HertzContact":
        """Build from the ``contact`` section and the study's largest impact speed [d_m/tau].

        The time step is ``dt_per_tc`` times the elastic contact time of the mean pair at
        ``impact_speed``.
        """
        e_y, poisson = float(contact["youngs_modulus"]), float(contact["poisson"])
        e_n, mu = float(contact["e_n"]), float(contact["mu"])
        if e_y <= 0:
            raise ValueError(f"contact.youngs_modulus must be > 0, got {e_y}")
        if not -1.0 < poisson < 0.5:
            raise ValueError(f"contact.poisson must lie in (-1, 0.5), got {poisson}")
        if mu < 0:
            raise ValueError(f"contact.mu must be >= 0, got {mu}")
        _check_restitution(e_n)
        k = float(hertz_prefactor(effective_modulus(e_y, poisson), R_EFF_MEAN))
        t_c = hertz_contact_time(k, M_EFF_MEAN, impact_speed)
        dt = float(contact["dt_per_tc"]) * t_c
        return cls(e_y, poisson, e_n, mu, float(impact_speed), t_c, dt)


#: Keys of the ``contact`` section that only the other law reads.
_OTHER_LAW_KEYS = {
    "hooke": ("youngs_modulus", "poisson"),
    "hertz": ("k_n", "damping_correction", "tangential"),
}


def law_section(contact: dict) -> dict:
    """The ``contact`` section without the keys only the other law reads: what a run of this
    law depends on (so that a Hertz default never reruns a linear-spring study)."""
    drop = _OTHER_LAW_KEYS[contact.get("model", "hooke")]
    return {k: v for k, v in contact.items() if k not in drop}


def contact_model(contact: dict, impact_speed: float) -> "ContactModel | HertzContact":
    """The contact law of a ``contact`` config section: :class:`ContactModel` (``hooke``,
    the default) or :class:`HertzContact` (``hertz``, whose time step needs the study's
    largest impact speed [d_m/tau])."""
    law = contact.get("model", "hooke")
    if law == "hooke":
        return ContactModel.from_config(contact)
    if law == "hertz":
        return HertzContact.from_config(contact, impact_speed)
    raise ValueError(f"contact.model must be one of {CONTACT_LAWS}, got {law!r}")


# --------------------------------------------------------------------------
# geometry and preparation
# --------------------------------------------------------------------------
def mean_disk_area(size_dist: str, poly: float, ratio: float) -> float:
    """Expected area of one flow disk [d_m^2] for the size distribution."""
    if size_dist == "uniform":
        mean_d2 = D_MEAN**2 * (1.0 + poly**2 / 3.0)
    elif size_dist == "bidisperse":
        d_s, d_l = bidisperse_diameters(ratio)
        mean_d2 = 0.5 * (d_s**2 + d_l**2)
    else:
        raise ValueError(
            f"system.size_distribution must be uniform or bidisperse, got {size_dist!r}"
        )
    return math.pi * mean_d2 / 4.0


def mean_sphere_volume(size_dist: str, poly: float, ratio: float) -> float:
    """Expected volume of one flow sphere [d_m^3] for the size distribution.

    Uniform diameters in ``d_m (1 +/- poly)`` have ``<d^3> = d_m^3 (1 + poly^2)``.
    """
    if size_dist == "uniform":
        mean_d3 = D_MEAN**3 * (1.0 + poly**2)
    elif size_dist == "bidisperse":
        d_s, d_l = bidisperse_diameters(ratio)
        mean_d3 = 0.5 * (d_s**3 + d_l**3)
    else:
        raise ValueError(
            f"system.size_distribution must be uniform or bidisperse, got {size_dist!r}"
        )
    return math.pi * mean_d3 / 6.0


def particle_density(dimension: int) -> float:
    """Density that gives a flow particle of diameter ``d_m`` the mass 1: per area for
    disks (2D), per volume for spheres (3D) [m_d/d_m^dimension]."""
    return {2: DISK_DENSITY, 3: SPHERE_DENSITY}[check_dimension(dimension)]


def bidisperse_diameters(ratio: float) -> tuple[float, float]:
    """Small and large diameters with mean ``d_m`` and ``d_l / d_s = ratio``."""
    d_s = 2.0 * D_MEAN / (1.0 + ratio)
    return d_s, ratio * d_s


def max_diameter(system: dict) -> float:
    """Largest flow-disk diameter the distribution can produce [d_m]."""
    if system["size_distribution"] == "uniform":
        return D_MEAN * (1.0 + system["polydispersity"])
    return bidisperse_diameters(system["bidisperse_ratio"])[1]


@dataclass(frozen=True)
class Packing:
    """Lattice and compression settings of the prepare stage.

    Attributes
    ----------
    n_flow : int
        Number of flow disks.
    L_x : float
        Wall length = periodic length in x [d_m].
    n_wall : int
        Disks per wall row (3D: spheres per wall edge along x); wall disk diameter
        ``L_x / n_wall``.
    lattice_a : float
        Initial lattice spacing [d_m].
    n_col, n_row : int
        Lattice columns and rows.
    H_nominal : float
        Gap for the target nu using the *expected* disk area (3D: sphere volume) [d_m]; the
        template uses the actual area (volume) of the drawn particles.
    dimension : int
        2 (disks) or 3 (spheres).
    L_z : float
        Periodic box depth in z [d_m]: a whole number of wall-sphere diameters in 3D, 1 in 2D
        (the thickness of a 2D box).
    n_lay : int
        Lattice layers in z (1 in 2D).
    """

    n_flow: int
    L_x: float
    n_wall: int
    lattice_a: float
    n_col: int
    n_row: int
    H_nominal: float
    dimension: int = 2
    L_z: float = 1.0
    n_lay: int = 1

    @property
    def d_wall(self) -> float:
        """Wall disk diameter [d_m]."""
        return self.L_x / self.n_wall


#: Largest volume fraction a packing may be compressed to, per dimension: above the densest
#: packings of near-monodisperse disks (0.907, hexagonal) and spheres (0.740, fcc).
MAX_NU = {2: 0.92, 3: 0.75}


def packing(system: dict, nu: float, dimension: int = 2) -> Packing:
    """Lattice for ``system`` (config section), a target volume fraction and the dimension.

    In 3D the box is ``L_x`` by ``system.box_depth`` in x-z, the lattice simple cubic and
    the walls square sheets of ``L_x/d_wall`` by ``L_z/d_wall`` frozen spheres.

    Raises
    ------
    ValueError
        If ``nu`` or ``n_flow`` are out of range, the box depth is not a whole number of
        wall-sphere diameters, or the initial lattice would already be denser than ``nu``.
    """
    nu_max = MAX_NU[check_dimension(dimension)]
    if not 0.0 < nu < nu_max:
        raise ValueError(f"nu must lie in (0, {nu_max}) in {dimension}D, got {nu}")
    n_flow = int(system["n_flow"])
    if n_flow < 1:
        raise ValueError(f"system.n_flow must be >= 1, got {n_flow}")
    L_x = float(system["wall_length"])
    n_wall = int(round(L_x / D_MEAN))
    a = float(system["lattice_spacing"]) * max_diameter(system)
    n_col = int(L_x // a)
    if n_col < 1:
        raise ValueError(f"system.wall_length={L_x} is shorter than one lattice spacing {a:.3g}")
    sizes = (system["size_distribution"], system["polydispersity"], system["bidisperse_ratio"])
    if dimension == 2:
        L_z, n_lay, solid = 1.0, 1, n_flow * mean_disk_area(*sizes)
    else:
        L_z = _box_depth(system, L_x / n_wall, a)
        n_lay, solid = int(L_z // a), n_flow * mean_sphere_volume(*sizes)
    n_row = -(-n_flow // (n_col * n_lay))
    H_nominal = solid / (nu * L_x * L_z)
    nu_lattice = solid / (L_x * L_z * n_row * a)
    if nu_lattice >= nu:
        raise ValueError(
            f"nu={nu} is below the initial lattice volume fraction {nu_lattice:.3f}; "
            "lower system.lattice_spacing"
        )
    return Packing(n_flow, L_x, n_wall, a, n_col, n_row, H_nominal, dimension, L_z, n_lay)


def _box_depth(system: dict, d_wall: float, lattice_a: float) -> float:
    """``system.box_depth`` [d_m], checked: whole wall spheres, at least one lattice layer."""
    L_z = float(system["box_depth"])
    n_wall_z = round(L_z / d_wall)
    if abs(L_z - n_wall_z * d_wall) > 1e-9 * L_z:
        raise ValueError(
            f"system.box_depth={L_z} must be a whole number of wall-sphere diameters "
            f"d_wall={d_wall:.6g} (the wall sheets are periodic in z)"
        )
    if L_z < lattice_a:
        raise ValueError(
            f"system.box_depth={L_z} is shorter than one lattice spacing {lattice_a:.3g}"
        )
    return L_z


# --------------------------------------------------------------------------
# run lengths and sampling
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class RunLength:
    """Number of steps and dump interval of a shear or ramp run.

    Attributes
    ----------
    n_steps : int
        Steps of the run (a multiple of ``sample_every``).
    sample_every : int
        Steps between dumped frames.
    n_frames : int
        Frames after the initial one.
    strain : float
        Shear strain ``v t / H`` the run covers.
    capped : bool
        True when ``max_time`` rather than ``strain`` set the length.
    """

    n_steps: int
    sample_every: int
    n_frames: int
    strain: float
    capped: bool

    def scaled(self, chunks: int) -> "RunLength":
        """The length of ``chunks`` such runs one after the other (a run continued in chunks
        of strain to a power target)."""
        if chunks < 1:
            raise ValueError(f"chunks must be >= 1, got {chunks}")
        if chunks == 1:
            return self
        return dataclasses.replace(
            self,
            n_steps=self.n_steps * chunks,
            n_frames=self.n_frames * chunks,
            strain=self.strain * chunks,
        )


def run_length(
    contact: ContactModel,
    v_wall: float,
    H: float,
    strain: float,
    max_time: float,
    frames: int,
    min_sample_tc: float,
    min_time: float = 0.0,
) -> RunLength:
    """Steps and sampling for a run of ``strain`` at speed ``v_wall``, within [min_time, max_time].

    Frames are never closer than ``min_sample_tc`` contact times (samples closer
    than a collision are not independent), so a short run gets fewer frames.

    Parameters
    ----------
    contact : ContactModel
        Supplies ``dt`` and ``t_c``.
    v_wall : float
        Top-wall speed [d_m/tau], > 0.
    H : float
        Gap [d_m].
    strain : float
        Requested strain.
    max_time : float
        Cap on the simulated time [tau].
    frames : int
        Requested number of dumped frames.
    min_sample_tc : float
        Smallest allowed dump interval in units of ``t_c``.
    min_time : float
        Floor on the simulated time [tau], so fast runs still span several windows.
    """
    if v_wall <= 0:
        raise ValueError(f"wall speed must be > 0, got {v_wall}")
    if frames < 1:
        raise ValueError(f"frames must be >= 1, got {frames}")
    t_strain = strain * H / v_wall
    if min_time > max_time:
        raise ValueError(f"min_time={min_time} exceeds max_time={max_time}")
    # fast runs get at least min_time (enough windows), slow runs at most max_time
    t_run = min(max(t_strain, min_time), max_time)
    n_total = max(1, math.ceil(t_run / contact.dt))
    min_every = max(1, math.ceil(min_sample_tc * contact.t_c / contact.dt))
    # ceil, not floor: n_total // frames can be 1 for short runs, giving up to 2x frames
    every = max(min_every, math.ceil(n_total / frames))
    n_frames = max(1, round(n_total / every))
    n_steps = n_frames * every
    return RunLength(
        n_steps, every, n_frames, v_wall * n_steps * contact.dt / H, t_strain > max_time
    )


def shear_rate(v_wall: float, gap: float) -> float:
    """Mean shear rate ``gamma_dot = v_wall / gap`` [1/tau] of plane shear across ``gap`` [d_m].

    For the walls geometry ``gap`` is H and ``v_wall`` the top wall's speed; for the
    Lees-Edwards geometry ``gap`` is the box height L_y (the H of the same disks, L_x and nu)
    and ``v_wall = gamma_dot L_y`` the speed of the periodic image above the box relative
    to the box, the wall-equivalent speed.
    """
    if gap <= 0:
        raise ValueError(f"gap must be > 0, got {gap}")
    return v_wall / gap


#: Samples of the system stress averaged into one row of the stress series.
STRESS_SAMPLES_PER_ROW = 10


def stress_sampling(dt: float, t_c: float, every_tc: float) -> tuple[int, int]:
    """Steps between rows of the stress series and between the samples averaged into a row.

    Parameters
    ----------
    dt, t_c : float
        Time step and binary contact time [tau].
    every_tc : float
        Interval between rows in contact times (``response.stress_every_tc``); 0: no series.

    Returns
    -------
    (stress_every, stress_sample_every) : tuple of int
        ``(0, 1)`` for no series; otherwise the row interval rounded to a whole number of
        samples, :data:`STRESS_SAMPLES_PER_ROW` samples per row where the interval allows.
    """
    if every_tc < 0:
        raise ValueError(f"response.stress_every_tc must be >= 0, got {every_tc}")
    if every_tc == 0:
        return 0, 1
    row_steps = max(1, round(every_tc * t_c / dt))
    sample = max(1, row_steps // STRESS_SAMPLES_PER_ROW)
    return sample * max(1, round(row_steps / sample)), sample


def ramp_wall_speed(
    A_flow: float, L_x: float, H_start: float, nu_end: float, duration: float
) -> float:
    """Top-wall speed along y [d_m/tau] that takes the gap from ``H_start`` to nu_end's.

    Parameters
    ----------
    A_flow : float
        Total flow-disk area [d_m^2] (3D: flow-sphere volume [d_m^3]).
    L_x : float
        Wall length [d_m] (3D: the wall area L_x L_z [d_m^2]).
    H_start : float
        Gap at the start [d_m].
    nu_end : float
        Volume fraction at the end, in (0, 0.92).
    duration : float
        Duration of the ramp [tau].

    Returns
    -------
    float
        Negative for compression.
    """
    if not 0.0 < nu_end < 0.92:
        raise ValueError(f"ramp.nu_end must lie in (0, 0.92), got {nu_end}")
    return (A_flow / (nu_end * L_x) - H_start) / duration


def as_dict(obj) -> dict:
    """Dataclass to a plain dict (for meta.json)."""
    return asdict(obj)
