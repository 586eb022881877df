"""ship.free_trim: the GZ curve of a G that moves with heel and trim, by iterating the trim.

Reference: for a G that does not move, the iteration must reproduce the hull's own free-trim GZ
(``StationHull.gz``, which solves sinkage and trim together by Newton): rtol 1e-9, atol 1e-9 m
(both stop at round-off residuals; 1e-9 m of GZ is a millionth of a millimetre). For G moved
to port by t, GZ = Y_G - Y_B is t exactly at zero heel (the weight's lever), atol 1e-9 m.
"""
import numpy as np
import pytest

from ship.free_trim import free_trim_gz, free_trim_hull, slope_gm
from ship import PrismaticHull
from ship.offsets import wigley_hull

RHO = 1025.0


@pytest.fixture(scope="module")
def loaded():
    hull = wigley_hull()
    mass = 0.9 * hull.hydrostatics(6.25).volume * RHO
    return hull, mass, 4.0


def test_fixed_g_reproduces_the_hulls_own_free_trim_curve(loaded):
    hull, mass, kg = loaded
    lcg = hull.hydrostatics(hull.draft(mass, RHO)).lcb
    heels = np.radians([0.0, 10.0, 25.0, 40.0, 60.0])
    gz, trims, drafts = free_trim_gz(hull, mass, lambda heel, trim: (lcg, 0.0, kg), heels, RHO)
    expected = np.asarray(hull.gz(heels, mass, kg, lcg=lcg, rho=RHO))
    np.testing.assert_allclose(gz, expected, rtol=1e-9, atol=1e-9)
    assert np.all(drafts > 0.0) and np.all(np.isfinite(trims))


def test_a_g_off_the_centre_line_heels_the_lever_by_its_offset(loaded):
    hull, mass, kg = loaded
    lcg = hull.hydrostatics(hull.draft(mass, RHO)).lcb
    gz = free_trim_gz(hull, mass, lambda heel, trim: (lcg, 0.3, kg), np.array([0.0]), RHO)[0]
    np.testing.assert_allclose(gz, [0.3], atol=1e-9)


def test_slope_gm_is_km_minus_kg_for_a_fixed_g():
    """GM by the slope of GZ against KM - KG from the upright hydrostatics. The two are
    different quadratures of the section polygons (heeled clipped areas against the upright
    waterline's chords), which differ by O(spacing^2): 3.9e-5 m at 64 points a section, 5.8e-6 m
    at 256; atol 2e-5 m at 256 points (1.7e-5 of GM)."""
    hull = wigley_hull(points=256)
    mass, kg = 0.9 * hull.hydrostatics(6.25).volume * RHO, 4.0
    draft = hull.draft(mass, RHO)
    lcg = hull.hydrostatics(draft).lcb
    gm, removed = slope_gm(hull, mass, lambda heel, trim: (lcg, 0.0, kg), RHO)
    assert gm == pytest.approx(hull.hydrostatics(draft).km - kg, abs=2e-5)
    assert 0.0 <= removed < 1e-3


def test_a_prism_becomes_two_stations_and_a_station_hull_stays_itself():
    prism = PrismaticHull(100.0, np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 12.0], [-10.0, 12.0],
                                           [-10.0, 0.0]]))
    stations = free_trim_hull(prism, "box")
    assert hasattr(stations, "floating_position") and stations.name == "box"
    hull = wigley_hull()
    assert free_trim_hull(hull, "ignored") is hull
