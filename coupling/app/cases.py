"""Case files: TOML in, typed frozen dataclasses out, validated on load, unknown keys refused.

A case names the ship, its tanks and their water, the fluid model and the scenarios (a roll
decay, and the ``run`` scenario: waves or calm). Units are in the key names (``_m``, ``_s``,
``_deg``, ``_kg``). Built-in cases live in ``coupling/app/cases/*.toml``; any other CASE is a path.
``Case.to_toml()`` gives the fully resolved case (every default filled in), which every archive
stores, so a run can be repeated from its archive alone.

Layout (every key optional unless marked; defaults in ``SCHEMA``)::

    name = "dekat-4m"
    description = "..."
    [ship]                 # builtin = "dekat-tanker" fills every ship key; any key overrides it;
                           # hull = a built-in hull or an offsets file (its dimensions replace
                           # length_m, breadth_m, depth_m); "" is the box of those keys;
                           # radiation = "memory" (default) | "single-period";
                           # loading = "water-added" (default) | "water-included": whether
                           # mass_kg and vcg_m leave the tank water out or count it as solid
    [[ship.stations]]      # or the hull inline, one table per station: x_m, y_m = [..],
                           # z_m = [..] (the section polygon, as an offsets file's)
    [[tanks]]              # zero or more; breadth_m, length_m, height_m, floor_above_keel_m and
                           # fill_depth_m required
    [fluid]                # model, cells, cells_x, cells_y, cfl, sequence_start,
                           # oscillator_damping_ratio, modes, manning_s_m13,
                           # laminar_viscosity_m2_s, scheme = "glimm" (default) |
                           # "conservative" (swe1d and swe2d tanks)
    [decay]                # roll0_deg, duration_s, time_step_s, record_every, snapshot_every_s
    [run]                  # duration_s, time_step_s, record_every, snapshot_every_s
    [waves]                # kind = "none" | "regular" | "jonswap", and their parameters (a
                           # JONSWAP sea: zero_crossing_period_s instead of peak_period_s)
    [flooding]             # ship_motion = "free" | "fixed", sea_level_above_keel_m (fixed
                           # only), atmospheric_pressure_pa, substeps
    [[compartments]]       # zero or more boxes (name, x_min_m, x_max_m, y_min_m, y_max_m,
                           # floor_above_keel_m, ceiling_above_keel_m required; fill_depth_m,
                           # air_pipe, model = "quasi-static" | "swe1d" | "swe2d", cells,
                           # cells_x, jet_inflow, scheme = "conservative" (default) |
                           # "glimm" (swe1d and swe2d))
    [[openings]]           # zero or more (name, first, second, plane, center_y_m,
                           # center_z_above_keel_m required; shape and its sizes, center_x_m,
                           # side_angle_deg, discharge_coefficient, opens_at_s)

Flooding (``coupling.flooding``, docs/flooding.md): compartments are boxes in ship axes (x from
G, + forward; y from the centre line, + to port; heights above the keel), openings lie on their
boundaries, ``first`` -> ``second`` is the positive flow direction and the sea, when it is a
side, is ``first`` (positive into the ship). ``ship_motion = "fixed"`` holds the ship upright at
rest with the sea at ``sea_level_above_keel_m`` (a test rig such as the draining bucket; the
ship's mass, KG and roll period are then not needed).

Schemes (``scheme``, per water body, read by swe1d and swe2d only): "glimm" is Glimm's random
choice, whose sampling moves volume that the volume correction hands back; "conservative" is
finite volumes (MUSCL-Hancock) that conserve the volume to rounding, the correction then only
returning what the dry-depth clipping took. Tanks default to "glimm" (the scheme their
validation and regression figures were taken with); flooded compartments and decks to
"conservative" (their water comes and goes through openings and runs thin over dry floors,
where the random choice's volume error is largest; docs/water-model.md).
"""
import math
import tomllib
from dataclasses import asdict, dataclass, fields, replace
from importlib import resources
from pathlib import Path

import numpy as np

from ship import HullError, PrismaticHull, StationHull, builtin_hull, read_offsets
from ship.dekat import BILGE_DECREMENT_N_PER_DEG, PUBLISHED
from ship.waves import jonswap_peak_period
from sloshing.glimm1d import DEFAULT_CFL, SCHEMES

from coupling.dynamics.fluids import FLUID_MODELS
from coupling.flooding.openings import PLANES, SHAPES, OpeningError, Shape


MAX_DECK_CELLS = 1_000_000          # swe2d grid, cells_x * cells_y
# The shallow-water scheme a water body gets when the case does not name one (module docstring).
TANK_SCHEME = "glimm"
COMPARTMENT_SCHEME = "conservative"


class CaseError(ValueError):
    """A case that cannot be run: the message names the field, the value and what is allowed."""


def _dekat_ship():
    """The built-in de Kat tanker's ship keys, from ship.dekat (one place for its numbers)."""
    # The equivalent hull on the published Lpp (ship.seed_hulls: meets Delta, T, B, D and GM
    # 9.50 m at KG 10.0 m), with radiation memory; the 261.8 m box of earlier releases stays
    # reachable as hull = "" with length_m = 261.8 (docs/ship-model.md).
    hull = builtin_hull("dekat-tanker")
    return dict(builtin="dekat-tanker", hull="dekat-tanker", radiation="memory",
                length_m=float(hull.length),
                breadth_m=PUBLISHED["breadth"][0], depth_m=PUBLISHED["depth"][0],
                bilge_radius_m=0.0, mass_kg=PUBLISHED["displacement"][0],
                vcg_m=PUBLISHED["vcg"][0], roll_period_s=PUBLISHED["roll_period"][0],
                coefficient_period_s=PUBLISHED["roll_period"][0],
                viscous_decrement_per_deg=BILGE_DECREMENT_N_PER_DEG, panels=64)


DEKAT_SHIP = _dekat_ship()
BUILTIN_SHIPS = {"dekat-tanker": DEKAT_SHIP}


