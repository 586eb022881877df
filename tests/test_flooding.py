"""Flooding: the hydraulic flow through openings (against closed forms and direct quadrature),
the air pockets of the flooding graph, and a compartment's level and centroid.

References: the orifice law dQ = Cd sign(dh) sqrt(2 g |dh|) dA integrated in closed form over a
rectangle (free and drowned outflow), and scipy's adaptive quadrature of the same area integral
over (u, v) for the trapezoid and the circle (the module integrates the chord over height with a
cosine-mapped Gauss rule; the direct 2-D quadrature shares nothing with it).
"""
import math

import numpy as np
import pytest
from scipy import integrate

from coupling.flooding import (SEA, BoxCompartment, FloodingGraph, Opening, Pose, Shape,
                               hydraulic_flow, wetted_area)

G, RHO, CD = 9.81, 1025.0, 0.68
UPRIGHT_SIDE = (0.0, 1.0)           # side plane upright: eta = v


def rectangle_free(cd, width, bottom, top, level):
    """Closed form: free outflow (downstream dry) through a rectangle from a level above it."""
    top = min(top, level)
    if level <= bottom:
        return 0.0
    return cd * width * math.sqrt(2 * G) * (2.0 / 3.0) * ((level - bottom) ** 1.5
                                                        - (level - top) ** 1.5)


def rectangle_drowned(cd, width, bottom, top, high, low):
    """Closed form with both sides wet over part of the opening: below the low level the head
    difference high - low is constant, between the levels the upper side runs free."""
    below = max(0.0, min(low, top) - bottom)
    return (cd * width * math.sqrt(2 * G * (high - low)) * below
            + rectangle_free(cd, width, max(bottom, low), top, high))


def direct_flow(shape, eta0, gradient, level_a, level_b, cd=CD, pressure_a=0.0, pressure_b=0.0):
    """The area integral of the orifice law by nested scipy quad over the shape's (u, v): the
    inner integral along u told where the integrand kinks (the levels, and where the pressure
    difference changes sign), the outer one over v."""
    shift = (pressure_a - pressure_b) / (RHO * G)
    kink_heights = (level_a, level_b, level_a + shift, level_b - shift)

    def q(u, v):
        eta = eta0 + gradient[0] * u + gradient[1] * v
        p_a = pressure_a + RHO * G * max(level_a - eta, 0.0)
        p_b = pressure_b + RHO * G * max(level_b - eta, 0.0)
        d = p_a - p_b
        if d > 0 and eta < level_a:
            return cd * math.sqrt(2 * d / RHO)
        if d < 0 and eta < level_b:
            return -cd * math.sqrt(-2 * d / RHO)
        return 0.0

    if shape.kind == "circular":
        r = 0.5 * shape.diameter
        v_range = (-r, r)
        half_u = lambda v: math.sqrt(max(r * r - v * v, 0.0))      # noqa: E731
    else:
        h = shape.height
        flare = math.tan(shape.side_angle) if shape.kind == "trapezoidal" else 0.0
        v_range = (-0.5 * h, 0.5 * h)
        half_u = lambda v: 0.5 * shape.width + (v + 0.5 * h) * flare      # noqa: E731

    def inner(v):
        a = half_u(v)
        points = []
        if gradient[0] != 0.0:
            points = [u for u in ((k - eta0 - gradient[1] * v) / gradient[0]
                                  for k in kink_heights) if -a < u < a]
        return integrate.quad(q, -a, a, args=(v,), points=points or None, epsabs=1e-14,
                              epsrel=1e-13, limit=200)[0]

    v_points = []
    if gradient[1] != 0.0 and gradient[0] == 0.0:
        v_points = [(k - eta0) / gradient[1] for k in kink_heights]
        v_points = [v for v in v_points if v_range[0] < v < v_range[1]]
    return integrate.quad(inner, *v_range, points=v_points or None, epsabs=1e-13,
                          epsrel=1e-12, limit=400)[0]


# ---- openings ----------------------------------------------------------------------------------
def test_opening_above_both_levels_passes_nothing():
    # Exactly zero: no point of the opening is wet on either side.
    for shape in (Shape("rectangular", width=1.0, height=0.5), Shape("circular", diameter=0.7),
                  Shape("trapezoidal", width=0.8, height=1.0)):
        for gradient in (UPRIGHT_SIDE, (0.3, 0.95), (0.0, 0.0)):
            assert hydraulic_flow(shape, 2.0, gradient, 1.0, 0.0, 0.5, 0.0, CD) == 0.0


