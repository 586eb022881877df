"""The sweep engine, under its former name: it lives in ``coupling.run.sweep``; this module
re-exports it for existing users."""
from coupling.run.sweep import (THREAD_VARIABLES, SweepError, SweepLayout, _key, _period_points,
                                _period_fields, _period_key, PERIOD_LAYOUT, REALISATION_DIMENSION,
                                SURVIVAL_POINT_VARIABLES, _survival_points, _survival_fields,
                                _survival_key, SURVIVAL_LAYOUT, _previous_rows, _Executor,
                                _refinement, _points, run_sweep, _write_sorted)

__all__ = ["THREAD_VARIABLES", "SweepError", "SweepLayout", "_key", "_period_points",
           "_period_fields", "_period_key", "PERIOD_LAYOUT", "REALISATION_DIMENSION",
           "SURVIVAL_POINT_VARIABLES", "_survival_points", "_survival_fields", "_survival_key",
           "SURVIVAL_LAYOUT", "_previous_rows", "_Executor", "_refinement", "_points", "run_sweep",
           "_write_sorted"]