@dataclass(frozen=True)
class ShipCase:
    builtin: str = ""
    length_m: float = math.nan
    breadth_m: float = math.nan
    depth_m: float = math.nan
    bilge_radius_m: float = 0.0
    mass_kg: float = math.nan            # the ship without tank water
    vcg_m: float = math.nan              # KG of the ship without tank water
    roll_period_s: float = math.nan      # intact natural roll period, sizes the roll inertia
    coefficient_period_s: float = 10.0   # where added mass and damping are evaluated
    viscous_decrement_per_deg: float = 0.0   # Bertin N: half-cycle decrement N phi_m^2 (deg)
    panels: int = 64                     # BEM panels on the wetted section
    # radiation: "memory" (the Cummins equation: infinite-frequency added mass and retardation
    # functions from the BEM over a frequency table, ship.memory) or "single-period" (added mass
    # and damping at coefficient_period_s)
    radiation: str = "memory"
    # loading: what mass_kg and vcg_m describe. "water-added": the ship without its tank water,
    # which comes on top (the loaded ship floats deeper); "water-included": the loaded ship
    # with its tank water counted as solid at the centroid of its upright volume, so the
    # ship's own mass and KG are what is left when that water is taken out (own_mass_and_kg)
    loading: str = "water-added"
    # hull: "" - the box of length_m x breadth_m x depth_m (bilge_radius_m); or a built-in hull
    # (ship.builtin_hull: dekat-tanker, vassalos-roro, wigley, box-barge) or an offsets file
    # (.csv / .toml, ship.read_offsets), whose length, breadth and depth then replace those keys
    hull: str = ""


@dataclass(frozen=True)
class TankCase:
    breadth_m: float
    length_m: float
    height_m: float
    floor_above_keel_m: float
    fill_depth_m: float
    center_y_m: float = 0.0
    density_kg_m3: float = 1025.0


@dataclass(frozen=True)
class FluidCase:
    """The fluid model and its keys. Each model reads only its own keys and ignores the rest
    (so one case runs under every model): cells - swe1d; cells_x, cells_y - swe2d; cfl,
    sequence_start, manning_s_m13, scheme - swe1d and swe2d; laminar_viscosity_m2_s - swe1d
    (Glimm2D has no laminar film drag); oscillator_damping_ratio - oscillator and multimodal
    (each mode's); modes - multimodal."""
    model: str = "swe1d"
    cells: int = 128                     # swe1d: cells across the tank
    # swe2d: cells along the ship (x) and across it (y). Across, the 1-D default; along, coarse:
    # the sway-heave-roll ship forces every x alike, so the water stays uniform along x and the
    # x-sweeps solve trivial problems (each cell along x costs a full y-row; docs/model-ladder.md).
    cells_x: int = 8
    cells_y: int = 128
    cfl: float = DEFAULT_CFL             # random-choice Courant number, (0, 0.5]
    sequence_start: int = 1
    oscillator_damping_ratio: float = 0.02
    modes: int = 8                       # multimodal: antisymmetric sloshing modes (1, 3, 5, ...)
    # Bed friction, off by default: Manning's n (swe1d and swe2d), and the kinematic viscosity
    # of the laminar film drag 3 nu v / h^2 (swe1d only; at model scale, or its Froude-scaled
    # full-scale equivalent nu_model * scale^1.5).
    manning_s_m13: float = 0.0
    laminar_viscosity_m2_s: float = 0.0
    # swe1d and swe2d: "glimm" (random choice) or "conservative" (finite volumes); tanks keep
    # Glimm by default, the scheme of their validation (docs/water-model.md).
    scheme: str = TANK_SCHEME


@dataclass(frozen=True)
class DecayCase:
    roll0_deg: float = 10.0
    duration_s: float = 300.0
    time_step_s: float = 0.05
    record_every: int = 2
    snapshot_every_s: float = 0.5        # surface / deck depth snapshots (swe1d, swe2d), 0: none


@dataclass(frozen=True)
class RunCase:
    duration_s: float = 600.0
    time_step_s: float = 0.05
    record_every: int = 2
    snapshot_every_s: float = 0.0        # free-surface snapshots (swe1d), 0: none


@dataclass(frozen=True)
class WavesCase:
    kind: str = "none"                   # none, regular, jonswap
    height_m: float = 2.0
    period_s: float = 10.0
    phase_deg: float = 0.0
    significant_height_m: float = 3.0
    peak_period_s: float = 10.0
    gamma: float = 3.3
    seed: int = 0
    components: int = 200


SEA_NAME = "sea"
# The fewest components of a JONSWAP sea (waves.components, see _validate: the record's
# frequencies repeat after 2 pi / d_omega = components x Tp / 4.8, about 10 Tp at 50).
JONSWAP_MIN_COMPONENTS = 50
# The seed's four measured opening types lie between 0.669 and 0.694 (type 1, a 3 cm x 3 cm
# square: 0.694); the default is the middle of that range.
DEFAULT_DISCHARGE_COEFFICIENT = 0.68
# openings.discharge_preset: named values of the coefficient. Vassalos & Letizia's K for
# side-shell damage of a Ro-Ro deck (in their hydraulic law K takes the place of Cd): about 1.4
# for pure inflow, 0.8 with water on both sides of an opening facing the waves, 1.0 away from
# the waves; and the draining-bucket opening type 1 (3 cm x 3 cm square) of the seed, 0.694.
DISCHARGE_PRESETS = {"inflow-only": 1.4, "both-sides": 0.8, "away-from-waves": 1.0,
                     "bucket-type-1": 0.694}
COMPARTMENT_MODELS = ("quasi-static", "swe1d", "swe2d")
RADIATION_MODELS = ("single-period", "memory")
LOADING_CONDITIONS = ("water-added", "water-included")


@dataclass(frozen=True)
class FloodingCase:
    ship_motion: str = "free"            # free: coupled with the ship; fixed: held at rest
    sea_level_above_keel_m: float = math.nan   # fixed only (may be below the keel: < 0)
    atmospheric_pressure_pa: float = 101325.0
    substeps: int = 1                    # flooding RK4 steps per coupling step


@dataclass(frozen=True)
class CompartmentCase:
    name: str
    x_min_m: float                       # ship axes: from G, + forward
    x_max_m: float
    y_min_m: float                       # from the centre line, + to port
    y_max_m: float
    floor_above_keel_m: float
    ceiling_above_keel_m: float
    fill_depth_m: float = 0.0            # water at rest upright at the start
    air_pipe: bool = False               # vents to the atmosphere whatever its water does
    model: str = "quasi-static"          # quasi-static | swe1d (across the deck) | swe2d (its floor)
    cells: int = 64                      # swe1d, swe2d: cells across the compartment (y)
    cells_x: int = 8                     # swe2d: cells along it (x)
    jet_inflow: bool = True              # swe1d, swe2d: inflow through a wall brings its jet speed
    # swe1d, swe2d: flood water enters, drains and runs thin over dry floors, where Glimm's
    # sampling moves the most volume; the conservative scheme needs no correction for it.
    scheme: str = COMPARTMENT_SCHEME


