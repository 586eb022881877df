"""Glimm's random-choice method on the deck plane (2-D shallow water, ship-fixed frame): water on
vehicle decks and in long compartments.

Grid and state: cells (nx, ny), first index along the ship (x, forward), second across (y, to
port); h is the depth above the local floor elevation b (m above the tank's floor plane, which
lies at z = floor_z relative to G), u the velocity along x and v along y. Solid cells hold no
water; their faces are walls.

Scheme: dimensional splitting of the 1-D random-choice sweep of ``Glimm1D`` (``_kernels.py``,
note above ``advance_glimm1d``). In a sweep along n every face between two fluid cells gets the
hydrostatic reconstruction in s = h sqrt(G) with the ground jump
    D = -dn (q_L + q_R) / 2 + (sqrt(G_L) + sqrt(G_R)) / 2 * (b_R - b_L),   q = f_n / sqrt(G)
(derived in ``_kernels2d.py``), and one exact Riemann problem in (h, u_n) with the tangential
velocity u_t carried passively across the contact. Each cell samples the problem on the face its
sweep's theta picks and adds the departure of that sample from its own face state, with the
advective correction:
    U_new = U + (W_f(xi) - U^f) - dt/dn (A(U^+) - A(U^-)),   A = (h u_n, h u_n^2, h u_n u_t),
so that, averaged over theta, each sweep is the conservative, well-balanced hydrostatic
reconstruction finite-volume update (no volume bias) for the tangential momentum too.

Splitting: step n runs an x-sweep then a y-sweep when the sequence index n is even, a y-sweep
then an x-sweep when it is odd, each over the full dt: two steps make a Strang-symmetric
X Y Y X sequence (second order in the splitting for smooth flow), and the state never needs more
than one transposition per step (``_kernels2d.py``, layouts).

Sampling: one number per sweep, shared by all its rows: theta_x = vdc(n; k1, k2) for the
x-sweeps and theta_y = vdc(n; k1_y, k2_y) (default (7, 3)) for the y-sweeps of step n, the
two coordinates of a Halton-like point (coprime bases 5 and 7), so the pair is equidistributed
in the unit square and the two sweeps of a step do not sample the same fraction of their cells.
The index advances by one per step and is stored: the same ``sequence_start`` reproduces a run
bit for bit (with any number of threads).

Time step and CFL: one dt for both sweeps, so that every exact wave speed of every face problem
of both sweeps crosses at most ``cfl`` of a cell. The first sweep's speeds are exact from the
start state. The second sweep's state exists only after the first sweep, so dt is first sized on
that direction's exact speed from its previous sweep raised by 5 %; after the first sweep the
second sweep's face problems are solved exactly, and if any wave would exceed the Courant number
the step is redone from the untouched start state with dt sized on those exact speeds (counted in
``step_retries``). ``max_courant`` records the largest Courant number of any sweep (never above
``cfl``). As in 1-D the steps left to t_end share the remaining time equally.

Forcing: the rigid-body apparent acceleration f = g_ship - a_G - omega_dot x r - omega x (omega
x r) (- 2 omega x v, Coriolis, off by default) at each column's mid-depth
z = floor_z + b + h/2, from roll (TankMotion) and also pitch and surge (DeckMotion); the along-deck
components f_x, f_y drive the flow and G = -f_z is the normal gravity. Its affine coefficients
are formed once per step. With no pitch and no surge they are the 1-D ``forcing_coefficients``
bit for bit. ForcingTerms switches as in 1-D: heel_gravity the tilt of gravity (roll and pitch),
translation -a_G, roll_acceleration / normal_roll_acceleration the along-deck / normal parts of
the Euler term of the full angular acceleration, centripetal, coriolis.

Volume, boundaries, friction: "wall" or "open" (transmissive) per side; the water through open
sides is the exact face flux at x/t = 0 times dt (``boundary_inflow``); with
``volume_correction`` (default) every step ends on start volume + inflow by a uniform level
change over the wet fluid cells. Manning friction is implicit, once per step after both sweeps:
(u, v) <- (u, v) / (1 + dt G n^2 |U| / h^(4/3)). Openings (run's ``sources``, a
``sloshing.sources.CellSources``: rates m^3/s into cells i * ny + j, entry velocities (u, v))
feed or drain their cells once per step after the friction, as a mass and momentum source
(outflow at the cell's own velocity, never more than the cell holds); what passed
(``opening_volume``, per group ``source_passed``) is added to the volume correction's target.

Threads: within a sweep the lines are independent; ``parallel=True`` runs them on numba's
threads in fixed chunks of whole lines, and every sum is formed chunk by chunk in chunk order,
so results are bit-identical serially and with any number of threads.
"""
import logging
import math
from dataclasses import dataclass

