"""Box compartment water under heel and trim (``ship.boxes``).

References, each independent of the module's piecewise-Simpson integration:
* the 2-D ``BoxCompartment`` (level by root finding on ``ship._kernels.submerged_section``) at
  trim 0;
* closed forms for a prism under an inclined plane that cuts only the walls (the water depth is
  linear in x and y over the whole floor);
* scipy's adaptive quadrature over x of the exact 2-D section (``submerged_section``, without
  telling it where the section's shape changes), and a fine midpoint sum over (x, y) of the
  water columns found from ``earth_height`` alone;
* the exact mirror x -> -x, trim -> -trim, and the explicit rotation matrices R_y(trim) R_x(roll).
"""
import math

import numpy as np
import pytest
from scipy import integrate

from coupling.flooding import BoxCompartment
from ship.boxes import box_level, box_water, earth_height
from ship._kernels import submerged_section

DEG = math.pi / 180.0
# An off-centre box (x -4..16, y -3..5, z -1..2.5 m about O) so no term hides behind a zero.
BOX = (-4.0, 16.0, -3.0, 5.0, -1.0, 2.5)
CAPACITY = 20.0 * 8.0 * 3.5


def corner_etas(box, roll, trim):
    x = np.array(box[0:2])[:, None, None]
    y = np.array(box[2:4])[None, :, None]
    z = np.array(box[4:6])[None, None, :]
    return earth_height(x, y, z, roll, trim).ravel()


def rotation(roll, trim):
    """earth <- ship: R_y(trim) R_x(roll), written out."""
    cr, sr, ct, st = math.cos(roll), math.sin(roll), math.cos(trim), math.sin(trim)
    r_x = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    r_y = np.array([[ct, 0, st], [0, 1, 0], [-st, 0, ct]])
    return r_y @ r_x


def test_earth_height_is_the_rotation():
    """Reference: the rotation matrices. Round-off only (atol 1e-14 m on unit-sized points).
    Also the sign conventions: positive roll lifts port (+y), positive trim puts the bow down."""
    rng = np.random.default_rng(1)
    points = rng.uniform(-1, 1, (50, 3))
    for roll, trim in ((0.3, 0.05), (-0.6, -0.08), (0.0, 0.0), (1.0, 0.5)):
        expected = points @ rotation(roll, trim).T
        eta = earth_height(points[:, 0], points[:, 1], points[:, 2], roll, trim)
        np.testing.assert_allclose(eta, expected[:, 2], rtol=0, atol=1e-14)
    assert earth_height(0.0, 1.0, 0.0, 0.1, 0.0) > 0.0          # port lifted
    assert earth_height(1.0, 0.0, 0.0, 0.0, 0.1) < 0.0          # bow down


@pytest.mark.parametrize("heel_deg", [-30.0, -5.0, 0.0, 3.0, 17.0, 40.0])
@pytest.mark.parametrize("fill", [0.02, 0.3, 0.5, 0.8, 0.97])
def test_trim_zero_is_the_2d_compartment(heel_deg, fill):
    """Reference: BoxCompartment.level / centroid (2-D section times length). At the same level
    the volume and the centroid are the same sums up to round-off: rtol 1e-12 on the volume,
    atol 1e-12 m on the centroid (metre-sized box). The two levels come from two root searches
    with xtol 1e-13 x corner range: atol 1e-12 x range."""
    roll = heel_deg * DEG
    box = BoxCompartment("a", *BOX)
    volume = fill * box.capacity
    level = box.level(volume, roll)
    heights = box.corner_heights(roll)
    assert box_level(volume, *BOX, roll, 0.0) == pytest.approx(
        level, rel=0, abs=1e-12 * (heights.max() - heights.min()))
    area = submerged_section(*box._section, 0.0, roll, 0.0, level)[0]
    water, (x, y, z) = box_water(*BOX, level, roll, 0.0)
    assert water == pytest.approx(box.length * area, rel=1e-12, abs=0)
    # ship axes -> earth (Y, Z) as BoxCompartment.centroid returns them
    earth_y = y * math.cos(roll) - z * math.sin(roll)
    earth_z = y * math.sin(roll) + z * math.cos(roll)
    expected_y, expected_z = box.centroid(volume, roll)
    assert earth_y == pytest.approx(expected_y, rel=0, abs=1e-12)
    assert earth_z == pytest.approx(expected_z, rel=0, abs=1e-12)
    assert x == pytest.approx(0.5 * (BOX[0] + BOX[1]), rel=0, abs=1e-12)


