"""A compartment's role decides what its water counts as in a damaged run's outcomes (water on
deck or in the hold), not its water model: a shallow-water hold is a hold.

Reference: roro-s1's intact lower hold, cut to the shell, holds the flooded hold's water at rest,
3,787.96 m3 (ship.seed_hulls.roro_damaged_position: the reference computed apart from the run);
as a swe1d cross-section it stays a box (6.180 m x 27.7 m x 22.7 m = 3,885.9 m3). No opening
reaches it, so over 1 s after the damage its water stays that (rtol 1e-9: the
volume is the compartment's own, moved only by rounding), whether it is quasi-static or swe1d;
the deck, dry before the damage, holds a few m3 at most.
"""
import numpy as np
import pytest

from ship import builtin_hull
from ship.seed_hulls import roro_damaged_position

from coupling.case import CaseError, is_deck, load_case, parse_case, with_overrides
from coupling.results.archive import read_archive
from coupling.run.scenario import run_scenario

# m3: the flooded hold's water (lost buoyancy, free trim) that roro-s1's intact hold holds; its
# fill depth is printed to 1 mm, so the hold holds it to 1e-4.
HOLD_VOLUME = roro_damaged_position(builtin_hull("vassalos-roro", flare=0.3)).flood_volume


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


@pytest.mark.slow
@pytest.mark.parametrize("hold_model", ["quasi-static", "swe1d"])
def test_a_shallow_water_hold_is_counted_as_hold_water(hold_model):
    result = run_scenario(_roro(hold_model, "hold"))
    outcomes = result.outcomes
    expected = HOLD_VOLUME if hold_model == "quasi-static" else 6.180 * 27.7 * 22.7
    assert outcomes["hold_water_volume_final_m3"] == pytest.approx(expected, rel=1e-4)
    assert outcomes["deck_water_volume_max_m3"] < 50.0


def test_a_shallow_water_compartment_is_empty_space():
    text = load_case("roro-s1").to_toml().replace("permeability = 1.0", "permeability = 0.9", 1)
    with pytest.raises(CaseError, match=r"compartments\[0\]\.permeability = 0\.9: must be 1 for "
                                        r"a swe2d compartment"):
        parse_case(text)


@pytest.mark.slow          # the Ro-Ro hull's BEM table, about 30 s of a fresh session
def test_the_level_inside_an_opening_is_the_deck_above_the_sea_when_dry(tmp_path):
    """opening_inside_level: at rest, roro-s1's damage opens onto a dry deck whose lowest point
    stands at its floor height less the loaded draft above the calm waterline. Without the hold
    water (no trim) that holds to rounding (atol 1e-9 m). With it, the hold trims the ship 0.50
    deg by the stern at the start and the deck over the opening's footprint lies 0.32 mm lower
    (measured): within 1 mm. That is the seed's damaged freeboard, 0.70 m, within 5 mm: the
    coupled ship trims about amidships, the free-trim flooded ship of the deck's placement about
    its damaged waterplane's centre of flotation (3.6 mm lower at the damage, measured). For a
    quasi-static second side it is that compartment's plane, compartment_level itself
    (box-flooding's door into the store: the same numbers)."""
    text = load_case("roro-s1").to_toml()
    deck = load_case("roro-s1").compartments[0].floor_above_keel_m
    for hold_fill, tolerance in (("6.18", 1e-3), ("0.0", 1e-9)):
        changed = text.replace("fill_depth_m = 6.18\n", f"fill_depth_m = {hold_fill}\n")
        assert changed != text or hold_fill == "6.18"
        case = with_overrides(parse_case(changed), ship__radiation="single-period",
                              run__duration_s=1.0)
        run_scenario(case, output=tmp_path / "r.h5")
        data = read_archive(tmp_path / "r.h5")
        freeboard = deck - data["attributes"]["loaded_draft_m"]
        inside = data["variables"]["opening_inside_level"]["values"][0, 0]
        assert inside == pytest.approx(freeboard, abs=tolerance), hold_fill
        if hold_fill != "0.0":
            assert inside == pytest.approx(0.70, abs=5e-3)
    assert freeboard == pytest.approx(deck - 5.625, abs=1e-9)     # the empty-hold ship floats high
    box = with_overrides(load_case("box-flooding"), run__duration_s=5.0)
    run_scenario(box, output=tmp_path / "b.h5")
    v = read_archive(tmp_path / "b.h5")["variables"]
    door = [str(n) for n in v["opening"]["values"]].index("door")
    np.testing.assert_array_equal(v["opening_inside_level"]["values"][:, door],
                                  v["compartment_level"]["values"][:, 1])