@dataclass(frozen=True)
class OpeningCase:
    name: str
    first: str                           # "sea" or a compartment; + flow from first to second
    second: str                          # a compartment
    plane: str                           # side (x-z), transverse (y-z), horizontal (x-y)
    center_y_m: float
    center_z_above_keel_m: float
    center_x_m: float = 0.0
    shape: str = "rectangular"           # rectangular, circular, trapezoidal, triangular
    width_m: float = math.nan            # along the plane's first axis (x; y if transverse);
                                         # trapezoidal: at the bottom edge
    height_m: float = math.nan           # along its second axis (z; y if horizontal)
    diameter_m: float = math.nan         # circular
    side_angle_deg: float = 15.0         # trapezoidal: SOLAS damage, sides 15 deg off vertical
    discharge_coefficient: float = DEFAULT_DISCHARGE_COEFFICIENT
    opens_at_s: float = 0.0              # closed (no flow, no air path) before this time


@dataclass(frozen=True)
class StationCase:
    """One station of a hull given inline in the case (``[[ship.stations]]``): its position x
    (m from amidships, + forward) and the section polygon (y m to port, z m above the keel)."""
    x_m: float
    y_m: tuple
    z_m: tuple


@dataclass(frozen=True)
class Case:
    name: str
    description: str
    ship: ShipCase
    tanks: tuple
    fluid: FluidCase
    decay: DecayCase
    run: RunCase
    waves: WavesCase
    flooding: FloodingCase = FloodingCase()
    compartments: tuple = ()
    openings: tuple = ()
    # [[ship.stations]]: the hull given inline, each a StationCase (x_m, y_m, z_m)
    hull_stations: tuple = ()

    @property
    def floods(self):
        return bool(self.compartments)

    @property
    def ship_fixed(self):
        return self.floods and self.flooding.ship_motion == "fixed"

    def to_toml(self):
        lines = [f"name = {_toml_value(self.name)}",
                 f"description = {_toml_value(self.description)}"]
        for title, section in (("ship", self.ship), ("fluid", self.fluid),
                               ("decay", self.decay), ("run", self.run),
                               ("waves", self.waves)):
            lines += ["", f"[{title}]"]
            lines += [f"{key} = {_toml_value(value)}" for key, value in asdict(section).items()]
            if title == "ship":
                for station in self.hull_stations:
                    lines += ["", "[[ship.stations]]"]
                    lines += [f"{key} = {_toml_value(value)}"
                              for key, value in asdict(station).items()]
        for tank in self.tanks:
            lines += ["", "[[tanks]]"]
            lines += [f"{key} = {_toml_value(value)}" for key, value in asdict(tank).items()]
        if self.floods:
            lines += ["", "[flooding]"]
            lines += [f"{key} = {_toml_value(value)}"
                      for key, value in asdict(self.flooding).items()]
            for title, items in (("compartments", self.compartments),
                                 ("openings", self.openings)):
                for item in items:
                    lines += ["", f"[[{title}]]"]
                    lines += [f"{key} = {_toml_value(value)}"
                              for key, value in asdict(item).items()]
        return "\n".join(lines) + "\n"


def _toml_value(value):
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(item) for item in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else "nan"
    text = str(value).replace("\\", "\\\\").replace('"', '\\"')
    return f'"{text}"'


# ---- validation --------------------------------------------------------------------------------
def _number(where, value, kind=float):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise CaseError(f"{where} = {value!r}: must be a number")
    if kind is int:
        if isinstance(value, float) and not value.is_integer():
            raise CaseError(f"{where} = {value!r}: must be an integer")
        return int(value)
    value = float(value)
    if not math.isfinite(value):
        raise CaseError(f"{where} = {value!r}: must be finite")
    return value


def _table(where, raw, cls, required=()):
    if not isinstance(raw, dict):
        raise CaseError(f"{where}: must be a table")
    names = {f.name: f for f in fields(cls)}
    unknown = sorted(set(raw) - set(names))
    if unknown:
        raise CaseError(f"{where}.{unknown[0]}: unknown key (allowed: {', '.join(names)})")
    missing = [name for name in required if name not in raw]
    if missing:
        raise CaseError(f"{where}.{missing[0]}: missing (required: {', '.join(required)})")
    values = {}
    for name, value in raw.items():
        kind = names[name].type            # str, bool, int or float (real types)
        if kind is bool:
            if not isinstance(value, bool):
                raise CaseError(f"{where}.{name} = {value!r}: must be true or false")
            values[name] = value
        elif kind is str:
            if not isinstance(value, str):
                raise CaseError(f"{where}.{name} = {value!r}: must be a string")
            values[name] = value
        elif (kind is float and isinstance(value, float) and math.isnan(value)
              and isinstance(names[name].default, float) and math.isnan(names[name].default)):
            values[name] = value           # "not given", as the resolved case writes it
        else:
            values[name] = _number(f"{where}.{name}", value, kind)
    return cls(**values)


def _require(condition, where, value, unit, allowed):
    if not condition:
        unit_text = f" {unit}" if unit else ""
        # numbers as the case would write them; names (strings) quoted, as TOML has them
        text = repr(value) if isinstance(value, str) else f"{value:g}"
        raise CaseError(f"{where} = {text}{unit_text}: {allowed}")


