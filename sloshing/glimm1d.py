"""Glimm's random-choice method for the water in a tank across the ship (1-D, ship-fixed frame).

Scheme: non-staggered random choice (Toro 2001, section 7.3.2) with one exact Riemann problem per
cell face and step, shared by the two cells beside it. Each cell is replaced by its own state plus
the departure of that face solution, sampled at one point of its half-cell next to the face
given by the step's van der Corput number, from the cell's own face state. Chosen over Chorin's
staggered form because the grid stays fixed: walls sit on cell faces every step, the loads and
the volume are sums over the same cells every step, and the 2-D solver can reuse it dimension by
dimension.

Forcing: the ship-frame accelerations enter through the face states (hydrostatic reconstruction
of the apparent potential of the forcing, with the effective gravity varying across the tank;
derived in the note above ``advance_glimm1d`` in ``_kernels.py``). A tank held at a steady heel,
sway acceleration, roll rate or any steady mix of them and started from its hydrostatic surface
(a plane, or a wedge when part of the floor is dry) stays there, at rest, to rounding.

Volume: the expected update over the sampling number is the conservative, well-balanced
hydrostatic-reconstruction finite-volume update, so the sampling has no volume bias; a single
sample still moves volume by up to a bore height times a cell. After every step the volume is
restored to its initial value plus the water that crossed open boundaries (the exact face
fluxes) by a uniform change of level over the wet cells (switch ``volume_correction``, on by
default); what it hands back is counted in ``volume_added``, the water through the boundaries in
``boundary_inflow``, and depths clipped at a dry shoreline in ``clipped_volume``. The time loop
runs in compiled code; Python is entered once per call of ``run`` or once per output time of
``solve``.

Bed friction (Manning and a laminar film law) is off by default and applied as an implicit split
step after each sample, so a thin layer slows down but never reverses.
"""
import logging
from dataclasses import dataclass

import numpy as np

from . import _kernels as k
from . import _kernels_fv as kfv
from ._checks import finite, non_negative, positive
from ._solver_common import (BOUNDARY_KINDS, DEFAULT_CFL, SHALLOW_FILL_RATIO_LIMIT,
                             DiagnosticsLayout, SloshingError, WaterSolver, check_cell_count,
                             check_cfl, check_interval, check_parallel, check_sequence_pair,
                             check_sequence_start, check_sources, check_terms,
                             fill_ratio_warning, hydrostatic_depths, set_dry)
from .constants import DENSITY, GRAVITY
from .motion import TankMotion, motion_at, motion_table
from .sources import CellSources

# DEFAULT_CFL, SHALLOW_FILL_RATIO_LIMIT and SloshingError are written once in
# ``_solver_common``; the package and the coupling read them from here.
__all__ = ["DEFAULT_CFL", "SCHEMES", "SHALLOW_FILL_RATIO_LIMIT", "STATUS_MESSAGES", "Glimm1D",
           "SloshingError", "SloshingHistory", "check_scheme"]

logger = logging.getLogger(__name__)

STATUS_MESSAGES = {
    k.STATUS_NONPOSITIVE_NORMAL_GRAVITY: "the effective gravity normal to the deck became <= 0 "
                                         "(the water would leave the floor): the shallow-water "
                                         "model does not apply to this motion",
    k.STATUS_NONFINITE_STATE: "a depth or velocity became non-finite",
    k.STATUS_STEP_LIMIT: "the step limit was reached",
}

_WALLS = (k.BOUNDARY_WALL, k.BOUNDARY_WALL)
_SIDES = ("y_min", "y_max")

# The update schemes on the exact face solver: Glimm's random choice, and conservative finite
# volumes (MUSCL-Hancock; ``_kernels_fv.py``), chosen per water body.
SCHEMES = ("glimm", "conservative")


