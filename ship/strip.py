"""A prismatic ship with strip-theory hydrodynamics: the ship model a case file describes.

From a hull, the ship's own mass and KG, its intact roll period and a viscous roll-damping
decrement, build the ``ShipModel`` and the wave excitation table:

* added mass, radiation damping (sway, heave, roll, sway-roll) and beam-sea excitation from the
  2-D BEM (``ship.radiation``) on the section at the draft, times the hull length (strip theory,
  no end effects), evaluated at ``coefficient_period`` (constant-coefficient equations: a
  regular-wave run passes its wave period, a decay the roll period);
* the rigid-body roll inertia about G is whatever gives the intact ship (no tank water) the
  given roll period as the damped roll period of its linearised coupled sway-heave-roll
  equations (its own GM, added mass and radiation damping; the strong sway-roll damping
  coupling B24 of a wide box lengthens the period by 1.3 % over the undamped sway-free
  estimate I + A44 - A24^2 / (m + A22) = m g GM (T_roll / 2 pi)^2);
* the quadratic viscous roll damping from a Bertin decrement N (per degree): the half-cycle
  decrement N phi_m^2 (degrees) is b = N 180 / pi per radian in d(phi) = a phi_m + b phi_m^2,
  and b = (4/3) B2 / (I + A) (validation README), with I + A the intact coupled inertia. It is
  a property of the hull, so a loaded ship keeps the intact value;
* with water on board (``carried_mass``), the hull floats at the draft of ship plus water, and
  its added mass, damping and excitation are those at that draft.

``radiation`` chooses the radiation model:

* "single-period" (default): constant A and B at ``coefficient_period``, as above;
* "memory": the Cummins equation (``ship.memory``): the BEM is solved once on the frequency
  table ``ship.memory.memory_frequencies`` (for the de Kat tanker 0.024 to 1.93 rad/s: 77
  frequencies at 16 m, 76 at the 4 m fill's 16.81 m, where one more irregular-frequency
  estimate falls within a quarter spacing of a grid point) at the model's draft, cleaned as the single-period coefficients (heave decoupled, damping
  positive semi-definite), and turned into a ``RadiationMemory``: the model's mass matrix has
  A_inf and its radiation damping is the memory force; ``damping`` stays zero (no linear
  damping beyond radiation) and the quadratic viscous term is kept. The table is kept in memory
  per (hull, draft, G, rho, g, panels, grid), so building the ship again in the same process
  costs the transform only; with ``cache_dir`` it is also stored on disk (below).

The BEM table on disk: one ``.npz`` file per table, named by the SHA-256 of everything the
table depends on - the hull's polygons and stations, the draft, G, rho, g, the panel count, the
frequencies, and the source code of the BEM (``ship/radiation.py``, ``ship/strip_stations.py``
and ``_cleaned`` here; ``table_name``), so a changed BEM never reads an old table. Looked up
first among the tables shipped with the package (``SHIPPED_TABLES``, ``ship/data/bem``: those of
the built-in cases, written by scripts/make_bem_tables.py, so a first run of a built-in case
solves none), then in ``cache_dir`` (a folder; None keeps nothing on disk), else solved and
written there. Float64 arrays stored as they are, so a table read back is bit-identical to the
one computed and the run's results do not depend on whether the cache was warm (a shipped table
is the one solved where it was written: another machine's LAPACK may round a fresh solve
differently in the last bits). The radiation memory made from a table (its kernel, A_inf and
diagnostics) is kept beside it in ``cache_dir`` (``memory-kernel-<same digest>.npz``, valid for
the source of ``ship/memory.py`` it was made by): the transform costs about a second for the
tanker's long heave tail. A file that cannot be read is computed again (a warning is logged)
and replaced; written under a temporary name and renamed, so parallel processes never see half
a file (docs/costs.md: tens of seconds of BEM per draft for a station hull, milliseconds read
back). The rigid roll inertia is still sized with
  the single-period coefficients at the roll period (the intact ship's damped roll period of
  the linearised equations at that period is the given one; with memory the linearised ship's
  A(omega), B(omega) at its own roll frequency are the same numbers to the back-transform's
  accuracy, ``ShipModel.damped_roll_period``). ``coefficient_period`` then only names the
  period of the excitation kept at hand.
"""
import functools
import hashlib
import inspect
import logging
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from .constants import GRAVITY, RHO_SEA
from .dynamics import HEAVE, ROLL, SWAY, ShipModel, damped_roll_period
from .hydrostatics import HullError
from .memory import KERNEL_TOLERANCE, TAIL_POWER, RadiationMemory
from .memory import memory_frequencies as default_memory_frequencies
from .radiation import PANELS_PER_WAVELENGTH, shortest_wave
from .strip_stations import (hull_hydrodynamics, hull_key, hull_longest_panel,
                             hull_waterline_beam)
