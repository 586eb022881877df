"""Sway-heave-roll of a ship in beam seas, about G, with a fixed-step integrator.

    (M + A) x_dd + B x_d + [0, 0, B44q phi_d |phi_d|] = F_hydrostatic(Z, phi) + F_wave(t)
                                                         + F_external(t, state)

x = (Y, Z, phi): sway and heave of G in earth axes (m) from its calm-water equilibrium, roll
(rad, +y side up). M = diag(m, m, I_xx) is the rigid ship without tank water; A and B are the
added mass and damping about G (kg, kg m, kg m^2 and N s/m, N s, N m s/rad; constant: the
values at the frequency of interest, which is what a regular-wave or decay run needs);
B44q (N m s^2/rad^2) the quadratic (viscous) roll damping.

Radiation memory (``memory``, a ``ship.memory.RadiationMemory``, optional): the Cummins form

    (M + A_inf) x_dd + B_extra x_d + [0, 0, B44q phi_d |phi_d|] = F_hydrostatic + F_wave
                                                     + F_external + mu(t),
    mu(t) = -integral_0^t K(t - tau) x_d(tau) dtau,

with A_inf the memory's infinite-frequency added mass (``added_mass`` is A_inf: leave it None)
and ``damping`` any linear damping beyond radiation (B_extra, none by default: ``ship.strip``
has only the quadratic viscous term). The memory force needs the velocity history, so it is the
integrator's: ``ShipIntegrator`` stores the velocities of its accepted steps and adds mu to the
loads at every RK stage (``ship.memory.MemoryConvolution``); ``accelerations`` called directly
takes whatever loads it is given. Without memory the equations are the constant-coefficient
ones above, unchanged.

Hydrostatics (``restoring``):
* "hull" (default): buoyancy and its moment about G from the hull section clipped at the calm
  waterline at the instantaneous heave and roll, exact to any angle, heave-roll coupled;
* a ``GZCurve`` from a stability booklet: roll restoring -Delta g GZ(phi), heave restoring
  linear, rho g A_wp Z, no coupling.

Mooring (``mooring``, a ``SwayMooring``, optional): a horizontal linear spring and damper on
sway at G, -k Y - c Y_d on the sway force and nothing on heave or roll (a soft-spring mooring as
model basins hold a ship at zero speed: its line attached at G's height, so it adds no roll
moment). Its spring energy k Y^2 / 2 is part of ``potential_energy`` and its damper part of the
damping in ``ShipIntegrator.powers``. Without it sway has no restoring force at all.

Gravity acts on the ship's own mass at G. Water inside the ship is not known here: its weight
and dynamic loads arrive through ``external`` (earth axes). ``draft`` is the upright draft of the
calm-water equilibrium (the hull floating the ship plus whatever static load ``external``
will add); by default the draft that floats the ship alone.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from .constants import GRAVITY, RHO_SEA
from ._checks import finite_positive
from ._kernels import stations_submerged_shared, submerged_section
from . import _kernels as kernels
from .hydrostatics import HullError
from .integrate import rk4_step, step_count
from .memory import MemoryConvolution
from .roll import GZCurve, capsize_status

SWAY, HEAVE, ROLL = 0, 1, 2


def _finite_positive(name, value, unit):
    return finite_positive(name, value, unit, HullError)


def _matrix(name, value, unit):
    matrix = np.zeros((3, 3)) if value is None else np.asarray(value, dtype=float)
    if matrix.shape != (3, 3) or not np.all(np.isfinite(matrix)):
        raise HullError(f"{name}: must be a finite 3 x 3 matrix (sway, heave, roll), {unit}")
    return matrix


@dataclass(frozen=True)
class SwayMooring:
    """A soft sway mooring at G: spring ``stiffness`` (N/m) and damper ``damping`` (N s/m)."""
    stiffness: float
    damping: float = 0.0

    def __post_init__(self):
        _finite_positive("mooring stiffness", self.stiffness, "N/m")
        if not (math.isfinite(self.damping) and self.damping >= 0.0):
            raise HullError(f"mooring damping = {self.damping!r} N s/m: must be finite and >= 0")

    @classmethod
    def from_period(cls, sway_mass, period, damping_ratio):
        """The mooring that gives ``sway_mass`` (kg: the ship with what it carries and its sway
        added mass) the undamped sway natural period ``period`` (s) and the damping ratio
        ``damping_ratio`` (fraction of critical): k = m (2 pi / T)^2, c = 2 zeta m (2 pi / T)."""
        _finite_positive("sway_mass", sway_mass, "kg")
        _finite_positive("mooring period", period, "s")
        if not (math.isfinite(damping_ratio) and damping_ratio >= 0.0):
            raise HullError(f"mooring damping ratio = {damping_ratio!r}: must be finite and >= 0")
        omega = 2.0 * math.pi / period
        return cls(sway_mass * omega ** 2, 2.0 * damping_ratio * sway_mass * omega)

    def force(self, sway, sway_velocity):
        """Sway force (N) on the ship at sway ``sway`` (m) and velocity (m/s)."""
        return -self.stiffness * sway - self.damping * sway_velocity

    def energy(self, sway):
        """Spring energy (J) at sway ``sway`` (m)."""
        return 0.5 * self.stiffness * sway ** 2


@dataclass(frozen=True)
class ShipState:
    """Sway Y (m), heave Z (m) of G in earth axes from calm equilibrium, roll (rad), and their
    rates (m/s, m/s, rad/s)."""
    sway: float = 0.0
    heave: float = 0.0
    roll: float = 0.0
    sway_velocity: float = 0.0
    heave_velocity: float = 0.0
    roll_rate: float = 0.0

    def as_array(self):
        return np.array([self.sway, self.heave, self.roll,
                         self.sway_velocity, self.heave_velocity, self.roll_rate], dtype=float)


@dataclass(frozen=True)
class ShipModel:
    hull: object                      # PrismaticHull
    mass: float                       # kg, the ship without tank water
    vcg: float                        # m, G above the keel
    roll_inertia: float               # kg m^2, rigid-body I_xx about G
    added_mass: np.ndarray = None     # 3 x 3 about G: kg, kg m, kg m^2
    damping: np.ndarray = None        # 3 x 3 about G: N s/m, N s, N m s/rad
    roll_quadratic_damping: float = 0.0   # N m s^2/rad^2
    restoring: object = "hull"        # "hull" or a GZCurve
    draft: float = None               # m, upright calm-water equilibrium draft
    rho: float = RHO_SEA               # kg/m^3
    g: float = GRAVITY                   # m/s^2
    memory: object = None             # ship.memory.RadiationMemory or None
    mooring: object = None            # SwayMooring or None (sway free)
    _mass_matrix_inverse: np.ndarray = field(init=False, repr=False, compare=False)
    _total_mass: np.ndarray = field(init=False, repr=False, compare=False)
    _section: tuple = field(init=False, repr=False, compare=False)
    _stations: tuple = field(init=False, repr=False, compare=False, default=None)
    _gz: object = field(init=False, repr=False, compare=False)
    _hydrostatics: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        _finite_positive("mass", self.mass, "kg")
        _finite_positive("roll_inertia", self.roll_inertia, "kg m2")
        _finite_positive("rho", self.rho, "kg/m3")
        _finite_positive("g", self.g, "m/s2")
        stations = hasattr(self.hull, "stations")        # a StationHull, else a prism
        depth = float(self.hull.depth if stations else self.hull.section[:, 1].max())
        if not (math.isfinite(self.vcg) and 0.0 < self.vcg < depth):
            raise HullError(f"vcg = {self.vcg!r} m: must lie between the keel (0) and the "
                            f"deck ({depth:g} m)")
        draft = self.hull.draft(self.mass, self.rho) if self.draft is None else self.draft
        if not (isinstance(draft, (int, float, np.floating)) and math.isfinite(draft)
                and 0.0 < draft < depth):
            raise HullError(f"draft = {draft!r} m: must lie between 0 and the depth "
                            f"{depth:g} m (above it the deck is under water)")
        object.__setattr__(self, "draft", float(draft))
        if self.memory is None:
            added = _matrix("added_mass", self.added_mass, "kg, kg m, kg m2")
        else:
            infinite = getattr(self.memory, "infinite_added_mass", None)
            if infinite is None or not hasattr(self.memory, "retardation"):
                raise HullError(f"memory = {self.memory!r}: must be a ship.memory."
                                "RadiationMemory or None")
            infinite = _matrix("memory.infinite_added_mass", infinite, "kg, kg m, kg m2")
            if self.added_mass is None:
                added = infinite.copy()
            else:
                added = _matrix("added_mass", self.added_mass, "kg, kg m, kg m2")
                if not np.allclose(added, infinite, rtol=1e-12, atol=0.0):
                    raise HullError("added_mass: with memory it is the memory's infinite-"
                                    "frequency added mass A_inf; leave it None")
        damping = _matrix("damping", self.damping, "N s/m, N s, N m s/rad")
        if not np.allclose(added, added.T, rtol=1e-9, atol=0.0):
            raise HullError("added_mass: must be symmetric (zero-speed radiation)")
        total = np.diag([self.mass, self.mass, self.roll_inertia]) + added
        if np.min(np.linalg.eigvalsh(total)) <= 0.0:
            raise HullError("mass + added_mass: must be positive definite (a ship with no "
                            "inertia in some direction)")
        if np.min(np.linalg.eigvalsh(0.5 * (damping + damping.T))) < -1e-12 * np.abs(
                damping).max(initial=0.0):
            raise HullError("damping: must not feed energy in (its symmetric part must be "
                            "positive semi-definite)")
        if not (math.isfinite(self.roll_quadratic_damping) and self.roll_quadratic_damping >= 0):
            raise HullError(f"roll_quadratic_damping = {self.roll_quadratic_damping!r} "
                            "N m s2/rad2: must be finite and >= 0")
        if self.mooring is not None and not isinstance(self.mooring, SwayMooring):
            raise HullError(f"mooring = {self.mooring!r}: must be a SwayMooring or None")
        object.__setattr__(self, "added_mass", added)
        object.__setattr__(self, "damping", damping)
        object.__setattr__(self, "_mass_matrix_inverse", np.linalg.inv(total))
        object.__setattr__(self, "_total_mass", total)
        if stations:
            sections = [np.asarray(p, dtype=float) for p in self.hull.sections]
            offsets = np.cumsum([0] + [p.shape[0] for p in sections]).astype(np.int64)
            # Stations of one shape (a parallel midbody) are clipped once per evaluation.
            first = {}
            representative = np.array([first.setdefault(p.tobytes(), k)
                                       for k, p in enumerate(sections)], dtype=np.int64)
            object.__setattr__(self, "_section", None)
            object.__setattr__(self, "_stations", (
                np.ascontiguousarray(np.concatenate([p[:, 0] for p in sections])),
                np.ascontiguousarray(np.concatenate([p[:, 1] for p in sections])), offsets,
                np.ascontiguousarray(self.hull.even_keel_weights), representative))
            displacement = self.rho * self.hull.hydrostatics(self.draft).volume
        else:
            object.__setattr__(self, "_section",
                               (np.ascontiguousarray(self.hull.section[:, 0]),
                                np.ascontiguousarray(self.hull.section[:, 1])))
            area, _, _ = submerged_section(*self._section, 0.0, 0.0, 0.0, self.draft)
            displacement = self.rho * self.hull.length * area
        upright = self.hull.upright(displacement, self.vcg, self.rho)
        capacity = self.hull.capacity if stations else self.hull.section_area * self.hull.length
        object.__setattr__(self, "_hydrostatics", (displacement, upright, capacity))
        gm = self.upright["GM"] if isinstance(self.restoring, str) else None
        if gm is not None and not gm > 0.0:
            raise HullError(f"GM = {gm:.4g} m (KB + BM - KG with KG = vcg = {self.vcg:g} m): "
                            "must be > 0, the ship is unstable upright")
        if isinstance(self.restoring, GZCurve):
            curve = self.restoring
        elif self.restoring == "hull":
            # To 180 deg: a box can keep a positive lever well past 90 deg at low KG. A station
            # hull's lever at even keel, as its restoring force is taken (no pitch freedom):
            # the capsize limit is then the one of the motion computed.
            curve = GZCurve.from_hull(self.hull, self.displacement, self.vcg, self.rho,
                                      max_heel=math.pi, points=181,
                                      fixed_trim=0.0 if stations else None)
        else:
            raise HullError(f"restoring = {self.restoring!r}: must be 'hull' or a GZCurve")
        object.__setattr__(self, "_gz", curve)

    # ---- particulars ---------------------------------------------------------------------------
    @property
    def displacement(self):
        """Mass (kg) the hull floats at the equilibrium draft (ship plus static external load)."""
        return self._hydrostatics[0]

    @property
    def upright(self):
        """Upright hydrostatics at the equilibrium draft (draft, KB, BM, GM, waterplane_area)."""
        return dict(self._hydrostatics[1])

    @property
    def gz_curve(self):
        return self._gz

    @property
    def vanishing_angle(self):
        """Angle of vanishing stability (rad) at the equilibrium displacement."""
        return self._gz.vanishing_angle

    @property
    def stiffness(self):
        """Linear hydrostatic stiffness of the hull about the equilibrium: diag(0, rho g A_wp,
        Delta g GM) (N/m, N/m, N m/rad), GM with the ship's own KG. Tank water is not known
        here: for a loaded ship this is the hull's part only (the water's weight and free
        surface act through the coupling's loads)."""
        upright = self.upright
        return np.diag([0.0, self.rho * self.g * upright["waterplane_area"],
                        self.displacement * self.g * upright["GM"]])

    def natural_period(self, mode):
        """Undamped uncoupled small-amplitude period (s) of heave or roll, of the ship alone
        (no tank water: see ``stiffness``)."""
        index = {"heave": HEAVE, "roll": ROLL}[mode]
        inertia = self._total_mass[index, index]
        if self.memory is not None:
            rigid = inertia - self.added_mass[index, index]

            def period_at(omega):
                added = self.added_mass[index, index] if math.isinf(omega) else \
                    self.memory.added_mass_from_kernel(omega)[0, index, index]
                return 2.0 * math.pi * math.sqrt((rigid + added) / self.stiffness[index, index])
            return self._memory_period(period_at)
        return 2.0 * math.pi * math.sqrt(inertia / self.stiffness[index, index])

    def _memory_period(self, period_at, iterations=50):
        """With memory, the period T = period_at(2 pi / T) (coefficients at the response's own
        frequency, the memory's back-transforms), by fixed-point iteration from A_inf."""
        period = period_at(math.inf)
        for _ in range(iterations):
            previous, period = period, period_at(2.0 * math.pi / period)
            if abs(period - previous) <= 1e-10 * period:
                break
        return period

    def damped_roll_period(self):
        """Period (s) of the roll mode of the linearised coupled sway-heave-roll equations of the
        ship alone (no tank water) with the linear damping (the quadratic term left out): 2 pi / Im(lambda) of the eigenvalue
        whose mode has the largest roll share, lambda from the state matrix
        [[0, I], [-(M + A)^-1 C, -(M + A)^-1 B]]. With memory, A and B are the memory's
        A(omega) and B(omega) (back-transforms, plus ``damping``) at the period's own frequency
        (fixed-point iteration)."""
        if self.memory is not None:
            rigid = self._total_mass - self.added_mass

            def period_at(omega):
                if math.isinf(omega):
                    return damped_roll_period(self._total_mass, self.damping, self.stiffness)
                return damped_roll_period(
                    rigid + self.memory.added_mass_from_kernel(omega)[0],
                    self.memory.damping_from_kernel(omega)[0] + self.damping, self.stiffness)
            return self._memory_period(period_at)
        inverse = self._mass_matrix_inverse
        state_matrix = np.block([[np.zeros((3, 3)), np.eye(3)],
                                 [-inverse @ self.stiffness, -inverse @ self.damping]])
        values, vectors = np.linalg.eig(state_matrix)
        oscillatory = np.flatnonzero(values.imag > 1e-12)
        share = np.abs(vectors[ROLL, oscillatory]) / np.linalg.norm(vectors[:3, oscillatory],
                                                                    axis=0)
        return 2.0 * math.pi / values[oscillatory[np.argmax(share)]].imag

    # ---- the equations ----------------------------------------------------------------------------
    def hydrostatic_loads(self, heave, roll):
        """Buoyancy minus the ship's own weight: (F_Y, F_Z, M about G), N and N m, earth axes.
        Returns None once the hull has left the water or gone under (no hydrostatic state)."""
        weight = self.mass * self.g
        if self.restoring == "hull":
            volume, centroid_y, _ = self._submerged(heave, roll)
            if volume <= 0.0 or volume >= self._hydrostatics[2] * (1.0 - 1e-12):
                return None
            buoyancy = self.rho * self.g * volume
            return np.array([0.0, buoyancy - weight, buoyancy * centroid_y])
        heave_stiffness = self.rho * self.g * self._hydrostatics[1]["waterplane_area"]
        return np.array([0.0, self.displacement * self.g - weight - heave_stiffness * heave,
                         -self.displacement * self.g * self._gz(roll)])

    def potential_energy(self, heave, roll, sway=0.0):
        """Hydrostatic potential V (J) with F = -grad V, for energy checks, plus the mooring's
        spring energy at ``sway`` (m). Hull restoring: V = m g Z - rho g L A z_B (z_B the earth
        height of the centre of buoyancy); booklet GZ: V = -(Delta - m) g Z + C33 Z^2 / 2 +
        Delta g integral_0^phi GZ."""
        spring = 0.0 if self.mooring is None else self.mooring.energy(sway)
        if not isinstance(self.restoring, str):
            heave_stiffness = self.rho * self.g * self._hydrostatics[1]["waterplane_area"]
            return (-(self.displacement - self.mass) * self.g * heave
                    + 0.5 * heave_stiffness * heave ** 2
                    + self.displacement * self.g * self._gz.integral(roll)) + spring
        volume, _, centroid_z = self._submerged(heave, roll)
        return self.mass * self.g * heave - self.rho * self.g * volume * centroid_z + spring

    def mooring_loads(self, state):
        """The mooring's loads (N, N, N m, earth axes) at the state vector: zero without one."""
        if self.mooring is None:
            return np.zeros(3)
        return np.array([self.mooring.force(state[SWAY], state[3 + SWAY]), 0.0, 0.0])


    def _submerged(self, heave, roll):
        """(volume m3, Y, Z) of the hull below the calm water at ``heave`` (m) and ``roll``
        (rad): the centroid in earth axes, Y from G, Z from the calm water. A station hull
        is taken at even keel (the ship has no pitch)."""
        lift = self.vcg - self.draft + heave           # earth height of G above the water
        if self._section is not None:
            area, centroid_y, centroid_z = submerged_section(*self._section, self.vcg, roll,
                                                             lift, 0.0)
            return self.hull.length * area, centroid_y, centroid_z
        return stations_submerged_shared(*self._stations, self.vcg, roll, lift, 0.0)

    def kinetic_energy(self, state):
        velocity = state[3:]
        return 0.5 * velocity @ self._total_mass @ velocity

    def accelerations(self, state, loads, extra_mass=None):
        """(Y_dd, Z_dd, phi_dd) at the state vector under ``loads`` (N, N, N m, earth axes):
        everything except damping, hydrostatics included (and, with memory, the memory force:
        ``ShipIntegrator`` adds it to the loads). ``extra_mass`` (3 x 3, same units as
        the mass matrix) is inertia carried on board whose reaction the caller has left out of
        ``loads``, e.g. tank water moving with the ship; it is solved for implicitly."""
        velocity = state[3:]
        damping = self.damping @ velocity
        damping[ROLL] += self.roll_quadratic_damping * velocity[ROLL] * abs(velocity[ROLL])
        if extra_mass is None:
            return self._mass_matrix_inverse @ (loads - damping)
        return np.linalg.solve(self._total_mass + extra_mass, loads - damping)


