"""The case model, under its former name: it lives in ``coupling.case`` (schema, checks,
parsing, derived quantities); this module re-exports it for existing users."""
from coupling.case.schema import (MAX_DECK_CELLS, TANK_SCHEME, COMPARTMENT_SCHEME, CaseError,
                                  ShipCase, TankCase, FluidCase, DecayCase, RunCase, WavesCase,
                                  SEA_NAME, JONSWAP_MIN_COMPONENTS, DEFAULT_DISCHARGE_COEFFICIENT,
                                  DISCHARGE_PRESETS, COMPARTMENT_MODELS, RADIATION_MODELS,
                                  LOADING_CONDITIONS, FloodingCase, CompartmentCase, OpeningCase,
                                  StationCase, Case, _toml_value)
from coupling.case.ships import _dekat_ship, DEKAT_SHIP, BUILTIN_SHIPS
from coupling.case.derived import (BREAKING_STEEPNESS, breaking_period, steepness, own_mass_and_kg,
                                   hull_of, _inline_hull, case_hull)
from coupling.case.checks import (_number, _require, _validate, _spaces, _validate_no_overlap,
                                  _validate_flooding, _PLANE_FACES, _COMPARTMENT_RANGE,
                                  _validate_opening)
from coupling.case.parse import (_table, _hull_dimensions, parse_case, _zero_crossing_resolved,
                                 _discharge_presets_resolved, _array, builtin_cases, load_case,
                                 with_overrides)

__all__ = ["MAX_DECK_CELLS", "TANK_SCHEME", "COMPARTMENT_SCHEME", "CaseError", "ShipCase",
           "TankCase", "FluidCase", "DecayCase", "RunCase", "WavesCase", "SEA_NAME",
           "JONSWAP_MIN_COMPONENTS", "DEFAULT_DISCHARGE_COEFFICIENT", "DISCHARGE_PRESETS",
           "COMPARTMENT_MODELS", "RADIATION_MODELS", "LOADING_CONDITIONS", "FloodingCase",
           "CompartmentCase", "OpeningCase", "StationCase", "Case", "_toml_value", "_dekat_ship",
           "DEKAT_SHIP", "BUILTIN_SHIPS", "BREAKING_STEEPNESS", "breaking_period", "steepness",
           "own_mass_and_kg", "hull_of", "_inline_hull", "case_hull", "_number", "_require",
           "_validate", "_spaces", "_validate_no_overlap", "_validate_flooding", "_PLANE_FACES",
           "_COMPARTMENT_RANGE", "_validate_opening", "_table", "_hull_dimensions", "parse_case",
           "_zero_crossing_resolved", "_discharge_presets_resolved", "_array", "builtin_cases",
           "load_case", "with_overrides"]
