"""The fluid-model ladder (docs/model-ladder.md): five ways to treat the water in one tank, one
interface, so every case runs under every model and the runs compare side by side.

Every model gives the loads of its water on the ship in earth axes (force Y, force Z, N; roll
moment about G, N m) for the ship's instantaneous motion, and the 3 x 3 mass matrix of the water
carried as a rigid body (``rigid_mass``). The coupled loop moves that rigid inertia to the ship's
side of the equation and solves for it implicitly (an explicit exchange of the water's inertial
reaction is unstable once the water is a sizeable fraction of the ship):

* ``instantaneous`` models (``frozen``, ``quasi-static``) are pure functions of the ship's state:
  their loads are exactly the rigid-body reaction of the water at its (fixed or instantaneous)
  centroid, so the loop evaluates them at every Runge-Kutta stage with the accelerations left out
  (``static_loads``) and the rigid mass added to the ship's;
* ``dynamic`` models (``oscillator``, ``swe1d``, ``swe2d``) have a state of their own, advanced
  over each ship step along the ship's motion (``advance``); their full loads are exchanged once
  a step and the rigid mass times the accelerations the water was given is added back, so only
  the water's departure from rigid motion is explicit.

Rigid body at ship-frame position r_s (relative to G), earth offset r = R(phi) r_s: the water on
the ship exerts F = -m (a_G + phi_dd e_x x r - phi_d^2 r + g e_Z) and M = r x F - I_c phi_dd, whose
acceleration part is -M_rigid (Y_dd, Z_dd, phi_dd) with
    M_rigid = m [[1, 0, -r_Z], [0, 1, r_Y], [-r_Z, r_Y, r_Y^2 + r_Z^2 + I_c / m]].
"""
import logging
import math
from dataclasses import dataclass

import numpy as np

from ship.constants import GRAVITY, RHO_SEA
from ship import PrismaticHull
from ship.integrate import rk4_step
from sloshing import Glimm1D, Glimm2D, TankMotion
from sloshing.motion import N_TERMS, apparent_acceleration
from sloshing.periods import linear_first_mode_period
from sloshing.glimm1d import DEFAULT_CFL


logger = logging.getLogger(__name__)

ALL_TERMS = np.ones(N_TERMS)          # every apparent-acceleration term on


@dataclass(frozen=True)
class Tank:
    """A rectangular tank across the ship, lengths in m, ship axes relative to G.

    breadth: across the ship (y); length: along it (x); height: floor to lid; floor_z: height of
    the floor relative to G (negative below G); center_y: the tank's centre line (+ to port);
    fill_depth: water depth at rest upright; density: kg/m3; name: how log messages call it."""
    breadth: float
    length: float
    height: float
    floor_z: float
    fill_depth: float
    center_y: float = 0.0
    density: float = RHO_SEA
    name: str = ""

    @property
    def volume(self):
        return self.breadth * self.length * self.fill_depth

    @property
    def mass(self):
        return self.density * self.volume

    @property
    def fill_ratio(self):
        return self.fill_depth / self.breadth

    def section(self):
        """The tank's cross-section polygon (counter-clockwise) in ship axes relative to G."""
        half = 0.5 * self.breadth
        y0, z0 = self.center_y, self.floor_z
        return np.array([(y0 - half, z0), (y0 + half, z0), (y0 + half, z0 + self.height),
                         (y0 - half, z0 + self.height)])


def ship_to_earth(roll, y, z):
    """Earth-axes components (Y, Z) of the ship-axes vector (y, z) at ``roll``: a point's
    offset from G, or a force."""
    c, s = math.cos(roll), math.sin(roll)
    return y * c - z * s, y * s + z * c


def rigid_mass_matrix(mass, offset_y, offset_z, centroidal_inertia):
    """M_rigid of a body of ``mass`` (kg) at earth offset (Y, Z) from G (m), with its own roll
    inertia about its centroid (kg m2): see the module docstring."""
    return mass * np.array([[1.0, 0.0, -offset_z],
                            [0.0, 1.0, offset_y],
                            [-offset_z, offset_y, offset_y ** 2 + offset_z ** 2
                             + centroidal_inertia / mass]])


def rigid_static_loads(mass, offset_y, offset_z, roll_rate, g):
    """The acceleration-free part of the rigid body's loads on the ship: centripetal and weight
    (F_Y, F_Z, M about G), earth axes."""
    force_y = mass * roll_rate ** 2 * offset_y
    force_z = mass * roll_rate ** 2 * offset_z - mass * g
    return np.array([force_y, force_z, offset_y * force_z - offset_z * force_y])


