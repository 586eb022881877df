"""First-mode sloshing periods of a rectangular tank of breadth b filled to depth h: one
definition, used by the solvers' warnings, the fluid models, the validation suite and the tests.

* plain shallow water (no dispersion): T = 2 b / sqrt(g h);
* linear potential flow: omega^2 = (pi g / b) tanh(pi h / b), T = 2 pi / omega.

The shallow-water period is the shorter, by 2.5 % at h/b = 0.12 and by a quarter at h/b = 0.5.
"""
import math


def swe_first_mode_period(breadth, fill_depth, g):
    """First-mode sloshing period of plain shallow water, 2 b / sqrt(g h), s."""
    return 2.0 * breadth / math.sqrt(g * fill_depth)


def linear_first_mode_period(breadth, fill_depth, g):
    """First-mode period from linear theory, omega^2 = (pi g / b) tanh(pi h / b), s."""
    omega2 = math.pi * g / breadth * math.tanh(math.pi * fill_depth / breadth)
    return 2.0 * math.pi / math.sqrt(omega2)
