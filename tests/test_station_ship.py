"""The ship model on a hull from offsets, and the case keys ship.hull and ship.radiation.

References: a prism is the one-station special case, so the ship model and strip theory on
``PrismaticHull.as_stations()`` must give the prism's own numbers (to rounding: the same
sections, summed with the trapezoid's two end weights L/2); the built-in tanker's published
particulars (Lpp 310.2 m, B 47.2 m, D 26.07 m).
"""
import math

import numpy as np
import pytest

from conftest import DEKAT_4M_CASE
from coupling.results.archive import read_archive
from coupling.case import CaseError, parse_case
from coupling.app.cli import main
from coupling.run.build import prepare
from ship import PrismaticHull
from ship.dynamics import ShipModel
from ship.strip import strip_theory_ship

PRISM = PrismaticHull.box(100.0, 20.0, 12.0, bilge_radius=2.0)


def test_ship_model_on_stations_equals_the_prism():
    """Hydrostatic loads and potential energy at heave and roll up to 1 rad: rel 1e-12 of the
    buoyancy (the sums differ in rounding only)."""
    added, damping = np.diag([1e6, 1e6, 1e8]), np.zeros((3, 3))
    prism = ShipModel(PRISM, 1.0e7, 6.0, 4e8, added, damping)
    stations = ShipModel(PRISM.as_stations(), 1.0e7, 6.0, 4e8, added, damping)
    assert stations.draft == pytest.approx(prism.draft, rel=1e-13)
    scale = prism.mass * prism.g
    for heave, roll in ((0.1, 0.2), (-0.3, 0.5), (0.0, 1.0), (0.4, -0.7)):
        np.testing.assert_allclose(stations.hydrostatic_loads(heave, roll),
                                   prism.hydrostatic_loads(heave, roll), rtol=0,
                                   atol=1e-12 * scale * 10.0)
        assert stations.potential_energy(heave, roll) == pytest.approx(
            prism.potential_energy(heave, roll), rel=1e-12)
    assert stations.vanishing_angle == pytest.approx(prism.vanishing_angle, rel=1e-12)


def test_strip_theory_on_stations_equals_the_prism():
    """Added mass, damping, excitation and the sized roll inertia: rel 1e-10 (the BEM of the
    same section, times L either way)."""
    prism = strip_theory_ship(PRISM, 1.0e7, 6.0, 8.0, 9.0, 0.01, panels=32)
    stations = strip_theory_ship(PRISM.as_stations(), 1.0e7, 6.0, 8.0, 9.0, 0.01, panels=32)
    for name in ("added_mass", "damping"):
        np.testing.assert_allclose(getattr(stations.model, name), getattr(prism.model, name),
                                   rtol=1e-10, atol=1e-10 * np.abs(getattr(prism.model,
                                                                           name)).max())
    assert stations.model.roll_inertia == pytest.approx(prism.model.roll_inertia, rel=1e-10)
    np.testing.assert_allclose(stations.coefficient_excitation, prism.coefficient_excitation,
                               rtol=1e-10)


def case_text(extra):
    return DEKAT_4M_CASE.replace('builtin = "dekat-tanker"', 'builtin = "dekat-tanker"\n' + extra)


def test_a_case_on_the_builtin_tanker_hull(tmp_path, capsys):
    case = parse_case(case_text('hull = "dekat-tanker"'))
    assert (case.ship.length_m, case.ship.breadth_m, case.ship.depth_m) == \
        pytest.approx((310.2, 47.2, 26.07), rel=1e-12)
    assert parse_case(case.to_toml()) == case
    prepared = prepare(case)
    assert prepared.strip.model.upright["GM"] > 9.0       # with 4 m of water: 16.4 m draft
    path = tmp_path / "tanker.toml"
    path.write_text(case.to_toml())
    output = tmp_path / "d.h5"
    assert main(["decay", str(path), "--duration", "20", "-o", str(output)]) == 0
    model = read_archive(output)["attributes"]["ship_model"]
    assert "lines not published" in model and "strip theory over the 41 stations" in model


@pytest.mark.parametrize("extra, field", [
    ('hull = "titanic"', "ship.hull = 'titanic': builtin hull = 'titanic': unknown"),
    ('hull = "dekat-tanker"\nlength_m = 200.0', "ship.length_m = 200.0: the hull 'dekat-tanker' "
                                                "has 310.2 m"),
    ('hull = "missing.csv"', "ship.hull = 'missing.csv'"),
    ('radiation = "magic"', "ship.radiation = 'magic': must be one of single-period, memory"),
])
def test_bad_hull_and_radiation_keys_are_one_line(extra, field):
    with pytest.raises(CaseError) as error:
        parse_case(case_text(extra))
    assert field in str(error.value) and "\n" not in str(error.value)