def point_energy(mass, y, z, along_deck_velocity, state, g):
    """Kinetic plus potential energy (J, earth frame, potential zero at Z = 0) of masses at
    ship-frame points (y, z) relative to G moving along the deck at ``along_deck_velocity``
    relative to the tank, for the ship state vector (sway, heave, roll and their rates)."""
    roll, roll_rate = state[2], state[5]
    c, s = math.cos(roll), math.sin(roll)
    offset_y = y * c - z * s
    offset_z = y * s + z * c
    velocity_y = state[3] - roll_rate * offset_z + along_deck_velocity * c
    velocity_z = state[4] + roll_rate * offset_y + along_deck_velocity * s
    kinetic = 0.5 * mass * (velocity_y ** 2 + velocity_z ** 2)
    potential = mass * g * (state[1] + offset_z)
    return float(np.sum(kinetic + potential))


class FluidModel:
    """Common part: the tank, gravity and the water carried as a rigid block at rest."""
    name = ""
    instantaneous = True

    def __init__(self, tank, g=GRAVITY):
        self.tank = tank
        self.g = g
        # A rigid block breadth x fill: its own roll inertia about its centroid.
        self.centroidal_inertia = tank.mass * (tank.breadth ** 2 + tank.fill_depth ** 2) / 12.0
        self.rest_centroid = (tank.center_y, tank.floor_z + 0.5 * tank.fill_depth)

    def rigid_mass(self, roll):
        """Mass matrix of the water as a block at its resting centroid, rolled with the ship."""
        offset = ship_to_earth(roll, *self.rest_centroid)
        return rigid_mass_matrix(self.tank.mass, *offset, self.centroidal_inertia)

    def first_moment(self, roll):
        """Mass times earth Y offset from G of the water's centre of mass (kg m) at ``roll``
        (rad) in its present state: the block at its resting centroid by default."""
        return self.tank.mass * ship_to_earth(roll, *self.rest_centroid)[0]

    def departure_moment(self, roll):
        """``first_moment`` less that of the rigid block at the resting centroid (kg m): how
        far, times its mass, the water's centre of mass has moved across the ship from where
        the rigid-body part of the coupling (``rigid_mass``) carries it."""
        return (self.first_moment(roll)
                - self.tank.mass * ship_to_earth(roll, *self.rest_centroid)[0])

    def rigid_centripetal_sway(self, roll, roll_rate):
        """The sway force (N, earth axes) of the rigid block's centripetal acceleration, the
        acceleration-free part of its sway reaction (``rigid_static_loads``)."""
        return self.tank.mass * roll_rate ** 2 * ship_to_earth(roll, *self.rest_centroid)[0]

    def start(self, motion):
        """Set the water's initial state for the ship's initial motion."""

    def advance(self, t_start, t_end, path):
        """Advance the water's own state along the ship motion ``path`` (an object with a
        vectorised ``table(times)``, as sloshing accepts). Instantaneous models have none."""

    def volume(self):
        return self.tank.volume

    def surface(self):
        """Depths across the tank (m) when the model resolves them, else None."""
        return None

    def relative_kinetic_energy(self):
        """Kinetic energy (J) of the water's motion relative to the tank: 0 for water that
        moves with it."""
        return 0.0

    def energy(self, state):
        """The water's kinetic and potential energy in the earth frame (J), for the ship state
        vector; the block at rest at its resting centroid by default."""
        return (point_energy(self.tank.mass, *self.rest_centroid, 0.0, state, self.g)
                + 0.5 * self.centroidal_inertia * state[5] ** 2)


class FrozenWater(FluidModel):
    """The water as a solid mass at its resting centroid (reference only)."""
    name = "frozen"

    def static_loads(self, motion):
        offset = ship_to_earth(motion.roll, *self.rest_centroid)
        return rigid_static_loads(self.tank.mass, *offset, motion.roll_rate, self.g)

    def loads(self, motion):
        acceleration = np.array([motion.sway_acc, motion.heave_acc, motion.roll_acc])
        return self.static_loads(motion) - self.rigid_mass(motion.roll) @ acceleration

    def instantaneous_mass(self, roll):
        return self.rigid_mass(roll)


