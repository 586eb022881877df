"""The loading-condition key ship.loading: whether ship.mass_kg and ship.vcg_m are the ship
without its tank water ("water-added", the default) or the loaded ship with the water counted
as solid ("water-included").

References: mass and moment balance (the ship's own mass and KG plus the water's, at the
centroid of its upright volume, give back the case's displacement and KG: exact but for
rounding, rel 1e-12); the hull's hydrostatics (the loaded ship floats at the draft the hull
gives for its whole displacement, hull.draft, to the solver's tolerance, rel 1e-12).
"""
import pytest

from conftest import DEKAT_4M_CASE
from coupling.case import CaseError, own_mass_and_kg, parse_case
from coupling.run.build import prepare

SINGLE = DEKAT_4M_CASE.replace('builtin = "dekat-tanker"',
                               'builtin = "dekat-tanker"\nradiation = "single-period"')


def case(loading=None, text=SINGLE):
    if loading is None:
        return parse_case(text)
    return parse_case(text.replace('builtin = "dekat-tanker"',
                                   f'builtin = "dekat-tanker"\nloading = "{loading}"'))


def test_water_added_is_the_default_and_leaves_the_ship_as_given():
    added = case()
    assert added.ship.loading == "water-added"
    assert own_mass_and_kg(added) == (added.ship.mass_kg, added.ship.vcg_m)


def test_water_included_takes_the_solid_water_out_of_the_displacement_and_kg():
    included = case("water-included")
    tank = included.tanks[0]
    water = tank.density_kg_m3 * tank.breadth_m * tank.length_m * tank.fill_depth_m
    height = tank.floor_above_keel_m + 0.5 * tank.fill_depth_m
    mass, kg = own_mass_and_kg(included)
    assert mass + water == pytest.approx(included.ship.mass_kg, rel=1e-12)
    assert (mass * kg + water * height) / (mass + water) == pytest.approx(included.ship.vcg_m,
                                                                          rel=1e-12)
    assert kg > included.ship.vcg_m            # the water sits low (5.2 to 9.2 m above the keel)


def test_the_key_round_trips_and_changes_the_loaded_draft_as_the_hydrostatics_say():
    added, included = case(), case("water-included")
    assert parse_case(included.to_toml()) == included
    assert 'loading = "water-included"' in included.to_toml()
    hull = prepare(added).strip.model.hull
    tank = added.tanks[0]
    water = tank.density_kg_m3 * tank.breadth_m * tank.length_m * tank.fill_depth_m
    model_added, model_included = prepare(added).strip.model, prepare(included).strip.model
    assert model_added.draft == pytest.approx(hull.draft(added.ship.mass_kg + water), rel=1e-12)
    # Included: ship plus water displace the published 202,600 t, at the published 16.00 m.
    assert model_included.draft == pytest.approx(hull.draft(added.ship.mass_kg), rel=1e-12)
    assert model_included.draft == pytest.approx(16.0, abs=5e-4)
    assert model_included.mass == pytest.approx(added.ship.mass_kg - water, rel=1e-12)


def test_a_bad_loading_is_one_line():
    with pytest.raises(CaseError) as error:
        case("water-maybe")
    message = str(error.value)
    assert "ship.loading = 'water-maybe'" in message and "water-added, water-included" in message
    assert "\n" not in message


def test_more_water_than_displacement_is_refused():
    text = SINGLE.replace('builtin = "dekat-tanker"',
                          'builtin = "dekat-tanker"\nloading = "water-included"\nmass_kg = 1e6')
    with pytest.raises(CaseError, match="must exceed the tank water"):
        parse_case(text)