def _validate(case):
    ship = case.ship
    # A ship held fixed (a flooding test rig) needs its geometry only.
    dynamic = ("mass_kg", "vcg_m", "roll_period_s") if not case.ship_fixed else ()
    for name in ("length_m", "breadth_m", "depth_m", *dynamic, "coefficient_period_s"):
        value = getattr(ship, name)
        _require(value > 0.0, f"ship.{name}", value, "", "must be > 0 (give it, or set "
                 "ship.builtin)" if math.isnan(value) else "must be > 0")
    _require(0.0 <= ship.bilge_radius_m <= min(0.5 * ship.breadth_m, ship.depth_m),
             "ship.bilge_radius_m", ship.bilge_radius_m, "m",
             "must lie between 0 and the smaller of half the breadth and the depth")
    if dynamic:
        _require(ship.vcg_m < ship.depth_m, "ship.vcg_m", ship.vcg_m, "m",
                 f"must lie below the deck ({ship.depth_m:g} m)")
    _require(ship.viscous_decrement_per_deg >= 0.0, "ship.viscous_decrement_per_deg",
             ship.viscous_decrement_per_deg, "1/deg", "must be >= 0")
    _require(16 <= ship.panels <= 400, "ship.panels", ship.panels, "", "must lie in 16..400")
    if ship.loading not in LOADING_CONDITIONS:
        raise CaseError(f"ship.loading = {ship.loading!r}: must be one of "
                        f"{', '.join(LOADING_CONDITIONS)}")
    if ship.radiation not in RADIATION_MODELS:
        raise CaseError(f"ship.radiation = {ship.radiation!r}: must be one of "
                        f"{', '.join(RADIATION_MODELS)}")
    for name in ("roll_period_s", "coefficient_period_s") if dynamic else \
            ("coefficient_period_s",):
        _require(0.5 <= getattr(ship, name) <= 60.0, f"ship.{name}", getattr(ship, name), "s",
                 "must lie between 0.5 and 60 s")
    for i, tank in enumerate(case.tanks):
        where = f"tanks[{i}]"
        for name in ("breadth_m", "length_m", "height_m", "density_kg_m3"):
            _require(getattr(tank, name) > 0.0, f"{where}.{name}", getattr(tank, name), "",
                     "must be > 0")
        _require(tank.fill_depth_m > 0.0, f"{where}.fill_depth_m", tank.fill_depth_m, "m",
                 "must be > 0 (a tank without water is not a tank case)")
        _require(tank.fill_depth_m < tank.height_m, f"{where}.fill_depth_m", tank.fill_depth_m,
                 "m", f"must be below the tank top ({tank.height_m:g} m above its floor)")
        _require(tank.floor_above_keel_m >= 0.0, f"{where}.floor_above_keel_m",
                 tank.floor_above_keel_m, "m", "must be >= 0 (inside the hull)")
        _require(tank.floor_above_keel_m + tank.height_m <= ship.depth_m + 1e-9,
                 f"{where}.height_m", tank.height_m, "m",
                 f"the tank top must not rise above the deck ({ship.depth_m:g} m above the "
                 f"keel; floor at {tank.floor_above_keel_m:g} m)")
        _require(abs(tank.center_y_m) + 0.5 * tank.breadth_m <= 0.5 * ship.breadth_m + 1e-9,
                 f"{where}.breadth_m", tank.breadth_m, "m",
                 f"the tank must fit inside the ship's breadth {ship.breadth_m:g} m")
        _require(tank.length_m <= ship.length_m, f"{where}.length_m", tank.length_m, "m",
                 f"must not exceed the ship length {ship.length_m:g} m")
        # The lid is not modelled: the surface heeled statically to the decay's start angle
        # must stay below it.
        top = tank.fill_depth_m + 0.5 * tank.breadth_m * math.tan(
            math.radians(min(abs(case.decay.roll0_deg), 60.0)))
        _require(top < tank.height_m, f"{where}.fill_depth_m", tank.fill_depth_m, "m",
                 f"heeled to decay.roll0_deg = {case.decay.roll0_deg:g} deg its surface would "
                 f"reach the lid ({top:.2f} m >= {tank.height_m:g} m above the floor); the lid "
                 "is not modelled")
    fluid = case.fluid
    if fluid.model not in FLUID_MODELS:
        raise CaseError(f"fluid.model = {fluid.model!r}: must be one of "
                        f"{', '.join(FLUID_MODELS)}")
    _require(8 <= fluid.cells <= 100_000, "fluid.cells", fluid.cells, "", "must lie in 8..100000")
    # Glimm2D needs two cells a side; across, as many as the 1-D model; the grid's size bounds
    # the memory of a run and of its depth snapshots (8 bytes a cell each).
    _require(2 <= fluid.cells_x <= 100_000, "fluid.cells_x", fluid.cells_x, "",
             "must lie in 2..100000 (cells along the ship, swe2d)")
    _require(8 <= fluid.cells_y <= 100_000, "fluid.cells_y", fluid.cells_y, "",
             "must lie in 8..100000 (cells across the ship, swe2d)")
    _require(fluid.cells_x * fluid.cells_y <= MAX_DECK_CELLS, "fluid.cells_x * fluid.cells_y",
             fluid.cells_x * fluid.cells_y, "", f"must be at most {MAX_DECK_CELLS} (swe2d)")
    _require(0.0 < fluid.cfl <= 0.5, "fluid.cfl", fluid.cfl, "", "must lie in (0, 0.5]")
    _require(fluid.sequence_start >= 0, "fluid.sequence_start", fluid.sequence_start, "",
             "must be >= 0")
    _require(1 <= fluid.modes <= 200, "fluid.modes", fluid.modes, "", "must lie in 1..200")
    _require(fluid.scheme in SCHEMES, "fluid.scheme", fluid.scheme, "",
             f"must be one of {', '.join(SCHEMES)} (the shallow-water scheme, swe1d and swe2d)")
    _require(0.0 <= fluid.oscillator_damping_ratio < 1.0, "fluid.oscillator_damping_ratio",
             fluid.oscillator_damping_ratio, "", "must lie in [0, 1)")
    for name, unit, law in (("manning_s_m13", "s/m^(1/3)", "Manning"),
                            ("laminar_viscosity_m2_s", "m2/s", "laminar")):
        value = getattr(fluid, name)
        _require(math.isfinite(value) and value >= 0.0, f"fluid.{name}", value, unit,
                 f"must be finite and >= 0 (0: no {law} bed friction)")
    for title, section in (("decay", case.decay), ("run", case.run)):
        _require(0.0 < section.duration_s <= 1e6, f"{title}.duration_s", section.duration_s, "s",
                 "must lie in (0, 1e6]")
        _require(0.0 < section.time_step_s <= 1.0, f"{title}.time_step_s", section.time_step_s,
                 "s", "must lie in (0, 1]")
        _require(section.duration_s >= section.time_step_s, f"{title}.duration_s",
                 section.duration_s, "s",
                 f"must be at least one time step ({title}.time_step_s = "
                 f"{section.time_step_s:g} s)")
        _require(section.record_every >= 1, f"{title}.record_every", section.record_every, "",
                 "must be >= 1")
    _require(0.0 < abs(case.decay.roll0_deg) <= 60.0, "decay.roll0_deg", case.decay.roll0_deg,
             "deg", "must be nonzero and at most 60")
    for title in ("decay", "run"):
        interval = getattr(case, title).snapshot_every_s
        _require(interval >= 0.0, f"{title}.snapshot_every_s", interval, "s", "must be >= 0")
    waves = case.waves
    if waves.kind not in ("none", "regular", "jonswap"):
        raise CaseError(f"waves.kind = {waves.kind!r}: must be none, regular or jonswap")
    for name in ("height_m", "significant_height_m"):
        _require(getattr(waves, name) > 0.0, f"waves.{name}", getattr(waves, name), "m",
                 "must be > 0")
    for name in ("period_s", "peak_period_s"):
        _require(0.5 <= getattr(waves, name) <= 60.0, f"waves.{name}", getattr(waves, name), "s",
                 "must lie between 0.5 and 60 s")
    if waves.kind == "regular":
        _require(steepness(waves.height_m, waves.period_s) <= BREAKING_STEEPNESS,
                 "waves.period_s", waves.period_s, "s",
                 f"the {waves.height_m:g} m wave would be steeper than breaking (H/lambda = "
                 f"{steepness(waves.height_m, waves.period_s):.3f} > 1/7); the shortest period "
                 f"for that height is {breaking_period(waves.height_m):.2f} s")
    _require(1.0 <= waves.gamma <= 7.0, "waves.gamma", waves.gamma, "", "must lie in [1, 7]")
    _require(waves.seed >= 0, "waves.seed", waves.seed, "", "must be >= 0")
    _require(1 <= waves.components <= 10_000, "waves.components", waves.components, "",
             "must lie in 1..10000")
    if waves.kind == "jonswap":
        # The components share 0.2..5 omega_p in equal bins d_omega = 4.8 omega_p / components.
        # Equally spaced frequencies would repeat the record after 2 pi / d_omega =
        # components Tp / 4.8; the random offset of each frequency inside its bin breaks the
        # exact repetition but adds no resolution, so a record longer than that holds no new
        # frequencies and a lightly damped roll resonance sees only the few lines inside it.
        # Fewer than JONSWAP_MIN_COMPONENTS (50: about 10 peak periods) is refused.
        _require(waves.components >= JONSWAP_MIN_COMPONENTS, "waves.components",
                 waves.components, "",
                 f"a JONSWAP sea needs {JONSWAP_MIN_COMPONENTS}..10000 components (fewer repeat "
                 f"the record too soon: equally spaced components repeat after 2 pi / d_omega = "
                 f"components x Tp / 4.8 = {waves.components * waves.peak_period_s / 4.8:.3g} s "
                 f"here, {JONSWAP_MIN_COMPONENTS * waves.peak_period_s / 4.8:.3g} s at "
                 f"{JONSWAP_MIN_COMPONENTS}, and the jitter inside each bin adds no frequencies)")
    _validate_flooding(case)
    _validate_no_overlap(case)
    if dynamic and ship.loading == "water-included":
        own_mass_and_kg(case)               # the ship left when the water is taken out
    return case