class QuasiStaticWater(FluidModel):
    """de Kat's (1996) quasi-static water: the free surface horizontal at every instant, and the
    water a point mass at the centroid of that horizontal-surface volume (exact polygon
    hydrostatics, the lid included), with no rotation of its own.

    The centroid's earth offset from G, p(phi), moves with the heel along the "curve of
    centres", whose tangent is horizontal (so its potential m g p_Z has the slope m g p_Y, the
    weight's moment). Its earth velocity is v_G + J phi_d with J = dp/dphi; from the Lagrangian
    T = m |v_G + J phi_d|^2 / 2, V = m g p_Z the water acts on the ship with the mass matrix
    m [[1, 0, J_Y], [0, 1, J_Z], [J_Y, J_Z, |J|^2]] on (Y_dd, Z_dd, phi_dd) and the loads
    -m J' phi_d^2 - m g e_Z (forces) and J . (-m J' phi_d^2 - m g e_Z) (roll), J' = d2p/dphi2.
    At small heel |J| is the distance from G to the tank's metacentre, z_c + i_t / V - KG: the
    water swings as a pendulum hung there. J and J' are central differences of p over
    +-DIFFERENCE_STEP rad (p is smooth: the level moves continuously with the heel).

    Left out, and so not in its energy: the kinetic energy of the flow inside the tank that
    keeps the surface level (the water's motion relative to its centroid), and any sloshing;
    the model dissipates nothing."""
    name = "quasi-static"
    # rad: the differences' truncation is ~h^2 / 6 of the third derivative (1e-8 of J here),
    # their rounding ~1e-16 |p| / h^2 in J' (1e-7 m/rad2 for |p| ~ 10 m)
    DIFFERENCE_STEP = 1e-4

    def __init__(self, tank, g=GRAVITY):
        super().__init__(tank, g)
        self.centroidal_inertia = 0.0          # a point mass: no rotation of its own
        self._tank_hull = PrismaticHull(tank.length, tank.section())
        self._area = tank.breadth * tank.fill_depth
        self._last_roll = None
        self._last_kinematics = None

    def centroid_offset(self, roll):
        """Earth offset (Y, Z) from G (m) of the water's centroid at ``roll``."""
        return self._tank_hull.submerged_centroid(roll, self._area)

    def kinematics(self, roll):
        """(p, J, J'): the centroid's earth offset from G and its first and second derivatives
        with respect to the heel (m, m/rad, m/rad2), each a (2,) array (Y, Z)."""
        # Asked for several times per Runge-Kutta stage (loads and mass) at the same roll.
        if roll != self._last_roll:
            h = self.DIFFERENCE_STEP
            below, here, above = (np.array(self.centroid_offset(roll + d)) for d in (-h, 0.0, h))
            self._last_roll = roll
            self._last_kinematics = (here, (above - below) / (2.0 * h),
                                     (above - 2.0 * here + below) / h ** 2)
        return self._last_kinematics

    def static_loads(self, motion):
        _, jacobian, curvature = self.kinematics(motion.roll)
        mass = self.tank.mass
        force = -mass * curvature * motion.roll_rate ** 2 - np.array([0.0, mass * self.g])
        return np.array([force[0], force[1], float(jacobian @ force)])

    def first_moment(self, roll):
        return self.tank.mass * float(self.kinematics(roll)[0][0])

    def energy(self, state):
        offset, jacobian, _ = self.kinematics(state[2])
        velocity = state[3:5] + jacobian * state[5]
        return float(0.5 * self.tank.mass * velocity @ velocity
                     + self.tank.mass * self.g * (state[1] + offset[1]))

    def instantaneous_mass(self, roll):
        _, (j_y, j_z), _ = self.kinematics(roll)
        return self.tank.mass * np.array([[1.0, 0.0, j_y],
                                          [0.0, 1.0, j_z],
                                          [j_y, j_z, j_y ** 2 + j_z ** 2]])

    def loads(self, motion):
        acceleration = np.array([motion.sway_acc, motion.heave_acc, motion.roll_acc])
        return self.static_loads(motion) - self.instantaneous_mass(motion.roll) @ acceleration


