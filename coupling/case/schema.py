"""The case schema: the typed, frozen dataclasses of a case file (one per table), their
constants and allowed values, and ``Case.to_toml()``, the fully resolved case every archive
stores. The layout and its keys: ``coupling.case``."""
import math
from dataclasses import asdict, dataclass, fields

from ship.constants import RHO_SEA
from sloshing.glimm1d import DEFAULT_CFL


MAX_DECK_CELLS = 1_000_000          # swe2d grid, cells_x * cells_y
# The shallow-water scheme a water body gets when the case does not name one (module docstring).
TANK_SCHEME = "glimm"
COMPARTMENT_SCHEME = "conservative"


class CaseError(ValueError):
    """A case that cannot be run: the message names the field, the value and what is allowed."""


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
    # hull_flare: the built-in vassalos-roro's side flare above its design waterline, the
    # fraction of the gap between the waterline half-breadth and B/2 closed at 8.2 m above the
    # keel (ship.seed_hulls); 0: wall-sided. No other hull takes it.
    hull_flare: float = 0.0


@dataclass(frozen=True)
class TankCase:
    breadth_m: float
    length_m: float
    height_m: float
    floor_above_keel_m: float
    fill_depth_m: float
    center_y_m: float = 0.0
    density_kg_m3: float = RHO_SEA

    @property
    def volume_m3(self):
        """The water's volume at rest, m3."""
        return self.breadth_m * self.length_m * self.fill_depth_m

    @property
    def mass_kg(self):
        """The water's mass, kg (the product in this order, as every run has taken it)."""
        return self.density_kg_m3 * self.breadth_m * self.length_m * self.fill_depth_m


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
    # The roll the run starts from, deg (+ starboard down), at rest: MSC.141(76) heels a ship
    # that floats upright 1 deg towards the damage.
    initial_roll_deg: float = 0.0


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
    # How a survival sweep sets the period when it sets Hs (PERIOD_RULES): "fixed" keeps
    # peak_period_s at every height; "msc141" Tp = 4 sqrt(Hs) (MSC.141(76)); "stockholm" the
    # Stockholm Agreement's steepness, Tz = 3.13 sqrt(Hs) (Tp from Tz with gamma, as
    # zero_crossing_period_s). Hs in m, periods in s.
    period_rule: str = "fixed"
    # The sea starts from calm: its elevation (the wave loads on the ship and the sea level at
    # every opening) rises over this many wave periods (regular: period_s; JONSWAP:
    # peak_period_s) by a half-cosine, (1 - cos(pi t / T_r)) / 2; 0: at full height from t = 0.
    ramp_periods: float = 3.0


# A wave run's soft sway mooring (MooringCase.use): "waves" - moored in any run with waves
# (regular or JONSWAP runs, RAO sweeps, survival sweeps), free in calm water (decays, calm runs);
# "always" - moored in every run, decays included; "never" - sway free in every run.
MOORING_USES = ("waves", "always", "never")


@dataclass(frozen=True)
class MooringCase:
    """A soft-spring sway mooring at G, as a model basin holds a ship at zero speed (de Kat's
    tanker was so held): a linear spring and damper on sway sized from the ship's sway inertia
    (its displacement, tank and flood water included, plus its sway added mass) to give the
    undamped sway natural period ``sway_period_s`` and the damping ratio ``damping_ratio``.
    The default period is twelve times the de Kat tanker's 10 s roll period, so the spring's
    force at the wave periods is below 1 % of the sway inertia's; the small damping ratio, as a
    basin's spring mooring has, gives the model some low-frequency sway damping (its radiation
    damping vanishes at long periods and it has no viscous sway drag) while its force at the
    wave periods stays below 1 % of the sway inertia's (docs/ship-model.md)."""
    use: str = "waves"
    sway_period_s: float = 120.0
    damping_ratio: float = 0.05