import numba
import numpy as np

from . import _kernels as k
from . import _kernels2d as kd
from . import _kernels_fv as kfv
from ._checks import finite, non_negative, positive
from ._solver_common import (BOUNDARY_KINDS, DEFAULT_CFL, SHALLOW_FILL_RATIO_LIMIT,
                             DiagnosticsLayout, WaterSolver, check_cell_count, check_cfl,
                             check_interval, check_parallel, check_sequence_pair,
                             check_sequence_start, check_sources, check_terms,
                             fill_ratio_warning, hydrostatic_depths, set_dry)
from .constants import DENSITY, GRAVITY
from .glimm1d import STATUS_MESSAGES, check_scheme
from .motion import DeckMotion, TankMotion

logger = logging.getLogger(__name__)

STATUS_MESSAGES_2D = {
    **STATUS_MESSAGES,
    kd.STATUS_2D_SECOND_SWEEP_COURANT: "the second sweep of a step could not be brought within "
                                       "the Courant number",
}

_SIDES = ("x_min", "x_max", "y_min", "y_max")   # SIDE2D_* order


def _boundary_codes(boundary):
    """int64[4] kernel codes (x_min, x_max, y_min, y_max) from "wall", "open" or a dict."""
    if isinstance(boundary, str):
        if boundary not in BOUNDARY_KINDS:
            raise ValueError(f"boundary = {boundary!r}: must be 'wall', 'open' or a dict with "
                             "exactly the keys 'x_min', 'x_max', 'y_min', 'y_max'")
        boundary = dict.fromkeys(_SIDES, boundary)
    if not isinstance(boundary, dict) or set(boundary) != set(_SIDES):
        raise ValueError(f"boundary = {boundary!r}: must be 'wall', 'open' or a dict with "
                         "exactly the keys 'x_min', 'x_max', 'y_min', 'y_max'")
    codes = np.empty(4, dtype=np.int64)
    for index, side in enumerate(_SIDES):
        if boundary[side] not in BOUNDARY_KINDS:
            raise ValueError(f"boundary[{side!r}] = {boundary[side]!r}: must be 'wall' or "
                             "'open'")
        codes[index] = BOUNDARY_KINDS[boundary[side]]
    return codes


def _deck_motion(motion, what="motion"):
    """A DeckMotion from None, a TankMotion or a DeckMotion."""
    if motion is None:
        return DeckMotion()
    if isinstance(motion, DeckMotion):
        return motion
    if isinstance(motion, TankMotion):
        return DeckMotion.from_tank_motion(motion)
    raise TypeError(f"{what} = {motion!r}: must be None, a TankMotion or a DeckMotion")


