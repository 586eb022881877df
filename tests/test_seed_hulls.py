"""The seed ships' equivalent hulls (ship.seed_hulls) and strip theory over stations
(ship.strip_stations).

References: the published particulars (de Kat 1996: Lpp 310.2 m, B 47.2 m, T 16 m, Delta
202,600 t, KG 10 m, GM 9.50 m, Cb about 0.84; Vassalos & Letizia's numerical Ro-Ro: Lpp
126.1 m, B 22.7 m, T 5.625 m, Delta 8,807 t, KM 11.62 m, Cb 0.53), which the forms are solved
to meet; for the strips, the prismatic hull's own single-section coefficients times its length.
"""
import math

import numpy as np
import pytest

from ship import PrismaticHull, builtin_hull
from ship.radiation import section_hydrodynamics
from ship.seed_hulls import (DEKAT_PUBLISHED, RORO_LOWER_HOLD, RORO_PUBLISHED,
                             design_hydrostatics, dekat_assumptions, dekat_tanker_form,
                             form_offsets, roro_damaged_waterline, roro_vehicle_deck,
                             vassalos_roro_form)
from ship.strip_stations import strip_coefficients, waterline_breadth

RHO = 1025.0


def test_the_tanker_meets_its_published_particulars():
    """Volume 202,600 t / 1.025 t/m3 and KM = KG + GM = 19.50 m to 1e-9 (the solve's
    tolerance); Cb 0.8437 (published 'about 0.84', to 0.005)."""
    form = dekat_tanker_form()
    volume, kb, bm, waterplane = design_hydrostatics(*form_offsets(form), form.draft)
    p = DEKAT_PUBLISHED
    assert volume == pytest.approx(p["displacement"] / RHO, rel=1e-9)
    assert kb + bm == pytest.approx(p["kg"] + p["gm"], rel=1e-9)
    assert volume / (p["length"] * p["breadth"] * p["draft"]) == pytest.approx(0.84, abs=0.005)
    # the de Kat compartment (82.5 m amidships) lies in the parallel middle body
    assert form.parallel_fraction * p["length"] >= 82.5
    assert any("GM 9.50 m" in line for line in dekat_assumptions(form))


def test_the_roro_meets_its_published_particulars():
    """Volume 8,807 t / 1.025 t/m3 and KM 11.62 m to 1e-9; Cb 0.53 to 0.005 (the published
    value has two digits)."""
    form = vassalos_roro_form()
    volume, kb, bm, waterplane = design_hydrostatics(*form_offsets(form), form.draft)
    p = RORO_PUBLISHED
    assert volume == pytest.approx(p["displacement"] / RHO, rel=1e-9)
    assert kb + bm == pytest.approx(p["km"], rel=1e-9)
    assert volume / (p["length"] * p["breadth"] * p["draft"]) == pytest.approx(0.53, abs=0.005)
    # a box of the same breadth and draft could not: KM = T/2 + B^2/(12 T) = 10.45 m
    box_km = p["draft"] / 2 + p["breadth"] ** 2 / (12.0 * p["draft"])
    assert box_km == pytest.approx(10.45, abs=0.005) and kb + bm > box_km + 1.0


def test_the_roro_vehicle_deck_lies_the_damaged_freeboard_above_the_flooded_waterline():
    """Lost buoyancy (the seed: 0.7 m damaged freeboard, ~4,000 t in the hold): at the damaged
    waterline the hull's volume less the hold box's equals the intact volume to 1e-9 (brentq
    to 1e-12 m); the hold then holds 4,041 t, the seed's "about 4,000 t" within 2 %; the deck
    is 0.7 m above it and the hull's assumptions say so."""
    hull = builtin_hull("vassalos-roro")
    p, hold = RORO_PUBLISHED, RORO_LOWER_HOLD
    waterline = roro_damaged_waterline(hull)
    area = (hold["x_max"] - hold["x_min"]) * p["breadth"]
    hold_volume = area * (waterline - hold["floor"])
    assert hull.hydrostatics(waterline).volume - hold_volume == pytest.approx(
        p["displacement"] / RHO, rel=1e-9)
    assert RHO * hold_volume == pytest.approx(4.0e6, rel=0.02)
    assert roro_vehicle_deck(hull) == pytest.approx(waterline + 0.7, abs=1e-12)
    assert 8.16 < roro_vehicle_deck(hull) < 8.18
    assert any(f"vehicle deck {roro_vehicle_deck(hull):.3f} m" in line
               for line in hull.assumptions)