from .waves import ExcitationTable

@dataclass(frozen=True)
class StripShip:
    model: ShipModel
    decrement_b: float                # 1/rad, the viscous decrement behind B2
    coefficient_period: float         # s, where the model's added mass and damping are taken
    coefficient_excitation: np.ndarray  # (3,) complex, whole-ship excitation at that period
                                        # (None with memory: made on demand)
    panels: int = 64
    radiation: str = "single-period"  # or "memory" (model.memory holds it)
    cache_dir: object = None          # where BEM tables are kept (None: in this process only)

    def excitation(self, periods):
        """Wave excitation table (whole ship, per m of wave amplitude) at ``periods`` (s,
        increasing) from the BEM at the model's draft; each period is a BEM solve per distinct
        section (docs/costs.md), so ask for the periods a run needs (the coefficient period's is
        already at hand). The table is kept like the memory's (``_coefficient_table``: in
        this process, and in ``cache_dir``), so the realisations of a sweep solve it once."""
        periods = np.atleast_1d(np.asarray(periods, dtype=float))
        source = ("2-D BEM (ship.radiation, Haskind relations) per station, strip theory"
                  if hasattr(self.model.hull, "stations") else
                  "2-D BEM (ship.radiation, Haskind relations) x hull length")
        if (periods.size == 1 and periods[0] == self.coefficient_period
                and self.coefficient_excitation is not None):
            return ExcitationTable(periods, self.coefficient_excitation[None, :], source)
        m = self.model
        _, _, excitation = _coefficient_table(m.hull, m.draft, 2.0 * math.pi / periods, m.vcg,
                                              m.rho, m.g, self.panels, self.cache_dir)
        return ExcitationTable(periods, excitation, source)


def _symmetric_section_coefficients(hull, draft, omega, vcg, rho, g, panels, cache_dir=None):
    """Whole-ship added mass, damping and excitation at one frequency; heave exactly decoupled
    (a symmetric section: the BEM leaves rounding-level cross terms). A table of one frequency
    (``_coefficient_table``): shipped, kept in ``cache_dir``, or solved."""
    added, damping, excitation = _coefficient_table(hull, draft, np.array([omega], dtype=float),
                                                    vcg, rho, g, panels, cache_dir)
    return added[0].copy(), damping[0].copy(), excitation[0].copy()


def _cleaned(added, damping):
    """Whole-ship A and B symmetric, heave exactly decoupled, B positive semi-definite."""
    # In 2-D, sway and roll radiate the same antisymmetric wave, so their damping block is rank
    # one (B_ij proportional to R_i R_j*, R the radiated amplitudes): positive semi-definite
    # but singular. The panel solution misses symmetry by ~1 %, which leaves an eigenvalue of
    # about -1e-5 of the largest; it is set to zero so the damping cannot feed energy in.
    values, vectors = np.linalg.eigh(0.5 * (damping + damping.T))
    damping = (vectors * np.maximum(values, 0.0)) @ vectors.T
    for i, j in ((SWAY, HEAVE), (HEAVE, ROLL)):
        added[i, j] = added[j, i] = 0.0
        damping[i, j] = damping[j, i] = 0.0
    return 0.5 * (added + added.T), 0.5 * (damping + damping.T)


log = logging.getLogger(__name__)

# The memory's BEM tables already solved, per (section, draft, vcg, rho, g, panels, grid).
_TABLES = {}
_TABLES_KEPT = 8


