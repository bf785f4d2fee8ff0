"""Helpers for tiny hand-written LAMMPS scripts in the physics tests.

Each test builds a few disks with the project's contact model (the same
``pair_style gran/hooke k_n NULL gamma_n NULL mu 1``, or the Hertz-Mindlin law of
``contact_law_hertz.lmp``, ``fix nve/sphere disc``,
``fix enforce2d`` and ``set density/disc 4/pi`` as the templates), runs the
real ``lmp`` through :func:`simulation.lammps_runner.run_lammps` and reads plain
text dumps with numpy.  Units: lj, d_m = 1, m(d_m) = 1.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from simulation import params
from simulation.lammps_runner import run_lammps

FLOAT = "%.17g"


def _f(value) -> str:
    """A float as LAMMPS input text with full precision (numpy scalars included)."""
    return repr(float(value))


@dataclass
class Disk:
    """One disk of a snippet: position, diameter, velocity, spin, frozen or not."""

    x: float
    y: float
    d: float = 1.0
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0
    frozen: bool = False

    @property
    def mass(self) -> float:
        """Mass from the areal density 4/pi (as ``set density/disc``)."""
        return params.DISK_DENSITY * np.pi * self.d**2 / 4.0


@dataclass
class Snippet:
    """A LAMMPS script of a few disks with the gran/hooke contact law.

    Attributes
    ----------
    disks : list of Disk
        Atom ``i + 1`` is ``disks[i]``.
    k_n, gamma_n, mu, dt : float
        Contact law and time step, as passed to the templates.
    n_steps : int
        Steps to run.
    box : tuple
        ``(xlo, xhi, ylo, yhi)``; the box is periodic in x and y.
    every : int
        Dump interval of the per-step dumps (0 = no per-step dumps).
    extra : list of str
        Extra LAMMPS commands inserted before ``run``.
    limit_damping : bool
        Add gran/hooke's ``limit_damping`` keyword (clamps tensile normal force).
    triclinic : bool
        Make the box triclinic (tilt 0), as fix deform needs for a shear (``extra``).
    law_lines : list of str, optional
        Commands that set the contact law instead of gran/hooke (then ``k_n`` and
        ``gamma_n`` are unused), e.g. :func:`hertz_law_lines`.
    """

    disks: list[Disk]
    k_n: float
    gamma_n: float
    mu: float
    dt: float
    n_steps: int
    box: tuple[float, float, float, float] = (-5.0, 5.0, -5.0, 5.0)
    every: int = 0
    extra: list[str] = field(default_factory=list)
    limit_damping: bool = False
    triclinic: bool = False
    law_lines: list[str] | None = None

    def script(self) -> str:
        """The LAMMPS input text."""
        xlo, xhi, ylo, yhi = self.box
        lines = [
            "dimension 2",
            "units lj",
            "atom_style sphere",
            "atom_modify map array",
            "boundary p p p",
            "comm_modify vel yes",
            f"region box {'prism' if self.triclinic else 'block'} {_f(xlo)} {_f(xhi)} "
            f"{_f(ylo)} {_f(yhi)} -0.5 0.5{' 0.0 0.0 0.0' if self.triclinic else ''} units box",
            "create_box 1 box",
        ]
        for disk in self.disks:
            lines.append(f"create_atoms 1 single {_f(disk.x)} {_f(disk.y)} 0.0 units box")
        for i, disk in enumerate(self.disks, start=1):
            lines.append(f"set atom {i} diameter {_f(disk.d)}")
        lines.append(f"set group all density/disc {_f(params.DISK_DENSITY)}")
        for i, disk in enumerate(self.disks, start=1):
            lines.append(f"set atom {i} vx {_f(disk.vx)} vy {_f(disk.vy)} vz 0.0")
            lines.append(f"set atom {i} omega 0.0 0.0 {_f(disk.omega)}")
        frozen = [str(i) for i, disk in enumerate(self.disks, start=1) if disk.frozen]
        moving = [str(i) for i, disk in enumerate(self.disks, start=1) if not disk.frozen]
        limit = " limit_damping" if self.limit_damping else ""
        if self.law_lines is None:
            lines += [
                f"pair_style gran/hooke {_f(self.k_n)} NULL {_f(self.gamma_n)} NULL "
                f"{_f(self.mu)} 1{limit}",
                "pair_coeff * *",
            ]
        else:
            lines += self.law_lines
        lines += [
            "neighbor 0.3 bin",
            "neigh_modify delay 0 every 1 check yes",
            f"timestep {_f(self.dt)}",
        ]
        if frozen:
            lines += [f"group wall id {' '.join(frozen)}", "fix freeze wall freeze"]
        lines += [
            f"group mobile id {' '.join(moving)}",
            "fix integrate mobile nve/sphere disc",
            "fix twod all enforce2d",
        ]
        if self.every:
            lines += [
                "compute cprop all property/local patom1 patom2 cutoff radius",
                "compute cpair all pair/local dist force p1 p2 p4 p5 p6 p8 p9 cutoff radius",
                f"dump contacts all local {self.every} contacts.dump c_cprop[1] c_cprop[2] "
                "c_cpair[1] c_cpair[2] c_cpair[3] c_cpair[4] c_cpair[5] c_cpair[6] c_cpair[7] "
                "c_cpair[8] c_cpair[9]",
                f"dump_modify contacts format float {FLOAT}",
                f"dump atoms all custom {self.every} atoms.dump id mass radius x y vx vy omegaz",
                f"dump_modify atoms sort id format float {FLOAT}",
            ]
        lines += self.extra
        lines += [
            "thermo_modify lost error",
            f"run {int(self.n_steps)}",
            "write_dump all custom final.dump id mass radius x y z vx vy vz omegaz "
            f"modify sort id format float {FLOAT}",
        ]
        return "\n".join(lines) + "\n"

    def run(self, run_dir: str | Path) -> Path:
        """Write ``in.snippet`` to ``run_dir``, run LAMMPS there, return ``run_dir``."""
        run_dir = Path(run_dir)
        run_dir.mkdir(parents=True, exist_ok=True)
        template = run_dir / "in.snippet"
        template.write_text(self.script())
        run_lammps(template, {}, run_dir)
        return run_dir


def hertz_law_lines(contact, template_dir: str | Path) -> list[str]:
    """The project's Hertz-Mindlin law (``contact_law_hertz.lmp`` of ``template_dir``) with the
    values of ``contact`` (:class:`simulation.params.HertzContact`), for :class:`Snippet`."""
    values = contact.lammps_variables()
    names = ("youngs_modulus", "poisson", "e_n", "mu", "tangential_damping")
    return [f"variable {n} index {_f(values[n])}" for n in names] + [
        f"include {Path(template_dir).resolve() / 'contact_law_hertz.lmp'}"
    ]


#: Columns of Snippet's contacts.dump.
CONTACT_COLUMNS = ("i", "j", "dist", "fn", "fs1", "fs2", "ft", "vn1", "vn2", "vt1", "vt2")


def read_final(run_dir: str | Path) -> dict[str, np.ndarray]:
    """Columns of ``final.dump`` (sorted by id) as float arrays."""
    return read_atom_frames(Path(run_dir) / "final.dump")[0][1]


def _text_frames(path: str | Path):
    """Yield ``(step, column names, rows x columns array)`` of a plain-text LAMMPS dump."""
    lines = Path(path).read_text().splitlines()
    k = 0
    while k < len(lines):
        assert lines[k].startswith("ITEM: TIMESTEP"), (path, k, lines[k])
        step = int(lines[k + 1])
        n = int(lines[k + 3])
        cols = lines[k + 8].split()[2:]
        data = np.loadtxt(lines[k + 9 : k + 9 + n], ndmin=2) if n else np.zeros((0, len(cols)))
        yield step, cols, data
        k += 9 + n


def read_atom_frames(path: str | Path) -> list[tuple[int, dict[str, np.ndarray]]]:
    """All frames of a plain-text ``dump custom``: ``[(step, {column: array}), ...]``."""
    return [
        (step, {c: data[:, m] for m, c in enumerate(cols)})
        for step, cols, data in _text_frames(path)
    ]


def read_local_frames(path: str | Path, columns=CONTACT_COLUMNS) -> list[tuple[int, np.ndarray]]:
    """All frames of a plain-text ``dump local``: ``[(step, rows x columns array), ...]``."""
    frames = []
    for step, cols, data in _text_frames(path):
        assert len(cols) == len(columns), (path, step, cols)
        frames.append((step, data))
    return frames


def head_on_pairs(
    diameters: tuple[float, float],
    n_pairs: int,
    v_rel: float,
    dt: float,
    spacing: float = 3.0,
    first_gap_steps: int = 2,
) -> tuple[list[Disk], np.ndarray]:
    """``n_pairs`` independent head-on pairs, spaced ``spacing`` apart in y.

    Pair ``i`` starts with a gap ``(first_gap_steps + f_i) v_rel dt`` with
    ``f_i = 1 - (i + 1/2)/n_pairs``, so the overlap at its first contact step
    is the fraction ``phase_i = (i + 1/2) / n_pairs`` of ``v_rel dt`` (the
    ``phase`` of :func:`simulation.params.restitution_velocity_verlet`).  The
    centre of mass of each pair is at rest.

    Returns
    -------
    disks : list of Disk
        Atoms ``2i + 1`` (left, moving +x) and ``2i + 2`` (right, moving -x).
    phases : ndarray
        Contact phase of each pair.
    """
    d1, d2 = diameters
    m1, m2 = Disk(0, 0, d1).mass, Disk(0, 0, d2).mass
    phases = (np.arange(n_pairs) + 0.5) / n_pairs
    disks = []
    for i, phase in enumerate(phases):
        gap = (first_gap_steps + 1.0 - phase) * v_rel * dt
        y = (i - 0.5 * (n_pairs - 1)) * spacing
        disks.append(Disk(-0.5 * d1 - 0.5 * gap, y, d1, vx=v_rel * m2 / (m1 + m2)))
        disks.append(Disk(0.5 * d2 + 0.5 * gap, y, d2, vx=-v_rel * m1 / (m1 + m2)))
    return disks, phases


def pair_box(n_pairs: int, spacing: float = 3.0) -> tuple[float, float, float, float]:
    """A box holding :func:`head_on_pairs` with room around every pair."""
    half = 0.5 * n_pairs * spacing
    return (-5.0, 5.0, -half, half)


def applied_forces(frames: list[tuple[int, dict]], index: int, dt: float) -> np.ndarray:
    """The force LAMMPS applied to atom ``index`` (0-based) at every dumped step.

    Needs a ``dump custom`` of ``vx vy mass`` at *every* step from step 0, with
    no force on the atom at step 0.  Velocity Verlet gives
    ``v_{n+1} - v_n = (f_n + f_{n+1}) dt / (2 m)``, so the applied forces
    follow exactly by recursion from ``f_0 = 0``.  These are the forces of
    the time integration (positions ``x_n``, half-step velocities), not the
    end-of-step re-evaluation that ``compute pair/local`` reports.

    Returns
    -------
    ndarray, shape (n_frames, 2)
        ``(f_x, f_y)`` at each frame.
    """
    steps = np.array([s for s, _ in frames])
    assert np.all(np.diff(steps) == 1) and steps[0] == 0, "need a dump at every step from 0"
    v = np.array([[a["vx"][index], a["vy"][index]] for _, a in frames])
    m = frames[0][1]["mass"][index]
    f = np.zeros_like(v)
    for n in range(len(v) - 1):
        f[n + 1] = 2.0 * m * (v[n + 1] - v[n]) / dt - f[n]
    return f


def energy_budget_closure(meta) -> tuple[float, float]:
    """``(E_end - E_start - int (P_in - D) dt) / scale`` of a densely dumped run, with
    ``scale = int |P_in| dt + int D dt`` (the walls' work can have either sign while the flow
    starts; the dissipation cannot); returns (closure, int D dt).  ``meta`` is the run's
    :class:`analysis.core.runmeta.RunMeta`; every frame's budget is
    :func:`analysis.frame.budget.frame_budget`."""
    from analysis.dumps import readers
    from analysis.frame import budget, mechanics

    t, p_in, d_rate, energy = [], [], [], []
    for af, cf in readers.iter_run_frames(meta):
        b = budget.frame_budget(af, mechanics.contact_mechanics(af, cf, meta.contact), meta.contact)
        t.append(af.timestep * meta.dt)
        p_in.append(b["P_in"])
        d_rate.append(b["D_rate"])
        energy.append(b["E_total"])
    t, p_in, d_rate = map(np.asarray, (t, p_in, d_rate))
    dissipated = np.trapezoid(d_rate, t)
    scale = np.trapezoid(np.abs(p_in), t) + dissipated
    assert scale > 0
    return (energy[-1] - energy[0] - np.trapezoid(p_in - d_rate, t)) / scale, dissipated
