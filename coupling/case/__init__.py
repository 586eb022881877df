"""Case files: TOML in, typed frozen dataclasses out, validated on load, unknown keys refused.

A case names the ship, its tanks and their water, the fluid model and the scenarios (a roll
decay, and the ``run`` scenario: waves or calm). Units are in the key names (``_m``, ``_s``,
``_deg``, ``_kg``). Built-in cases live in ``coupling/case/builtin/*.toml``; any other CASE
is a path.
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
    [run]                  # duration_s, time_step_s, record_every, snapshot_every_s (each
                           # section: at least 40 steps and 10 records per the shortest
                           # natural period, checks.shortest_natural_period)
    [waves]                # kind = "none" | "regular" | "jonswap", and their parameters (a
                           # JONSWAP sea: zero_crossing_period_s instead of peak_period_s);
                           # ramp_periods (the sea rises from calm over that many periods)
    [mooring]              # use = "waves" (default) | "always" | "never", sway_period_s,
                           # damping_ratio: the soft sway spring and damper at G
    [flooding]             # ship_motion = "free" | "fixed", sea_level_above_keel_m (fixed
                           # only), atmospheric_pressure_pa, substeps
    [[compartments]]       # zero or more boxes (name, x_min_m, x_max_m, y_min_m, y_max_m,
                           # floor_above_keel_m, ceiling_above_keel_m required; fill_depth_m,
                           # air_pipe, model = "quasi-static" | "swe1d" | "swe2d", cells,
                           # cells_x, jet_inflow, scheme = "conservative" (default) |
                           # "glimm" (swe1d and swe2d))
    [[openings]]           # zero or more (name, first, second, plane, center_y_m,
                           # center_z_above_keel_m required; shape and its sizes, center_x_m,
                           # side_angle_deg, discharge_coefficient or discharge_preset,
                           # opens_at_s)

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

Modules, lowest first: ``schema`` (the dataclasses, ``Case.to_toml``), ``ships`` (the built-in
ship keys), ``derived`` (own mass and KG, the hull, wave steepness, an opening's shape), ``checks`` (every rule, once),
``parse`` (TOML in, presets, ``load_case``, ``with_overrides``).
"""
from coupling.case.schema import (MAX_DECK_CELLS, TANK_SCHEME, COMPARTMENT_SCHEME, CaseError,
                                  ShipCase, TankCase, FluidCase, DecayCase, RunCase, WavesCase,
                                  MooringCase, MOORING_USES,
                                  SEA_NAME, JONSWAP_MIN_COMPONENTS, DEFAULT_DISCHARGE_COEFFICIENT,
                                  DISCHARGE_PRESETS, COMPARTMENT_MODELS, RADIATION_MODELS,
                                  LOADING_CONDITIONS, FloodingCase, CompartmentCase, OpeningCase,
                                  StationCase, Case)
from coupling.case.ships import DEKAT_SHIP, BUILTIN_SHIPS
from coupling.case.derived import (BREAKING_STEEPNESS, breaking_period, steepness, own_mass_and_kg,
                                   hull_of, case_hull, damage_heel_sign, damage_time, is_deck,
                                   opening_shape, water_models, models_tag, tank_fluid_model,
                                   fluid_option_error)
from coupling.case.parse import parse_case, builtin_cases, load_case, with_overrides

__all__ = ["fluid_option_error", "models_tag", "tank_fluid_model", "water_models",
           "breaking_period", "BREAKING_STEEPNESS", "builtin_cases", "BUILTIN_SHIPS", "Case",
           "case_hull", "CaseError", "COMPARTMENT_MODELS", "COMPARTMENT_SCHEME", "CompartmentCase",
           "damage_heel_sign", "damage_time", "DecayCase", "DEFAULT_DISCHARGE_COEFFICIENT",
           "DEKAT_SHIP", "DISCHARGE_PRESETS", "FloodingCase", "FluidCase", "hull_of", "is_deck",
           "JONSWAP_MIN_COMPONENTS", "load_case", "LOADING_CONDITIONS", "MAX_DECK_CELLS",
           "MooringCase", "MOORING_USES",
           "OpeningCase", "opening_shape", "own_mass_and_kg", "parse_case", "RADIATION_MODELS",
           "RunCase", "SEA_NAME", "ShipCase", "StationCase", "steepness", "TANK_SCHEME", "TankCase",
           "WavesCase", "with_overrides"]