# The BEM tables shipped with the package (scripts/make_bem_tables.py writes them): those
# of the built-in cases, named as in a cache folder, read before ``cache_dir``.
SHIPPED_TABLES = Path(__file__).parent / "data" / "bem"


@functools.cache
def _source_digest():
    """SHA-256 of the code that makes a BEM table (the section BEM, the strip sum and the
    cleaning ``_cleaned``): a table on disk, shipped or cached, is only used by that code. The
    rest of this module (the ship built on the table) is not in it, so editing it leaves the
    tables valid."""
    digest = hashlib.sha256()
    for name in ("radiation.py", "strip_stations.py"):
        digest.update((Path(__file__).parent / name).read_bytes())
    digest.update(inspect.getsource(_cleaned).encode())
    return digest.digest()


def table_name(hull, draft, frequencies, vcg, rho, g, panels):
    """The file name (``bem-table-<digest>.npz``) of the BEM table of these inputs, shipped or
    in a cache folder: the SHA-256 of the code (``_source_digest``) and of every input."""
    digest = hashlib.sha256(_source_digest())
    for part in _table_key(hull, draft, frequencies, vcg, rho, g, panels):
        digest.update(part if isinstance(part, bytes) else np.float64(part).tobytes())
    return f"bem-table-{digest.hexdigest()[:40]}.npz"


def _table_key(hull, draft, frequencies, vcg, rho, g, panels):
    return (hull_key(hull), float(draft), float(vcg), float(rho), float(g), int(panels),
            np.asarray(frequencies, dtype=float).tobytes())


def _read_table(path):
    try:
        with np.load(path) as stored:
            return stored["added_mass"], stored["damping"], stored["excitation"]
    except FileNotFoundError:
        return None
    except Exception as error:          # a damaged file: computed again and replaced
        log.warning("BEM table %s cannot be read (%s): computing it again", path, error)
        return None


def _write_table(path, table):
    _write_arrays(path, added_mass=table[0], damping=table[1], excitation=table[2])


