"""What the 1-D and the 2-D solver (``Glimm1D``, ``Glimm2D``) share: the argument checks they
make alike, the error of a kernel that cannot go on, the bookkeeping around a kernel call (the
diagnostics vector, the water set dry when a state is handed in, the volume warning), the
skeleton of ``run``, the fill-ratio warning's text and the fixed point of the hydrostatic
state. What depends on the dimension (grids, boundaries, the forcing, the loads) stays with each
solver."""
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from . import _kernels as k
from ._checks import finite
from .motion import ForcingTerms
from .periods import linear_first_mode_period, swe_first_mode_period
from .sources import CellSources

# Courant number of the sampling by default: the largest at which no sample sees two problems.
DEFAULT_CFL = 0.5

# Warn once the volume correction has handed back more than this fraction of the volume.
VOLUME_WARNING_FRACTION = 0.01

# Above this fill ratio (mean depth / walled length: h/b across a tank) plain shallow-water
# sloshing is measurably too fast (no dispersion).
SHALLOW_FILL_RATIO_LIMIT = 0.15

BOUNDARY_KINDS = {"wall": k.BOUNDARY_WALL, "open": k.BOUNDARY_OPEN}


class SloshingError(RuntimeError):
    """The water model cannot continue (the message says why and when)."""


def check_cfl(cfl):
    """``cfl`` as a float; ValueError unless in (0, 0.5]."""
    cfl = float(cfl)
    if not (0.0 < cfl <= 0.5):
        raise ValueError(f"cfl = {cfl!r}: the Courant number must lie in (0, 0.5]")
    return cfl


def check_cell_count(name, value):
    """A number of cells as an int; ValueError unless an integer >= 2."""
    if isinstance(value, bool) or int(value) != value or value < 2:
        raise ValueError(f"{name} = {value!r}: must be an integer >= 2")
    return int(value)


def check_sequence_start(sequence_start):
    """``sequence_start`` as an int; ValueError unless an integer >= 0 (not a bool)."""
    if isinstance(sequence_start, bool) or int(sequence_start) != sequence_start \
            or sequence_start < 0:
        raise ValueError(f"sequence_start = {sequence_start!r}: must be an integer >= 0")
    return int(sequence_start)


def check_sequence_pair(name, k1, k2):
    """(k1, k2) of a van der Corput sequence as ints; ValueError unless integers (not bools)
    with k1 >= 2 and 1 <= k2 < k1 coprime. ``name`` names the pair in the message."""
    if isinstance(k1, bool) or isinstance(k2, bool) or int(k1) != k1 or int(k2) != k2:
        raise ValueError(f"{name} = ({k1}, {k2}): must be integers")
    k1 = int(k1)
    k2 = int(k2)
    if k1 < 2 or not 1 <= k2 < k1 or math.gcd(k1, k2) != 1:
        raise ValueError(f"{name} = ({k1}, {k2}): need k1 >= 2 and 1 <= k2 < k1 coprime")
    return k1, k2


def check_parallel(parallel):
    """``parallel`` as a bool; ValueError unless True or False."""
    if parallel not in (True, False):
        raise ValueError(f"parallel = {parallel!r}: must be True or False")
    return bool(parallel)


def check_terms(terms):
    """The ForcingTerms ``terms`` (None: the defaults); TypeError for anything else."""
    terms = ForcingTerms() if terms is None else terms
    if not isinstance(terms, ForcingTerms):
        raise TypeError("terms must be a ForcingTerms")
    return terms


def check_interval(t_start, t_end):
    """(t_start, t_end) of a ``run`` as floats; ValueError unless finite and in order."""
    t_start = finite("t_start", t_start, "s")
    t_end = finite("t_end", t_end, "s")
    if t_end < t_start:
        raise ValueError(f"t_end = {t_end} s: must be >= t_start = {t_start} s")
    return t_start, t_end


def check_sources(sources, n_cells):
    """A run's ``sources``: a CellSources (None: none) with every cell in [0, ``n_cells``)."""
    if sources is None:
        sources = CellSources.none()
    if not isinstance(sources, CellSources):
        raise TypeError(f"sources = {sources!r}: must be a sloshing.sources.CellSources")
    sources.check_cells(n_cells)
    return sources