@pytest.mark.parametrize("level", [2.0, 0.3, -0.2, -0.6])
def test_free_outflow_through_a_rectangle_meets_the_closed_form(level):
    # Closed form (2/3) Cd w sqrt(2g) [(L - z1)^1.5 - (L - z2)^1.5]; rtol 1e-10: after the
    # sigma^2 map the 12-node rule is exact for the rectangle up to rounding (measured 1e-13).
    shape = Shape("rectangular", width=0.5, height=1.0)
    q = hydraulic_flow(shape, 0.0, UPRIGHT_SIDE, level, 0.0, -10.0, 0.0, CD)
    assert q == pytest.approx(rectangle_free(CD, 0.5, -0.5, 0.5, level), rel=1e-10, abs=1e-15)


@pytest.mark.parametrize("high, low", [(0.3, -0.2), (2.0, 0.1), (0.45, 0.4), (1.0, -0.49)])
def test_partly_drowned_rectangle_meets_the_closed_form(high, low):
    shape = Shape("rectangular", width=0.5, height=1.0)
    expected = rectangle_drowned(CD, 0.5, -0.5, 0.5, high, low)
    assert hydraulic_flow(shape, 0.0, UPRIGHT_SIDE, high, 0.0, low, 0.0, CD) == \
        pytest.approx(expected, rel=1e-10)
    # the flow reverses exactly when the sides are swapped (inside level higher)
    assert hydraulic_flow(shape, 0.0, UPRIGHT_SIDE, low, 0.0, high, 0.0, CD) == \
        pytest.approx(-expected, rel=1e-10)


# Vassalos & Letizia's situational coefficients: 1.4 where only the sea's water reaches the
# opening, 0.8 where both sides' does, the outflow onto a dry sea side 0.9 (a test value).
BOTH, INFLOW_DRY, OUTFLOW_DRY = 0.8, 1.4, 0.9


@pytest.mark.parametrize("high, low", [(0.3, -0.2), (2.0, 0.1), (0.45, 0.4), (1.0, -0.49),
                                       (1.0, -3.0), (2.0, 0.7)])
def test_situational_coefficients_meet_the_closed_form(high, low):
    """Closed form: below the lower level the drowned part takes the both-sides coefficient,
    between the levels the free part takes the one-side coefficient of the flow's direction:
    rectangle_drowned's two terms with their own Cd (rtol 1e-10 as the plain closed forms)."""
    shape = Shape("rectangular", width=0.5, height=1.0)
    below = max(0.0, min(low, 0.5) + 0.5)
    drowned = BOTH * 0.5 * math.sqrt(2 * G * (high - low)) * below
    free = rectangle_free(1.0, 0.5, min(max(-0.5, low), 0.5), 0.5, high)
    situational = (INFLOW_DRY, OUTFLOW_DRY)
    assert hydraulic_flow(shape, 0.0, UPRIGHT_SIDE, high, 0.0, low, 0.0, BOTH,
                          one_side_cd=situational) == \
        pytest.approx(drowned + INFLOW_DRY * free, rel=1e-10, abs=1e-15)
    # the other way (water only on side b above its level): the outflow coefficient
    assert hydraulic_flow(shape, 0.0, UPRIGHT_SIDE, low, 0.0, high, 0.0, BOTH,
                          one_side_cd=situational) == \
        pytest.approx(-(drowned + OUTFLOW_DRY * free), rel=1e-10, abs=1e-15)


def test_situational_coefficients_of_a_horizontal_opening():
    """A hatch (one height): water over it from above only flows with the inflow value, with
    water on both sides with the both-sides one (Q = Cd A sqrt(2 g dh), rtol 1e-14)."""
    hatch = Shape("rectangular", width=1.0, height=2.0)
    situational = (INFLOW_DRY, OUTFLOW_DRY)
    onto_dry = hydraulic_flow(hatch, 0.0, (0.0, 0.0), 0.5, 0.0, -1.0, 0.0, BOTH,
                              one_side_cd=situational)
    assert onto_dry == pytest.approx(INFLOW_DRY * 2.0 * math.sqrt(2 * G * 0.5), rel=1e-14)
    both_wet = hydraulic_flow(hatch, 0.0, (0.0, 0.0), 0.5, 0.0, 0.2, 0.0, BOTH,
                              one_side_cd=situational)
    assert both_wet == pytest.approx(BOTH * 2.0 * math.sqrt(2 * G * 0.3), rel=1e-14)