def _write_arrays(path, **arrays):
    """``np.savez`` under a temporary name, then renamed: parallel processes never see half a
    file; a failure only warns."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(handle, "wb") as stream:
            np.savez(stream, **arrays)
        os.replace(temporary, path)
    except OSError as error:            # the cache is an economy, never a reason to stop
        log.warning("%s not kept in %s (%s)", "BEM table" if path.name.startswith("bem-")
                    else "memory kernel", path.parent, error)


def _coefficient_table(hull, draft, frequencies, vcg, rho, g, panels, cache_dir=None):
    """Whole-ship A(omega), B(omega) ((n, 3, 3), cleaned as ``_cleaned``) and the wave
    excitation ((n, 3) complex, per m of wave amplitude) on ``frequencies``: kept in this
    process, else the shipped table (``SHIPPED_TABLES``), else read from / written to
    ``cache_dir`` when given (module docstring), else solved."""
    key = _table_key(hull, draft, frequencies, vcg, rho, g, panels)
    table = _TABLES.get(key)
    if table is not None:
        return table
    name = table_name(hull, draft, frequencies, vcg, rho, g, panels)
    shipped = SHIPPED_TABLES / name
    table = _read_table(shipped) if shipped.is_file() else None
    path = None if cache_dir is None else Path(cache_dir) / name
    if table is None and path is not None:
        table = _read_table(path)
    if table is None:
        count = len(frequencies)
        log.info("solving the BEM on %d %s at draft %.3f m (once per draft%s)", count,
                 "frequency" if count == 1 else "frequencies", draft,
                 f"; kept in {cache_dir}" if path is not None else "")
        added, damping, excitation = hull_hydrodynamics(hull, draft, frequencies, vcg, rho, g,
                                                        panels=panels)
        pairs = [_cleaned(a, b) for a, b in zip(added, damping)]
        table = (np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs]),
                 np.asarray(excitation))
        if path is not None:
            _write_table(path, table)
    if len(_TABLES) >= _TABLES_KEPT:
        _TABLES.pop(next(iter(_TABLES)))
    _TABLES[key] = table
    return table


def ship_memory(hull, draft, vcg, rho=RHO_SEA, g=GRAVITY, panels=64, frequencies=None,
                cache_dir=None):
    """The ``RadiationMemory`` of the hull at ``draft`` (whole ship, about G at ``vcg``) from the
    2-D BEM on ``frequencies`` (rad/s; default ``ship.memory.memory_frequencies`` for the
    waterline beam and the draft); the BEM table and the memory's kernel kept in ``cache_dir``
    when given (``_memory_from_table``)."""
    if frequencies is None:
        frequencies = default_memory_frequencies(hull_waterline_beam(hull, draft), draft, g)
    frequencies = np.asarray(frequencies, dtype=float)
    added, damping, _ = _coefficient_table(hull, draft, frequencies, vcg, rho, g, panels,
                                           cache_dir)
    source = (f"2-D BEM (ship.radiation, {panels} panels) over L = {hull.length:g} m on "
              f"{frequencies.size} frequencies {frequencies[0]:.4g}..{frequencies[-1]:.4g} "
              "rad/s")
    kernel_name = None
    if cache_dir is not None:
        kernel_name = "memory-kernel-" + table_name(
            hull, draft, frequencies, vcg, rho, g, panels)[len("bem-table-"):]
    return _memory_from_table(frequencies, added, damping, source, cache_dir, kernel_name)


@functools.cache
def _memory_digest():
    """SHA-256 of the code that turns a BEM table into a memory (``ship/memory.py``)."""
    return hashlib.sha256((Path(__file__).parent / "memory.py").read_bytes()).digest()


_CONSISTENCY_FLOATS = ("cutoff_s",)
_CONSISTENCY_ARRAYS = ("infinite_added_mass_spread", "added_mass_rebuilt_error",
                       "damping_back_error")


def _memory_from_table(frequencies, added, damping, source, cache_dir, name):
    """``RadiationMemory.from_coefficients`` of the table (defaults), its kernel, A_inf and
    diagnostics kept in ``cache_dir`` as ``name`` (None: nothing kept). The transform costs a
    second or more for a long heave tail, reading it back milliseconds; the file holds the
    digest of ``ship/memory.py`` and is used only by that code, and its float64 arrays are the
    computed ones bit for bit."""
    path = None if cache_dir is None or name is None else Path(cache_dir) / name
    if path is not None:
        try:
            with np.load(path) as stored:
                if stored["memory_digest"].tobytes() == _memory_digest():
                    consistency = {key: float(stored[key]) for key in _CONSISTENCY_FLOATS}
                    consistency["infinite_added_mass_band_rad_s"] = tuple(
                        float(w) for w in stored["infinite_added_mass_band_rad_s"])
                    consistency.update({key: stored[key] for key in _CONSISTENCY_ARRAYS})
                    return RadiationMemory(stored["infinite_added_mass"], stored["times"],
                                           stored["kernel"], None, frequencies, added, damping,
                                           TAIL_POWER, float(KERNEL_TOLERANCE), consistency,
                                           source)
        except FileNotFoundError:
            pass
        except Exception as error:      # a damaged file: computed again and replaced
            log.warning("memory kernel %s cannot be read (%s): computing it again", path, error)
    memory = RadiationMemory.from_coefficients(frequencies, added, damping, source=source)
    if path is not None:
        arrays = {key: memory.consistency[key] for key in _CONSISTENCY_FLOATS + _CONSISTENCY_ARRAYS}
        arrays["infinite_added_mass_band_rad_s"] = np.array(
            memory.consistency["infinite_added_mass_band_rad_s"])
        _write_arrays(path, memory_digest=np.frombuffer(_memory_digest(), dtype=np.uint8),
                      infinite_added_mass=memory.infinite_added_mass, times=memory.times,
                      kernel=memory.kernel, **arrays)
    return memory


def solved_frequencies(hull, draft, roll_period, coefficient_period, radiation,
                       memory_frequencies=None, g=GRAVITY):
    """The frequencies (rad/s) ``strip_theory_ship`` solves the BEM at for a ship loaded to
    ``draft`` (m): the roll and coefficient periods' (s), and with ``radiation = "memory"`` its
    table (``memory_frequencies``, default ``ship.memory.memory_frequencies``). A run's
    excitation periods come on top (``StripShip.excitation``)."""
    omegas = [2.0 * math.pi / roll_period, 2.0 * math.pi / coefficient_period]
    if radiation == "memory":
        table = (default_memory_frequencies(hull_waterline_beam(hull, draft), draft, g)
                 if memory_frequencies is None else memory_frequencies)
        omegas += list(np.asarray(table, dtype=float))
    return np.array(omegas)


def ship_tables(hull, mass, vcg, roll_period, coefficient_period, carried_mass, radiation,
                memory_frequencies=None, rho=RHO_SEA, g=GRAVITY):
    """The BEM tables ``strip_theory_ship`` reads, as (draft m, frequencies rad/s) pairs: the
    intact ship's at its roll period (the rigid inertia is sized on it), then with memory the
    loaded ship's memory table, or the loaded ship's at the coefficient period when it differs
    from the intact one (water on board, or another period). ``table_name`` names their files;
    the run's excitation periods come on top (``StripShip.excitation``)."""
    intact_draft = hull.draft(mass, rho)
    tables = [(intact_draft, np.array([2.0 * math.pi / roll_period]))]
    draft = hull.draft(mass + carried_mass, rho)
    if radiation == "memory":
        if memory_frequencies is None:
            memory_frequencies = default_memory_frequencies(hull_waterline_beam(hull, draft),
                                                            draft, g)
        tables.append((draft, np.asarray(memory_frequencies, dtype=float)))
    elif carried_mass or coefficient_period != roll_period:
        tables.append((draft, np.array([2.0 * math.pi / coefficient_period])))
    return tables


