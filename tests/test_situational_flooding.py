"""Situational flooding coefficients in a case (Vassalos & Letizia's K: 1.4 for pure inflow
onto a dry side, 0.8 with water on both sides of an opening facing the waves, 1.0 away from
them): the keys, the "vassalos-letizia" preset, its errors, and what it does to the Ro-Ro's
first inflow.

Reference for the run: while the vehicle deck is dry the damage passes only the sea's water, so
its flow with the preset is 1.4 / 0.8 = 1.75 times the flow with the plain "both-sides" value,
the ship's motion up to the damage being the same to the bit. The deck is taken quasi-static
here (its level the plane holding its volume over all its 1,700 m2): in the first coupling step
it rises by a fraction of a millimetre and drowns only that much of the 0.7 m head at the sill,
so the step's mean flow is 1.75 times to rtol 2e-3. (A shallow-water deck fills its wall cell
by a quarter of the head within that step, and the ratio is 1.47: the situational coefficient
acts on the water where it is.)
"""
import math

import numpy as np
import pytest

from coupling.app.cli import main
from coupling.case import load_case, parse_case, with_overrides
from coupling.results.archive import read_archive
from coupling.run.scenario import run_scenario

def _roro_text(preset, **changes):
    text = load_case("roro-s1").to_toml()
    old = "discharge_coefficient = 0.8\n"
    assert text.count(old) == 1
    text = text.replace(old, f'discharge_preset = "{preset}"\n' if preset else old)
    for old, new in changes.items():
        assert old in text
        text = text.replace(old, new)
    return text


def test_the_preset_gives_the_three_coefficients_by_the_side_the_waves_come_from():
    starboard = parse_case(_roro_text("vassalos-letizia")).openings[0]
    assert (starboard.discharge_coefficient, starboard.discharge_coefficient_inflow_dry,
            starboard.discharge_coefficient_outflow_dry) == (0.8, 1.4, 0.8)
    port = parse_case(_roro_text("vassalos-letizia",
                                 **{"center_y_m = -11.35": "center_y_m = 11.35"})).openings[0]
    assert (port.discharge_coefficient, port.discharge_coefficient_inflow_dry) == (1.0, 1.4)
    # the resolved case holds the numbers and round-trips
    again = parse_case(parse_case(_roro_text("vassalos-letizia")).to_toml()).openings[0]
    assert again.discharge_coefficient_inflow_dry == 1.4
    # left out, the one-side coefficients are the both-sides one (nan in the resolved case)
    plain = load_case("roro-s1").openings[0]
    assert math.isnan(plain.discharge_coefficient_inflow_dry)


@pytest.mark.parametrize("changes, message", [
    ({"discharge_coefficient = 0.8": "discharge_coefficient = 0.8\ndischarge_preset = "
                                     "\"vassalos-letizia\""},
     "give either discharge_preset or discharge_coefficient, not both"),
    ({'kind = "jonswap"': 'kind = "none"',
      "discharge_coefficient = 0.8": 'discharge_preset = "vassalos-letizia"'},
     "is for a side-shell opening to the sea in waves"),
    ({"discharge_coefficient_inflow_dry = nan": "discharge_coefficient_inflow_dry = 2.0"},
     "openings[0].discharge_coefficient_inflow_dry = 2: must lie in (0, 1.5]"),
    ({"discharge_coefficient_outflow_dry = nan": "discharge_coefficient_outflow_dry = -1.0"},
     "openings[0].discharge_coefficient_outflow_dry = -1: must lie in (0, 1.5]"),
])
def test_bad_situational_input_is_one_line_and_exit_code_2(changes, message, tmp_path, capsys):
    text = load_case("roro-s1").to_toml()
    for old, new in changes.items():
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert main(["run", str(path), "--duration", "21", "-o", str(tmp_path / "o.h5")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], lines


def test_the_first_inflow_onto_the_dry_deck_takes_the_inflow_coefficient(tmp_path):
    flows = {}
    for preset in ("both-sides", "vassalos-letizia"):
        text = _roro_text(preset, **{'model = "swe2d"': 'model = "quasi-static"'})
        # (the sea, ramped up from calm over three peak periods and taken at the moored ship's
        # calm position, first flows in over the record after the opening opens at 20 s)
        case = with_overrides(parse_case(text), ship__radiation="single-period",
                              run__duration_s=21.0)
        run_scenario(case, output=tmp_path / f"{preset}.h5")
        variables = read_archive(tmp_path / f"{preset}.h5")["variables"]
        time = np.asarray(variables["time"]["values"])
        flows[preset] = (time, np.asarray(variables["opening_flow"]["values"])[:, 0])
    time, plain = flows["both-sides"]
    _, situational = flows["vassalos-letizia"]
    # (the record at 20 s already holds flow: the last RK4 stage of the step ending there
    # sees the opening open)
    closed = time < 20.0 - 1e-9
    np.testing.assert_array_equal(situational[closed], plain[closed])
    assert np.all(plain[closed] == 0.0)
    inflow = np.flatnonzero(~closed & (plain > 0.0))
    assert inflow.size >= 2
    # the two runs are the same until the first inflow: the deck is dry over its first two
    # records in both (later the water each has let in makes the ships differ)
    for first in inflow[:2]:
        assert plain[first] > 0.0
        assert situational[first] / plain[first] == pytest.approx(1.4 / 0.8, rel=2e-3)
