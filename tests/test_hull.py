"""Prismatic hull hydrostatics: exact GZ against the wall-sided formula and hand-computed points."""
import math

import numpy as np
import pytest

from ship import HullError, PrismaticHull

RHO = 1025.0


def test_box_upright_particulars_of_the_dekat_equivalent_hull():
    # validation README: the equivalent prismatic hull L = 261.8 m, B = 47.2 m with the
    # displaced volume 197,660 m3 floats at T = 16.0 m with KB 8.0 m, BM 11.6 m. Quoted to 3
    # digits (the 261.8 m is rounded), so rel 1e-3.
    hull = PrismaticHull.box(length=261.8, breadth=47.2, depth=26.07)
    upright = hull.upright(197_660 * RHO, vcg=10.0, rho=RHO)
    assert upright["draft"] == pytest.approx(16.0, rel=1e-3)
    assert upright["KB"] == pytest.approx(8.0, rel=1e-3)
    assert upright["BM"] == pytest.approx(11.6, rel=1e-3)
    assert upright["GM"] == pytest.approx(8.0 + 11.6 - 10.0, rel=2e-3)


def test_box_gz_equals_the_wall_sided_formula_before_the_deck_edge_immerses():
    # Exact for a wall-sided section while neither deck edge nor bilge leaves or enters the
    # water: GZ = sin(phi) (GM + BM tan^2(phi) / 2). Deck edge immersion of the de Kat box at
    # atan((D - T) / (B/2)) = 23.1 deg; up to 20 deg both are polygon integrals, rel 1e-9.
    hull = PrismaticHull.box(length=261.8, breadth=47.2, depth=26.07)
    displacement = 197_660 * RHO
    upright = hull.upright(displacement, vcg=10.0, rho=RHO)
    heel = np.radians([0.5, 2.0, 5.0, 10.0, 15.0, 20.0])
    expected = np.sin(heel) * (upright["GM"] + 0.5 * upright["BM"] * np.tan(heel) ** 2)
    assert hull.gz(heel, displacement, 10.0, rho=RHO) == pytest.approx(expected, rel=1e-9)


def test_half_filled_square_at_45_degrees_by_hand():
    # Hand computation: a 2 m x 2 m square floating half immersed and heeled 45 deg has its
    # waterline along the diagonal; the immersed triangle (-1,0), (1,0), (-1,2) has its centroid at
    # (-1/3, 2/3), i.e. Y_B = -sqrt(2)/2 in earth axes; with KG = 0.5 m, Y_G = -0.5 sin 45 deg,
    # so GZ = (1 - 0.5) sin 45 deg = 0.353553 m. Exact geometry: rel 1e-12.
    hull = PrismaticHull.box(length=1.0, breadth=2.0, depth=2.0)
    gz = hull.gz(math.radians(45.0), 2.0 * RHO, vcg=0.5, rho=RHO)
    assert gz == pytest.approx(0.5 * math.sin(math.radians(45.0)), rel=1e-12)


def test_deck_edge_immersion_reduces_gz_below_the_wall_sided_value():
    hull = PrismaticHull.box(length=261.8, breadth=47.2, depth=26.07)
    displacement = 197_660 * RHO
    upright = hull.upright(displacement, vcg=10.0, rho=RHO)
    heel = math.radians(35.0)
    wall_sided = math.sin(heel) * (upright["GM"] + 0.5 * upright["BM"] * math.tan(heel) ** 2)
    assert 0.0 < hull.gz(heel, displacement, 10.0, rho=RHO) < 0.9 * wall_sided


def test_gz_is_odd_in_heel():
    # Symmetric section: GZ(-phi) = -GZ(phi); root finding to 1e-13, hence rel 1e-9.
    hull = PrismaticHull.box(length=100.0, breadth=20.0, depth=12.0, bilge_radius=2.0)
    displacement = 100.0 * 20.0 * 6.0 * RHO * 0.97
    heel = np.radians([3.0, 17.0, 40.0, 70.0])
    assert hull.gz(-heel, displacement, 6.0, rho=RHO) == pytest.approx(
        -hull.gz(heel, displacement, 6.0, rho=RHO), rel=1e-9)


def test_bilge_radius_cuts_each_corner_by_the_polygon_arc():
    # Exact: each bilge is a quarter circle of radius r drawn as n chords; the polygon keeps n
    # triangles of area (r^2 / 2) sin(pi / (2 n)) of the corner square r^2, so the section loses
    # r^2 - n (r^2 / 2) sin(pi / (2 n)) per corner (-> r^2 (1 - pi/4) as n grows). rel 1e-12.
    r, n = 2.0, 24
    hull = PrismaticHull.box(length=1.0, breadth=20.0, depth=12.0, bilge_radius=r, arc_points=n)
    cut = r ** 2 - n * 0.5 * r ** 2 * math.sin(math.pi / (2 * n))
    assert hull.section_area == pytest.approx(20.0 * 12.0 - 2.0 * cut, rel=1e-12)
    assert cut == pytest.approx(r ** 2 * (1.0 - math.pi / 4.0), rel=5e-3)


@pytest.mark.parametrize("kwargs, field", [
    (dict(length=-1.0, breadth=10.0, depth=5.0), "length"),
    (dict(length=10.0, breadth=0.0, depth=5.0), "breadth"),
    (dict(length=10.0, breadth=10.0, depth=float("nan")), "depth"),
    (dict(length=10.0, breadth=10.0, depth=5.0, bilge_radius=6.0), "bilge_radius"),
])
def test_bad_hull_data_is_named(kwargs, field):
    with pytest.raises(HullError, match=field):
        PrismaticHull.box(**kwargs)


def test_displacement_beyond_the_hull_is_refused():
    hull = PrismaticHull.box(length=10.0, breadth=10.0, depth=5.0)
    with pytest.raises(HullError, match="sink"):
        hull.draft(10.0 * 10.0 * 6.0 * RHO, rho=RHO)