def panel_resolution(hull, draft, panels, omega, g=GRAVITY):
    """(longest panel m, shortest wave m, panels needed) of the BEM on ``hull`` at ``draft``
    (m) with ``panels`` per section at the frequencies ``omega`` (rad/s): the shortest wave is
    that of the highest frequency; it is resolved when the longest panel is at most
    1/PANELS_PER_WAVELENGTH of it, and then ``panels needed`` is 0, else the next multiple of
    8 that would resolve it (the longest panel shrinks about as 1/panels). Geometry only: no
    BEM is solved."""
    longest = hull_longest_panel(hull, draft, panels)
    wave = shortest_wave(float(np.max(omega)), g)
    if longest <= wave / PANELS_PER_WAVELENGTH:
        return longest, wave, 0
    return longest, wave, int(math.ceil(panels * longest * PANELS_PER_WAVELENGTH / wave / 8.0)) * 8


# Ships already built in this process (a sweep's points share one): StripShip and its
# ShipModel are frozen, so the same arguments can hand back the same object.
_SHIPS = {}
_SHIPS_KEPT = 8


def strip_theory_ship(hull, mass, vcg, roll_period, coefficient_period=10.0,
                      viscous_decrement_per_deg=0.0, carried_mass=0.0, panels=64, rho=RHO_SEA,
                      g=GRAVITY, radiation="single-period", memory_frequencies=None,
                      cache_dir=None):
    """The ship (mass kg and KG ``vcg`` m without tank water; intact roll period s) with
    ``carried_mass`` kg of tank water on board, as ``StripShip`` (``_strip_theory_ship``); the
    same arguments in the same process give the same (immutable) ship without solving again."""
    frequencies = (None if memory_frequencies is None
                   else np.asarray(memory_frequencies, dtype=float).tobytes())
    key = (type(hull).__name__, hull_key(hull), getattr(hull, "rule", ""), float(mass),
           float(vcg), float(roll_period), float(coefficient_period),
           float(viscous_decrement_per_deg), float(carried_mass), int(panels), float(rho),
           float(g), radiation, frequencies)
    ship = _SHIPS.get(key)
    if ship is None:
        ship = _strip_theory_ship(hull, mass, vcg, roll_period, coefficient_period,
                                  viscous_decrement_per_deg, carried_mass, panels, rho, g,
                                  radiation, memory_frequencies, cache_dir)
        if len(_SHIPS) >= _SHIPS_KEPT:
            _SHIPS.pop(next(iter(_SHIPS)))
        _SHIPS[key] = ship
    return ship


