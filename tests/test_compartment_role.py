"""A compartment's role decides what its water counts as in a damaged run's outcomes (water on
deck or in the hold), not its water model: a shallow-water hold is a hold.

Reference: roro-s1's intact lower hold holds 6.270 m x 27.7 m x 22.7 m = 3,942.5 m3 at rest and
no opening reaches it, so over 1 s after the damage its water stays that (rtol 1e-9: the
volume is the compartment's own, moved only by rounding), whether it is quasi-static or swe1d;
the deck, dry before the damage, holds a few m3 at most.
"""
import pytest

from coupling.case import CaseError, is_deck, load_case, parse_case, with_overrides
from coupling.run.scenario import run_scenario

HOLD_VOLUME = 6.270 * 27.7 * 22.7      # m3


def _roro(hold_model, hold_role):
    text = load_case("roro-s1").to_toml()
    block = text[text.index('name = "lower hold"'):]
    block = block[:block.index("[[")] if "[[" in block else block
    changed = block.replace('role = "hold"', f'role = "{hold_role}"').replace(
        'model = "quasi-static"', f'model = "{hold_model}"')
    assert changed != block or hold_model == "quasi-static"
    return with_overrides(parse_case(text.replace(block, changed)),
                          ship__radiation="single-period", run__duration_s=21.0)


def test_the_role_or_else_the_model_makes_a_deck():
    case = load_case("roro-s1")
    deck, hold = case.compartments
    assert is_deck(deck) and not is_deck(hold)
    assert is_deck(with_overrides(case).compartments[0])
    shallow_hold = _roro("swe1d", "hold").compartments[1]
    assert shallow_hold.model == "swe1d" and not is_deck(shallow_hold)
    unnamed = _roro("swe1d", "").compartments[1]
    assert is_deck(unnamed)                 # left out: shallow water is a deck
    with pytest.raises(CaseError, match=r"compartments\[1\]\.role = 'bilge': must be"):
        _roro("quasi-static", "bilge")


@pytest.mark.parametrize("hold_model", ["quasi-static", "swe1d"])
def test_a_shallow_water_hold_is_counted_as_hold_water(hold_model):
    result = run_scenario(_roro(hold_model, "hold"))
    outcomes = result.outcomes
    assert outcomes["hold_water_volume_final_m3"] == pytest.approx(HOLD_VOLUME, rel=1e-9)
    assert outcomes["deck_water_volume_max_m3"] < 50.0


def test_a_shallow_water_compartment_is_empty_space():
    text = load_case("roro-s1").to_toml().replace("permeability = 1.0", "permeability = 0.9", 1)
    with pytest.raises(CaseError, match=r"compartments\[0\]\.permeability = 0\.9: must be 1 for "
                                        r"a swe2d compartment"):
        parse_case(text)