# Regular waves steeper than this (height over deep-water length) break (Michell's limit,
# about 0.142); the linear excitation and the undisturbed incident wave mean nothing there.
BREAKING_STEEPNESS = 1.0 / 7.0


def breaking_period(height, g=9.81):
    """The shortest period (s) at which a regular deep-water wave of ``height`` (m) does not
    break: H / (g T^2 / 2 pi) = BREAKING_STEEPNESS."""
    return math.sqrt(2.0 * math.pi * height / (g * BREAKING_STEEPNESS))


def steepness(height, period, g=9.81):
    """H / lambda of a regular deep-water wave (lambda = g T^2 / 2 pi)."""
    return height / (g * period ** 2 / (2.0 * math.pi))


def _spaces(case):
    """(where, its key to name, box (x, y, z ranges, m from G's x / the centre line / the
    keel)) of every tank and compartment: tanks are centred on G's x."""
    out = []
    for i, t in enumerate(case.tanks):
        out.append((f"tanks[{i}]", "center_y_m",
                    ((-0.5 * t.length_m, 0.5 * t.length_m),
                     (t.center_y_m - 0.5 * t.breadth_m, t.center_y_m + 0.5 * t.breadth_m),
                     (t.floor_above_keel_m, t.floor_above_keel_m + t.height_m))))
    for i, c in enumerate(case.compartments):
        out.append((f"compartments[{i}]", "y_min_m",
                    ((c.x_min_m, c.x_max_m), (c.y_min_m, c.y_max_m),
                     (c.floor_above_keel_m, c.ceiling_above_keel_m))))
    return out


def _validate_no_overlap(case):
    """Tanks and compartments may touch but not share volume (1 mm tolerance)."""
    spaces = _spaces(case)
    for j, (where_j, key_j, box_j) in enumerate(spaces):
        for where_i, _, box_i in spaces[:j]:
            if all(min(a[1], b[1]) - max(a[0], b[0]) > 1e-3 for a, b in zip(box_i, box_j)):
                value = getattr(case.tanks[int(where_j[6:-1])] if where_j.startswith("tanks")
                                else case.compartments[int(where_j[13:-1])], key_j)
                raise CaseError(f"{where_j}.{key_j} = {value!r} m: the space overlaps "
                                f"{where_i} (tanks lie centred on G's x; spaces may touch, "
                                "not overlap)")