@pytest.mark.parametrize("heel_deg, trim_deg", [(0.0, 3.0), (0.0, -2.0), (5.0, 3.0),
                                                (-4.0, -1.5)])
def test_plane_cutting_only_the_walls_closed_form(heel_deg, trim_deg):
    """Reference: the closed form for a prism under a plane that touches neither floor nor
    ceiling. The water depth over the floor point (x, y) is
        d = d_c + a (x - x_c) + b (y - y_c),   a = tan(trim) / cos(roll), b = -tan(roll),
        d_c = ((level + x_c sin(trim)) / cos(trim) - y_c sin(roll)) / cos(roll) - floor,
    (the cos(trim) factor: a ship-axes depth, the plane being horizontal in earth axes), so
        V = L B d_c,  x = x_c + a L^2 / (12 d_c),  y = y_c + b B^2 / (12 d_c),
        z = floor + (d_c^2 + a^2 L^2 / 12 + b^2 B^2 / 12) / (2 d_c).
    Exact both ways: rtol 1e-12 (volume), atol 1e-12 m (centroid)."""
    roll, trim = heel_deg * DEG, trim_deg * DEG
    x_min, x_max, y_min, y_max, floor, ceiling = BOX
    length, breadth = x_max - x_min, y_max - y_min
    x_c, y_c = 0.5 * (x_min + x_max), 0.5 * (y_min + y_max)
    d_c = 1.6
    z_c = floor + d_c                                   # the plane's ship z over the floor centre
    level = earth_height(x_c, y_c, z_c, roll, trim)
    a = math.tan(trim) / math.cos(roll)
    b = -math.tan(roll)
    assert d_c == pytest.approx(((level + x_c * math.sin(trim)) / math.cos(trim)
                                 - y_c * math.sin(roll)) / math.cos(roll) - floor, abs=1e-13)
    depths = [d_c + a * sx * length / 2 + b * sy * breadth / 2 for sx in (-1, 1) for sy in (-1, 1)]
    assert 0.0 < min(depths) and max(depths) < ceiling - floor      # walls only
    volume, (x, y, z) = box_water(*BOX, level, roll, trim)
    assert volume == pytest.approx(length * breadth * d_c, rel=1e-12, abs=0)
    assert x == pytest.approx(x_c + a * length ** 2 / (12 * d_c), rel=0, abs=1e-12)
    assert y == pytest.approx(y_c + b * breadth ** 2 / (12 * d_c), rel=0, abs=1e-12)
    assert z == pytest.approx(floor + (d_c ** 2 + a ** 2 * length ** 2 / 12
                                       + b ** 2 * breadth ** 2 / 12) / (2 * d_c), rel=0, abs=1e-12)
    if heel_deg == 0.0:
        assert x != pytest.approx(x_c, abs=1e-3)        # the wedge's shift is really tested


def quad_reference(box, level, roll, trim):
    """Volume and ship-axes centroid by scipy quad over x of the exact 2-D section below
    l(x) = (level + x sin(trim)) / cos(trim) (submerged_section: earth-axes centroid)."""
    x_min, x_max, y_min, y_max, floor, ceiling = box
    ys = np.array([y_min, y_max, y_max, y_min])
    zs = np.array([floor, floor, ceiling, ceiling])
    c, s = math.cos(roll), math.sin(roll)

    def section(x):
        area, earth_y, earth_z = submerged_section(
            ys, zs, 0.0, roll, 0.0, (level + x * math.sin(trim)) / math.cos(trim))
        return area, earth_y * c + earth_z * s, -earth_y * s + earth_z * c   # ship (y, z)

    def q(f):
        return integrate.quad(f, x_min, x_max, epsabs=0.0, epsrel=1e-13, limit=400)[0]

    volume = q(lambda x: section(x)[0])
    moment_x = q(lambda x: x * section(x)[0])
    moment_y = q(lambda x: section(x)[0] * section(x)[1])
    moment_z = q(lambda x: section(x)[0] * section(x)[2])
    return volume, np.array([moment_x, moment_y, moment_z]) / volume


def grid_reference(box, level, roll, trim, n=2000):
    """Volume and centroid by a midpoint sum over an n x n (x, y) grid of the water columns:
    each column holds the ship z below the plane, found from earth_height (linear in z)."""
    x_min, x_max, y_min, y_max, floor, ceiling = box
    x = x_min + (np.arange(n) + 0.5) * (x_max - x_min) / n
    y = y_min + (np.arange(n) + 0.5) * (y_max - y_min) / n
    cell = (x_max - x_min) * (y_max - y_min) / n ** 2
    xx, yy = np.meshgrid(x, y, indexing="ij")
    eta0 = earth_height(xx, yy, 0.0, roll, trim)
    top = np.clip((level - eta0) / (earth_height(xx, yy, 1.0, roll, trim) - eta0), floor, ceiling)
    depth = top - floor
    volume = depth.sum() * cell
    moments = np.array([(xx * depth).sum(), (yy * depth).sum(),
                        (0.5 * (top ** 2 - floor ** 2)).sum()]) * cell
    return volume, moments / volume


