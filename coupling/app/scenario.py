"""The decay and scenario runs, under their former name: they live in ``coupling.run`` (build,
record, analysis, scenario); this module re-exports them for existing users."""
from coupling.run.build import (GRAVITY, RHO_SEA, Prepared, ship_description, tanks_of,
                                initial_flood_mass, flooding_of, trim_stiffness, CACHE_VARIABLE,
                                bem_cache_dir, prepare, fluids_for, sea_of, excitation_periods)
from coupling.run.record import (EXTRA_VARIABLES, LONGITUDINAL_VARIABLES, WAVE_VARIABLES,
                                 STATISTICS_ATTRIBUTES, SNAPSHOT_VARIABLES, FLOODING_VARIABLES,
                                 FLOODING_LABELS, COMPARTMENT_SNAPSHOTS, _snapshot_layout,
                                 _open_archive, _swe_compartments, _compartment_snapshot_layout,
                                 _flooding_record)
from coupling.run.analysis import (outcome_attributes, water_dissipation, energy_budget,
                                   WATER_ENERGY, energy_attributes, irregular_statistics,
                                   irregular_attributes, EQUIVALENT_DAMPING_AMPLITUDE_DEG,
                                   _decay_analysis, amplitude_after_cycles)
from coupling.run.scenario import RunResult, _run, damage_time, _run_fixed, run_decay, run_scenario

__all__ = ["GRAVITY", "RHO_SEA", "Prepared", "ship_description", "tanks_of", "initial_flood_mass",
           "flooding_of", "trim_stiffness", "CACHE_VARIABLE", "bem_cache_dir", "prepare",
           "fluids_for", "sea_of", "excitation_periods", "EXTRA_VARIABLES",
           "LONGITUDINAL_VARIABLES", "WAVE_VARIABLES", "STATISTICS_ATTRIBUTES",
           "SNAPSHOT_VARIABLES", "FLOODING_VARIABLES", "FLOODING_LABELS", "COMPARTMENT_SNAPSHOTS",
           "_snapshot_layout", "_open_archive", "_swe_compartments",
           "_compartment_snapshot_layout", "_flooding_record", "outcome_attributes",
           "water_dissipation", "energy_budget", "WATER_ENERGY", "energy_attributes",
           "irregular_statistics", "irregular_attributes", "EQUIVALENT_DAMPING_AMPLITUDE_DEG",
           "_decay_analysis", "amplitude_after_cycles", "RunResult", "_run", "damage_time",
           "_run_fixed", "run_decay", "run_scenario"]