def deck_motion_table(motion, t_start, t_end, spacing):
    """The motion as the 2-D kernels' table (rows as DeckMotion.as_row): one row for None, a
    TankMotion or a DeckMotion; rows every ``spacing`` s for a callable t -> TankMotion or
    DeckMotion, or an object with a vectorised ``table(times)`` in the TankMotion layout
    (t, roll, roll_rate, roll_acc, sway_acc, heave_acc), such as HarmonicRoll."""
    if motion is None or isinstance(motion, (TankMotion, DeckMotion)):
        return np.array([_deck_motion(motion).as_row()], dtype=float)
    if not callable(motion) and not hasattr(motion, "table"):
        raise TypeError(f"motion = {motion!r}: must be None, a TankMotion, a DeckMotion or a "
                        "callable t -> TankMotion or DeckMotion")
    n_intervals = max(1, int(math.ceil((t_end - t_start) / spacing)))
    times = np.linspace(t_start, t_end, n_intervals + 1)
    if hasattr(motion, "table"):
        tank = np.asarray(motion.table(times), dtype=float)
        if tank.ndim != 2 or tank.shape[1] != 6:
            raise ValueError("a motion's table(times) must have the columns (t, roll, "
                             "roll_rate, roll_acc, sway_acc, heave_acc)")
        table = np.zeros((tank.shape[0], kd.N_DECK2D_COLUMNS))
        table[:, [kd.DECK2D_TIME, kd.DECK2D_ROLL, kd.DECK2D_ROLL_RATE, kd.DECK2D_ROLL_ACC,
                  kd.DECK2D_SWAY_ACC, kd.DECK2D_HEAVE_ACC]] = tank
    else:
        rows = []
        for t in times:
            m = motion(float(t))
            if not isinstance(m, (TankMotion, DeckMotion)):
                raise TypeError(f"motion({t}) returned {type(m).__name__}: a motion callable "
                                "must return a TankMotion or a DeckMotion")
            rows.append(_deck_motion(m).as_row(float(t)))
        table = np.array(rows, dtype=float)
    if not np.all(np.isfinite(table)):
        raise ValueError("the motion table must be finite")
    return np.ascontiguousarray(table)


def _motion_at(motion, time):
    if motion is None or isinstance(motion, (TankMotion, DeckMotion)):
        return _deck_motion(motion)
    return _deck_motion(motion(float(time)), "motion(t)")


@dataclass(frozen=True)
class DeckLoads:
    """What the water exerts on the ship, ship axes (x forward, y to port, z up), SI:
    force_x, force_y, force_z (N); roll_moment, pitch_moment, yaw_moment (N m) about G,
    right-handed about x, y, z (roll positive in the +roll sense, as Glimm1D.loads)."""
    force_x: float
    force_y: float
    force_z: float
    roll_moment: float
    pitch_moment: float
    yaw_moment: float