def _strip_theory_ship(hull, mass, vcg, roll_period, coefficient_period, viscous_decrement_per_deg,
                       carried_mass, panels, rho, g, radiation, memory_frequencies, cache_dir):
    """The ship (mass kg and KG ``vcg`` m without tank water; intact roll period s) with
    ``carried_mass`` kg of tank water on board, as ``StripShip`` (its excitation table is made
    on demand, ``StripShip.excitation(periods)``). ``radiation``: "single-period" (constant
    coefficients at ``coefficient_period``) or "memory" (the Cummins equation on the frequency
    table ``memory_frequencies``, rad/s, default ``ship.memory.memory_frequencies``; its BEM
    table kept in the folder ``cache_dir`` when given)."""
    if radiation not in ("single-period", "memory"):
        raise HullError(f"radiation = {radiation!r}: must be 'single-period' or 'memory'")
    # The rigid inertia is the ship's own: sized with the intact coefficients at the roll
    # period, whatever period the model's coefficients are evaluated at.
    tables = ship_tables(hull, mass, vcg, roll_period, coefficient_period, carried_mass,
                         radiation, memory_frequencies, rho, g)
    (intact_draft, (roll_omega,)), loaded = tables[0], tables[1:]
    added, damping, excitation = _symmetric_section_coefficients(
        hull, intact_draft, roll_omega, vcg, rho, g, panels, cache_dir)
    upright = hull.upright(mass, vcg, rho)
    if not upright["GM"] > 0.0:
        raise HullError(f"GM = {upright['GM']:.4g} m (KB + BM - KG with KG = vcg = {vcg:g} m): "
                        "must be > 0, the ship is unstable upright")
    stiffness = np.diag([0.0, rho * g * upright["waterplane_area"], mass * g * upright["GM"]])

    def period(roll_inertia):
        mass_matrix = np.diag([mass, mass, roll_inertia]) + added
        return damped_roll_period(mass_matrix, damping, stiffness)

    # Start from the undamped, sway-free estimate, then match the damped coupled period.
    coupled_inertia = stiffness[ROLL, ROLL] * (roll_period / (2.0 * math.pi)) ** 2
    guess = (coupled_inertia - added[ROLL, ROLL]
             + added[SWAY, ROLL] ** 2 / (mass + added[SWAY, SWAY]))
    if not guess > 0.0:
        raise HullError(f"roll_period = {roll_period:g} s: too short for this hull, the added "
                        "inertia alone exceeds the inertia it asks for")
    roll_inertia = brentq(lambda i: period(i) - roll_period, 0.3 * guess, 3.0 * guess,
                          xtol=1e-9 * guess)
    decrement_b = viscous_decrement_per_deg * 180.0 / math.pi
    quadratic = 0.75 * decrement_b * coupled_inertia

    draft = hull.draft(mass + carried_mass, rho)
    if radiation == "memory":
        # The coefficient period names only the excitation kept at hand: made on demand.
        excitation = None
    elif loaded:
        (_, (omega,)), = loaded
        added, damping, excitation = _symmetric_section_coefficients(
            hull, draft, omega, vcg, rho, g, panels, cache_dir)
    if radiation == "memory":
        (_, frequencies), = loaded
        memory = ship_memory(hull, draft, vcg, rho, g, panels, frequencies, cache_dir)
        model = ShipModel(hull=hull, mass=mass, vcg=vcg, roll_inertia=roll_inertia,
                          roll_quadratic_damping=quadratic, restoring="hull", draft=draft,
                          rho=rho, g=g, memory=memory)
        return StripShip(model, decrement_b, float(coefficient_period), excitation, panels,
                         radiation, cache_dir)
    model = ShipModel(hull=hull, mass=mass, vcg=vcg, roll_inertia=roll_inertia,
                      added_mass=added, damping=damping, roll_quadratic_damping=quadratic,
                      restoring="hull", draft=draft, rho=rho, g=g)
    return StripShip(model, decrement_b, float(coefficient_period), excitation, panels,
                     cache_dir=cache_dir)
