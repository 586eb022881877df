"""The rules a case must meet, each in one place: ``_validate(case)`` raises ``CaseError``
naming the key, its value and what is allowed; an opening's own parameters are checked by the
rules of the flooding layer's Opening and Shape (``check_argument``), their refusals put in
the case's keys and units."""
import math

from sloshing.glimm1d import SCHEMES
from sloshing.periods import linear_first_mode_period, swe_first_mode_period
from ship.constants import GRAVITY

from coupling.dynamics.models import FLUID_MODELS
from coupling.flooding.openings import check_argument, OpeningError
from coupling.case.schema import (CaseError, COMPARTMENT_MODELS, COMPARTMENT_ROLES,
                                  JONSWAP_MIN_COMPONENTS, LOADING_CONDITIONS, MAX_DECK_CELLS,
                                  MOORING_USES, PERIOD_RULES, RADIATION_MODELS, SEA_NAME)
from coupling.case.derived import (breaking_period, BREAKING_STEEPNESS, opening_shape, own_mass_and_kg,
                                   steepness)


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


def _require(condition, where, value, unit, allowed):
    if not condition:
        raise _refusal(where, value, unit, allowed)


def _refusal(where, value, unit, allowed):
    unit_text = f" {unit}" if unit else ""
    # numbers as the case would write them; names (strings) quoted, as TOML has them
    text = repr(value) if isinstance(value, str) else f"{value:g}"
    return CaseError(f"{where} = {text}{unit_text}: {allowed}")


def _validate(case, run_limits=True):
    """``case``, or CaseError for its first bad field. ``run_limits``: False for a case read back
    from an archive to be drawn (its time step checked when it ran, by the rules of then)."""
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
        # Blame the field that put the tank outside: its breadth when the tank is wider than
        # the ship even centred, else its offset, with the offsets that keep it inside.
        _require(tank.breadth_m <= ship.breadth_m + 1e-9, f"{where}.breadth_m", tank.breadth_m,
                 "m", f"the tank must fit inside the ship's breadth {ship.breadth_m:g} m")
        room = 0.5 * (ship.breadth_m - tank.breadth_m)
        _require(abs(tank.center_y_m) <= room + 1e-9, f"{where}.center_y_m", tank.center_y_m,
                 "m", f"puts the side of the {tank.breadth_m:g} m wide tank outside the ship's "
                      f"breadth {ship.breadth_m:g} m; it must lie between {-room:g} and "
                      f"{room:g} m")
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
    if run_limits:
        _validate_time_steps(case)
    _require(0.0 < abs(case.decay.roll0_deg) <= 60.0, "decay.roll0_deg", case.decay.roll0_deg,
             "deg", "must be nonzero and at most 60")
    _require(abs(case.run.initial_roll_deg) <= 60.0, "run.initial_roll_deg",
             case.run.initial_roll_deg, "deg", "must lie in [-60, 60]")
    _require(case.run.initial_roll_deg == 0.0 or case.flooding.ship_motion != "fixed",
             "run.initial_roll_deg", case.run.initial_roll_deg, "deg",
             "must be 0 for a ship held fixed (flooding.ship_motion = \"fixed\")")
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
    _require(0.0 <= waves.ramp_periods <= 100.0, "waves.ramp_periods", waves.ramp_periods,
             "wave periods", "must lie in [0, 100] (0: no ramp)")
    mooring = case.mooring
    _require(mooring.use in MOORING_USES, "mooring.use", mooring.use, "",
             f"must be one of {', '.join(MOORING_USES)}")
    _require(10.0 <= mooring.sway_period_s <= 3600.0, "mooring.sway_period_s",
             mooring.sway_period_s, "s", "must lie in [10, 3600] (a soft mooring: well above the "
             "roll and wave periods)")
    _require(0.0 <= mooring.damping_ratio <= 2.0, "mooring.damping_ratio", mooring.damping_ratio,
             "", "must lie in [0, 2] (fraction of critical damping)")
    _require(waves.seed >= 0, "waves.seed", waves.seed, "", "must be >= 0")
    _require(waves.period_rule in PERIOD_RULES, "waves.period_rule", waves.period_rule, "",
             f"must be one of {', '.join(PERIOD_RULES)} (how a survival sweep sets the period "
             "with Hs)")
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


