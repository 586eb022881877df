"""RAO points, under their former name: they live in ``coupling.run.rao``; this module
re-exports them for existing users."""
from coupling.run.rao import (RAO_EXTRA_VARIABLES, SWEEP_VARIABLES, rao_point, _rao_point,
                              _drop_first, rao_point_function, LINEAR_ROLL_VARIABLES,
                              linear_roll_point)

__all__ = ["RAO_EXTRA_VARIABLES", "SWEEP_VARIABLES", "rao_point", "_rao_point", "_drop_first",
           "rao_point_function", "LINEAR_ROLL_VARIABLES", "linear_roll_point"]