def test_an_opening_without_situational_coefficients_flows_as_before():
    """An Opening whose one-side coefficients are left out, or equal its Cd, takes the plain
    path: the very bits of hydraulic_flow with its Cd alone."""
    shape = Shape("trapezoidal", width=0.8, height=1.0)
    plain = Opening("o", SEA, 0, shape, "side", (0.0, -5.0, 0.0), BOTH)
    same = Opening("o", SEA, 0, shape, "side", (0.0, -5.0, 0.0), BOTH, cd_inflow_dry=BOTH,
                   cd_outflow_dry=BOTH)
    differs = Opening("o", SEA, 0, shape, "side", (0.0, -5.0, 0.0), BOTH,
                      cd_inflow_dry=INFLOW_DRY)
    assert not plain.situational and not same.situational and differs.situational
    assert differs.largest_cd == INFLOW_DRY and plain.largest_cd == BOTH
    for opening in (plain, same):
        assert opening.flow(0.1, 0.4, 0.0, -0.2, 0.0) == hydraulic_flow(
            shape, *opening.height(0.1), 0.4, 0.0, -0.2, 0.0, BOTH)
    assert differs.flow_cd(True, False) == INFLOW_DRY and differs.flow_cd(False, False) == BOTH
    assert differs.flow_cd(True, True) == BOTH
    with pytest.raises(ValueError, match=r"cd_inflow_dry = 2\.0: must lie in \(0, 1\.5\]"):
        Opening("o", SEA, 0, shape, "side", (0.0, -5.0, 0.0), BOTH, cd_inflow_dry=2.0)


@pytest.mark.parametrize("shape", [Shape("rectangular", width=0.6, height=0.4),
                                   Shape("circular", diameter=0.5),
                                   Shape("trapezoidal", width=0.8, height=1.0)])
@pytest.mark.parametrize("gradient", [UPRIGHT_SIDE, (math.sin(0.2), math.cos(0.2)),
                                      (0.0, math.sin(0.05)), (0.0, 0.0)])
def test_submerged_opening_obeys_the_head_difference(shape, gradient):
    # Both levels above the whole opening: Q = Cd A sqrt(2 g dh) at any heel, rtol 1e-12; a
    # gauge air pressure on the lower side counts as head (p / rho g).
    q = hydraulic_flow(shape, 0.0, gradient, 3.0, 0.0, 2.2, 0.0, CD, RHO, G)
    assert q == pytest.approx(CD * shape.area * math.sqrt(2 * G * 0.8), rel=1e-12)
    q_air = hydraulic_flow(shape, 0.0, gradient, 3.0, 0.0, 2.2, RHO * G * 1.0, CD, RHO, G)
    assert q_air == pytest.approx(-CD * shape.area * math.sqrt(2 * G * 0.2), rel=1e-12)


@pytest.mark.parametrize("shape", [Shape("circular", diameter=0.5),
                                   Shape("trapezoidal", width=0.8, height=1.0),
                                   Shape("trapezoidal", width=0.3, height=0.6,
                                         side_angle=math.radians(30))])
@pytest.mark.parametrize("gradient", [UPRIGHT_SIDE, (math.sin(0.25), math.cos(0.25))])
@pytest.mark.parametrize("levels", [(0.1, -0.15, 0.0, 0.0), (0.6, -1.0, 0.0, 0.0),
                                    (-0.05, 0.2, 0.0, 0.0), (0.3, 0.0, 0.0, 2000.0)])
def test_partly_submerged_trapezoid_and_circle_meet_direct_quadrature(shape, gradient, levels):
    # Reference: nested scipy quad of the area integral, told the kinks (epsrel 1e-12). rtol
    # 1e-8: the 12-node rule is exact for the polygons' linear chords; the circle's chord has
    # square-root ends just beyond some pieces, which costs it ~1e-9 (measured).
    level_a, level_b, p_a, p_b = levels
    q = hydraulic_flow(shape, 0.0, gradient, level_a, p_a, level_b, p_b, CD, RHO, G)
    expected = direct_flow(shape, 0.0, gradient, level_a, level_b, CD, p_a, p_b)
    assert q == pytest.approx(expected, rel=1e-8, abs=1e-12)


def test_wetted_area_of_the_shapes():
    # Half the circle below its centre at any tilt; the whole shape below a level above it.
    circle = Shape("circular", diameter=1.0)
    assert wetted_area(circle, 0.0, (0.6, 0.8), 0.0) == pytest.approx(math.pi / 8, rel=1e-12)
    trapezoid = Shape("trapezoidal", width=0.5, height=1.0)
    assert trapezoid.area == pytest.approx(0.5 + math.tan(math.radians(15)), rel=1e-14)
    assert wetted_area(trapezoid, 0.0, (0.3, 0.9), 10.0) == pytest.approx(trapezoid.area,
                                                                          rel=1e-12)


# ---- compartments and the graph -----------------------------------------------------------------
def test_box_level_holds_the_volume_and_stays_horizontal():
    box = BoxCompartment("a", -5, 5, -6, -3, -2, 2)
    assert box.level(30.0, 0.0) == pytest.approx(-1.0, abs=1e-12)
    assert box.level(0.0, 0.1) == pytest.approx(box.corner_heights(0.1).min())
    assert box.level(box.capacity, 0.1) == pytest.approx(box.corner_heights(0.1).max())