SEA_NAME = "sea"
PERIOD_RULES = ("fixed", "msc141", "stockholm")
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
# openings.discharge_preset = "vassalos-letizia": the three together, chosen as the flow goes -
# 1.4 where only the sea reaches the opening (pure inflow onto a dry side), with water on both
# sides 0.8 if the opening faces the waves (a side-shell opening on the side they come from:
# starboard, y < 0, since the beam waves travel towards +Y), else 1.0. The seed gives no pure
# outflow value; the both-sides one is taken (an assumption).
SITUATIONAL_PRESET = "vassalos-letizia"
SITUATIONAL_INFLOW_DRY = 1.4
COMPARTMENT_MODELS = ("quasi-static", "swe1d", "swe2d")
COMPARTMENT_ROLES = ("", "deck", "hold")
RADIATION_MODELS = ("single-period", "memory")
LOADING_CONDITIONS = ("water-added", "water-included")


@dataclass(frozen=True)
class FloodingCase:
    ship_motion: str = "free"            # free: coupled with the ship; fixed: held at rest
    sea_level_above_keel_m: float = math.nan   # fixed only (may be below the keel: < 0)
    atmospheric_pressure_pa: float = 101325.0
    substeps: int = 1                    # flooding RK4 steps per coupling step
    # Cut the compartments to the hull's shell (a free ship): a quasi-static compartment to the
    # part of its box inside the hull, a swe2d deck's cells outside it made solid (walls); a
    # swe1d cross-section stays a box. false: the boxes as given.
    clip_to_hull: bool = True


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
    # What its water counts as in a damaged run's outcomes: "deck" (water on deck) or "hold";
    # "" (default): a shallow-water compartment is a deck, a quasi-static one a hold.
    role: str = ""
    # The fraction of the space water can fill (0, 1]; 1 (default): an empty space. Cargo or
    # structure spread evenly: volume and surface permeability alike (quasi-static only).
    permeability: float = 1.0

    @property
    def initial_volume_m3(self):
        """The water in the compartment at the start (at rest, upright), m3: its permeable part
        of the box below the fill depth."""
        return (self.fill_depth_m * (self.x_max_m - self.x_min_m) * (self.y_max_m - self.y_min_m)
                * self.permeability)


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
    discharge_coefficient: float = DEFAULT_DISCHARGE_COEFFICIENT   # water on both sides
    opens_at_s: float = 0.0              # closed (no flow, no air path) before this time
    # Where only the first side's water reaches the opening (pure inflow onto a dry side) and
    # where only the second's does (pure outflow); nan: discharge_coefficient there too.
    discharge_coefficient_inflow_dry: float = math.nan
    discharge_coefficient_outflow_dry: float = math.nan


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
    mooring: MooringCase = MooringCase()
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

    def moored(self, in_waves):
        """Whether a run of this case holds the ship with its sway mooring: ``in_waves``, a run
        with waves (``mooring.use``)."""
        return self.mooring.use == "always" or (self.mooring.use == "waves" and in_waves)

    def to_toml(self):
        lines = [f"name = {_toml_value(self.name)}",
                 f"description = {_toml_value(self.description)}"]
        for title, section in (("ship", self.ship), ("fluid", self.fluid),
                               ("decay", self.decay), ("run", self.run),
                               ("waves", self.waves), ("mooring", self.mooring)):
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


# The tables of a case file and the dataclass each is read into (``[[tanks]]``,
# ``[[compartments]]`` and ``[[openings]]`` are arrays of them).
CASE_TABLES = {"ship": ShipCase, "tanks": TankCase, "fluid": FluidCase, "decay": DecayCase,
               "run": RunCase, "waves": WavesCase, "mooring": MooringCase,
               "flooding": FloodingCase, "compartments": CompartmentCase,
               "openings": OpeningCase}
CASE_KEYS = ("name", "description", *CASE_TABLES)
# Keys a case file may give that its resolved case does not hold: each is turned into the
# table's own fields as the case is read (``[[ship.stations]]`` into the inline hull,
# zero_crossing_period_s into peak_period_s, discharge_preset into the discharge coefficients).
INPUT_ONLY_KEYS = {"ship": ("stations",), "waves": ("zero_crossing_period_s",),
                   "openings": ("discharge_preset",)}


def accepted_keys(table):
    """Every key a case file's ``table`` (a key of ``CASE_TABLES``) accepts, in the schema's
    order: the dataclass's fields, then the input-only keys."""
    return (tuple(f.name for f in fields(CASE_TABLES[table]))
            + INPUT_ONLY_KEYS.get(table, ()))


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