def test_sections_are_counter_clockwise_polygons_with_the_waterline_breadth():
    """Every station's polygon encloses a positive area (shoelace) and is the form's
    half-breadth b(x) wide at the waterline (exact: the side is wall-sided there)."""
    form = vassalos_roro_form()
    x, sections = form_offsets(form)
    for section in sections:
        y, z = section[:, 0], section[:, 1]
        assert 0.5 * np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z) > 0.0
    middle = sections[len(sections) // 2]
    assert waterline_breadth(middle, form.draft) == pytest.approx(form.breadth, rel=1e-12)


def test_strips_of_a_prism_are_its_section_times_its_length():
    """Two identical stations L apart: the trapezoid gives L times the section's coefficients
    exactly (rel 1e-12, rounding)."""
    hull = PrismaticHull.box(100.0, 20.0, 12.0, bilge_radius=2.0)
    omega = np.array([0.5, 0.8])
    strips = strip_coefficients([-50.0, 50.0], [hull.section, hull.section], 6.0, omega, 5.0,
                                panels=32)
    section = section_hydrodynamics(hull.section, 6.0, omega, 5.0, panels=32)
    np.testing.assert_allclose(strips.added_mass, 100.0 * section.added_mass, rtol=1e-12,
                               atol=1e-9 * np.abs(section.added_mass).max() * 100.0)
    np.testing.assert_allclose(strips.damping, 100.0 * section.damping, rtol=1e-12,
                               atol=1e-9 * np.abs(section.damping).max() * 100.0)
    np.testing.assert_allclose(strips.excitation, 100.0 * section.excitation, rtol=1e-12,
                               atol=1e-9 * np.abs(section.excitation).max() * 100.0)


def test_tanker_strips_converge_with_the_station_spacing():
    """Strip theory over the tanker form's 41 stations against every other one (21): the
    trapezoidal sums of sway, heave and roll added mass and damping at 10 s agree within 1 %
    (measured 0.3-0.6 %: the sum converges with the spacing)."""
    form = dekat_tanker_form()
    x, sections = form_offsets(form)
    omega = np.array([2.0 * math.pi / 10.0])
    fine = strip_coefficients(x, sections, form.draft, omega, 10.0, panels=32)
    coarse = strip_coefficients(x[::2], sections[::2], form.draft, omega, 10.0, panels=32)
    for name in ("added_mass", "damping"):
        np.testing.assert_allclose(np.diag(getattr(coarse, name)[0]),
                                   np.diag(getattr(fine, name)[0]), rtol=0.01)


@pytest.mark.parametrize("name", ["dekat-tanker", "vassalos-roro"])
def test_builtin_seed_hulls_float_at_their_published_condition(name):
    """ship.builtin_hull: at the published displacement the hull floats at the published draft
    (rel 1e-9, the form's solve) upright and at even keel (LCG at the LCB: trim < 1e-12 rad);
    the tanker's GM at KG 10 m is 9.50 m, the Ro-Ro's KM 11.62 m (rel 1e-9); the free-trim GZ
    rises from 0 with slope GM: GZ(0.1 deg) / sin(0.1 deg) within 0.1 % of GM (measured:
    tanker 2e-6; Ro-Ro -7.5e-4, approaching GM linearly in the angle, -0.67 % at 1 deg, as
    its fine end sections narrow right below the waterline)."""
    from ship import builtin_hull
    from ship.seed_hulls import DESIGN_CONDITIONS
    hull = builtin_hull(name)
    draft, displacement, kg = DESIGN_CONDITIONS[name]
    assert hull.draft(displacement, RHO) == pytest.approx(draft, rel=1e-9)
    hydrostatics = hull.hydrostatics(draft)
    expected_km = 19.5 if name == "dekat-tanker" else 11.62
    assert hydrostatics.km == pytest.approx(expected_km, rel=1e-9)
    _, trim = hull.equilibrium(displacement, kg, rho=RHO)
    assert abs(trim) < 1e-12
    gm = hydrostatics.km - kg
    gz = hull.gz(math.radians(0.1), displacement, kg, rho=RHO)
    assert gz / math.sin(math.radians(0.1)) == pytest.approx(gm, rel=1e-3)
    assert hull.assumptions and "lines not published" in hull.assumptions[0]