def damped_roll_period(mass_matrix, damping, stiffness):
    """Period (s) of the roll mode of M x_dd + B x_d + C x = 0 (sway, heave, roll): 2 pi / Im of
    the eigenvalue whose mode has the largest roll share, from the state matrix
    [[0, I], [-M^-1 C, -M^-1 B]]."""
    inverse = np.linalg.inv(mass_matrix)
    state_matrix = np.block([[np.zeros((3, 3)), np.eye(3)],
                             [-inverse @ stiffness, -inverse @ damping]])
    values, vectors = np.linalg.eig(state_matrix)
    oscillatory = np.flatnonzero(values.imag > 1e-12)
    share = np.abs(vectors[ROLL, oscillatory]) / np.linalg.norm(vectors[:3, oscillatory], axis=0)
    return 2.0 * math.pi / values[oscillatory[np.argmax(share)]].imag


def left_range_status(time):
    return (f"left the hydrostatic range at t = {time:.3f} s (hull sunk or lifted clear of "
            "the water)")


class ShipLeftHydrostaticRange(Exception):
    """Raised inside the integrator only, turned into a status by ``ShipIntegrator``."""


@dataclass(frozen=True)
class StageLoads:
    """What the caller of ``ShipIntegrator`` promises about its ``external`` and ``extra_mass``
    so that the integrator may take its compiled step (``ship._kernels.ship_rk4_step``):
    ``external(t, state)`` equals ``timed_external(t)``, a function of time alone (None:
    ``external`` is None), and ``extra_mass(t, state)`` equals the mass matrix about G of the rigid ``blocks``
    rolled to the stage's roll, summed in row order as ``FluidModel.rigid_mass`` builds each:
    rows (mass kg, centroid y m, centroid z m, ship axes from G, roll inertia about the
    centroid kg m2); an empty (0, 4) array when ``extra_mass`` is None."""
    timed_external: object = None
    blocks: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))