class ShallowWater(FluidModel):
    """Common part of the Glimm shallow-water models (``swe1d``, ``swe2d``): the water's own
    state on the solver's grid, started at rest in the ship's initial heel, advanced along the
    ship's motion, and its loads and energies column by column.

    The state is ``depth`` and ``velocities``, arrays of the solver's grid in the order its
    ``run`` takes them: across the tank last (v), along the ship before it (u, 2-D only).
    A subclass builds ``solver`` and gives ``per_length`` (the factor from the solver's loads and
    volumes to the tank's: its length for a cross-section solver, 1 for one that covers the
    deck), ``column_area`` (floor area of one column, m2), ``column_y`` (each column's y,
    broadcast to the depth's shape) and ``_ship_axes_loads``."""
    instantaneous = False
    per_length = 1.0

    def __init__(self, tank, g, solver, column_area, column_y):
        super().__init__(tank, g)
        self.solver = solver
        self.column_area = column_area
        self.column_y = column_y
        self.depth = None
        self.velocities = ()

    def start(self, motion):
        # At rest in the ship's initial heel (no dynamic terms): the plane surface of the scheme.
        self.depth, *velocities = self.solver.hydrostatic_state(
            fill_depth=self.tank.fill_depth, motion=TankMotion(roll=motion.roll))
        self.velocities = tuple(velocities)

    def advance(self, t_start, t_end, path):
        self.depth, *velocities = self.solver.run(self.depth, *self.velocities, t_end,
                                                  motion=path, t_start=t_start)
        self.velocities = tuple(velocities)

    def _ship_axes_loads(self, motion):
        """(force y, force z, roll moment about G) of the whole tank, ship axes (N, N, N m)."""
        raise NotImplementedError

    def loads(self, motion):
        force_y, force_z, moment = self._ship_axes_loads(motion)
        earth_y, earth_z = ship_to_earth(motion.roll, force_y, force_z)
        return np.array([earth_y, earth_z, moment])

    def volume(self):
        return self.solver.volume(self.depth) * self.per_length

    def volume_handed_back(self):
        """Net volume (m3) the solver's volume correction has given back so far (negative:
        taken)."""
        return self.solver.volume_added * self.per_length

    def volume_clipped(self):
        """Net volume (m3) the solver's dry-depth clipping has added so far (negative: taken);
        the conservative scheme's correction should hand back exactly its opposite."""
        return self.solver.clipped_volume * self.per_length

    @property
    def scheme(self):
        """The solver's scheme: "glimm" or "conservative" (``sloshing.glimm1d.SCHEMES``)."""
        return self.solver.scheme

    def surface(self):
        return self.depth.copy()

    def _column_mass(self):
        return self.tank.density * self.column_area * self.depth

    def first_moment(self, roll):
        # Each column's mass at its own centroid, mid-depth above the floor.
        c, s = math.cos(roll), math.sin(roll)
        z = self.tank.floor_z + 0.5 * self.depth
        return float(np.sum(self._column_mass() * (self.column_y * c - z * s)))

    def relative_kinetic_energy(self):
        speed_squared = sum(velocity ** 2 for velocity in self.velocities)
        return 0.5 * float(np.sum(self._column_mass() * speed_squared))

    def energy(self, state):
        # Each column as a mass at its mid-depth moving with its depth-averaged velocity; the
        # along-ship velocity is orthogonal to every motion of the sway-heave-roll ship, so its
        # kinetic energy simply adds.
        mass = self._column_mass()
        *along, across = self.velocities
        return (point_energy(mass, self.column_y, self.tank.floor_z + 0.5 * self.depth, across,
                             state, self.g)
                + sum(0.5 * float(np.sum(mass * velocity ** 2)) for velocity in along))