def _validate_flooding(case):
    ship, flooding = case.ship, case.flooding
    if flooding.ship_motion not in ("free", "fixed"):
        raise CaseError(f"flooding.ship_motion = {flooding.ship_motion!r}: must be free or fixed")
    if case.openings and not case.compartments:
        raise CaseError("openings: given without compartments ([[compartments]])")
    if flooding.ship_motion == "fixed":
        _require(math.isfinite(flooding.sea_level_above_keel_m),
                 "flooding.sea_level_above_keel_m", flooding.sea_level_above_keel_m, "m",
                 "must be given for a fixed ship (may be < 0: the sea below the keel)")
    elif not math.isnan(flooding.sea_level_above_keel_m):
        raise CaseError(f"flooding.sea_level_above_keel_m = "
                        f"{flooding.sea_level_above_keel_m:g} m: only for ship_motion = "
                        "\"fixed\" (a free ship floats at its own waterline)")
    _require(1e4 <= flooding.atmospheric_pressure_pa <= 1e6, "flooding.atmospheric_pressure_pa",
             flooding.atmospheric_pressure_pa, "Pa", "must lie in [1e4, 1e6]")
    _require(1 <= flooding.substeps <= 1000, "flooding.substeps", flooding.substeps, "",
             "must lie in 1..1000")
    half_length, half_breadth = 0.5 * ship.length_m, 0.5 * ship.breadth_m
    names = {}
    for i, c in enumerate(case.compartments):
        where = f"compartments[{i}]"
        if c.name in names or c.name == SEA_NAME or not c.name:
            raise CaseError(f"{where}.name = {c.name!r}: must be non-empty, not "
                            f"{SEA_NAME!r} and unique")
        names[c.name] = c
        for low, high, bound, axis in (("x_min_m", "x_max_m", half_length, "length"),
                                       ("y_min_m", "y_max_m", half_breadth, "breadth")):
            a, b = getattr(c, low), getattr(c, high)
            _require(b > a, f"{where}.{high}", b, "m", f"must exceed {low} = {a:g} m")
            _require(-bound - 1e-9 <= a and b <= bound + 1e-9, f"{where}.{low}", a, "m",
                     f"the compartment ({low} to {high}) must lie inside the ship's {axis}, "
                     f"{-bound:g} to {bound:g} m")
        _require(c.floor_above_keel_m >= 0.0, f"{where}.floor_above_keel_m",
                 c.floor_above_keel_m, "m", "must be >= 0 (inside the hull)")
        _require(c.ceiling_above_keel_m > c.floor_above_keel_m, f"{where}.ceiling_above_keel_m",
                 c.ceiling_above_keel_m, "m",
                 f"must lie above the floor ({c.floor_above_keel_m:g} m)")
        _require(c.ceiling_above_keel_m <= ship.depth_m + 1e-9, f"{where}.ceiling_above_keel_m",
                 c.ceiling_above_keel_m, "m", f"must not rise above the deck ({ship.depth_m:g} m)")
        _require(0.0 <= c.fill_depth_m < c.ceiling_above_keel_m - c.floor_above_keel_m,
                 f"{where}.fill_depth_m", c.fill_depth_m, "m",
                 "must lie in [0, the compartment's height)")
        if c.model not in COMPARTMENT_MODELS:
            raise CaseError(f"{where}.model = {c.model!r}: must be one of "
                            f"{', '.join(COMPARTMENT_MODELS)}")
        for key in ("cells", "cells_x"):
            value = getattr(c, key)
            if isinstance(value, bool) or not isinstance(value, int) \
                    or not 2 <= value <= 100_000:
                raise CaseError(f"{where}.{key} = {value!r}: must be an integer in 2..100000")
        _require(c.scheme in SCHEMES, f"{where}.scheme", c.scheme, "",
                 f"must be one of {', '.join(SCHEMES)} (the shallow-water scheme, swe1d and "
                 "swe2d)")
        if c.model == "swe2d" and c.cells * c.cells_x > MAX_DECK_CELLS:
            raise CaseError(f"{where}.cells_x = {c.cells_x!r}: cells_x * cells = "
                            f"{c.cells * c.cells_x} must be at most {MAX_DECK_CELLS} (swe2d)")
    opening_names = set()
    for i, o in enumerate(case.openings):
        where = f"openings[{i}]"
        if o.name in opening_names or not o.name:
            raise CaseError(f"{where}.name = {o.name!r}: must be non-empty and unique")
        opening_names.add(o.name)
        known = ", ".join([SEA_NAME, *names])
        if o.first != SEA_NAME and o.first not in names:
            raise CaseError(f"{where}.first = {o.first!r}: no such compartment (known: {known})")
        if o.second == SEA_NAME:
            raise CaseError(f"{where}.second = {o.second!r}: the sea is always first (flow "
                            "positive into the ship)")
        if o.second not in names:
            raise CaseError(f"{where}.second = {o.second!r}: no such compartment (known: "
                            f"{', '.join(names)})")
        if o.first == o.second:
            raise CaseError(f"{where}.second = {o.second!r}: must differ from first")
        _validate_opening(where, o, [names[n] for n in (o.first, o.second) if n in names],
                          o.first == SEA_NAME, ship)


_PLANE_FACES = {   # plane: (centre key, compartment faces, hull faces, in-plane axes)
    "side": ("center_y_m", ("y_min_m", "y_max_m"), "y", ("x", "z")),
    "transverse": ("center_x_m", ("x_min_m", "x_max_m"), "x", ("y", "z")),
    "horizontal": ("center_z_above_keel_m", ("floor_above_keel_m", "ceiling_above_keel_m"), "z",
                   ("x", "y")),
}
_COMPARTMENT_RANGE = {"x": ("x_min_m", "x_max_m"), "y": ("y_min_m", "y_max_m"),
                      "z": ("floor_above_keel_m", "ceiling_above_keel_m")}


def _validate_opening(where, o, compartments, to_sea, ship):
    if o.plane not in PLANES:
        raise CaseError(f"{where}.plane = {o.plane!r}: must be one of {', '.join(PLANES)}")
    if o.shape not in SHAPES:
        raise CaseError(f"{where}.shape = {o.shape!r}: must be one of {', '.join(SHAPES)}")
    _require(0.0 < o.discharge_coefficient <= 1.5, f"{where}.discharge_coefficient",
             o.discharge_coefficient, "", "must lie in (0, 1.5]")
    sizes = ("diameter_m",) if o.shape == "circular" else ("width_m", "height_m")
    for name in ("width_m", "height_m", "diameter_m"):
        value = getattr(o, name)
        if name in sizes:
            _require(value > 0.0, f"{where}.{name}", value, "m",
                     "must be > 0" if not math.isnan(value) else
                     f"must be given (> 0) for a {o.shape} opening")
        elif not math.isnan(value):
            raise CaseError(f"{where}.{name} = {value:g} m: not used by a {o.shape} opening "
                            f"(give {' and '.join(sizes)})")
    _require(0.0 <= o.side_angle_deg < 80.0, f"{where}.side_angle_deg", o.side_angle_deg, "deg",
             "must lie in [0, 80) (trapezoid sides flaring outward going up)")
    _require(0.0 <= o.opens_at_s < math.inf, f"{where}.opens_at_s", o.opens_at_s, "s",
             "must be >= 0 (the time the opening opens)")
    try:
        shape = Shape(o.shape, width=o.width_m, height=o.height_m, diameter=o.diameter_m,
                      side_angle=math.radians(o.side_angle_deg))
    except OpeningError as error:
        raise CaseError(f"{where}: {error}") from None
    key, faces, hull_axis, axes = _PLANE_FACES[o.plane]
    centre = {"x": o.center_x_m, "y": o.center_y_m, "z": o.center_z_above_keel_m}
    position = getattr(o, key)
    tolerance = 1e-6
    for c in compartments:
        bounds = [getattr(c, face) for face in faces]
        if min(abs(position - b) for b in bounds) > tolerance:
            raise CaseError(f"{where}.{key} = {position:g} m: outside the boundary of compartment "
                            f"{c.name!r} ({o.plane} openings lie on its {faces[0]} "
                            f"{bounds[0]:g} or {faces[1]} {bounds[1]:g})")
        half = shape.half_extent
        for axis, extent in zip(axes, half):
            low, high = (getattr(c, k) for k in _COMPARTMENT_RANGE[axis])
            if centre[axis] - extent < low - tolerance or centre[axis] + extent > high + tolerance:
                name = {"x": "center_x_m", "y": "center_y_m", "z": "center_z_above_keel_m"}[axis]
                raise CaseError(f"{where}.{name} = {centre[axis]:g} m: the opening (half size "
                                f"{extent:g} m along {axis}) reaches outside the boundary of "
                                f"compartment {c.name!r} ({low:g} to {high:g} m along {axis})")
    if to_sea:
        hull = {"x": (-0.5 * ship.length_m, 0.5 * ship.length_m),
                "y": (-0.5 * ship.breadth_m, 0.5 * ship.breadth_m), "z": (0.0, ship.depth_m)}
        if min(abs(position - b) for b in hull[hull_axis]) > tolerance:
            raise CaseError(f"{where}.{key} = {position:g} m: an opening to the sea must lie on "
                            f"the hull ({hull_axis} = {hull[hull_axis][0]:g} or "
                            f"{hull[hull_axis][1]:g} m)")


