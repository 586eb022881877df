"""Hulls from offsets (StationHull): the prism as the one-section case, the Wigley hull's closed
forms, free trim against independent root finds, and the offsets readers."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ship.boxes import box_water
from ship import (HullError, Hydrostatics, PrismaticHull, StationHull, builtin_hull,
                  read_offsets)
from ship import offsets
from ship.catalogue import builtin_hulls
from ship.offsets import wigley_hull, write_offsets

RHO = 1025.0


def rect(breadth, depth):
    return np.array([(-0.5 * breadth, 0.0), (0.5 * breadth, 0.0), (0.5 * breadth, depth),
                     (-0.5 * breadth, depth)])


def tapered_barge():
    """A 40 m x 12 m x 5 m box whose forward half tapers (linearly in section properties, see
    the rule) to a 4 m wide bow: fore-aft asymmetric, LCB aft of amidships."""
    return StationHull([-20.0, 0.0, 20.0], [rect(12.0, 5.0), rect(12.0, 5.0), rect(4.0, 5.0)],
                       name="tapered")


def earth(x, y, z, heel, trim):
    """Earth (X, Y, height) of a ship point: the attitude R_y(trim) R_x(heel) of the brief."""
    zeta = y * math.sin(heel) + z * math.cos(heel)
    return (x * math.cos(trim) + math.sin(trim) * zeta, y * math.cos(heel) - z * math.sin(heel),
            -x * math.sin(trim) + math.cos(trim) * zeta)


# ---- the prism as a station hull --------------------------------------------------------------
@pytest.mark.parametrize("prism", [
    PrismaticHull.box(length=40.0, breadth=12.0, depth=5.0),
    PrismaticHull.box(length=100.0, breadth=20.0, depth=12.0, bilge_radius=2.0),
], ids=["box", "bilge-radius"])
def test_two_identical_stations_reproduce_the_prismatic_hull(prism):
    # Reference: PrismaticHull (exact 2-D polygon hydrostatics x L). Two identical stations are
    # the same solid, so only round-off separates them: both root finds stop within a few ulp
    # of the level, the sums run over 2 stations instead of one section: rel 1e-12 (measured
    # 2e-16), GZ atol 1e-12 m (measured 2.5e-14 m).
    section = prism.section
    half = 0.5 * prism.length
    hull = StationHull([-half, half], [section, section])
    displacement = 0.55 * prism.length * prism.section_area * RHO
    vcg = 0.4 * float(section[:, 1].max())
    assert hull.draft(displacement, RHO) == pytest.approx(prism.draft(displacement, RHO),
                                                          rel=1e-12)
    upright = prism.upright(displacement, vcg, RHO)
    h = hull.hydrostatics(upright["draft"])
    assert h.kb == pytest.approx(upright["KB"], rel=1e-12)
    assert h.bm == pytest.approx(upright["BM"], rel=1e-12)
    assert h.km - vcg == pytest.approx(upright["GM"], rel=1e-12)
    assert h.bml == pytest.approx(upright["BML"], rel=1e-12)
    assert h.waterplane_area == pytest.approx(upright["waterplane_area"], rel=1e-12)
    assert abs(h.lcb) < 1e-12 * prism.length and abs(h.lcf) < 1e-12 * prism.length
    for field in ("volume", "kb", "bm", "km", "waterplane_area", "bml", "kml"):
        assert getattr(prism.hydrostatics(upright["draft"]), field) == pytest.approx(
            getattr(h, field), rel=1e-12)
    heel = np.radians([2.0, 10.0, 25.0, 40.0, 60.0, 85.0])
    expected = prism.gz(heel, displacement, vcg, rho=RHO)
    assert np.max(np.abs(hull.gz(heel, displacement, vcg, rho=RHO) - expected)) < 1e-12
    assert np.max(np.abs(hull.gz_fixed_trim(heel, displacement, vcg, rho=RHO) - expected)) \
        < 1e-12
    assert np.max(np.abs(prism.as_stations().gz(heel, displacement, vcg, rho=RHO)
                         - expected)) < 1e-12


@pytest.mark.parametrize("level, heel_deg, trim_deg", [
    (2.0, 0.0, 3.0), (1.5, 20.0, 4.0), (2.5, 35.0, -6.0), (0.4, 10.0, 8.0)])
def test_heeled_and_trimmed_box_equals_the_exact_box_integrals(level, heel_deg, trim_deg):
    # Reference: ship.boxes.box_water, the exact piecewise-Simpson box
    # integral (split where the plane passes a corner), an independent code. The station hull's
    # Gauss pieces are cut where the waterline passes a vertex height, so a prism is integrated
    # exactly under heel and trim too, deck and bilge corners crossed along the length
    # (the last case: the aft keel corners emerge). rel 1e-12 (measured 2e-15).
    hull = builtin_hull("box-barge")
    heel, trim = math.radians(heel_deg), math.radians(trim_deg)
    volume, centroid = hull.submerged(level, heel, trim)
    expected_volume, expected_centroid = box_water(-20.0, 20.0, -6.0, 6.0, 0.0, 5.0, level,
                                                   heel, trim)
    assert volume == pytest.approx(expected_volume, rel=1e-12)
    assert np.asarray(centroid) == pytest.approx(np.asarray(expected_centroid), rel=1e-12,
                                                 abs=1e-12)


def test_the_gauss_pieces_integrate_the_interpolated_solid_under_heel_and_trim():
    # Reference: the same interpolated solid (section properties linear in x between stations)
    # integrated by brute force: 20001-point composite Simpson in x of the section properties
    # blended at each x (kinks where the waterline crosses a corner limit it to ~h^2 = 1e-6 m
    # of 20 m panels): rel 1e-7. Checks the panel basis and the cuts on a non-prismatic hull.
    from ship._kernels import submerged_section
    hull = tapered_barge()
    level, heel, trim = 1.6, math.radians(30.0), math.radians(5.0)
    volume, centroid = hull.submerged(level, heel, trim)
    totals = np.zeros(4)
    for k in range(2):
        x0, x1 = hull.stations[k], hull.stations[k + 1]
        xs = np.linspace(x0, x1, 20001)
        values = np.zeros((4, xs.size))
        for i, x in enumerate(xs):
            t = (x - x0) / (x1 - x0)
            line = (level + x * math.sin(trim)) / math.cos(trim)
            for j, w in ((k, 1.0 - t), (k + 1, t)):
                a, cy, cz = submerged_section(np.ascontiguousarray(hull.sections[j][:, 0]),
                                              np.ascontiguousarray(hull.sections[j][:, 1]),
                                              0.0, heel, 0.0, line)
                values[:, i] += w * np.array([a, a * x, a * cy, a * cz])
        h = xs[1] - xs[0]
        simpson = np.ones(xs.size)
        simpson[1:-1:2], simpson[2:-1:2] = 4.0, 2.0
        totals += values @ simpson * h / 3.0
    s, c = math.sin(heel), math.cos(heel)
    yb, zb = totals[2] / totals[0], totals[3] / totals[0]
    assert volume == pytest.approx(totals[0], rel=1e-7)
    assert np.asarray(centroid) == pytest.approx(
        np.array([totals[1] / totals[0], yb * c + zb * s, -yb * s + zb * c]), rel=1e-7,
        abs=1e-7)


# ---- the Wigley hull --------------------------------------------------------------------------
L, B, T, D = 100.0, 10.0, 6.25, 10.0
WIGLEY = {  # closed forms at the design draft (derived in ship.offsets.wigley_hull)
    "volume": 4.0 / 9.0 * L * B * T,
    "waterplane_area": 2.0 / 3.0 * L * B,
    "kb": 5.0 / 8.0 * T,
    "bm": 3.0 / 35.0 * B ** 2 / T,
    "bml": 3.0 / 40.0 * L ** 2 / T,
}


@pytest.mark.parametrize("name", builtin_hulls())
def test_compiled_trimmed_integrals_are_the_python_loop_to_the_bit(name):
    """Reference: the Python loop of ``StationHull._integrals`` at a trim (``compiled=False``),
    which the compiled kernel must repeat operation for operation: atol 0. A difference moves
    a flooded space's level in its last bits, and the capsize of a damaged ship can hang on
    them. Levels from below the keel to above the deck, heels to 69 deg, trims to 4.6 deg."""
    hull = builtin_hull(name)
    rng = np.random.default_rng(11)
    cut = 0
    for _ in range(150):
        heel, trim = rng.uniform(-1.2, 1.2), rng.uniform(-0.08, 0.08)
        level = rng.uniform(-0.2, 1.2) * hull.depth
        reference = hull._integrals(level, heel, trim, compiled=False)
        assert hull._integrals(level, heel, trim) == reference, (level, heel, trim)
        cut += 0.0 < reference[0]
    assert cut > 100            # most draws cut the solid (not all dry, not all under)


@pytest.mark.parametrize("name", builtin_hulls())
def test_compiled_heel_tables_are_numpys_unique_heights_to_the_bit(name):
    """Reference: each station's vertex heights by ``numpy.unique`` and its whole section by
    ``submerged_section`` (the tables' formulation before they were compiled); atol 0, as the
    integrals above cut the solid at exactly these heights."""
    from ship._kernels import submerged_section
    hull = builtin_hull(name)
    for heel in np.concatenate([[0.0], np.random.default_rng(5).uniform(-1.5, 1.5, 40)]):
        s, c = math.sin(heel), math.cos(heel)
        heights = [np.unique(y * s + z * c) for y, z in zip(hull._y, hull._z)]
        whole = []
        for y, z in zip(hull._y, hull._z):
            area, centroid_y, centroid_z = submerged_section(y, z, 0.0, heel, 0.0, math.inf)
            whole.append((area, area * centroid_y, area * centroid_z))
        hull._heel_cache = (None, None)
        tables = hull._heel_data(heel)
        assert tables[0] == [h.tolist() for h in heights]
        assert tables[1] == [(float(h[0]), float(h[-1])) for h in heights]
        assert tables[2] == whole


def test_builtin_wigley_meets_its_closed_forms():
    # Reference: the analytic Wigley integrals (volume (4/9) L B T, waterplane (2/3) L B,
    # KB 5T/8, BM (3/35) B^2/T, BML (3/40) L^2/T). The built-in offsets (21 stations, Simpson;
    # 64 chords a side below T) are documented to 1e-4: measured volume -6.1e-5 (the chords'
    # -1/(4 M^2)), KB 1.2e-5, BM 3.7e-6, BML 6.1e-5, waterplane exact (Simpson on a parabola).
    h = builtin_hull("wigley").hydrostatics(T)
    for field, exact in WIGLEY.items():
        assert getattr(h, field) == pytest.approx(exact, rel=1e-4), field
    assert h.waterplane_area == pytest.approx(WIGLEY["waterplane_area"], rel=1e-13)
    assert abs(h.lcb) < 1e-12 and abs(h.lcf) < 1e-12 and abs(h.tcb) < 1e-12
    assert h.km == pytest.approx(h.kb + h.bm, rel=1e-15)
    assert h.kml == pytest.approx(h.kb + h.bml, rel=1e-15)


@pytest.mark.parametrize("rule", ["trapezoidal", "simpson"])
def test_wigley_volume_and_kb_errors_are_the_rules_closed_forms(rule):
    # Reference: the rules' exact errors on this hull (sections similar, y scaled by
    # (1 - xi^2)). Chords in z (M equal steps of T): each section's area is (1 - 1/(4 M^2)) and
    # its z-moment (1 - 1/(5 M^2)) of the exact one (chord error of a parabola), so
    # KB = (5T/8) (1 - 1/(5M^2)) / (1 - 1/(4M^2)) at every x. Along x (N equal intervals):
    # trapezoidal gives (1 - 1/N^2) of the integral of (1 - xi^2), Simpson is exact. Both are
    # identities: rel 1e-12 (round-off). The error falls with more stations as 1/N^2.
    M = 16
    errors = []
    for stations in (11, 21, 41):
        n = stations - 1
        h = wigley_hull(stations=stations, points=M, rule=rule).hydrostatics(T)
        along = 1.0 - 1.0 / n ** 2 if rule == "trapezoidal" else 1.0
        assert h.volume == pytest.approx(WIGLEY["volume"] * along * (1.0 - 0.25 / M ** 2),
                                         rel=1e-12)
        assert h.waterplane_area == pytest.approx(WIGLEY["waterplane_area"] * along, rel=1e-12)
        assert h.kb == pytest.approx(WIGLEY["kb"] * (1.0 - 0.2 / M ** 2)
                                     / (1.0 - 0.25 / M ** 2), rel=1e-12)
        errors.append(abs(h.waterplane_area / WIGLEY["waterplane_area"] - 1.0))
    if rule == "trapezoidal":
        assert errors[0] > errors[1] > errors[2]


@pytest.mark.parametrize("rule", ["trapezoidal", "simpson"])
def test_wigley_waterplane_inertia_error_is_the_rules_closed_form(rule):
    # Reference: I_T = (4/105) L B^3 = (B^3 L / 12) x integral of (1 - xi^2)^3 d xi / 2 with
    # the integral 32/35 (BM x volume: the chords in z do not enter it, the waterline lies on
    # a vertex). Euler-Maclaurin for this degree-6 integrand (its slope vanishes at the ends,
    # so both rules are h^4), h = 2/N: trapezoidal error (2/15) h^4 - h^6/21, Simpson
    # (4 T_h - T_2h)/3: -(8/15) h^4 + (20/21) h^6 - identities, atol 1e-12 on the relative
    # error. It falls 16-fold per halving of the station spacing (measured 15.8, 16.0 and
    # 15.1, 15.8 from 11 to 21 to 41 stations).
    exact = 4.0 / 105.0 * L * B ** 3
    errors = []
    for stations in (11, 21, 41):
        step = 2.0 / (stations - 1)
        if rule == "trapezoidal":
            expected = (2.0 / 15.0 * step ** 4 - step ** 6 / 21.0) / (32.0 / 35.0)
        else:
            expected = (-8.0 / 15.0 * step ** 4 + 20.0 / 21.0 * step ** 6) / (32.0 / 35.0)
        h = wigley_hull(stations=stations, points=8, rule=rule).hydrostatics(T)
        error = h.bm * h.volume / exact - 1.0
        assert error == pytest.approx(expected, rel=0.0, abs=1e-12)
        errors.append(abs(error))
    assert errors[0] > 10.0 * errors[1] > 100.0 * errors[2]


def test_gz_slope_at_upright_is_the_metacentric_height():
    # Reference: hydrostatics(draft).km - KG. The waterplane inertia and the heeled integrals
    # describe one solid, so GZ / sin(phi) -> GM as phi -> 0; at phi = 1e-3 rad the wall-sided
    # correction BM tan^2(phi) / 2 is ~1e-6 of GM: rel 1e-5 (measured 7e-7). Both hulls: symmetric (Wigley)
    # and fore-aft asymmetric (tapered, free trim).
    for hull, fraction, vcg in ((builtin_hull("wigley"), 0.45, 4.0),
                                (tapered_barge(), 0.35, 2.5)):
        displacement = fraction * hull.capacity * RHO
        h = hull.hydrostatics(hull.draft(displacement, RHO))
        phi = 1e-3
        assert hull.gz(phi, displacement, vcg, rho=RHO) / math.sin(phi) == pytest.approx(
            h.km - vcg, rel=1e-5)


# ---- free trim --------------------------------------------------------------------------------
@pytest.mark.parametrize("heel_deg, lcg", [(0.0, None), (0.0, 1.5), (20.0, -1.0),
                                           (45.0, 3.0), (70.0, None)])
def test_free_trim_balances_force_and_moment(heel_deg, lcg):
    # Reference: weight = buoyancy and X_B = X_G (earth), recomputed here from hull.submerged
    # at the returned position with the attitude of the brief. Requirement 1e-9 of Delta and of
    # Delta L; the solver stops at 1e-13 (measured <= 3e-14).
    hull = tapered_barge()
    displacement, vcg = 0.35 * hull.capacity * RHO, 3.0
    heel = math.radians(heel_deg)
    draft, trim = hull.equilibrium(displacement, vcg, lcg=lcg, heel=heel, rho=RHO)
    level = draft * math.cos(trim)
    volume, (xb, yb, zb) = hull.submerged(level, heel, trim)
    moved = lcg is not None
    if lcg is None:
        lcg = hull.hydrostatics(hull.draft(displacement, RHO)).lcb
    force = RHO * volume - displacement
    moment = RHO * volume * earth(xb, yb, zb, heel, trim)[0] \
        - displacement * earth(lcg, 0.0, vcg, heel, trim)[0]
    assert abs(force) < 1e-9 * displacement
    assert abs(moment) < 1e-9 * displacement * hull.length
    if heel_deg == 0.0:
        assert trim > 0.0 if moved else abs(trim) < 1e-13  # G forward of the LCB: bow down
    position = hull.floating_position(displacement, vcg, lcg, heel, RHO)
    assert abs(position.force_residual) < 1e-12 and abs(position.moment_residual) < 1e-12


def test_trim_from_a_moved_weight_is_d_over_gml():
    # Reference: the small-angle estimate trim = d / GM_L for G moved d forward of the
    # even-keel LCB, GM_L = KB + BML - KG of the even-keel waterplane. Its error is second
    # order in the trim (measured -2e-8 at d = 0.01 m, -8e-6 at 0.2 m, -2e-4 at 1 m on 40 m):
    # within 1 % (the brief: a few percent) up to d = 1 m.
    hull = tapered_barge()
    displacement, vcg = 0.35 * hull.capacity * RHO, 2.5
    h = hull.hydrostatics(hull.draft(displacement, RHO))
    assert h.lcb < -1.0 and h.lcf < -1.0      # asymmetric: the tapered bow moves both aft
    gml = h.kml - vcg
    _, even = hull.equilibrium(displacement, vcg, lcg=None, rho=RHO)
    assert abs(even) < 1e-13
    for d in (0.01, 0.2, 1.0):
        _, trim = hull.equilibrium(displacement, vcg, lcg=h.lcb + d, rho=RHO)
        assert trim == pytest.approx(d / gml, rel=1e-2)


def brute_force_gz(hull, heel, displacement, vcg, lcg):
    """Nested 1-D root finds: brentq on the level (volume) inside brentq on the trim (X_B =
    X_G), all from hull.submerged and the attitude written out here."""
    volume = displacement / RHO

    def level_at(trim):
        heights = [earth(x, y, z, heel, trim)[2] for x, section in
                   zip(hull.stations, hull.sections) for y, z in section]
        return brentq(lambda lv: hull.submerged(lv, heel, trim)[0] - volume, min(heights),
                      max(heights), xtol=1e-14, rtol=1e-15, maxiter=500)

    def moment(trim):
        _, (xb, yb, zb) = hull.submerged(level_at(trim), heel, trim)
        return earth(xb, yb, zb, heel, trim)[0] - earth(lcg, 0.0, vcg, heel, trim)[0]

    trim = brentq(moment, -0.3, 0.3, xtol=1e-15, rtol=1e-15, maxiter=500)
    _, (xb, yb, zb) = hull.submerged(level_at(trim), heel, trim)
    return earth(0.0, 0.0, vcg, heel, trim)[1] - earth(xb, yb, zb, heel, trim)[1], trim


def test_free_trim_gz_matches_a_brute_force_nested_root_find():
    # Reference: brute_force_gz above (independent of the hull's Newton solver, its level
    # bracket and its earth transformation). Requirement 1e-9 m; measured 3e-14 m.
    hull = tapered_barge()
    displacement, vcg, lcg = 0.35 * hull.capacity * RHO, 3.0, -1.0
    heel = np.radians([5.0, 20.0, 35.0, 60.0])
    gz = hull.gz(heel, displacement, vcg, lcg=lcg, rho=RHO)
    for phi, value in zip(heel, gz):
        expected, trim = brute_force_gz(hull, float(phi), displacement, vcg, lcg)
        assert abs(value - expected) < 1e-9
        assert abs(trim) > 1e-3              # the hull does trim: the test exercises it
    # Free trim matters: the fixed (zero) trim lever differs.
    fixed = hull.gz_fixed_trim(heel, displacement, vcg, rho=RHO)
    assert np.max(np.abs(fixed - gz)) > 1e-3


def test_fore_aft_symmetric_hull_floats_at_even_keel_at_every_heel():
    # Reference: the fixed-trim (zero-trim) GZ of the same hull. By symmetry no trim arises
    # with lcg = None (LCB = 0); the free-trim solver's trim is round-off and its GZ equals
    # the zero-trim one to atol 1e-12 m (measured 2e-16 m, trim exactly 0).
    hull = builtin_hull("wigley")
    displacement, vcg = hull.hydrostatics(T).volume * RHO, 4.5
    heel = np.radians([5.0, 15.0, 30.0, 50.0, 80.0])
    free = hull.gz(heel, displacement, vcg, rho=RHO)
    fixed = hull.gz_fixed_trim(heel, displacement, vcg, trim=0.0, rho=RHO)
    assert np.max(np.abs(free - fixed)) < 1e-12
    for phi in heel:
        assert abs(hull.equilibrium(displacement, vcg, heel=phi, rho=RHO)[1]) < 1e-12
    assert np.all(free > 0.0)


def test_gz_sign_and_symmetry_and_kn():
    # Reference: the prism's sign convention (PrismaticHull.gz: positive righting at positive
    # heel) and symmetry: a port-starboard symmetric hull gives GZ(-phi) = -GZ(phi) also with
    # free trim (rel 1e-10: separate root finds to 1e-13). KN = GZ + KG sin(phi) for the KG the
    # cross curves were computed at (identical); with the default KG = 0 the trim differs,
    # so KN - KG sin(phi) differs from GZ by the trim's effect (measured 0.3, 4.8, 6.7 mm of
    # 0.74, 1.73, 1.40 m): nonzero, below 1 cm.
    hull = tapered_barge()
    displacement, vcg, lcg = 0.35 * hull.capacity * RHO, 3.0, -1.0
    heel = np.radians([10.0, 30.0, 50.0])
    gz = hull.gz(heel, displacement, vcg, lcg=lcg, rho=RHO)
    assert np.all(gz > 0.0)
    assert hull.gz(-heel, displacement, vcg, lcg=lcg, rho=RHO) == pytest.approx(-gz, rel=1e-10)
    kn_at_kg = hull.kn(heel, displacement, RHO, lcg=lcg, vcg=vcg)
    assert kn_at_kg - vcg * np.sin(heel) == pytest.approx(gz, rel=1e-15, abs=1e-15)
    kn = hull.kn(heel, displacement, RHO, lcg=lcg)
    assert 1e-4 < np.max(np.abs(kn - vcg * np.sin(heel) - gz)) < 1e-2
    assert isinstance(hull.gz(0.3, displacement, vcg, rho=RHO), float)


# ---- PrismaticHull's new methods ------------------------------------------------------------
def test_prismatic_hull_hydrostatics_and_gz_signatures():
    # Reference: PrismaticHull.upright (unchanged) and as_stations(). lcg = None and lcg = 0
    # run the unchanged 2-D path (identical bits); another lcg trims the prism (free-trim GZ of
    # as_stations(), identical); rho passed positionally in the old place is caught.
    prism = PrismaticHull.box(length=40.0, breadth=12.0, depth=5.0, bilge_radius=1.0)
    displacement, vcg = 900e3, 2.5
    upright = prism.upright(displacement, vcg, RHO)
    h = prism.hydrostatics(upright["draft"])
    assert isinstance(h, Hydrostatics)
    assert (h.kb, h.bm, h.bml, h.waterplane_area) == pytest.approx(
        (upright["KB"], upright["BM"], upright["BML"], upright["waterplane_area"]), rel=1e-14)
    assert h.volume * RHO == pytest.approx(displacement, rel=1e-12)
    heel = np.radians([10.0, 30.0])
    base = prism.gz(heel, displacement, vcg, rho=RHO)
    assert np.array_equal(prism.gz(heel, displacement, vcg, lcg=0.0, rho=RHO), base)
    assert np.array_equal(prism.gz(heel, displacement, vcg, None, RHO), base)
    trimmed = prism.gz(heel, displacement, vcg, lcg=2.0, rho=RHO)
    assert np.array_equal(trimmed, prism.as_stations().gz(heel, displacement, vcg, lcg=2.0,
                                                          rho=RHO))
    assert not np.allclose(trimmed, base, rtol=1e-6, atol=0.0)
    with pytest.raises(HullError, match="lcg"):
        prism.gz(heel, displacement, vcg, RHO)


def test_box_barge_is_the_box_flooding_barge():
    # Reference: coupling/case/builtin/box-flooding.toml: 40 x 12 x 5 m, 984 t floats at T = 2.0 m
    # with GM 4.5 m at KG 2.5 m (box: KB = 1, BM = B^2 / (12 T) = 6). Exact: rel 1e-12.
    hull = builtin_hull("box-barge")
    assert isinstance(hull, StationHull) and hull.name == "box-barge"
    draft = hull.draft(984e3, RHO)
    assert draft == pytest.approx(2.0, rel=1e-12)
    assert hull.hydrostatics(draft).km - 2.5 == pytest.approx(4.5, rel=1e-12)
    assert len(hull.hydrostatics_table([1.0, 2.0, 3.0])) == 3


def test_builtin_hulls_are_listed_and_unknown_names_refused():
    assert builtin_hulls() == ["box-barge", "dekat-tanker", "vassalos-roro", "wigley"]
    with pytest.raises(HullError, match="box-barge, dekat-tanker, vassalos-roro, wigley"):
        builtin_hull("titanic")


# ---- offsets files ----------------------------------------------------------------------------
@pytest.mark.parametrize("suffix", [".csv", ".toml"])
def test_offsets_files_round_trip(tmp_path, suffix):
    # Reference: the hull written. Floats are written as repr, so reading back gives the same
    # stations and vertices bit for bit and hence identical hydrostatics.
    hull = wigley_hull(stations=11, points=8)
    path = tmp_path / f"wigley{suffix}"
    write_offsets(hull, path)
    back = read_offsets(path, rule="simpson") if suffix == ".csv" else read_offsets(path)
    assert np.array_equal(back.stations, hull.stations)
    assert all(np.array_equal(a, b) for a, b in zip(back.sections, hull.sections))
    assert back.rule == "simpson"
    assert back.hydrostatics(T) == hull.hydrostatics(T)


def test_csv_with_comments_and_inline_table():
    import tomllib
    text = """
name = "inline"
[[stations]]
x_m = -5.0
y_m = [-2.0, 2.0, 2.0, -2.0]
z_m = [0.0, 0.0, 3.0, 3.0]
[[stations]]
x_m = 5.0
y_m = [-2.0, 2.0, 2.0, -2.0]
z_m = [0.0, 0.0, 3.0, 3.0]
"""
    hull = StationHull.from_table(tomllib.loads(text))
    assert hull.name == "inline"
    assert hull.hydrostatics(1.0).volume == pytest.approx(40.0, rel=1e-15)
    assert hull.hydrostatics(1.0).bm == pytest.approx(4.0 ** 2 / 12.0, rel=1e-14)
    assert StationHull.from_table(tomllib.loads(text)["stations"]).length == 10.0


GOOD_CSV_ROWS = ["0.0,-1.0,0.0", "0.0,1.0,0.0", "0.0,1.0,2.0", "0.0,-1.0,2.0",
                 "4.0,-1.0,0.0", "4.0,1.0,0.0", "4.0,1.0,2.0", "4.0,-1.0,2.0"]


def station_toml(x, ys, zs):
    return f"[[stations]]\nx_m = {x}\ny_m = [{', '.join(ys)}]\nz_m = [{', '.join(zs)}]\n"


GOOD_TOML = [station_toml("0.0", ["-1.0", "1.0", "1.0", "-1.0"], ["0.0", "0.0", "2.0", "2.0"]),
             station_toml("4.0", ["-1.0", "1.0", "1.0", "-1.0"], ["0.0", "0.0", "2.0", "2.0"])]


@pytest.mark.parametrize("suffix, text, field", [
    (".csv", "station_x_m,y_m,z_m\n" + "\n".join(
        GOOD_CSV_ROWS[:1] + ["0.0,nan,0.0"] + GOOD_CSV_ROWS[2:]), "line 3: y_m = 'nan'"),
    (".csv", "station_x_m,y_m,z_m\n" + "\n".join(GOOD_CSV_ROWS[4:] + GOOD_CSV_ROWS[:4]),
     "station_x_m = 0.0 m after 4.0 m"),
    (".csv", "station_x_m,y_m,z_m\n" + "\n".join(GOOD_CSV_ROWS[:2] + GOOD_CSV_ROWS[4:]),
     "station_x_m = 0.0 m: 2 vertices"),
    (".csv", "station_x_m,y_m,z_m\n" + "\n".join(GOOD_CSV_ROWS[3::-1] + GOOD_CSV_ROWS[4:]),
     r"sections\[0\] \(x = 0 m\): area -4 m2: vertices run clockwise"),
    (".csv", "station_x_m,y_m,depth\n" + "\n".join(GOOD_CSV_ROWS), "column 'z_m' missing"),
    (".csv", "station_x_m,y_m,z_m\n" + "\n".join(GOOD_CSV_ROWS[:4]), "stations: 1 value"),
    (".toml", station_toml("0.0", ["-1.0", "1.0", "1.0", "-1.0"], ["0.0", "nan", "2.0", "2.0"])
     + GOOD_TOML[1], r"stations\[0\]\.z_m\[1\] = nan"),
    (".toml", GOOD_TOML[1] + GOOD_TOML[0], r"stations\[1\]\.x_m = 0.0 m after 4.0 m"),
    (".toml", station_toml("0.0", ["-1.0", "1.0"], ["0.0", "0.0"]) + GOOD_TOML[1],
     r"stations\[0\]: 2 vertices"),
    (".toml", station_toml("0.0", ["-1.0", "-1.0", "1.0", "1.0"], ["0.0", "2.0", "2.0", "0.0"])
     + GOOD_TOML[1], r"stations\[0\]: area -4 m2: vertices run clockwise"),
    (".toml", "[[stations]]\nx_m = 0.0\nz_m = [0.0, 0.0, 2.0]\n" + GOOD_TOML[1],
     r"stations\[0\]\.y_m missing"),
    (".toml", "rule = 'midpoint'\n" + GOOD_TOML[0] + GOOD_TOML[1], "rule = 'midpoint'"),
    (".toml", GOOD_TOML[0] + "rule = 'simpson'\n" + GOOD_TOML[1],
     r"stations\[0\]: unknown key 'rule'"),
    (".toml", "[[stations]\nx_m = 1", "not valid TOML"),
    (".txt", "anything", "suffix '.txt'"),
])
def test_bad_offsets_files_name_the_field(tmp_path, suffix, text, field):
    path = tmp_path / f"hull{suffix}"
    path.write_text(text)
    with pytest.raises(HullError, match=field) as error:
        read_offsets(path)
    assert "\n" not in str(error.value)
    assert path.name in str(error.value)


def test_missing_offsets_file(tmp_path):
    with pytest.raises(HullError, match="not found") as error:
        read_offsets(tmp_path / "nowhere.csv")
    assert "nowhere.csv" in str(error.value)


@pytest.mark.parametrize("kwargs, field", [
    (dict(stations=[0.0], sections=[rect(2, 2)]), "at least 2 stations"),
    (dict(stations=[0.0, 0.0], sections=[rect(2, 2)] * 2), r"stations\[1\] = 0.0 m after"),
    (dict(stations=[0.0, math.nan], sections=[rect(2, 2)] * 2), r"stations\[1\] = nan"),
    (dict(stations=[0.0, 1.0], sections=[rect(2, 2)]), "1 polygon"),
    (dict(stations=[0.0, 1.0], sections=[rect(2, 2), rect(2, 2)[::-1]]),
     r"sections\[1\].*clockwise"),
    (dict(stations=[0.0, 1.0], sections=[rect(2, 2), [[0, 0], [1, math.inf], [0, 1]]]),
     r"sections\[1\].*vertex 1 z = inf"),
    (dict(stations=[0.0, 1.0], sections=[rect(2, 2)] * 2, rule="simpson"), "odd number"),
    (dict(stations=[0.0, 1.0], sections=[np.zeros((3, 2))] * 2), "zero area"),
])
def test_bad_station_hull_data_is_named(kwargs, field):
    with pytest.raises(HullError, match=field) as error:
        StationHull(**kwargs)
    assert "\n" not in str(error.value)


def test_bad_arguments_are_named():
    hull = builtin_hull("box-barge")
    with pytest.raises(HullError, match="sink"):
        hull.gz(0.1, 40 * 12 * 5.5 * RHO, 2.5, rho=RHO)
    with pytest.raises(HullError, match="lcg = 30.0"):
        hull.equilibrium(984e3, 2.5, lcg=30.0)
    with pytest.raises(HullError, match="draft = 6.0"):
        hull.hydrostatics(6.0)
    with pytest.raises(HullError, match="trim"):
        hull.submerged(2.0, 0.0, 2.0)