class SweWater(ShallowWater):
    """Shallow water across the tank (``sloshing.Glimm1D``): one cross-section, the same along
    the whole tank length (its loads and volume per metre times the length).

    ``manning`` (Manning's n, s/m^(1/3)) and ``laminar_viscosity`` (nu, m2/s, laminar film drag
    3 nu v / h^2) are the solver's implicit bed friction, both off by default. ``scheme``: the
    solver's, "glimm" (random choice, the default) or "conservative" (finite volumes)."""
    name = "swe1d"

    def __init__(self, tank, g=GRAVITY, n_cells=128, cfl=DEFAULT_CFL, sequence_start=1,
                 manning=0.0, laminar_viscosity=0.0, scheme="glimm"):
        solver = Glimm1D(n_cells, tank.breadth, g=g, cfl=cfl, boundary="wall",
                         floor_z=tank.floor_z, center_y=tank.center_y,
                         sequence_start=sequence_start, density=tank.density,
                         manning=manning, laminar_viscosity=laminar_viscosity, label=tank.name,
                         scheme=scheme)
        self.per_length = tank.length
        super().__init__(tank, g, solver, tank.length * solver.cell_width, solver.cell_y)

    @property
    def velocity(self):
        """Depth-averaged velocity across the tank (m/s, + to port)."""
        return self.velocities[0]

    @velocity.setter
    def velocity(self, value):
        self.velocities = (value,)

    def _ship_axes_loads(self, motion):
        return self._section_loads(self.depth, self.velocity, motion)

    def _section_loads(self, depth, velocity, motion):
        force_y, force_z, moment = self.solver.loads(depth, velocity, motion)
        return force_y * self.tank.length, force_z * self.tank.length, moment * self.tank.length

    def loads_of(self, depth, velocity, motion):
        """``loads`` (earth axes, N, N, N m about G) of the water in the state (depth,
        velocity) rather than the model's own (the flooding graph's pending states)."""
        force_y, force_z, moment = self._section_loads(depth, velocity, motion)
        earth_y, earth_z = ship_to_earth(motion.roll, force_y, force_z)
        return np.array([earth_y, earth_z, moment])


class DeckWater(ShallowWater):
    """Shallow water on the tank's floor plan (``sloshing.Glimm2D``): ``n_cells_x`` cells
    along the ship over the tank length, ``n_cells_y`` across its breadth, walls all round. The
    tanks of a case have no longitudinal position, so the tank is centred on G's x (amidships
    for the built-in box ship): ``center_x`` moves it. The ship has no pitch, so the forcing is
    the same at every x and water started uniform along x stays so (the x-sweeps solve trivial
    problems); the solver's own loads are totals.

    ``manning``: Manning's n (s/m^(1/3)), off by default; Glimm2D has no laminar film drag.
    ``sequence_start``: the index of both sweeps' sampling numbers (x-sweeps (5, 3), y-sweeps
    (7, 3), README, using the solver) and of the sweep order. ``scheme``: the solver's,
    "glimm" (random choice, the default) or "conservative" (finite volumes). ``solid``:
    (n_cells_x, n_cells_y) bool, cells that hold no water (walls; the solver's)."""
    name = "swe2d"

    def __init__(self, tank, g=GRAVITY, n_cells_x=8, n_cells_y=128, cfl=DEFAULT_CFL,
                 sequence_start=1, manning=0.0, center_x=0.0, scheme="glimm", solid=None):
        solver = Glimm2D(n_cells_x, n_cells_y, tank.length, tank.breadth, g=g, cfl=cfl,
                         boundary="wall", floor_z=tank.floor_z, center_y=tank.center_y,
                         center_x=center_x, sequence_start=sequence_start,
                         density=tank.density, manning=manning, label=tank.name,
                         scheme=scheme, solid=solid)
        column_y = np.broadcast_to(solver.cell_y, (solver.nx, solver.ny))
        super().__init__(tank, g, solver, solver.cell_area, column_y)

    def _ship_axes_loads(self, motion):
        loads = self.solver.loads(self.depth, *self.velocities, motion)
        return loads.force_y, loads.force_z, loads.roll_moment

    def longitudinal_loads(self, motion):
        """The loads the sway-heave-roll ship does not take, recorded only (earth axes, G):
        force X (N, + forward), pitch moment about Y and yaw moment about Z (N m, right-handed:
        + pitch puts the bow down, + yaw turns it to port)."""
        loads = self.solver.loads(self.depth, *self.velocities, motion)
        pitch, yaw = ship_to_earth(motion.roll, loads.pitch_moment, loads.yaw_moment)
        return np.array([loads.force_x, pitch, yaw])


