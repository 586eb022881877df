"""The decay and scenario runs, under their former name: they live in ``coupling.run.scenario``;
this module re-exports them for existing users."""
from coupling.run.scenario import (GRAVITY, RHO_SEA, EXTRA_VARIABLES, LONGITUDINAL_VARIABLES,
                                   WAVE_VARIABLES, STATISTICS_ATTRIBUTES, SNAPSHOT_VARIABLES,
                                   FLOODING_VARIABLES, FLOODING_LABELS, COMPARTMENT_SNAPSHOTS,
                                   Prepared, ship_description, tanks_of, initial_flood_mass,
                                   flooding_of, trim_stiffness, CACHE_VARIABLE, bem_cache_dir,
                                   prepare, fluids_for, sea_of, excitation_periods, RunResult,
                                   _snapshot_layout, _open_archive, _swe_compartments,
                                   _compartment_snapshot_layout, _flooding_record, _run,
                                   damage_time, outcome_attributes, water_dissipation,
                                   energy_budget, WATER_ENERGY, energy_attributes,
                                   irregular_statistics, irregular_attributes, _run_fixed,
                                   run_decay, EQUIVALENT_DAMPING_AMPLITUDE_DEG, _decay_analysis,
                                   run_scenario, amplitude_after_cycles)

__all__ = ["GRAVITY", "RHO_SEA", "EXTRA_VARIABLES", "LONGITUDINAL_VARIABLES", "WAVE_VARIABLES",
           "STATISTICS_ATTRIBUTES", "SNAPSHOT_VARIABLES", "FLOODING_VARIABLES", "FLOODING_LABELS",
           "COMPARTMENT_SNAPSHOTS", "Prepared", "ship_description", "tanks_of",
           "initial_flood_mass", "flooding_of", "trim_stiffness", "CACHE_VARIABLE",
           "bem_cache_dir", "prepare", "fluids_for", "sea_of", "excitation_periods", "RunResult",
           "_snapshot_layout", "_open_archive", "_swe_compartments",
           "_compartment_snapshot_layout", "_flooding_record", "_run", "damage_time",
           "outcome_attributes", "water_dissipation", "energy_budget", "WATER_ENERGY",
           "energy_attributes", "irregular_statistics", "irregular_attributes", "_run_fixed",
           "run_decay", "EQUIVALENT_DAMPING_AMPLITUDE_DEG", "_decay_analysis", "run_scenario",
           "amplitude_after_cycles"]