# The fewest coupling steps, and records, per shortest natural period (``shortest_natural_period``)
# a decay or run may take. The ship's RK4 and the exchange of loads with the water happen once
# a step (the water's solvers substep to their own stability limits inside it: Glimm at its
# Courant number, the oscillators at a fiftieth of their period), so the step must resolve
# the periods of the coupled motion. Measured on dekat-4m's decay from 10 deg (swe1d, 300 s,
# records every 1 s), the roll amplitude after two cycles: 1.79 deg at dt = 1 s (10 steps a
# roll period), 1.75 at 0.5, 1.70 at 0.25 (40 steps), 1.69 at 0.125, 1.70 at 0.1, 1.62 at 0.05
# and 1.66 at 0.025 s: within 5 % of the finest steps from 40 steps a period down, where the
# random choice's own scatter (about 3 % between step sizes) takes over; the ship alone
# (dekat-intact) is within 0.06 % even at 10 steps. The records feed the decay analysis: at
# 2 s between records (5 an intact roll period) it missed the first half-cycle peak and gave
# 1.00 deg "after two cycles" at dt = 1 s and at dt = 0.05 s alike; at 1 s (10 a period) it
# found them.
MIN_STEPS_PER_PERIOD = 40
MIN_RECORDS_PER_PERIOD = 10


def shortest_natural_period(case):
    """(period s, what it is) of the shortest natural period a case's coupling step must
    resolve, or None: the free ship's intact roll period (``ship.roll_period_s``) and the first
    sloshing period of its tank water under a model that moves (swe1d, swe2d: shallow water;
    oscillator, multimodal: linear theory)."""
    periods = []
    if not case.ship_fixed and math.isfinite(case.ship.roll_period_s):
        periods.append((case.ship.roll_period_s, "the intact roll period (ship.roll_period_s)"))
    model = case.fluid.model
    for i, tank in enumerate(case.tanks):
        if model in ("swe1d", "swe2d"):
            period = swe_first_mode_period(tank.breadth_m, tank.fill_depth_m, GRAVITY)
        elif model in ("oscillator", "multimodal"):
            period = linear_first_mode_period(tank.breadth_m, tank.fill_depth_m, GRAVITY)
        else:
            continue
        periods.append((period, f"the first sloshing period of tanks[{i}] ({model})"))
    return min(periods) if periods else None


def _validate_time_steps(case):
    shortest = shortest_natural_period(case)
    if shortest is None:
        return
    period, what = shortest
    limit = period / MIN_STEPS_PER_PERIOD
    for title, section in (("decay", case.decay), ("run", case.run)):
        _require(section.time_step_s <= limit, f"{title}.time_step_s", section.time_step_s, "s",
                 f"gives {period / section.time_step_s:.3g} steps per {what}, {period:.3g} s; "
                 f"must be at most {limit:.3g} s (at least {MIN_STEPS_PER_PERIOD} steps per "
                 "shortest natural period)")
        interval = section.record_every * section.time_step_s
        _require(interval <= period / MIN_RECORDS_PER_PERIOD, f"{title}.record_every",
                 section.record_every, "",
                 f"records every {interval:.3g} s ({title}.time_step_s = "
                 f"{section.time_step_s:g} s), {period / interval:.3g} per {what}, "
                 f"{period:.3g} s; must record at least {MIN_RECORDS_PER_PERIOD} times a period "
                 f"(record_every at most {int(period / MIN_RECORDS_PER_PERIOD / section.time_step_s + 1e-9)})")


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
        _require(math.isfinite(c.permeability) and 0.0 < c.permeability <= 1.0,
                 f"{where}.permeability", c.permeability, "",
                 "must lie in (0, 1] (the fraction of the space water can fill)")
        _require(c.permeability == 1.0 or c.model == "quasi-static", f"{where}.permeability",
                 c.permeability, "", f"must be 1 for a {c.model} compartment (a permeable space "
                 "is modelled quasi-static only)")
        if c.role not in COMPARTMENT_ROLES:
            raise CaseError(f"{where}.role = {c.role!r}: must be \"deck\" or \"hold\" (what "
                            "its water counts as in the outcomes; left out: a shallow-water "
                            "compartment is a deck)")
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


