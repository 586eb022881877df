"""Quantities derived from a case: the ship's own mass and KG (tank water counted or not), its
hull, and the breaking limit of its waves."""
import math
from dataclasses import asdict

from ship.constants import GRAVITY
from ship import builtin_hull, builtin_hulls, hull_parameters, HullError, PrismaticHull, read_offsets, StationHull

from coupling.flooding.openings import Shape

from coupling.case.schema import CaseError, SEA_NAME


# Regular waves steeper than this (height over deep-water length) break (Michell's limit,
# about 0.142); the linear excitation and the undisturbed incident wave mean nothing there.
BREAKING_STEEPNESS = 1.0 / 7.0


def breaking_period(height, g=GRAVITY):
    """The shortest period (s) at which a regular deep-water wave of ``height`` (m) does not
    break: H / (g T^2 / 2 pi) = BREAKING_STEEPNESS."""
    return math.sqrt(2.0 * math.pi * height / (g * BREAKING_STEEPNESS))


def steepness(height, period, g=GRAVITY):
    """H / lambda of a regular deep-water wave (lambda = g T^2 / 2 pi)."""
    return height / (g * period ** 2 / (2.0 * math.pi))


def own_mass_and_kg(case):
    """(mass kg, KG m) of the ship without its tank water, from ``ship.mass_kg`` and
    ``ship.vcg_m`` as ``ship.loading`` reads them: as they are ("water-added"), or with the tank
    water - solid, at the centroid of its upright volume - taken out ("water-included")."""
    s = case.ship
    if s.loading == "water-added" or not case.tanks:
        return s.mass_kg, s.vcg_m
    masses = [t.mass_kg for t in case.tanks]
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


def hull_of(name, flare=0.0):
    """The hull a ``ship.hull`` value names: a built-in hull or an offsets file; ``flare`` the
    ``ship.hull_flare`` (only a built-in hull that takes it)."""
    if not isinstance(name, str):
        raise CaseError(f"ship.hull = {name!r}: must be a string (a built-in hull or a file)")
    if flare != 0.0:
        takers = [n for n in builtin_hulls() if "flare" in hull_parameters(n)]
        if name not in takers:
            raise CaseError(f"ship.hull_flare = {flare!r}: only a built-in hull that takes a "
                            f"flare ({', '.join(takers)}) has one, not ship.hull = {name!r}")
        try:
            return builtin_hull(name, flare=flare)
        except HullError as error:
            raise CaseError(f"ship.hull_flare = {flare!r}: {error}") from None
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
        return hull_of(s.hull, s.hull_flare)
    return PrismaticHull.box(length=s.length_m, breadth=s.breadth_m, depth=s.depth_m,
                             bilge_radius=s.bilge_radius_m)


def opening_shape(opening):
    """The flooding layer's ``Shape`` of an opening of the case (``OpeningCase``): its case keys
    in the constructor's terms (the side angle from deg to rad). Raises OpeningError for sizes
    the shape cannot take (the case checks put it in the case's keys first)."""
    return Shape(opening.shape, width=opening.width_m, height=opening.height_m,
                 diameter=opening.diameter_m, side_angle=math.radians(opening.side_angle_deg))


def damage_time(case):
    """The first opening time of a flooding case (s): when its damage happens."""
    return min((o.opens_at_s for o in case.openings), default=0.0)


def damage_heel_sign(case):
    """The sign of a heel towards the damage - the first opening to the sea: +1 if it is on
    the starboard side (y < 0; a positive roll puts starboard down), -1 on the port side, 0 on
    the centre line or without one."""
    to_sea = [o for o in case.openings if o.first == SEA_NAME]
    if not to_sea:
        return 0
    first = min(to_sea, key=lambda o: o.opens_at_s)
    return 1 if first.center_y_m < 0.0 else -1 if first.center_y_m > 0.0 else 0


def is_deck(compartment):
    """Whether a compartment's (``CompartmentCase``) water is water on deck in the outcomes: its
    ``role``, or, left out, whether it is shallow water (swe1d, swe2d)."""
    if compartment.role:
        return compartment.role == "deck"
    return compartment.model in ("swe1d", "swe2d")


def water_models(case):
    """The fluid model of every water body of ``case``, in words for summaries, archives and
    plot titles: the tanks' one model (``fluid.model``) and each compartment's own by name
    (``compartments[].model``), e.g. "tank swe1d" or "vehicle deck swe2d, lower hold
    quasi-static"; "no water on board" for a ship with neither."""
    parts = []
    if case.tanks:
        tanks = "tank" if len(case.tanks) == 1 else f"{len(case.tanks)} tanks"
        parts.append(f"{tanks} {case.fluid.model}")
    parts += [f"{c.name} {c.model}" for c in case.compartments]
    return ", ".join(parts) if parts else "no water on board"


def models_tag(case):
    """The fluid models ``case`` runs with, for file names: the distinct models of its tanks
    and compartments in the case's order joined by "+" ("swe1d", "swe2d+quasi-static"), or
    "no-water"."""
    models = ([case.fluid.model] if case.tanks else []) + [c.model for c in case.compartments]
    return "+".join(dict.fromkeys(models)) or "no-water"


def tank_fluid_model(case):
    """The model of the case's tanks (``fluid.model``), or "none" when it has no tanks: what
    an archive's ``fluid_model`` attribute holds (its ``water_models`` names every body)."""
    return case.fluid.model if case.tanks else "none"


def fluid_option_error(case, option="--fluid"):
    """Why ``option`` (the tanks' fluid model) has no meaning for ``case`` - it has no tanks -
    as one line; "" when it has tanks."""
    if case.tanks:
        return ""
    if case.compartments:
        spaces = ", ".join(f"{c.name} {c.model}" for c in case.compartments)
        return (f"{option}: case {case.name!r} has no tanks, so no fluid model to set; its "
                f"flooding spaces take theirs from the case, each its compartments[].model "
                f"({spaces})")
    return (f"{option}: case {case.name!r} has no tanks and no compartments (no water on "
            "board), so no fluid model to set")