def check_scheme(scheme):
    """The scheme's name, or ValueError naming the value and the choices."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme = {scheme!r}: must be one of {', '.join(SCHEMES)}")
    return scheme


def _boundary_codes(boundary, scheme="glimm"):
    """(starboard, port) kernel codes from "wall", "open" or {"y_min": ..., "y_max": ...};
    "periodic" (the section closes on itself) with the conservative scheme only."""
    if boundary == "periodic":
        if scheme != "conservative":
            raise ValueError("boundary = 'periodic': only with scheme = 'conservative'")
        return (kfv.BOUNDARY_PERIODIC, kfv.BOUNDARY_PERIODIC)
    if isinstance(boundary, str):
        boundary = dict.fromkeys(_SIDES, boundary)
    if not isinstance(boundary, dict) or set(boundary) != set(_SIDES):
        raise ValueError(f"boundary = {boundary!r}: must be 'wall', 'open' or a dict with the "
                         "keys 'y_min' and 'y_max'")
    codes = []
    for side in _SIDES:
        if boundary[side] not in BOUNDARY_KINDS:
            raise ValueError(f"boundary[{side!r}] = {boundary[side]!r}: must be 'wall' or 'open'")
        codes.append(BOUNDARY_KINDS[boundary[side]])
    return tuple(codes)


@dataclass(frozen=True)
class SloshingHistory:
    """Output of ``Glimm1D.solve``: one row per output time.

    time (s); depth, velocity (m, m/s; time x cell); force_y, force_z (N/m) and roll_moment (N m/m)
    exerted by the water on the ship per metre of tank length; volume (m^3/m).
    """
    time: np.ndarray
    depth: np.ndarray
    velocity: np.ndarray
    force_y: np.ndarray
    force_z: np.ndarray
    roll_moment: np.ndarray
    volume: np.ndarray


class Glimm1D(WaterSolver):
    """Shallow water across one tank, in the ship-fixed frame.

    Parameters
    ----------
    n_cells : number of cells across the tank.
    length : breadth of the tank across the ship, m.
    g : gravity, m/s2.
    cfl : Courant number, in (0, 0.5]: the fastest wave of a step crosses at most this fraction
        of a cell. Random choice: a sample never sees two Riemann problems up to 0.5, every
        sample is exact, so a smaller one only takes more steps (more cost, more sampling noise
        per second). Conservative scheme: 0.5 keeps the reconstructed edge depths positive.
    boundary : "wall" (reflecting), "open" (transmissive: zero-gradient ghost cells), or one of
        them per side as {"y_min": ..., "y_max": ...} (y_min is the starboard side, -y);
        "periodic" (the section closes on itself; conservative scheme only).
    scheme : "glimm" (default: Glimm's random choice, sampled, corrected for volume) or
        "conservative" (MUSCL-Hancock finite volumes with the exact face solution at x/t = 0
        as the flux: the volume is conserved to rounding, so the volume correction only hands
        back what the dry-depth clipping took; ``_kernels_fv.py`` derives it). The sequence
        parameters are unused by the conservative scheme.
    floor_z, center_y : height of the tank floor and position of its centre line relative to G in
        ship axes, m.
    sequence_start : index of the first van der Corput number used.
    density : water density, kg/m3 (used by the loads only).
    terms : ForcingTerms, which apparent-acceleration terms act.
    dry_depth : depths below this (m) are set to a dry bed.
    volume_correction : restore the volume after every step to its initial value plus the
        water that came in through open boundaries (see module docstring); default on.
    manning : Manning's bed-friction coefficient n, s/m^(1/3); 0 (default) is frictionless.
    laminar_viscosity : kinematic viscosity nu (m2/s) of a laminar film drag 3 nu v / h^2 (thin
        layers at model scale; water at 20 C: 1.0e-6); 0 (default) is off.
    k1, k2 : the van der Corput sequence parameters.
    label : names the solver's water in its log messages (e.g. "tanks[1]"); default none.
    parallel : run each step over numba's threads (NUMBA_NUM_THREADS), with results
        bit-identical to one thread. Off by default: it pays from about 2000 cells on an idle
        machine, but numba's OpenMP threads wait by spinning, so on a machine whose other core
        is busy it is several times slower (docs/costs.md).
    """
    _layout = DiagnosticsLayout(
        size=kfv.N_DIAGNOSTICS_FV, steps=k.DIAG_STEPS, volume_added=k.DIAG_VOLUME_ADDED,
        max_courant=k.DIAG_MAX_COURANT, time=k.DIAG_TIME, last_dt=k.DIAG_LAST_DT,
        boundary_inflow=k.DIAG_BOUNDARY_INFLOW, clipped_volume=k.DIAG_CLIPPED_VOLUME,
        opening_volume=k.DIAG_OPENING_VOLUME)
    _status_messages = STATUS_MESSAGES
    _logger = logger

    def __init__(self, n_cells, length, g=GRAVITY, cfl=DEFAULT_CFL, boundary="wall", floor_z=0.0,
                 center_y=0.0, sequence_start=1, *, density=DENSITY, terms=None,
                 dry_depth=1e-9, volume_correction=True, manning=0.0, laminar_viscosity=0.0,
                 k1=5, k2=3, parallel=False, max_steps=100_000_000, label="",
                 scheme="glimm"):
        self.scheme = check_scheme(scheme)
        self.n_cells = check_cell_count("n_cells", n_cells)
        self.length = positive("length", length, "m")
        self.g = positive("g", g, "m/s2")
        self.cfl = check_cfl(cfl)
        self.boundary = boundary
        self._boundary_codes = _boundary_codes(boundary, self.scheme)
        self.floor_z = finite("floor_z", floor_z, "m")
        self.center_y = finite("center_y", center_y, "m")
        self.sequence_start = check_sequence_start(sequence_start)
        self.sequence_index = self.sequence_start
        self.density = positive("density", density, "kg/m3")
        self.terms = check_terms(terms)
        self.dry_depth = non_negative("dry_depth", dry_depth, "m")
        self.volume_correction = bool(volume_correction)
        self.manning = non_negative("manning", manning, "s/m^(1/3)")
        self.laminar_viscosity = non_negative("laminar_viscosity", laminar_viscosity, "m2/s")
        self.k1, self.k2 = check_sequence_pair("(k1, k2)", k1, k2)
        self.parallel = check_parallel(parallel)
        self.max_steps = int(max_steps)
        self.label = str(label)
        self.cell_width = self.length / self.n_cells
        self.cell_y = self.center_y + (np.arange(self.n_cells) + 0.5) * self.cell_width \
            - 0.5 * self.length
        self._weights = self.terms.weights()
        self._init_diagnostics()

    def volume(self, h):
        """Water volume per metre of tank length, m^3/m."""
        return k.volume_of(np.ascontiguousarray(h, dtype=float), self.cell_width)

    # ---- state checks ------------------------------------------------------------------------
    def _state(self, h, u):
        h = np.array(h, dtype=float)
        u = np.array(u, dtype=float)
        if h.shape != (self.n_cells,):
            raise ValueError(f"h0 has shape {h.shape}: must be ({self.n_cells},)")
        if u.shape != (self.n_cells,):
            raise ValueError(f"u0 has shape {u.shape}: must be ({self.n_cells},)")
        if not np.all(np.isfinite(h)) or np.any(h < 0.0):
            bad = int(np.flatnonzero(~np.isfinite(h) | (h < 0.0))[0])
            raise ValueError(f"h0[{bad}] = {float(h[bad])!r}: depths must be finite and >= 0 m")
        if not np.all(np.isfinite(u)):
            bad = int(np.flatnonzero(~np.isfinite(u))[0])
            raise ValueError(f"u0[{bad}] = {float(u[bad])!r}: velocities must be finite (m/s)")
        dropped = set_dry(h < self.dry_depth, self.cell_width, h, u)
        return (h, u), dropped

    def _warn_fill_ratio(self, h):
        if self._warned_fill_ratio or self._boundary_codes != _WALLS:
            return
        ratio = self.volume(h) / self.length ** 2
        if ratio > SHALLOW_FILL_RATIO_LIMIT:
            logger.warning("%s%s", self._prefix, fill_ratio_warning(
                "h/b", ratio, self.length, ratio * self.length, self.g))
        self._warned_fill_ratio = True

    def _table(self, motion, t_start, t_end, h, u):
        wave_speed = float(np.max(np.abs(u) + np.sqrt(self.g * h)))
        spacing = self._motion_spacing(self.cell_width, wave_speed, t_start, t_end)
        return motion_table(motion, t_start, t_end, spacing)

    # ---- time stepping -----------------------------------------------------------------------
    def _run_kernel(self, state, t_start, t_end, table, volume, sources, passed):
        h, u = state
        if self.scheme == "conservative":
            return kfv.advance_fv1d(
                h, u, self.cell_y, self.cell_width, self.floor_z, t_start, t_end, self.cfl,
                self.g, self._weights, table, *self._boundary_codes, self.dry_depth, volume,
                self.volume_correction, self.manning, self.laminar_viscosity, True,
                self.max_steps, self._diagnostics, *sources.arrays(), passed)
        status, self.sequence_index = k.advance_glimm1d(
            h, u, self.cell_y, self.cell_width, self.floor_z, t_start, t_end, self.cfl, self.g,
            self._weights, table, *self._boundary_codes, self.sequence_index, self.k1, self.k2,
            self.dry_depth, volume, self.volume_correction, self.manning,
            self.laminar_viscosity, self.parallel, self.max_steps, self._diagnostics,
            *sources.arrays(), passed)
        return status

    def run(self, h0, u0, t_end, motion=None, t_start=0.0, opening_flow=None, sources=None):
        """Advance depths ``h0`` (m) and velocities ``u0`` (m/s) from ``t_start`` to ``t_end`` (s).

        ``motion``: None (fixed frame), a TankMotion (held constant) or a callable t -> TankMotion
        (prescribed motion; tabulated at about the sloshing time step and interpolated linearly).
        ``opening_flow``: water through openings in the side walls over the call, a dict
        {"y_min": q, "y_max": q} with q the discharge (m^2/s per metre of tank length, + into
        the tank) or a pair (q, v) with v the velocity across the deck the entering water brings
        (m/s, + to port; 0 if not given). It enters the wall cell as a mass and momentum flux
        through the wall (outflow leaves at the cell's velocity and never takes more than the
        cell holds); ``opening_volume`` counts what passed, and the volume correction keeps the
        volume at its start value plus that (and plus ``boundary_inflow``). The sides must be
        walls.
        ``sources``: a ``sloshing.sources.CellSources`` (openings anywhere: floor, deck head,
        end bulkheads), held over the call; rates m^2/s per metre of tank length. What each
        group passed is in ``source_passed`` afterwards (then ``opening_flow``'s sides with a discharge, y_min first).
        Returns new arrays (h, u); the sequence index carries on from call to call.
        """
        t_start, t_end = check_interval(t_start, t_end)
        return self._run((h0, u0), t_start, t_end, motion, self._sources(sources, opening_flow))

    def _sources(self, sources, opening_flow):
        """The CellSources of a run: ``sources``' groups, then ``opening_flow``'s sides."""
        sources = check_sources(sources, self.n_cells)
        groups = [(sources.cells[a:b], sources.weights[a:b], rate, velocity)
                  for a, b, rate, velocity in zip(sources.offsets[:-1], sources.offsets[1:],
                                                  sources.rates, sources.velocities)]
        for index, (discharge, velocity) in enumerate(self._opening_flows(opening_flow)):
            if discharge != 0.0:
                groups.append(([0 if index == 0 else self.n_cells - 1], [1.0], discharge,
                               (0.0, velocity)))
        return CellSources.of(groups) if groups else sources

    def _opening_flows(self, opening_flow):
        """(discharge m^2/s, entry velocity m/s) per side (y_min, y_max) from run's
        ``opening_flow``."""
        flows = [(0.0, 0.0), (0.0, 0.0)]
        if opening_flow is None:
            return flows
        if not isinstance(opening_flow, dict) or not set(opening_flow) <= set(_SIDES):
            raise ValueError(f"opening_flow = {opening_flow!r}: must be a dict with the keys "
                             "'y_min' and/or 'y_max'")
        for index, side in enumerate(_SIDES):
            if side not in opening_flow:
                continue
            value = opening_flow[side]
            discharge, velocity = value if isinstance(value, (tuple, list)) else (value, 0.0)
            discharge = finite(f"opening_flow[{side!r}] discharge", discharge, "m^2/s")
            velocity = finite(f"opening_flow[{side!r}] velocity", velocity, "m/s")
            if discharge != 0.0 and self._boundary_codes[index] != k.BOUNDARY_WALL:
                raise ValueError(f"opening_flow[{side!r}]: the {side} side is open; openings "
                                 "are in walls")
            flows[index] = (discharge, velocity)
        return flows

    def solve(self, h0, u0, output_times, motion=None):
        """Run through increasing ``output_times`` (s; the first is the start) and return a
        SloshingHistory with the state, the loads and the volume at each of them."""
        times = np.asarray(output_times, dtype=float)
        if times.ndim != 1 or times.size < 1 or not np.all(np.isfinite(times)) \
                or np.any(np.diff(times) <= 0.0):
            raise ValueError("output_times must be a finite, strictly increasing 1-D sequence (s)")
        (h, u), dropped = self._state(h0, u0)
        self._warn_fill_ratio(h)
        table = self._table(motion, times[0], times[-1], h, u)
        n = times.size
        depth = np.empty((n, self.n_cells))
        velocity = np.empty((n, self.n_cells))
        loads = np.empty((n, 3))
        volume = np.empty(n)
        for i, t in enumerate(times):
            if i > 0:
                self._advance((h, u), times[i - 1], t, table, CellSources.none(), dropped)
                dropped = 0.0
            depth[i] = h
            velocity[i] = u
            loads[i] = self.loads(h, u, motion_at(motion, t))
            volume[i] = self.volume(h)
        return SloshingHistory(times, depth, velocity, loads[:, 0], loads[:, 1], loads[:, 2],
                               volume)

    # ---- loads -------------------------------------------------------------------------------
    def _motion_args(self, motion):
        m = TankMotion() if motion is None else motion
        if not isinstance(m, TankMotion):
            raise TypeError("loads need the TankMotion at the instant of the state")
        return m.roll, m.roll_rate, m.roll_acc, m.sway_acc, m.heave_acc

    def _walls(self):
        return tuple(code == k.BOUNDARY_WALL for code in self._boundary_codes)

    def loads(self, h, u, motion=None):
        """(force_y N/m, force_z N/m, roll_moment N m/m): what the water exerts on the ship per
        metre of tank length, ship axes, roll moment about G positive in the +roll sense; from the
        pressure on the floor and the side walls ("open" boundaries: floor only)."""
        h = np.ascontiguousarray(h, dtype=float)
        u = np.ascontiguousarray(u, dtype=float)
        fy, fz, m, _, _ = k.pressure_loads(h, u, self.cell_y, self.cell_width, self.floor_z,
                                           *self._walls(), *self._motion_args(motion),
                                           self.g, self._weights, self.density)
        return fy, fz, m

    def wall_depths(self, h, u, motion=None):
        """Depths at the two side walls by hydrostatic extrapolation, m, returned as
        (starboard wall at -y, port wall at +y)."""
        h = np.ascontiguousarray(h, dtype=float)
        u = np.ascontiguousarray(u, dtype=float)
        _, _, _, left, right = k.pressure_loads(h, u, self.cell_y, self.cell_width, self.floor_z,
                                                True, True, *self._motion_args(motion), self.g,
                                                self._weights, self.density)
        return left, right

    def momentum_loads(self, h, u, motion=None):
        """A second evaluation of the loads, from the momentum balance of the water (a check of
        signs and magnitudes for ``loads``; it shares no code with the pressure sums).

        Returns (body_force_y, body_force_z, body_moment, momentum_y, angular_momentum): the
        apparent body forces on the water (N/m, N m/m) and its momentum (kg m/s per m) and angular
        momentum about G (kg m^2/s per m). The load on the ship is the body force minus the rate of
        change of the corresponding momentum (the caller differences successive states). The two
        agree at rest and in slow motion; in violent sloshing they differ by terms the
        depth-averaged model does not close (for example rho/2 * integral h dh/dy v^2, about 1 %
        of the roll moment at the 4 m resonance of the de Kat compartment)."""
        h = np.ascontiguousarray(h, dtype=float)
        u = np.ascontiguousarray(u, dtype=float)
        return k.momentum_loads(h, u, self.cell_y, self.cell_width, self.floor_z,
                                *self._motion_args(motion), self.g, self._weights, self.density)

    # ---- initial states ----------------------------------------------------------------------
    def hydrostatic_state(self, fill_depth=None, motion=None, volume=None):
        """Depths (and zero velocities) of the discrete equilibrium of this scheme under the steady
        ``motion`` (a TankMotion, held): a plane surface under heel or sway acceleration, a wedge
        when part of the floor is dry, a parabola under a steady roll rate. Give the fill depth at
        rest upright (m) or the volume (m^3 per m)."""
        if (fill_depth is None) == (volume is None):
            raise ValueError("give exactly one of fill_depth (m) or volume (m^3 per m)")
        if volume is None:
            volume = positive("fill_depth", fill_depth, "m") * self.length
        volume = positive("volume", volume, "m^3 per m")
        m = TankMotion() if motion is None else motion
        if not isinstance(m, TankMotion):
            raise TypeError("hydrostatic_state needs a steady motion: a TankMotion (held), not "
                            f"{type(motion).__name__}")
        u = np.zeros(self.n_cells)
        along = np.empty(self.n_cells)
        normal = np.empty(self.n_cells)

        def surface(h):
            if not k.forcing_fields(h, u, self.cell_y, self.floor_z, *self._motion_args(m),
                                    self.g, self._weights, along, normal):
                return None
            root_g = np.sqrt(normal)
            q = along / root_g
            potential = np.concatenate([[0.0], np.cumsum(0.5 * (q[1:] + q[:-1]))]) \
                * self.cell_width

            def depths(level):
                return np.maximum(level + potential, 0.0) / root_g

            low = -np.max(potential)
            return depths, low, low + volume / self.cell_width * np.max(root_g) + 1.0

        h = hydrostatic_depths(np.full(self.n_cells, volume / self.length), volume,
                               self.cell_width, self.dry_depth, surface)
        return h, u