# Levels as fractions of the corner range. At heel 10 deg, trim 4 deg (bow down) the fraction
# 0.12 leaves the floor dry at the stern and wet at the bow; 0.9 cuts the ceiling at the stern.
FLOOR_CASES = [(10.0, 4.0, 0.12), (10.0, 4.0, 0.35), (-25.0, 2.0, 0.08), (35.0, -5.0, 0.2),
               (10.0, 4.0, 0.9)]


@pytest.mark.parametrize("heel_deg, trim_deg, fraction", FLOOR_CASES)
def test_plane_cutting_the_floor_against_quadrature(heel_deg, trim_deg, fraction):
    """Reference: adaptive quad over x of the exact section (not told the break points, where
    the integrand is only C1). quad converges to ~1e-13 on such integrands: rtol 1e-10 on the
    volume, atol 1e-10 m on the centroid."""
    roll, trim = heel_deg * DEG, trim_deg * DEG
    etas = corner_etas(BOX, roll, trim)
    level = etas.min() + fraction * (etas.max() - etas.min())
    if fraction == 0.12:          # the case is what it says: stern floor dry, bow floor wet
        assert earth_height(BOX[0], np.array(BOX[2:4]), BOX[4], roll, trim).min() > level
        assert earth_height(BOX[1], np.array(BOX[2:4]), BOX[4], roll, trim).min() < level
    volume, centroid = box_water(*BOX, level, roll, trim)
    expected_volume, expected_centroid = quad_reference(BOX, level, roll, trim)
    assert 0.0 < volume < CAPACITY
    assert volume == pytest.approx(expected_volume, rel=1e-10, abs=0)
    np.testing.assert_allclose(centroid, expected_centroid, rtol=0, atol=1e-10)


@pytest.mark.parametrize("heel_deg, trim_deg, fraction", FLOOR_CASES[:3])
def test_plane_cutting_the_floor_against_a_grid(heel_deg, trim_deg, fraction):
    """Reference: midpoint sums over 1000^2 and 2000^2 (x, y) grids of exact water columns, from
    earth_height alone (no section formula shared). The column depth is piecewise linear with
    kinks, so the sum errs by O(h^2): measured at 2000^2 <= 2.2e-6 relative on the volume (the
    smallest, a 2.4 m3 wedge), <= 7.7e-6 m on the centroid, so rtol 5e-6 and atol 2e-5 m; and
    halving h must cut the volume's error 3..5 times (the grid converges on box_water's value,
    not merely near it)."""
    roll, trim = heel_deg * DEG, trim_deg * DEG
    etas = corner_etas(BOX, roll, trim)
    level = etas.min() + fraction * (etas.max() - etas.min())
    volume, centroid = box_water(*BOX, level, roll, trim)
    coarse_volume, _ = grid_reference(BOX, level, roll, trim, n=1000)
    expected_volume, expected_centroid = grid_reference(BOX, level, roll, trim, n=2000)
    assert volume == pytest.approx(expected_volume, rel=5e-6, abs=0)
    np.testing.assert_allclose(centroid, expected_centroid, rtol=0, atol=2e-5)
    assert 3.0 < (coarse_volume - volume) / (expected_volume - volume) < 5.0