# The case key (and its unit) of every argument of the flooding layer's Opening and Shape.
_OPENING_KEYS = {"plane": ("plane", ""), "cd": ("discharge_coefficient", ""),
                 "cd_inflow_dry": ("discharge_coefficient_inflow_dry", ""),
                 "cd_outflow_dry": ("discharge_coefficient_outflow_dry", ""),
                 "opens_at": ("opens_at_s", "s"), "kind": ("shape", ""), "width": ("width_m", "m"),
                 "height": ("height_m", "m"), "diameter": ("diameter_m", "m"),
                 "side_angle": ("side_angle_deg", "deg")}
_PLANE_FACES = {   # plane: (centre key, compartment faces, hull faces, in-plane axes)
    "side": ("center_y_m", ("y_min_m", "y_max_m"), "y", ("x", "z")),
    "transverse": ("center_x_m", ("x_min_m", "x_max_m"), "x", ("y", "z")),
    "horizontal": ("center_z_above_keel_m", ("floor_above_keel_m", "ceiling_above_keel_m"), "z",
                   ("x", "y")),
}
_COMPARTMENT_RANGE = {"x": ("x_min_m", "x_max_m"), "y": ("y_min_m", "y_max_m"),
                      "z": ("floor_above_keel_m", "ceiling_above_keel_m")}


def _check_opening_argument(where, o, argument, value):
    """The flooding layer's rule for its Opening or Shape ``argument`` (``value`` in its
    units), a refusal put in the case's key and unit."""
    try:
        check_argument(argument, value)
    except OpeningError as error:
        key, unit = _OPENING_KEYS[argument]
        case_value = getattr(o, key)
        allowed = error.allowed
        if unit == "m" and math.isnan(case_value):      # a size the case does not give
            allowed = f"must be given (> 0) for a {o.shape} opening"
        raise _refusal(f"{where}.{key}", case_value, unit, allowed) from None


def _validate_opening(where, o, compartments, to_sea, ship):
    _check_opening_argument(where, o, "plane", o.plane)
    _check_opening_argument(where, o, "kind", o.shape)
    _check_opening_argument(where, o, "cd", o.discharge_coefficient)
    for argument in ("cd_inflow_dry", "cd_outflow_dry"):
        value = getattr(o, _OPENING_KEYS[argument][0])
        _check_opening_argument(where, o, argument, None if math.isnan(value) else value)
    sizes = ("diameter_m",) if o.shape == "circular" else ("width_m", "height_m")
    for argument in ("width", "height", "diameter"):
        name = _OPENING_KEYS[argument][0]
        value = getattr(o, name)
        if name in sizes:
            _check_opening_argument(where, o, argument, value)
        elif not math.isnan(value):
            raise CaseError(f"{where}.{name} = {value:g} m: not used by a {o.shape} opening "
                            f"(give {' and '.join(sizes)})")
    side_angle = math.radians(o.side_angle_deg)
    _check_opening_argument(where, o, "side_angle", side_angle)
    _check_opening_argument(where, o, "opens_at", o.opens_at_s)
    # its rules checked, the shape is built for its half sizes
    shape = opening_shape(o)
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