class Glimm2D(WaterSolver):
    """Shallow water on the deck plane, in the ship-fixed frame (module docstring: scheme).

    Parameters
    ----------
    nx, ny : cells along the ship (x) and across it (y), each >= 2.
    length_x, length_y : size of the deck/compartment along and across the ship, m.
    g : gravity, m/s2.
    cfl : Courant number of every sweep, in (0, 0.5] (as Glimm1D).
    boundary : "wall", "open", or a dict with exactly the keys x_min, x_max, y_min, y_max, each
        "wall" or "open" (x_min: aft end, y_min: starboard side).
    floor_z : height of the floor plane relative to G, m.
    center_y, center_x : position of the deck's centre in ship axes, m.
    sequence_start : index of the first sampling number.
    floor_elevation : (nx, ny) height of the floor above the floor plane, m (camber, sheer,
        slopes, steps); default flat.
    solid : (nx, ny) bool, cells that hold no water (casings, pillars); their faces are walls.
    manning : Manning's n, s/m^(1/3) (0: frictionless).
    volume_correction : restore start volume + boundary inflow after every step (default on).
    label : names the deck's water in its log messages (e.g. "tanks[0]"); default none.
    k1, k2 : van der Corput parameters of the x-sweeps; k1_y, k2_y those of the y-sweeps
        (bases k1 and k1_y coprime).
    terms : ForcingTerms. density : kg/m3 (loads only). dry_depth : depths below it (m) are
        set dry. parallel : sweep lines on numba's threads (bit-identical to serial).
    scheme : "glimm" (default: random choice) or "conservative" (MUSCL-Hancock finite volumes
        on the same exact face solver, volume conserved to rounding; as Glimm1D). Both split
        the step into sweeps alternating X-Y and Y-X.
    """
    _layout = DiagnosticsLayout(
        size=kd.N_DIAGNOSTICS_2D, steps=kd.DIAG2D_STEPS, volume_added=kd.DIAG2D_VOLUME_ADDED,
        max_courant=kd.DIAG2D_MAX_COURANT, time=kd.DIAG2D_TIME, last_dt=kd.DIAG2D_LAST_DT,
        boundary_inflow=kd.DIAG2D_BOUNDARY_INFLOW, clipped_volume=kd.DIAG2D_CLIPPED_VOLUME,
        opening_volume=kd.DIAG2D_OPENING_VOLUME)
    _status_messages = STATUS_MESSAGES_2D
    _logger = logger

    def __init__(self, nx, ny, length_x, length_y, g=GRAVITY, cfl=DEFAULT_CFL, boundary="wall",
                 floor_z=0.0, center_y=0.0, sequence_start=1, *, center_x=0.0,
                 floor_elevation=None, solid=None, manning=0.0, volume_correction=True, k1=5,
                 k2=3, k1_y=7, k2_y=3, terms=None, density=DENSITY, dry_depth=1e-9,
                 parallel=False, max_steps=100_000_000, label="", scheme="glimm"):
        self.scheme = check_scheme(scheme)
        self.nx = check_cell_count("nx", nx)
        self.ny = check_cell_count("ny", ny)
        self.length_x = positive("length_x", length_x, "m")
        self.length_y = positive("length_y", length_y, "m")
        self.g = positive("g", g, "m/s2")
        self.cfl = check_cfl(cfl)
        self.boundary = boundary
        self._boundary_codes = _boundary_codes(boundary)
        self.floor_z = finite("floor_z", floor_z, "m")
        self.center_x = finite("center_x", center_x, "m")
        self.center_y = finite("center_y", center_y, "m")
        self.sequence_start = check_sequence_start(sequence_start)
        self.sequence_index = self.sequence_start
        shape = (self.nx, self.ny)
        if floor_elevation is None:
            elevation = np.zeros(shape)
        else:
            elevation = np.array(floor_elevation, dtype=float)
            if elevation.shape != shape:
                raise ValueError(f"floor_elevation has shape {elevation.shape}: must be "
                                 f"(nx, ny) = {shape}")
            if not np.all(np.isfinite(elevation)):
                bad = tuple(int(i) for i in np.argwhere(~np.isfinite(elevation))[0])
                raise ValueError(f"floor_elevation[{bad[0]}, {bad[1]}] = "
                                 f"{float(elevation[bad])!r}: must be finite (m)")
        self.floor_elevation = np.ascontiguousarray(elevation)
        if solid is None:
            solid_cells = np.zeros(shape, dtype=bool)
        else:
            solid_cells = np.asarray(solid)
            if solid_cells.shape != shape:
                raise ValueError(f"solid has shape {solid_cells.shape}: must be (nx, ny) = "
                                 f"{shape}")
            if solid_cells.dtype != bool:
                raise ValueError(f"solid has dtype {solid_cells.dtype}: must be bool")
            if solid_cells.all():
                raise ValueError("solid: every cell is solid, no water can be held")
        self.solid = np.array(solid_cells, dtype=bool)
        self._solid_codes = np.ascontiguousarray(self.solid.astype(np.uint8))
        self.manning = non_negative("manning", manning, "s/m^(1/3)")
        self.volume_correction = bool(volume_correction)
        self.k1, self.k2 = check_sequence_pair("(k1, k2)", k1, k2)
        self.k1_y, self.k2_y = check_sequence_pair("(k1_y, k2_y)", k1_y, k2_y)
        if math.gcd(self.k1, self.k1_y) != 1:
            raise ValueError(f"(k1, k1_y) = ({self.k1}, {self.k1_y}): the bases of the x- and "
                             "y-sweeps must be coprime")
        self.terms = check_terms(terms)
        self.density = positive("density", density, "kg/m3")
        self.dry_depth = non_negative("dry_depth", dry_depth, "m")
        self.parallel = check_parallel(parallel)
        self.max_steps = int(max_steps)
        self.label = str(label)
        self.dx = self.length_x / self.nx
        self.dy = self.length_y / self.ny
        self.cell_area = self.dx * self.dy
        self.cell_x = self.center_x + (np.arange(self.nx) + 0.5) * self.dx - 0.5 * self.length_x
        self.cell_y = self.center_y + (np.arange(self.ny) + 0.5) * self.dy - 0.5 * self.length_y
        self.floor_level = np.ascontiguousarray(self.floor_z + self.floor_elevation)
        self._weights = self.terms.weights()
        self._init_diagnostics()

    # ---- diagnostics -------------------------------------------------------------------------
    @property
    def step_retries(self):
        """Steps redone because the second sweep's exact waves would have exceeded ``cfl``."""
        return int(self._diagnostics[kd.DIAG2D_RETRIES])

    def volume(self, h):
        """Water volume over the fluid cells, m^3."""
        h = np.ascontiguousarray(h, dtype=float)
        if h.shape != (self.nx, self.ny):
            raise ValueError(f"h has shape {h.shape}: must be (nx, ny) = {(self.nx, self.ny)}")
        return kd.volume_of2d(h, self._solid_codes, self.cell_area)

    # ---- state checks ------------------------------------------------------------------------
    def _field(self, name, value):
        array = np.array(value, dtype=float)
        shape = (self.nx, self.ny)
        if array.shape != shape:
            raise ValueError(f"{name} has shape {array.shape}: must be (nx, ny) = {shape}")
        if not np.all(np.isfinite(array)):
            bad = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
            raise ValueError(f"{name}[{bad[0]}, {bad[1]}] = {float(array[bad])!r}: must be "
                             "finite")
        return np.ascontiguousarray(array)

    def _shaped(self, name, value):
        array = np.ascontiguousarray(value, dtype=float)
        if array.shape != (self.nx, self.ny):
            raise ValueError(f"{name} has shape {array.shape}: must be (nx, ny) = "
                             f"{(self.nx, self.ny)}")
        return array

    def _state(self, h0, u0, v0):
        h = self._field("h0", h0)
        u = self._field("u0", u0)
        v = self._field("v0", v0)
        if np.any(h < 0.0):
            bad = tuple(int(i) for i in np.argwhere(h < 0.0)[0])
            raise ValueError(f"h0[{bad[0]}, {bad[1]}] = {float(h[bad])!r}: depths must be "
                             ">= 0 m")
        wet_solid = self.solid & (h > 0.0)
        if np.any(wet_solid):
            bad = tuple(int(i) for i in np.argwhere(wet_solid)[0])
            raise ValueError(f"h0[{bad[0]}, {bad[1]}] = {float(h[bad])!r} in a solid cell: "
                             "solid cells hold no water (h0 must be 0 there)")
        dropped = set_dry((h < self.dry_depth) | self.solid, self.cell_area, h, u, v)
        return (h, u, v), dropped

    def _warn_fill_ratio(self, h):
        """As Glimm1D: once, if the mean depth over a walled direction's length exceeds
        SHALLOW_FILL_RATIO_LIMIT (x when x_min and x_max are walls, y likewise)."""
        if self._warned_fill_ratio:
            return
        self._warned_fill_ratio = True
        fluid_area = np.count_nonzero(~self.solid) * self.cell_area
        mean_depth = self.volume(h) / fluid_area
        codes = self._boundary_codes
        for axis, length, sides in (("x", self.length_x, (kd.SIDE2D_X_MIN, kd.SIDE2D_X_MAX)),
                                    ("y", self.length_y, (kd.SIDE2D_Y_MIN, kd.SIDE2D_Y_MAX))):
            ratio = mean_depth / length
            if ratio > SHALLOW_FILL_RATIO_LIMIT and all(codes[i] == k.BOUNDARY_WALL
                                                        for i in sides):
                logger.warning("%s%s", self._prefix, fill_ratio_warning(
                    f"h/L_{axis}", ratio, length, mean_depth, self.g, f" along {axis}"))

    def _table(self, motion, t_start, t_end, h, u, v):
        speed = float(np.max(np.maximum(np.abs(u), np.abs(v)) + np.sqrt(self.g * h)))
        spacing = self._motion_spacing(min(self.dx, self.dy), speed, t_start, t_end)
        return deck_motion_table(motion, t_start, t_end, spacing)

    # ---- time stepping -----------------------------------------------------------------------
    def _run_kernel(self, state, t_start, t_end, table, volume, sources, passed):
        h, u, v = state
        if self.scheme == "conservative":
            status, self.sequence_index = kfv.advance_fv2d(
                h, u, v, self.floor_elevation, self.floor_level, self._solid_codes, self.cell_x,
                self.cell_y, self.dx, self.dy, t_start, t_end, self.cfl, self.g, self._weights,
                table, self._boundary_codes, self.dry_depth, volume, self.volume_correction,
                self.manning, self.parallel, numba.get_num_threads() if self.parallel else 1,
                True, self.max_steps, self._diagnostics, *sources.arrays(), passed,
                self.sequence_index, kfv.BATCH_CELLS)
        else:
            status, self.sequence_index = kd.advance_glimm2d(
                h, u, v, self.floor_elevation, self.floor_level, self._solid_codes, self.cell_x,
                self.cell_y, self.dx, self.dy, t_start, t_end, self.cfl, self.g, self._weights,
                table, self._boundary_codes, self.sequence_index, self.k1, self.k2, self.k1_y,
                self.k2_y, self.dry_depth, volume, self.volume_correction, self.manning,
                self.parallel, self.max_steps, self._diagnostics, *sources.arrays(), passed,
                numba.get_num_threads() if self.parallel else 1, kd.TILE_CHUNKS_2D)
        return status

    def run(self, h0, u0, v0, t_end, motion=None, t_start=0.0, sources=None):
        """Advance depths ``h0`` (m) and velocities ``u0`` (along x), ``v0`` (along y) (m/s),
        arrays (nx, ny), from ``t_start`` to ``t_end`` (s).

        ``motion``: None (fixed frame), a TankMotion or DeckMotion (held), or a callable
        t -> TankMotion/DeckMotion (or an object with a vectorised ``table``, as HarmonicRoll),
        tabulated at about the time step and interpolated linearly in compiled code.
        ``sources``: None or a ``sloshing.sources.CellSources`` (openings in the floor, the deck
        head or the sides), held over the call: rates m^3/s (+ into the water), cells
        i * ny + j of fluid cells (i, j), entry velocities (u, v) m/s. Applied after every step
        (module docstring, volume); what each group passed is in ``source_passed`` afterwards,
        the running total in ``opening_volume``.
        Returns new arrays (h, u, v); the sequence index carries on from call to call."""
        t_start, t_end = check_interval(t_start, t_end)
        return self._run((h0, u0, v0), t_start, t_end, motion, self._sources(sources))

    def _sources(self, sources):
        """Run's ``sources`` checked: a CellSources (None: none) feeding fluid cells only."""
        sources = check_sources(sources, self.nx * self.ny)
        in_solid = self.solid.reshape(-1)[sources.cells]
        if np.any(in_solid):
            i, j = divmod(int(sources.cells[np.argmax(in_solid)]), self.ny)
            raise ValueError(f"source cell {i * self.ny + j} = (i, j) = ({i}, {j}) is a solid "
                             "cell: solid cells hold no water")
        return sources

    # ---- forcing and loads -------------------------------------------------------------------
    def forcing_coefficients(self, motion=None):
        """The 3 x 6 affine coefficients of (f_x, f_y, G) in (1, x, y, z, u, v) for a motion."""
        coefficients = np.zeros((3, 6))
        if isinstance(motion, TankMotion):
            # Already checked; no DeckMotion built (the coupled loop asks at every step).
            kd.deck_forcing_coefficients2d(motion.roll, motion.roll_rate, motion.roll_acc, 0.0,
                                           0.0, 0.0, 0.0, motion.sway_acc, motion.heave_acc,
                                           self.g, self._weights, coefficients)
            return coefficients
        m = _deck_motion(motion)
        kd.deck_forcing_coefficients2d(m.roll, m.roll_rate, m.roll_acc, m.pitch, m.pitch_rate,
                                       m.pitch_acc, m.surge_acc, m.sway_acc, m.heave_acc,
                                       self.g, self._weights, coefficients)
        return coefficients

    def forcing_fields(self, h, u=None, v=None, motion=None):
        """Cell values (f_x, f_y, G) (m/s2, arrays (nx, ny)) at each column's mid-depth."""
        h = self._field("h", h)
        u = np.zeros_like(h) if u is None else self._field("u", u)
        v = np.zeros_like(h) if v is None else self._field("v", v)
        fx, fy, normal = np.empty_like(h), np.empty_like(h), np.empty_like(h)
        kd.forcing_fields2d(h, u, v, self.floor_level, self.cell_x, self.cell_y,
                            self.forcing_coefficients(motion), fx, fy, normal)
        return fx, fy, normal

    def loads(self, h, u, v, motion=None):
        """DeckLoads: what the water exerts on the ship (ship axes, moments about G) from the
        pressure on the floor, on the wall faces (deck sides declared "wall" and faces of solid
        cells; hydrostatic extrapolation to the wall, as Glimm1D.loads) and on floor steps.
        ``motion``: the TankMotion or DeckMotion at the instant of the state (None: at rest)."""
        # Shapes only, as Glimm1D.loads: the coupled loop asks for the loads of the solver's own
        # state several times a step, where copying and checking every value cost more than the
        # loads themselves.
        h, u, v = (self._shaped(name, value) for name, value in (("h", h), ("u", u), ("v", v)))
        result = np.zeros(6)
        kd.pressure_loads2d(h, u, v, self.floor_elevation, self.floor_level, self._solid_codes,
                            self.cell_x, self.cell_y, self.dx, self.dy, self._boundary_codes,
                            self.forcing_coefficients(motion), self.density, result)
        return DeckLoads(*(float(x) for x in result))

    # ---- initial states ----------------------------------------------------------------------
    def hydrostatic_state(self, fill_depth=None, motion=None, volume=None):
        """Depths and zero velocities (h, u, v) of the scheme's discrete equilibrium under a
        steady ``motion`` (TankMotion or DeckMotion, held): s + B = level on the wet cells, B
        summed from the face jumps of the scheme (along x on the first row, then along y), dry
        where the floor is above the surface, none in solid cells. Exact to rounding where the
        forcing is uniform (steady heel, trim, acceleration of G) and for a steady rate about one
        axis over a flat floor (measured 1e-14 m/s after 100 steps); otherwise under rotation a
        second-order approximation (the module note of _kernels2d). A motion holding roll_rate
        and pitch_rate both non-zero has no equilibrium at all: by the Euler-angle kinematics it
        carries the yaw acceleration -pitch_rate roll_rate cos(roll), whose Euler force spins
        the water. Give the upright fill level
        above the floor plane (m; the volume is then that of the level surface over the floor
        elevation) or the volume (m^3)."""
        if (fill_depth is None) == (volume is None):
            raise ValueError("give exactly one of fill_depth (m) or volume (m^3)")
        fluid = ~self.solid
        if volume is None:
            fill = positive("fill_depth", fill_depth, "m")
            volume = float(np.sum(np.maximum(fill - self.floor_elevation, 0.0)[fluid])) \
                * self.cell_area
        volume = positive("volume", volume, "m^3")
        if not (motion is None or isinstance(motion, (TankMotion, DeckMotion))):
            raise TypeError("hydrostatic_state needs a steady motion: a TankMotion or "
                            f"DeckMotion (held), not {type(motion).__name__}")
        coefficients = self.forcing_coefficients(motion)
        area = self.cell_area
        h = np.where(fluid, volume / (np.count_nonzero(fluid) * area), 0.0)
        zeros = np.zeros_like(h)
        fx, fy, normal = np.empty_like(h), np.empty_like(h), np.empty_like(h)
        b = self.floor_elevation

        def surface(h):
            if not kd.forcing_fields2d(h, zeros, zeros, self.floor_level, self.cell_x,
                                       self.cell_y, coefficients, fx, fy, normal):
                return None
            root = np.sqrt(normal)
            qx = fx / root
            qy = fy / root
            jump_x = -0.5 * self.dx * (qx[:-1, :] + qx[1:, :]) \
                + 0.5 * (root[:-1, :] + root[1:, :]) * (b[1:, :] - b[:-1, :])
            jump_y = -0.5 * self.dy * (qy[:, :-1] + qy[:, 1:]) \
                + 0.5 * (root[:, :-1] + root[:, 1:]) * (b[:, 1:] - b[:, :-1])
            ground = np.zeros_like(h)
            ground[1:, 0] = np.cumsum(jump_x[:, 0])
            ground[:, 1:] = ground[:, :1] + np.cumsum(jump_y, axis=1)
            inverse_root = np.where(fluid, 1.0 / root, 0.0)

            def depths(level):
                return np.maximum(level - ground, 0.0) * inverse_root

            low = float(np.min(ground[fluid]))
            high = float(np.max(ground[fluid])) + volume / area * float(np.max(root)) + 1.0
            return depths, low, high

        h = hydrostatic_depths(h, volume, area, self.dry_depth, surface)
        return h, np.zeros_like(h), np.zeros_like(h)