@pytest.mark.parametrize("heel_deg", [0.0, 5.0, 20.0, 40.0, -40.0, -12.0])
@pytest.mark.parametrize("trim_deg", [-5.0, -1.0, 0.0, 0.5, 5.0])
def test_level_inverts_water(heel_deg, trim_deg):
    """Reference: box_water itself (round trip volume -> level -> volume).
    * rtol 1e-10 of the volume from 1e-6 of the capacity to 1 - 1e-8 (measured <= ~1.3e-11, at
      1e-6 with a flat floor: heel and trim 0);
    * near full also the room left, and down to 1e-8 of the capacity: 1e-10 of the smaller of
      the water and the room left, plus the round-off floor - the level's own round-off (4 ulp
      of the corner heights) times the largest waterplane area L B / (cos(roll) cos(trim)), and
      4 eps of the capacity for the volume's sum (measured within 1 ulp of the level)."""
    roll, trim = heel_deg * DEG, trim_deg * DEG
    etas = corner_etas(BOX, roll, trim)
    waterplane = 20.0 * 8.0 / (math.cos(roll) * math.cos(trim))
    floor = (waterplane * 4 * np.spacing(np.abs(etas).max()) + 4 * np.finfo(float).eps * CAPACITY)
    for fill in (1e-8, 1e-6, 1e-5, 1e-3, 0.1, 0.5, 0.9, 0.999, 1 - 1e-5, 1 - 1e-8):
        volume = fill * CAPACITY
        level = box_level(volume, *BOX, roll, trim)
        assert etas.min() <= level <= etas.max()
        back = box_water(*BOX, level, roll, trim)[0]
        if fill >= 1e-6:
            assert abs(back - volume) <= 1e-10 * volume, (fill, back, volume)
        assert abs(back - volume) <= 1e-10 * min(volume, CAPACITY - volume) + floor, (fill, back)
    # empty (or below) gives the lowest corner, full (or above) the highest
    assert box_level(0.0, *BOX, roll, trim) == pytest.approx(etas.min(), abs=1e-14)
    assert box_level(-1.0, *BOX, roll, trim) == pytest.approx(etas.min(), abs=1e-14)
    assert box_level(CAPACITY, *BOX, roll, trim) == pytest.approx(etas.max(), abs=1e-14)
    assert box_level(2 * CAPACITY, *BOX, roll, trim) == pytest.approx(etas.max(), abs=1e-14)
    assert box_water(*BOX, etas.min() - 0.1, roll, trim)[0] == 0.0
    assert box_water(*BOX, etas.max() + 0.1, roll, trim)[0] == pytest.approx(CAPACITY, rel=1e-14)


def test_empty_centroid_is_the_lowest_corner():
    """Reference: the box's corners. An empty box's centroid is the limit as the volume goes to 0:
    its lowest corner (heel and trim), the middle of its lowest edge (trim 0). Exact: 1e-12 m."""
    x_min, x_max, y_min, y_max, floor, _ = BOX
    assert box_water(*BOX, -50.0, 0.2, 0.03)[1] == pytest.approx((x_max, y_min, floor), abs=1e-12)
    assert box_water(*BOX, -50.0, -0.2, 0.0)[1] == pytest.approx(
        (0.5 * (x_min + x_max), y_max, floor), abs=1e-12)
    tiny = box_water(*BOX, corner_etas(BOX, 0.2, 0.03).min() + 1e-4, 0.2, 0.03)
    assert 0.0 < tiny[0] and tiny[1] == pytest.approx((x_max, y_min, floor), abs=1e-3)


@pytest.mark.parametrize("heel_deg, trim_deg", [(0.0, 3.0), (15.0, 4.0), (-35.0, 5.0),
                                                (40.0, 0.7)])
def test_mirror_in_trim(heel_deg, trim_deg):
    """Reference: the exact mirror x -> -x, trim -> -trim (eta is unchanged) for a box centred at
    x = 0: same volume (rtol 1e-13) and the mirrored centroid (atol 1e-12 m), at a fixed level and
    at a fixed volume."""
    box = (-10.0, 10.0) + BOX[2:]
    roll, trim = heel_deg * DEG, trim_deg * DEG
    etas = corner_etas(box, roll, trim)
    for fraction in (0.05, 0.3, 0.6, 0.95):
        level = etas.min() + fraction * (etas.max() - etas.min())
        v_plus, c_plus = box_water(*box, level, roll, trim)
        v_minus, c_minus = box_water(*box, level, roll, -trim)
        assert v_minus == pytest.approx(v_plus, rel=1e-13, abs=0)
        np.testing.assert_allclose(c_minus, (-c_plus[0], c_plus[1], c_plus[2]), rtol=0, atol=1e-12)
        if trim_deg >= 3.0:
            assert abs(c_plus[0]) > 1e-3          # the water really moved along the box
    volume = 0.4 * 20.0 * 8.0 * 3.5
    c_plus = box_water(*box, box_level(volume, *box, roll, trim), roll, trim)[1]
    c_minus = box_water(*box, box_level(volume, *box, roll, -trim), roll, -trim)[1]
    np.testing.assert_allclose(c_minus, (-c_plus[0], c_plus[1], c_plus[2]), rtol=0, atol=1e-12)


def test_bad_box():
    """A box without positive extents, or a trim beyond 90 deg, is refused."""
    with pytest.raises(ValueError):
        box_water(1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.5, 0.0, 0.0)
    with pytest.raises(ValueError):
        box_level(0.5, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 2.0)