def impulsive_roll_inertia(breadth, depth, density, length, modes=400, points=400):
    """Roll inertia (kg m2) of the water in a rectangular tank about the centre of its free
    surface in the impulsive limit (the Stokes-Joukowski potential with Phi = 0 on the free
    surface: the motion so fast that no sloshing mode responds).

    Phi = Omega (-y (zeta - h) + psi_1), zeta up from the floor: -y (zeta - h) meets the side
    walls and the surface, and psi_1 = sum_n a_n sin(k_n y) sinh(k_n (zeta - h)), k_n = (2n - 1)
    pi / b, corrects the floor (d psi_1 / d zeta = 2 y there); J = rho l integral over the
    wetted boundary of Phi/Omega times the wall's normal velocity/Omega. It tends to m b^2 / 12
    as h / b -> 0 (the columns riding up and down with the floor)."""
    b, h = breadth, depth
    k = (2.0 * np.arange(1, modes + 1) - 1.0) * math.pi / b
    series = (4.0 / b) * (-1.0) ** np.arange(modes) / k ** 2      # y = sum series sin(k y)
    amplitude = 2.0 * series / k

    def potential(y, zeta):
        # sinh(k (zeta - h)) / cosh(k h) without overflow
        profile = -(np.exp(-np.multiply.outer(zeta, k))
                    - np.exp(-np.multiply.outer(2.0 * h - zeta, k))) / (1.0 + np.exp(-2.0 * k * h))
        return -y * (zeta - h) + (np.sin(np.multiply.outer(y, k)) * profile) @ amplitude

    nodes, weights = np.polynomial.legendre.leggauss(points)
    zeta = 0.5 * h * (nodes + 1.0)
    wall = 0.5 * h * weights
    y = 0.5 * b * nodes
    floor = 0.5 * b * weights
    half = 0.5 * b
    sides = (np.sum(wall * potential(np.full_like(zeta, half), zeta) * (h - zeta))
             + np.sum(wall * potential(np.full_like(zeta, -half), zeta) * (zeta - h)))
    bottom = np.sum(floor * potential(y, np.zeros_like(y)) * (-y))
    return density * length * (sides + bottom)


class SlidingMassWater(FluidModel):
    """Sloshing as sliders on the deck (Graham & Rodriguez) over a rigid fixed part: the common
    part of ``OscillatorWater`` (one slider) and ``coupling.dynamics.multimodal.MultimodalWater``
    (one per mode). The subclass sets ``fixed_mass``, ``fixed_z``, ``fixed_inertia`` and, scalar
    or one per slider, ``slosh_mass``, ``slosh_z``, ``omega``, ``displacement``, ``velocity``."""
    instantaneous = False

    def relative_kinetic_energy(self):
        return 0.5 * float(np.sum(self.slosh_mass * self.velocity ** 2))

    def first_moment(self, roll):
        c, s = math.cos(roll), math.sin(roll)
        y = self.tank.center_y
        fixed = self.fixed_mass * (y * c - self.fixed_z * s)
        sliders = np.sum(self.slosh_mass * ((y + self.displacement) * c - self.slosh_z * s))
        return float(fixed + sliders)

    def energy(self, state):
        fixed = point_energy(self.fixed_mass, self.tank.center_y, self.fixed_z, 0.0, state,
                             self.g)
        sliders = point_energy(self.slosh_mass, self.tank.center_y + self.displacement,
                               self.slosh_z, self.velocity, state, self.g)
        # The springs' energy is the sloshing waves' potential energy above the level surface.
        springs = 0.5 * float(np.sum(self.slosh_mass * (self.omega * self.displacement) ** 2))
        return fixed + sliders + springs + 0.5 * self.fixed_inertia * state[5] ** 2

    def _fixed_loads(self, motion):
        """Loads of the fixed part, a rigid body (earth axes)."""
        fixed_offset = ship_to_earth(motion.roll, self.tank.center_y, self.fixed_z)
        acceleration = np.array([motion.sway_acc, motion.heave_acc, motion.roll_acc])
        return (rigid_static_loads(self.fixed_mass, *fixed_offset, motion.roll_rate, self.g)
                - rigid_mass_matrix(self.fixed_mass, *fixed_offset, self.fixed_inertia)
                @ acceleration)