def set_dry(dry, cell_size, depth, *velocities):
    """Sets the cells ``dry`` (a mask) of ``depth`` and ``velocities`` to a dry bed at rest, in
    place; returns the volume of the water they held (``cell_size``: a cell's width or area)."""
    dropped = float(np.sum(depth[dry])) * cell_size
    depth[dry] = 0.0
    for velocity in velocities:
        velocity[dry] = 0.0
    return dropped


def volume_warning(scheme, handed_back_percent, time):
    """The warning once the volume correction of a solver on ``scheme`` has handed back more
    than ``VOLUME_WARNING_FRACTION`` of the water (``handed_back_percent``: net, + given back,
    - taken, in % of the water, the figure a run's summary gives per body of water) at
    ``time`` (s): with the random choice the sampling moved it; with the conservative scheme
    the correction only returns what the dry-depth clipping moved (depths set dry below the dry
    depth, or lifted from below zero), so it names the clipping. Words a user reads, no names
    from the code."""
    if scheme == "conservative":
        return (f"dry-depth clipping {-handed_back_percent:+.2f} % of the water by t = "
                f"{time:.1f} s (thin water on a dry floor; the volume correction handed it "
                "back); the run's summary gives the figure at its end")
    return (f"volume correction {handed_back_percent:+.2f} % of the water by t = {time:.1f} s "
            "(random-choice sampling of strong bores or thin layers; + given back, - taken); "
            "the run's summary gives the figure at its end")


def fill_ratio_warning(ratio_name, ratio, length, mean_depth, g, direction=""):
    """The warning for a fill ratio ``ratio`` = mean depth / walled length above
    ``SHALLOW_FILL_RATIO_LIMIT``: ``ratio_name`` says which ("h/b" across a 1-D tank, "h/L_x"
    along x of a deck), ``direction`` the period's (" along x"; none in 1-D)."""
    swe = swe_first_mode_period(length, mean_depth, g)
    linear = linear_first_mode_period(length, mean_depth, g)
    return (f"fill ratio {ratio_name} = {ratio:.3f} > {SHALLOW_FILL_RATIO_LIMIT:.2f}: "
            f"shallow-water sloshing has no dispersion; its first-mode period{direction} "
            f"{swe:.2f} s is shorter than the linear {linear:.2f} s (use the oscillator model "
            "for deep fills)")


def hydrostatic_depths(h, volume, cell_size, dry_depth, surface):
    """The depths of a scheme's discrete equilibrium holding ``volume``, from the first guess
    ``h``. ``surface(h)`` gives, for the forcing of the state ``h``, the depths under a free
    surface as a function of its level, ``depths(level)``, and a bracket (low, high) of the
    level, or None where the normal gravity is not positive. The level holding ``volume`` (cells
    of ``cell_size``) is found, depths below ``dry_depth`` are set dry, and again from the new
    depths (the forcing depends on them: mid-depth lever arms) until they settle, at most 100
    times."""
    for _ in range(100):
        found = surface(h)
        if found is None:
            raise SloshingError("the effective gravity normal to the deck is <= 0 for this "
                                "motion: no hydrostatic state")
        depths, low, high = found

        def excess(level):
            return np.sum(depths(level)) * cell_size - volume

        level = brentq(excess, low, high, xtol=1e-15 * (abs(high) + 1.0), rtol=1e-15,
                       maxiter=500)
        h_new = depths(level)
        h_new[h_new < dry_depth] = 0.0
        converged = np.max(np.abs(h_new - h)) <= 1e-15 * np.max(h_new)
        h = h_new
        if converged:
            break
    return h


@dataclass(frozen=True)
class DiagnosticsLayout:
    """Where a solver's kernels keep each entry of its diagnostics vector, and its length."""
    size: int
    steps: int
    volume_added: int
    max_courant: int
    time: int
    last_dt: int
    boundary_inflow: int
    clipped_volume: int
    opening_volume: int