class ShipIntegrator:
    """Fixed-step RK4 of the 3-DOF equations, one step at a time, so a coupling can exchange
    loads every step. ``external(t, state) -> (F_Y, F_Z, M)`` (N, N, N m, earth axes) is called
    at every RK stage; ``waves`` is a ``WaveForcing`` or None; ``extra_mass(t, state)``, if
    given, returns inertia carried on board (3 x 3) whose reaction ``external`` leaves out
    (``ShipModel.accelerations``). Capsize (|roll| beyond the angle of
    vanishing stability) or leaving the hydrostatic range (sunk or lifted clear) sets
    ``status`` and stops stepping; no exception reaches the caller.

    The compiled step: with hull restoring (not a GZ curve), and either no ``external`` and no
    ``extra_mass`` or ``stage_loads`` (a ``StageLoads``) describing them, a step is one call of
    ``ship._kernels.ship_rk4_step`` with the waves' and the timed external loads evaluated
    at the three stage times beforehand; the same arithmetic as the Python path, bit for bit
    (``tests/test_compiled_step.py``). ``compiled=False`` keeps the Python path (the reference).

    A model with radiation memory: the velocities of the accepted steps are stored (from the
    start state on; ``rewind`` takes the last back) and the memory force mu at every RK stage is
    added to the loads in ``derivative`` (``ship.memory.MemoryConvolution``); ``memory_force``
    gives it at any (t, state) of the current step."""

    def __init__(self, model, time_step, state=None, time=0.0, waves=None, external=None,
                 extra_mass=None, stage_loads=None, compiled=True):
        _finite_positive("time_step", time_step, "s")
        self.model = model
        self.time_step = float(time_step)
        self.time = float(time)
        self.state = (state or ShipState()).as_array()
        self.waves = waves
        self.external = external
        self.extra_mass = extra_mass
        self.status = "running"
        self.steps = 0
        memory = getattr(model, "memory", None)
        self._memory = None if memory is None else MemoryConvolution(memory, self.time_step,
                                                                     self.state[3:])
        self._timed_external = None
        self._kernel_arguments = self._compiled_arguments(stage_loads) if compiled else None

    def _compiled_arguments(self, stage_loads):
        """The compiled step's fixed arguments (``ship._kernels.ship_rk4_step``), or None when
        a load is not one it can take (a GZ curve, or callbacks that ``stage_loads`` does not
        describe)."""
        model = self.model
        if not isinstance(model.restoring, str):
            return None
        if stage_loads is None:
            if self.external is not None or self.extra_mass is not None:
                return None
            stage_loads = StageLoads()
        elif (stage_loads.timed_external is None) != (self.external is None):
            raise ValueError("stage_loads.timed_external must be given exactly when external is")
        blocks = np.ascontiguousarray(stage_loads.blocks, dtype=float).reshape(-1, 4)
        if model._section is not None:
            kind, length = kernels.HULL_PRISM, float(model.hull.length)
            section_y, section_z = model._section
            offsets, weights = np.zeros(1, dtype=np.int64), np.zeros(1)
            representative = np.zeros(1, dtype=np.int64)
        else:
            kind, length = kernels.HULL_STATIONS, 0.0
            section_y, section_z, offsets, weights, representative = model._stations
        mooring = model.mooring
        k = kernels
        switches = np.zeros(k.N_SWITCHES, dtype=np.int64)
        for index, value in ((k.SWITCH_HULL, kind), (k.SWITCH_MOORING, mooring is not None),
                             (k.SWITCH_IMPLICIT_MASS, self.extra_mass is not None),
                             (k.SWITCH_WAVES, self.waves is not None),
                             (k.SWITCH_EXTERNAL, self.external is not None),
                             (k.SWITCH_MEMORY, self._memory is not None)):
            switches[index] = value
        parameters = np.zeros(k.N_PARAMETERS)
        for index, value in (
                (k.PARAMETER_LENGTH, length), (k.PARAMETER_VCG, model.vcg),
                (k.PARAMETER_DRAFT, model.draft), (k.PARAMETER_MASS, model.mass),
                (k.PARAMETER_RHO, model.rho), (k.PARAMETER_G, model.g),
                (k.PARAMETER_CAPACITY, model._hydrostatics[2]),
                (k.PARAMETER_ROLL_QUADRATIC, model.roll_quadratic_damping),
                (k.PARAMETER_MOORING_STIFFNESS, 0.0 if mooring is None else mooring.stiffness),
                (k.PARAMETER_MOORING_DAMPING, 0.0 if mooring is None else mooring.damping),
                (k.PARAMETER_SQUARE, 2.0)):
            parameters[index] = value
        matrices = np.ascontiguousarray(np.array([model._total_mass, model._mass_matrix_inverse,
                                                  model.damping], dtype=float))
        self._timed_external = stage_loads.timed_external
        return (switches, parameters, matrices, section_y, section_z, offsets, weights,
                representative, blocks)

    @property
    def compiled(self):
        """True when steps are taken by the compiled kernel (class docstring)."""
        return self._kernel_arguments is not None

    def _stage_tables(self, times):
        """The compiled kernels' arguments for the stage ``times`` ((row, t) pairs): the
        waves', timed external load's and memory history's values there, the memory's stage
        matrices, then the fixed arguments."""
        stage_loads = np.zeros((3, 3, 3))
        for row, t in times:
            if self.waves is not None:
                stage_loads[0, row] = self.waves.loads(t)
            if self._timed_external is not None:
                stage_loads[1, row] = self._timed_external(t)
        if self._memory is None:
            matrices = np.zeros((3, 3, 3))
        else:
            stage_loads[2], matrices = self._memory.stage_tables()
        return (stage_loads, matrices, *self._kernel_arguments)

    def loads(self, t, state):
        """Every load but damping and inertia at (t, state): hydrostatics + waves + external,
        and the mooring (spring and damper) if the model has one."""
        hydrostatic = self.model.hydrostatic_loads(state[HEAVE], state[ROLL])
        if hydrostatic is None:
            raise ShipLeftHydrostaticRange
        total = hydrostatic
        if self.model.mooring is not None:
            total = total + self.model.mooring_loads(state)
        if self.waves is not None:
            total = total + self.waves.loads(t)
        if self.external is not None:
            total = total + np.asarray(self.external(t, state), dtype=float)
        return total

    def memory_force(self, t, state):
        """The radiation memory force mu (N, N, N m) at t in the current step [time, time +
        time_step] with the stage ``state`` (zero without memory)."""
        if self._memory is None:
            return np.zeros(3)
        return self._memory.force((t - self.time) / self.time_step, state[3:])

    def powers(self, t, state):
        """(P_damping, P_waves) in W at (t, state) of the current step: the rate of work on the
        ship of its damping forces (linear and quadratic damping, the radiation memory force and
        the mooring's damper: negative while they take energy out) and of the wave excitation."""
        velocity = state[3:]
        damping = self.memory_force(t, state) - self.model.damping @ velocity
        if self.model.mooring is not None:
            damping[SWAY] -= self.model.mooring.damping * velocity[SWAY]
        damping[ROLL] -= (self.model.roll_quadratic_damping * velocity[ROLL]
                          * abs(velocity[ROLL]))
        wave = self.waves.loads(t) if self.waves is not None else np.zeros(3)
        return float(velocity @ damping), float(velocity @ wave)

    def derivative(self, t, state):
        if self._kernel_arguments is not None:
            fraction = 2.0 * (t - self.time) / self.time_step
            stage = round(fraction)
            if abs(fraction - stage) < 1e-6 and 0 <= stage <= 2:
                out = np.empty(6)
                if not kernels.ship_derivative(np.ascontiguousarray(state, dtype=float),
                                               stage, *self._stage_tables([(stage, t)]), out):
                    raise ShipLeftHydrostaticRange
                return out
        extra = None if self.extra_mass is None else self.extra_mass(t, state)
        if self._memory is not None:
            loads = self.loads(t, state) + self._memory.force((t - self.time) / self.time_step,
                                                              state[3:])
            return np.concatenate([state[3:], self.model.accelerations(state, loads, extra)])
        return np.concatenate([state[3:], self.model.accelerations(state, self.loads(t, state),
                                                                   extra)])

    def rewind(self, time, state):
        """Go back to an earlier (time, state) to repeat the last step (a predictor-corrector);
        with memory, the last step's stored velocity is dropped."""
        self.time = float(time)
        self.state = np.array(state, dtype=float)
        self.steps -= 1
        if self._memory is not None:
            self._memory.pop(self.state[3:])

    def step(self):
        """Advance one step; returns False (and sets ``status``) once the run has ended."""
        if self.status != "running":
            return False
        if self._kernel_arguments is not None:
            # the stage times exactly as rk4_step forms them
            step = self.time_step
            times = [(0, self.time), (1, self.time + 0.5 * step), (2, self.time + step)]
            new_state = np.empty(6)
            if kernels.ship_rk4_step(self.state, step, *self._stage_tables(times),
                                     new_state) == kernels.STEP_LEFT_RANGE:
                self.status = left_range_status(self.time)
                return False
        else:
            try:
                new_state = rk4_step(self.derivative, self.time, self.state, self.time_step)
            except ShipLeftHydrostaticRange:
                self.status = left_range_status(self.time)
                return False
        self.time += self.time_step
        self.steps += 1
        self.state = new_state
        if self._memory is not None:
            self._memory.push(new_state[3:])
        if not np.all(np.isfinite(new_state)):
            self.status = f"non-finite state at t = {self.time:.3f} s"
            return False
        limit = self.model.vanishing_angle
        if abs(new_state[ROLL]) > limit:
            self.status = capsize_status(self.time, new_state[ROLL], limit)
            return False
        return True


