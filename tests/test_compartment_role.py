"""A compartment's role decides what its water counts as in a damaged run's outcomes (water on
deck or in the hold), not its water model: a shallow-water hold is a hold.

Reference: roro-s1's intact lower hold holds 6.270 m x 27.7 m x 22.7 m = 3,942.5 m3 at rest and
no opening reaches it, so over 1 s after the damage its water stays that (rtol 1e-9: the
volume is the compartment's own, moved only by rounding), whether it is quasi-static or swe1d;
the deck, dry before the damage, holds a few m3 at most.
"""
import numpy as np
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


def test_the_level_inside_an_opening_is_the_deck_above_the_sea_when_dry(tmp_path):
    """opening_inside_level: at rest, roro-s1's damage opens onto a dry deck whose lowest point
    stands at its floor height less the loaded draft above the calm waterline. Without the hold
    water (no trim) that holds to rounding (atol 1e-9 m). With it, the hold trims the ship 0.66
    deg bow down at the start and the deck over the opening's footprint lies 0.40 mm lower
    (measured): the seed's damaged freeboard, 0.70 m, to 1 mm. For a quasi-static second side
    it is that compartment's plane, compartment_level itself (box-flooding's door into the
    store: the same numbers)."""
    from coupling.results.archive import read_archive
    text = load_case("roro-s1").to_toml()
    for hold_fill, tolerance in (("6.27", 1e-3), ("0.0", 1e-9)):
        changed = text.replace("fill_depth_m = 6.27\n", f"fill_depth_m = {hold_fill}\n")
        case = with_overrides(parse_case(changed), ship__radiation="single-period",
                              run__duration_s=1.0)
        run_scenario(case, output=tmp_path / "r.h5")
        data = read_archive(tmp_path / "r.h5")
        freeboard = 8.170 - data["attributes"]["loaded_draft_m"]
        inside = data["variables"]["opening_inside_level"]["values"][0, 0]
        assert inside == pytest.approx(freeboard, abs=tolerance), hold_fill
    assert freeboard == pytest.approx(2.545, abs=1e-9)          # the empty-hold ship floats high
    box = with_overrides(load_case("box-flooding"), run__duration_s=5.0)
    run_scenario(box, output=tmp_path / "b.h5")
    v = read_archive(tmp_path / "b.h5")["variables"]
    door = [str(n) for n in v["opening"]["values"]].index("door")
    np.testing.assert_array_equal(v["opening_inside_level"]["values"][:, door],
                                  v["compartment_level"]["values"][:, 1])