def own_mass_and_kg(case):
    """(mass kg, KG m) of the ship without its tank water, from ``ship.mass_kg`` and
    ``ship.vcg_m`` as ``ship.loading`` reads them: as they are ("water-added"), or with the tank
    water - solid, at the centroid of its upright volume - taken out ("water-included")."""
    s = case.ship
    if s.loading == "water-added" or not case.tanks:
        return s.mass_kg, s.vcg_m
    masses = [t.density_kg_m3 * t.breadth_m * t.length_m * t.fill_depth_m for t in case.tanks]
    heights = [t.floor_above_keel_m + 0.5 * t.fill_depth_m for t in case.tanks]
    own = s.mass_kg - sum(masses)
    if not own > 0.0:
        raise CaseError(f"ship.mass_kg = {s.mass_kg:g} kg: with ship.loading = "
                        f"'water-included' it must exceed the tank water ({sum(masses):g} kg)")
    kg = (s.mass_kg * s.vcg_m - sum(m * z for m, z in zip(masses, heights))) / own
    if not 0.0 < kg < s.depth_m:
        raise CaseError(f"ship.vcg_m = {s.vcg_m:g} m: with ship.loading = 'water-included' the "
                        f"ship's own KG would be {kg:.4g} m, outside the hull (0 to "
                        f"{s.depth_m:g} m)")
    return own, kg


def hull_of(name):
    """The hull a ``ship.hull`` value names: a built-in hull or an offsets file."""
    if not isinstance(name, str):
        raise CaseError(f"ship.hull = {name!r}: must be a string (a built-in hull or a file)")
    try:
        if name.lower().endswith((".csv", ".toml")):
            return read_offsets(name)
        return builtin_hull(name)
    except HullError as error:
        raise CaseError(f"ship.hull = {name!r}: {error}") from None


def _inline_hull(stations, name):
    """The StationHull of ``[[ship.stations]]`` (a list of {x_m, y_m, z_m} tables)."""
    try:
        return StationHull.from_table(stations, name=name, where="ship")
    except HullError as error:
        raise CaseError(str(error)) from None


def case_hull(case):
    """The hull of a case: given inline (``[[ship.stations]]``), named by ``ship.hull`` (built-in
    or offsets file), or the box of ``ship.length_m`` x ``breadth_m`` x ``depth_m``."""
    s = case.ship
    if case.hull_stations:
        return _inline_hull([asdict(station) for station in case.hull_stations], case.name)
    if s.hull:
        return hull_of(s.hull)
    return PrismaticHull.box(length=s.length_m, breadth=s.breadth_m, depth=s.depth_m,
                             bilge_radius=s.bilge_radius_m)


def _hull_dimensions(name, ship_raw, hull=None):
    """length_m, breadth_m and depth_m of the hull ``name`` (or of ``hull``, given inline);
    CaseError if the case gives other values for them itself."""
    hull = hull_of(name) if hull is None else hull
    sections = hull.sections if hasattr(hull, "sections") else [hull.section]
    dimensions = {"length_m": float(hull.length),
                  "breadth_m": float(max(np.ptp(np.asarray(s)[:, 0]) for s in sections)),
                  "depth_m": float(hull.depth if hasattr(hull, "depth")
                                   else np.max(hull.section[:, 1]))}
    builtin = BUILTIN_SHIPS.get(ship_raw.get("builtin", ""), {})
    for key, value in dimensions.items():
        given = ship_raw.get(key)
        if given is not None and given != builtin.get(key) and \
                not math.isclose(float(given), value, rel_tol=1e-9):
            raise CaseError(f"ship.{key} = {given!r}: the hull {name!r} has {value:.6g} m "
                            "(leave it out: the hull gives it)")
    return dimensions


