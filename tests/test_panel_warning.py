"""The BEM's panel-resolution warning: it names the case key (``ship.panels``) and its value,
comes once per run whatever the number of stations and frequencies, and the built-in cases do
not raise it about themselves. The bound is the BEM's own: the longest panel at most 1/8 of the
shortest wave solved for, lambda = 2 pi g / omega^2."""
import logging
import math

import pytest

from ship.constants import GRAVITY
from coupling.case import builtin_cases, load_case, parse_case
from coupling.run.build import excitation_periods, panel_warning, sea_of
from coupling.run.scenario import run_scenario

# A Wigley hull (21 distinct stations) with 16 panels a section in a 2 s regular beam wave
# (lambda = 6.2 m): the stations' longest panels are longer than 6.2 m / 8.
WIGLEY = """
name = "wigley-coarse"
[ship]
hull = "wigley"
mass_kg = 2.0e6
vcg_m = 3.0
roll_period_s = 8.0
radiation = "single-period"
panels = 16
[run]
duration_s = 0.4
time_step_s = 0.1
[waves]
kind = "regular"
height_m = 0.2
period_s = 2.0
"""


def _panel_records(caplog):
    return [r.getMessage() for r in caplog.records if "per wavelength" in r.getMessage()]


def test_a_coarse_run_warns_once_naming_the_case_key(caplog):
    case = parse_case(WIGLEY)
    with caplog.at_level(logging.WARNING):
        run_scenario(case)
    messages = _panel_records(caplog)
    assert len(messages) == 1, messages
    assert messages[0].startswith("ship.panels = 16: ")
    assert "\n" not in messages[0]
    # the shortest wave named is the 2 s wave's, 2 pi g / omega^2 = g T^2 / (2 pi)
    wave = GRAVITY * 2.0 ** 2 / (2.0 * math.pi)
    assert f"({wave:.3g} m" in messages[0]


def test_the_warning_names_a_panel_count_that_resolves_the_waves():
    case = parse_case(WIGLEY)
    periods = excitation_periods(sea_of(case))
    needed = int(panel_warning(case, periods).split("give ship.panels = ")[1].split()[0])
    assert needed > 16
    resolved = parse_case(WIGLEY.replace("panels = 16", f"panels = {needed}"))
    assert panel_warning(resolved, periods) == ""


@pytest.mark.parametrize("name", builtin_cases())
def test_builtin_cases_resolve_their_own_waves(name):
    case = load_case(name)
    sea = sea_of(case)
    assert panel_warning(case, () if sea is None else excitation_periods(sea)) == ""