def bottom_graph(air_pipe, sea_above=True):
    box = BoxCompartment("room", -1, 1, -1, 1, 0.0, 4.0, air_pipe=air_pipe)
    hole = Opening("hole", SEA, 0, Shape("circular", diameter=0.4), "horizontal",
                   (0.0, 0.0, 0.0), CD)
    graph = FloodingGraph([box], [hole])
    graph.start(0.0, Pose(height=-3.0 if sea_above else 1.0))
    return graph


def test_air_is_trapped_without_a_vent_above_the_water():
    assert bottom_graph(air_pipe=False).trapped().tolist() == [True]
    assert bottom_graph(air_pipe=True).trapped().tolist() == [False]
    # sea below the floor: the dry hole is an air path
    assert bottom_graph(air_pipe=False, sea_above=False).trapped().tolist() == [False]


def test_air_vents_through_a_neighbour_with_an_air_pipe():
    # B's only opening is a door high up into A, which has an air pipe: B vents through A;
    # once A's water covers the door, B's air is trapped.
    a = BoxCompartment("a", -1, 1, -2, 0, 0.0, 3.0, air_pipe=True)
    b = BoxCompartment("b", -1, 1, 0, 2, 0.0, 3.0)
    door = Opening("door", 0, 1, Shape("rectangular", width=0.5, height=0.5), "side",
                   (0.0, 0.0, 1.0), CD)
    graph = FloodingGraph([a, b], [door])
    graph.start(0.0, Pose())
    assert graph.trapped().tolist() == [False, False]
    graph.volume = np.array([4.0 * 2.0, 0.0])          # A filled 2 m, above the door top 1.25
    graph.update_air(0.0, Pose())
    assert graph.trapped().tolist() == [False, True]
    # Boyle in the pocket: half the air volume doubles the absolute pressure
    volume = np.array([8.0, 0.5 * b.capacity])
    assert graph.pressures(volume)[1] == pytest.approx(graph.p_atm, rel=1e-12)


@pytest.mark.parametrize("plane", ["side", "transverse", "horizontal"])
def test_opening_heights_follow_heel_and_trim(plane):
    """Under heel and trim an opening's centre height and its gradient over the plane give the
    earth height of every point of its outline (reference: the attitude R_y(trim) R_x(roll),
    ship.boxes.earth_height), to rounding (atol 1e-12 m); its top is the
    highest of them (the polygon's corners)."""
    from coupling.flooding import Opening, Shape
    from ship.boxes import earth_height
    from coupling.flooding.openings import PLANE_AXES
    opening = Opening("o", -1, 0, Shape("trapezoidal", width=1.0, height=0.6), plane,
                      (12.0, -4.0, 1.5), 0.68)
    roll, trim = math.radians(7.0), math.radians(-2.5)
    eta0, gradient = opening.height(roll, trim)
    points = opening.points()
    expected = earth_height(points[:, 0], points[:, 1], points[:, 2], roll, trim)
    index = {"x": 0, "y": 1, "z": 2}
    u, v = (points[:, index[a]] - opening.center[index[a]] for a in PLANE_AXES[plane])
    np.testing.assert_allclose(eta0 + gradient[0] * u + gradient[1] * v, expected, rtol=0,
                               atol=1e-12)
    assert opening.top(roll, trim) == pytest.approx(expected.max(), abs=1e-12)


@pytest.mark.parametrize("trim", [0.0, 0.02])
def test_a_permeable_compartment_holds_its_water_where_the_empty_box_holds_less(trim):
    """Permeability mu: V of water stands where V / mu stands in the empty box - the same level
    and centroid to the bit (the same arithmetic on V / mu), a capacity of mu times the box and
    an upright depth V / (mu A)."""
    box = ("hold", -5.0, 5.0, -3.0, 3.0, -4.0, 1.0)
    permeable = BoxCompartment(*box, permeability=0.85)
    empty = BoxCompartment(*box)
    assert permeable.capacity == pytest.approx(0.85 * empty.capacity, rel=1e-15)
    for volume in (10.0, 120.0, 0.85 * empty.capacity * 0.999):
        assert permeable.level(volume, 0.2, trim) == empty.level(volume / 0.85, 0.2, trim)
        assert permeable.centroid(volume, 0.2, trim) == empty.centroid(volume / 0.85, 0.2, trim)
        assert permeable.depth_upright(volume) == pytest.approx(volume / (0.85 * 60.0),
                                                                rel=1e-15)
    with pytest.raises(ValueError, match=r"permeability = 1\.2 must lie in \(0, 1\]"):
        BoxCompartment(*box, permeability=1.2)