class WaterSolver:
    """The part of ``Glimm1D`` and ``Glimm2D`` that does not depend on the dimension.

    A solver sets, as class attributes, ``_layout`` (its kernels' DiagnosticsLayout),
    ``_status_messages`` (kernel status -> why it stopped) and ``_logger`` (its own module's,
    so that its log records keep their logger's name); and has ``volume(h)``, ``_state``
    (the checked state and the water set dry), ``_warn_fill_ratio``, ``_table`` and
    ``_run_kernel`` (one kernel call over an interval). Volumes are m^3 per metre of tank length
    in 1-D and m^3 in 2-D.
    """

    def _init_diagnostics(self):
        """No steps taken yet, no warning given, no source passed."""
        self._diagnostics = np.zeros(self._layout.size)
        self._warned_fill_ratio = False
        self._warned_volume = False
        self._source_passed = np.zeros(0)

    @property
    def _prefix(self):
        """Log messages start with the solver's label (which tank), when it has one."""
        return f"{self.label}: " if self.label else ""

    # ---- diagnostics -------------------------------------------------------------------------
    @property
    def steps(self):
        """Time steps taken so far by this solver (in 2-D each an x- and a y-sweep)."""
        return int(self._diagnostics[self._layout.steps])

    @property
    def volume_added(self):
        """Net volume the volume correction has given back so far (negative: taken)."""
        return float(self._diagnostics[self._layout.volume_added])

    @property
    def boundary_inflow(self):
        """Net volume that came in through open boundaries so far (exact face fluxes; negative:
        went out)."""
        return float(self._diagnostics[self._layout.boundary_inflow])

    @property
    def opening_volume(self):
        """Net volume that came in through openings so far (run's ``sources``, and in 1-D its
        ``opening_flow``; negative: went out)."""
        return float(self._diagnostics[self._layout.opening_volume])

    @property
    def source_passed(self):
        """Volume (+ in) each source group of the last ``run`` passed (its ``sources`` groups,
        then in 1-D one per side of ``opening_flow`` with a discharge)."""
        return self._source_passed.copy()

    @property
    def clipped_volume(self):
        """Volume added by setting depths below ``dry_depth`` (or negative, at a thin shoreline
        cell) to a dry bed; the volume correction hands it back."""
        return float(self._diagnostics[self._layout.clipped_volume])

    @property
    def max_courant(self):
        """Largest Courant number of the sampling (of any sweep, in 2-D) used so far (never
        above ``cfl``)."""
        return float(self._diagnostics[self._layout.max_courant])

    @property
    def time_step(self):
        """The last time step taken, s."""
        return float(self._diagnostics[self._layout.last_dt])

    # ---- time stepping -----------------------------------------------------------------------
    def _motion_spacing(self, cell_size, wave_speed, t_start, t_end):
        """Spacing (s) of the motion table's rows: about one time step, at most the interval."""
        spacing = self.cfl * cell_size / max(wave_speed, 1e-3)
        return min(spacing, max(t_end - t_start, 1e-12))

    def _advance(self, state, t_start, t_end, table, sources, dropped):
        # ``dropped``: the water of the cells below dry_depth that ``_state`` set dry (a state
        # this solver handed back can hold some: a source's trickle onto a dry floor); it stays
        # in the volume target, so the correction gives it back to the wet cells; the clipping
        # counts it as taken.
        depth = state[0]
        volume = self.volume(depth) + dropped
        self._diagnostics[self._layout.clipped_volume] -= dropped
        passed = np.zeros(sources.n_groups)
        status = self._run_kernel(state, float(t_start), float(t_end), table, volume, sources,
                                  passed)
        self._source_passed = passed
        if status != k.STATUS_OK:
            raise SloshingError(f"{self._status_messages[status]} at t = "
                                f"{self._diagnostics[self._layout.time]:.6g} s")
        # Against the larger of the volumes before and after: a tank that starts dry and fills
        # through an opening has none before.
        reference = max(volume, self.volume(depth))
        if not self._warned_volume and reference > 0.0 \
                and abs(self.volume_added) > VOLUME_WARNING_FRACTION * reference:
            self._logger.warning("%s%s", self._prefix, volume_warning(
                self.scheme, 100.0 * self.volume_added / reference,
                float(self._diagnostics[self._layout.time])))
            self._warned_volume = True

    def _run(self, initial, t_start, t_end, motion, sources):
        """``run`` once its interval and ``sources`` are checked: ``initial`` is the state as
        handed in, (h0, u0) in 1-D, (h0, u0, v0) in 2-D; returns the new state."""
        state, dropped = self._state(*initial)
        self._warn_fill_ratio(state[0])
        if t_end > t_start:
            self._advance(state, t_start, t_end, self._table(motion, t_start, t_end, *state),
                          sources, dropped)
        else:
            self._source_passed = np.zeros(sources.n_groups)
        return state