@dataclass(frozen=True)
class ShipHistory:
    time: np.ndarray              # s
    sway: np.ndarray              # m
    heave: np.ndarray             # m
    roll: np.ndarray              # rad
    sway_velocity: np.ndarray     # m/s
    heave_velocity: np.ndarray    # m/s
    roll_rate: np.ndarray         # rad/s
    status: str                   # "done", "capsized ...", "left the hydrostatic range ..."


def simulate_ship(model, time_step, duration, state=None, waves=None, external=None,
                  progress=None):
    """Integrate the 3-DOF equations for ``duration`` (s) with fixed steps. ``progress``, if
    given, is called with the fraction done after every step (e.g. to drive a progress bar)."""
    n = step_count(time_step, duration)
    integrator = ShipIntegrator(model, time_step, state, 0.0, waves, external)
    record = np.empty((n + 1, 7))
    record[0] = integrator.time, *integrator.state
    done = 0
    for _ in range(n):
        running = integrator.step()
        if integrator.steps > done:          # the step that capsized is kept in the record
            done = integrator.steps
            record[done] = integrator.time, *integrator.state
            if progress is not None:
                progress(done / n)
        if not running:
            break
    status = "done" if integrator.status == "running" else integrator.status
    columns = record[:done + 1].T.copy()
    return ShipHistory(*columns, status)