def parse_case(text, source="case"):
    """A Case from TOML text; CaseError names the first bad field."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CaseError(f"{source}: not valid TOML ({error})") from None
    allowed = ("name", "description", "ship", "tanks", "fluid", "decay", "run", "waves",
               "flooding", "compartments", "openings")
    unknown = sorted(set(raw) - set(allowed))
    if unknown:
        raise CaseError(f"{unknown[0]}: unknown key (allowed: {', '.join(allowed)})")
    ship_raw = dict(raw.get("ship", {})) if isinstance(raw.get("ship", {}), dict) else None
    if ship_raw is None:
        raise CaseError("ship: must be a table")
    builtin = ship_raw.get("builtin", "")
    if not isinstance(builtin, str):
        raise CaseError(f"ship.builtin = {builtin!r}: must be a string, one of "
                        f"{', '.join(BUILTIN_SHIPS)}")
    if builtin:
        if builtin not in BUILTIN_SHIPS:
            raise CaseError(f"ship.builtin = {builtin!r}: must be one of "
                            f"{', '.join(BUILTIN_SHIPS)}")
        ship_raw = {**BUILTIN_SHIPS[builtin], **ship_raw}
    stations = ship_raw.pop("stations", None)
    hull_stations = ()
    if stations is not None:
        if ship_raw.get("hull"):
            raise CaseError(f"ship.stations: given with ship.hull = {ship_raw['hull']!r}: give "
                            "the hull either inline ([[ship.stations]]) or by name, not both")
        name = raw.get("name", Path(source).stem)
        hull = _inline_hull(stations, name if isinstance(name, str) else "inline")
        hull_stations = tuple(StationCase(float(x), tuple(float(v) for v in section[:, 0]),
                                          tuple(float(v) for v in section[:, 1]))
                              for x, section in zip(hull.stations, hull.sections))
        ship_raw = {**ship_raw, **_hull_dimensions("inline", ship_raw, hull)}
    elif ship_raw.get("hull"):
        ship_raw = {**ship_raw, **_hull_dimensions(ship_raw["hull"], ship_raw)}
    tanks_raw = raw.get("tanks", [])
    if not isinstance(tanks_raw, list):
        raise CaseError("tanks: must be an array of tables ([[tanks]])")
    tank_required = ("breadth_m", "length_m", "height_m", "floor_above_keel_m", "fill_depth_m")
    for key in ("name", "description"):
        if not isinstance(raw.get(key, ""), str):
            raise CaseError(f"{key} = {raw[key]!r}: must be a string")
    case = Case(
        name=raw.get("name", Path(source).stem),
        description=raw.get("description", ""),
        ship=_table("ship", ship_raw, ShipCase),
        tanks=tuple(_table(f"tanks[{i}]", t, TankCase, tank_required)
                    for i, t in enumerate(tanks_raw)),
        fluid=_table("fluid", raw.get("fluid", {}), FluidCase),
        decay=_table("decay", raw.get("decay", {}), DecayCase),
        run=_table("run", raw.get("run", {}), RunCase),
        waves=_table("waves", _zero_crossing_resolved(raw.get("waves", {})), WavesCase),
        flooding=_table("flooding", raw.get("flooding", {}), FloodingCase),
        compartments=_array(raw, "compartments", CompartmentCase,
                            ("name", "x_min_m", "x_max_m", "y_min_m", "y_max_m",
                             "floor_above_keel_m", "ceiling_above_keel_m")),
        openings=_array(_discharge_presets_resolved(raw), "openings", OpeningCase,
                        ("name", "first", "second", "plane", "center_y_m",
                         "center_z_above_keel_m")),
        hull_stations=hull_stations,
    )
    return _validate(case)


def _zero_crossing_resolved(waves):
    """``waves`` with a JONSWAP ``zero_crossing_period_s`` replaced by the peak period it gives
    at the sea's gamma (``ship.waves.jonswap_peak_period``, DNV-RP-C205 eq. 3.5.5.2), so the
    resolved case holds the peak period."""
    if not isinstance(waves, dict) or "zero_crossing_period_s" not in waves:
        return waves
    waves = dict(waves)
    tz = waves.pop("zero_crossing_period_s")
    if "peak_period_s" in waves:
        raise CaseError(f"waves.zero_crossing_period_s = {tz!r}: give either "
                        "zero_crossing_period_s or peak_period_s, not both")
    tz = _number("waves.zero_crossing_period_s", tz)
    gamma = _number("waves.gamma", waves.get("gamma", WavesCase.gamma))
    _require(0.5 <= tz <= 60.0, "waves.zero_crossing_period_s", tz, "s", "must lie in [0.5, 60]")
    _require(1.0 <= gamma <= 7.0, "waves.gamma", gamma, "", "must lie in [1, 7]")
    waves["peak_period_s"] = jonswap_peak_period(tz, gamma)
    return waves


def _discharge_presets_resolved(raw):
    """``raw`` with every opening's ``discharge_preset`` replaced by the discharge coefficient
    it names (the resolved case then holds the number)."""
    openings = raw.get("openings", [])
    if not isinstance(openings, list):
        return raw
    resolved = []
    for i, opening in enumerate(openings):
        if isinstance(opening, dict) and "discharge_preset" in opening:
            opening = dict(opening)
            preset = opening.pop("discharge_preset")
            where = f"openings[{i}]"
            if "discharge_coefficient" in opening:
                raise CaseError(f"{where}.discharge_preset = {preset!r}: give either "
                                "discharge_preset or discharge_coefficient, not both")
            if preset not in DISCHARGE_PRESETS:
                raise CaseError(f"{where}.discharge_preset = {preset!r}: must be one of "
                                f"{', '.join(DISCHARGE_PRESETS)}")
            opening["discharge_coefficient"] = DISCHARGE_PRESETS[preset]
        resolved.append(opening)
    return {**raw, "openings": resolved}


def _array(raw, key, cls, required):
    items = raw.get(key, [])
    if not isinstance(items, list):
        raise CaseError(f"{key}: must be an array of tables ([[{key}]])")
    return tuple(_table(f"{key}[{i}]", item, cls, required) for i, item in enumerate(items))


def builtin_cases():
    """Names of the built-in cases (the .toml files shipped in coupling/cases)."""
    folder = resources.files("coupling.app") / "cases"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def load_case(name_or_path):
    """A built-in case by name, or a case file by path."""
    if name_or_path in builtin_cases():
        text = (resources.files("coupling.app") / "cases" / f"{name_or_path}.toml").read_text()
        return parse_case(text, f"{name_or_path}.toml")
    path = Path(name_or_path)
    if not path.suffix and not path.exists():
        raise CaseError(f"case {name_or_path!r}: not a built-in case (built-in: "
                        f"{', '.join(builtin_cases())}) nor a file")
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise CaseError(f"case file {str(path)!r}: no such file") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as error:
        raise CaseError(f"case file {str(path)!r}: cannot be read ({error.__class__.__name__})") \
            from None
    return parse_case(text, str(path))


def with_overrides(case, **changes):
    """The case with some scenario fields replaced (from command-line flags), re-validated.
    Keys are ``section__field``, e.g. ``decay__roll0_deg=5``."""
    sections = {}
    for key, value in changes.items():
        if value is None:
            continue
        section, field = key.split("__")
        sections.setdefault(section, {})[field] = value
    updated = case
    for section, values in sections.items():
        updated = replace(updated, **{section: replace(getattr(updated, section), **values)})
    return _validate(updated)