class OscillatorWater(SlidingMassWater):
    """First-mode linear sloshing as an equivalent mass-spring-damper (Graham & Rodriguez 1952;
    Abramson 1966, NASA SP-106, rectangular tank), exact linear dispersion:

        omega_1^2 = (pi g / b) tanh(pi h / b),   m_1 = m 8 tanh(pi h / b) / (pi^3 h / b),

    m_1 slides along the deck at z_1 = h - (2b / pi) tanh(pi h / 2b) above the floor, the
    height at which the model's kinetic and potential energy match one-mode linear potential
    flow in a rolling tank (z_1 + g / omega_1^2 is the textbook height with the floor pressure
    included: the slider's weight, carried at its displaced position, supplies that part of the
    moment); the rest, m_0 = m - m_1, is rigid at the height that keeps the water's centre of
    mass at h / 2. The fixed part carries its own roll inertia I_0 = J_O - m_0 (z_0 - h)^2,
    J_O the impulsive potential-flow inertia about the surface centre
    (``impulsive_roll_inertia``): at high frequency the slider stays put, so the fixed part
    alone must carry J_O. The slider obeys
    m_1 (x_dd - f_y) = -k_1 x - c_1 x_d with f_y the apparent acceleration along the deck at its
    position (docs/conventions.md) and k_1 = m_1 omega_1^2; c_1 = 2 zeta_1 m_1 omega_1.
    Valid for deep fills (h/b > ~0.15), where plain shallow water has no dispersion."""
    name = "oscillator"

    def __init__(self, tank, g=GRAVITY, damping_ratio=0.02):
        super().__init__(tank, g)
        b, h = tank.breadth, tank.fill_depth
        ratio = math.pi * h / b
        self.omega = 2.0 * math.pi / linear_first_mode_period(b, h, g)
        self.slosh_mass = tank.mass * 8.0 * math.tanh(ratio) / (math.pi ** 3 * h / b)
        self.fixed_mass = tank.mass - self.slosh_mass
        self.slosh_z = tank.floor_z + h - 2.0 * b / math.pi * math.tanh(0.5 * ratio)
        self.fixed_z = ((tank.floor_z + 0.5 * h) * tank.mass
                        - self.slosh_z * self.slosh_mass) / self.fixed_mass
        self.damping_ratio = damping_ratio
        surface = tank.floor_z + h
        self.fixed_inertia = max(0.0, impulsive_roll_inertia(b, h, tank.density, tank.length)
                                 - self.fixed_mass * (self.fixed_z - surface) ** 2)
        self.displacement = 0.0
        self.velocity = 0.0

    def _apparent(self, motion, y, z, velocity=0.0):
        """(along, normal) apparent acceleration at ship-frame (y, z) for a mass moving at
        ``velocity`` along the deck (docs/conventions.md): the water model's own kernel, every
        term on, the Coriolis term 2 phi_d v included (the slider's is real)."""
        return apparent_acceleration(y, z, velocity, motion.roll, motion.roll_rate,
                                     motion.roll_acc, motion.sway_acc, motion.heave_acc, self.g,
                                     ALL_TERMS)

    def _along(self, motion, y, z):
        return self._apparent(motion, y, z)[0]

    def start(self, motion):
        # At rest in the initial heel: the spring balances the along-deck gravity.
        steady = TankMotion(roll=motion.roll)
        self.displacement = self._along(steady, self.tank.center_y, self.slosh_z) / self.omega ** 2
        self.velocity = 0.0

    def advance(self, t_start, t_end, path):
        # RK4 substeps of at most a fiftieth of the sloshing period along the motion path.
        n = max(1, int(math.ceil((t_end - t_start) * self.omega / (2 * math.pi) * 50)))
        times = np.linspace(t_start, t_end, 2 * n + 1)
        rows = path.table(times)
        zeta, omega = self.damping_ratio, self.omega
        step = (t_end - t_start) / n

        def rate(t, state):
            row = rows[int(round((t - t_start) / step * 2.0))]
            motion = TankMotion(*row[1:])
            forcing = self._along(motion, self.tank.center_y + state[0], self.slosh_z)
            return np.array([state[1],
                             forcing - omega ** 2 * state[0] - 2 * zeta * omega * state[1]])

        state = np.array([self.displacement, self.velocity])
        for i in range(n):
            state = rk4_step(rate, t_start + i * step, state, step)
        x, v = state
        self.displacement, self.velocity = x, v

    def loads(self, motion):
        # Fixed part: rigid body. Slider: spring and damper along the deck, its apparent weight
        # normal to it (it is held on its track), both in ship axes, then rotated.
        fixed = self._fixed_loads(motion)
        y1 = self.tank.center_y + self.displacement
        spring = self.slosh_mass * self.omega * (self.omega * self.displacement
                                                 + 2 * self.damping_ratio * self.velocity)
        force_y = spring
        # The track carries the slider's apparent weight, its Coriolis force 2 phi_d x_d included.
        force_z = -self.slosh_mass * self._apparent(motion, y1, self.slosh_z, self.velocity)[1]
        moment = y1 * force_z - self.slosh_z * force_y
        earth_y, earth_z = ship_to_earth(motion.roll, force_y, force_z)
        return fixed + np.array([earth_y, earth_z, moment])