def test_radiation_memory_from_the_case_and_calibration_check_of_its_10_s_period():
    """ship.radiation = "memory" builds the Cummins model (A_inf and retardation functions) on
    the built-in tanker hull. Calibration check, not a prediction: the roll inertia is sized
    for the case's 10 s on the single-period coefficients at that period, and the memory
    model's damped period (A, B back-transformed at its own frequency) keeps it: measured
    10.00097 s (9.7e-5); rel 5e-4, 5x that, and above the ~1e-4 a back-transformed roll added
    inertia 5e-4 off the BEM's gives (tests/test_memory.py: 1.9e-4 of period per 1e-3 of added
    mass). Catches the case key not reaching the model (no memory), or a memory model whose
    period is taken at A_inf or without its radiation damping (1-1.3 % off on the de Kat
    box)."""
    text = DEKAT_4M_CASE.replace('builtin = "dekat-tanker"',
                                 'builtin = "dekat-tanker"\nradiation = "memory"')
    text = text[:text.index("[[tanks]]")]
    prepared = prepare(parse_case(text))
    model = prepared.strip.model
    assert prepared.strip.radiation == "memory" and model.memory is not None
    assert model.damped_roll_period() == pytest.approx(10.0, rel=5e-4)
    assert math.isfinite(model.roll_inertia)


def inline_case(hull_lines):
    """A ship on the 40 x 12 x 5 m barge (KG 3 m, 984 t, roll period 6 s) with ``hull_lines``."""
    return ("[ship]\nmass_kg = 984000.0\nvcg_m = 3.0\nroll_period_s = 6.0\n"
            "radiation = \"single-period\"\npanels = 16\n" + hull_lines)


def test_a_hull_given_inline_is_the_offsets_file(tmp_path):
    """[[ship.stations]] in the case builds the same hull as the offsets file with the same
    stations (exact: the same numbers), fills length, breadth and depth from it, and survives
    the resolved case's round trip through TOML."""
    from ship import builtin_hull
    from ship.offsets import write_offsets
    path = tmp_path / "barge.toml"
    write_offsets(builtin_hull("box-barge"), path)
    body = path.read_text().split("[[stations]]", 1)[1]
    inline = parse_case(inline_case("[[ship.stations]]" + body.replace("[[stations]]",
                                                                      "[[ship.stations]]")))
    by_file = parse_case(inline_case(f'hull = "{path}"\n'))
    assert len(inline.hull_stations) == len(builtin_hull("box-barge").stations)
    assert (inline.ship.length_m, inline.ship.breadth_m, inline.ship.depth_m) == \
        (by_file.ship.length_m, by_file.ship.breadth_m, by_file.ship.depth_m) == (40.0, 12.0, 5.0)
    assert parse_case(inline.to_toml()) == inline
    a, b = prepare(inline).strip.model, prepare(by_file).strip.model
    assert a.draft == b.draft and a.roll_inertia == b.roll_inertia
    assert np.array_equal(a.added_mass, b.added_mass)


@pytest.mark.parametrize("station, field", [
    ("x_m = 0.0\ny_m = [0.0, 6.0]\nz_m = [0.0, 0.0]", "ship: stations[0]"),
    ("x_m = 0.0\ny_m = [0.0, 6.0, 6.0]\nz_m = [0.0, 0.0, 5.0]\ncolour = 1",
     "ship: stations[0]: unknown key 'colour'"),
    ("x_m = 0.0\ny_m = [0.0, 6.0, 6.0]", "ship: stations[0].z_m missing"),
])
def test_bad_inline_stations_are_one_line(station, field):
    with pytest.raises(CaseError) as error:
        parse_case(inline_case("[[ship.stations]]\n" + station + "\n"))
    assert field in str(error.value) and "\n" not in str(error.value)


def test_inline_stations_and_a_hull_name_together_are_refused():
    with pytest.raises(CaseError, match="either inline"):
        parse_case(inline_case('hull = "box-barge"\n[[ship.stations]]\nx_m = 0.0\n'
                               'y_m = [0.0, 6.0, 6.0]\nz_m = [0.0, 0.0, 5.0]\n'))
