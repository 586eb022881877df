"""Case files in: TOML text or a file to a checked ``Case`` (``parse_case``, ``load_case``), the
built-in cases (``builtin_cases``), and a case with some keys changed (``with_overrides``)."""
import math
import tomllib
from dataclasses import fields, replace
from importlib import resources
from pathlib import Path

import numpy as np

from ship.waves import jonswap_peak_period

from coupling.case.schema import (accepted_keys, Case, CASE_KEYS, CASE_TABLES, CaseError,
                                  DISCHARGE_PRESETS, SEA_NAME, SITUATIONAL_INFLOW_DRY,
                                  SITUATIONAL_PRESET, StationCase, WavesCase)
from coupling.case.ships import BUILTIN_SHIPS
from coupling.case.derived import _inline_hull, hull_of
from coupling.case.checks import _number, _require, _validate


def unknown_key_error(where, raw, allowed):
    """CaseError for the first key of ``raw`` not in ``allowed`` (listing them all), or None."""
    unknown = sorted(set(raw) - set(allowed))
    if not unknown:
        return None
    name = f"{where}.{unknown[0]}" if where else unknown[0]
    return CaseError(f"{name}: unknown key (allowed: {', '.join(allowed)})")


def _table(where, raw, table, required=()):
    """The dataclass of case table ``table`` (``CASE_TABLES``) from its TOML table ``raw``
    (named ``where`` in messages), its input-only keys already resolved."""
    if not isinstance(raw, dict):
        raise CaseError(f"{where}: must be a table")
    cls = CASE_TABLES[table]
    names = {f.name: f for f in fields(cls)}
    # the input-only keys are resolved before: listed as allowed, never left over here
    error = unknown_key_error(where, raw, accepted_keys(table))
    if error is not None:
        raise error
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


def _hull_dimensions(name, ship_raw, hull=None):
    """length_m, breadth_m and depth_m of the hull ``name`` (or of ``hull``, given inline);
    CaseError if the case gives other values for them itself."""
    hull = hull_of(name, ship_raw.get("hull_flare", 0.0)) if hull is None else hull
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


def parse_case(text, source="case", run_limits=True):
    """A Case from TOML text; CaseError names the first bad field. ``run_limits``: False for a
    case read back from an archive to be drawn, not run (the time-step limits left out)."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CaseError(f"{source}: not valid TOML ({error})") from None
    error = unknown_key_error("", raw, CASE_KEYS)
    if error is not None:
        raise error
    if not raw:
        raise CaseError(f"{source}: the case file is empty (a case needs at least a [ship] "
                        "table: its hull, ship.builtin or the hull's dimensions)")
    if "ship" not in raw:
        raise CaseError(f"{source}: no [ship] table (a case needs one: ship.builtin, or "
                        "ship.length_m, ship.breadth_m, ... of its hull)")
    ship_raw = dict(raw["ship"]) if isinstance(raw["ship"], dict) else None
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
        ship=_table("ship", ship_raw, "ship"),
        tanks=tuple(_table(f"tanks[{i}]", t, "tanks", tank_required)
                    for i, t in enumerate(tanks_raw)),
        fluid=_table("fluid", raw.get("fluid", {}), "fluid"),
        decay=_table("decay", raw.get("decay", {}), "decay"),
        run=_table("run", raw.get("run", {}), "run"),
        waves=_table("waves", _zero_crossing_resolved(raw.get("waves", {})), "waves"),
        flooding=_table("flooding", raw.get("flooding", {}), "flooding"),
        mooring=_table("mooring", raw.get("mooring", {}), "mooring"),
        compartments=_array(raw, "compartments",
                            ("name", "x_min_m", "x_max_m", "y_min_m", "y_max_m",
                             "floor_above_keel_m", "ceiling_above_keel_m")),
        openings=_array(_discharge_presets_resolved(raw), "openings",
                        ("name", "first", "second", "plane", "center_y_m",
                         "center_z_above_keel_m")),
        hull_stations=hull_stations,
    )
    return _validate(case, run_limits)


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
            # (nan, as a resolved case writes a one-side coefficient left out, is not given)
            for key in ("discharge_coefficient_inflow_dry", "discharge_coefficient_outflow_dry"):
                if isinstance(opening.get(key), float) and math.isnan(opening[key]):
                    del opening[key]
            given = [k for k in ("discharge_coefficient", "discharge_coefficient_inflow_dry",
                                 "discharge_coefficient_outflow_dry") if k in opening]
            if given:
                raise CaseError(f"{where}.discharge_preset = {preset!r}: give either "
                                f"discharge_preset or {given[0]}, not both")
            if preset == SITUATIONAL_PRESET:
                opening.update(_situational_coefficients(where, opening, raw))
            elif preset not in DISCHARGE_PRESETS:
                raise CaseError(f"{where}.discharge_preset = {preset!r}: must be one of "
                                f"{', '.join([*DISCHARGE_PRESETS, SITUATIONAL_PRESET])}")
            else:
                opening["discharge_coefficient"] = DISCHARGE_PRESETS[preset]
        resolved.append(opening)
    return {**raw, "openings": resolved}


def _situational_coefficients(where, opening, raw):
    """The three coefficients of the "vassalos-letizia" preset for a side-shell opening to the
    sea (schema: ``SITUATIONAL_PRESET``), the both-sides one by whether it faces the waves."""
    waves = raw.get("waves", {})
    kind = waves.get("kind", "none") if isinstance(waves, dict) else "none"
    if opening.get("first") != SEA_NAME or opening.get("plane") != "side" or kind == "none":
        raise CaseError(f"{where}.discharge_preset = {SITUATIONAL_PRESET!r}: is for a side-shell "
                        f"opening to the sea in waves (first = \"{SEA_NAME}\", plane = "
                        f"\"side\", waves.kind regular or jonswap); this one has first = "
                        f"{opening.get('first')!r}, plane = {opening.get('plane')!r}, "
                        f"waves.kind = {kind!r}")
    centre = opening.get("center_y_m")
    if not isinstance(centre, (int, float)) or isinstance(centre, bool) or centre == 0:
        raise CaseError(f"{where}.center_y_m = {centre!r}: the {SITUATIONAL_PRESET!r} preset "
                        "needs the side of the shell (< 0 starboard, > 0 port)")
    both = DISCHARGE_PRESETS["both-sides" if centre < 0 else "away-from-waves"]
    return {"discharge_coefficient": both,
            "discharge_coefficient_inflow_dry": SITUATIONAL_INFLOW_DRY,
            "discharge_coefficient_outflow_dry": both}


def _array(raw, key, required):
    items = raw.get(key, [])
    if not isinstance(items, list):
        raise CaseError(f"{key}: must be an array of tables ([[{key}]])")
    return tuple(_table(f"{key}[{i}]", item, key, required) for i, item in enumerate(items))


def builtin_cases():
    """Names of the built-in cases (the .toml files shipped in coupling/cases)."""
    folder = resources.files("coupling.case") / "builtin"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def load_case(name_or_path):
    """A built-in case by name, or a case file by path."""
    if name_or_path in builtin_cases():
        text = (resources.files("coupling.case") / "builtin"
                / f"{name_or_path}.toml").read_text()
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
