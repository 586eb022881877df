"""Tests of the exact shallow-water Riemann solver (sloshing.riemann, sloshing._kernels).

References
----------
* Stoker, J.J. (1957) "Water Waves", ch. 10 (dam break onto a wet bed) -- the tabulated star
  states of tests 1.
* Toro, E.F. (2001) "Shock-capturing methods for free-surface shallow flows", ch. 5: the depth
  function f_L(h) + f_R(h) + u_R - u_L = 0, the shock speeds, the fans and the dry-bed
  solutions.  The depth function is re-implemented here independently and solved with
  scipy.optimize.brentq.
* Ritter, A. (1892) dam break onto a dry bed (a special case of Toro's dry-bed fan).

Tolerances
----------
Every comparison states rel (relative) AND abs (absolute) tolerance.  Velocities can cancel to
zero, so their absolute tolerance is scaled by the velocity scale of the problem
    U = |u_L| + |u_R| + a_L + a_R   (a = sqrt(g h)),
the size of the terms u* is summed from; depths use the depth scale H = max(h_L, h_R) + U^2/g
(U^2/g being the depth that the velocity scale corresponds to).
"""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from sloshing.riemann import max_wave_speed_kernel, sample, star_state

G = 9.81
EPS = np.finfo(float).eps

HYPOTHESIS = settings(max_examples=250, deadline=None,
                      suppress_health_check=[HealthCheck.too_slow])

# Every float depth in [0, 10] m, subnormals included, plus exact 0 drawn often.
all_depths = st.one_of(st.just(0.0), st.floats(min_value=0.0, max_value=10.0))
# The same without the layers thinner than 1e-150 m.  star_state raises ZeroDivisionError below
# about 1e-160 m (h * h_K underflows to 0; see test_thin_layer_*); all_depths keeps that range
# under test in test_sample_is_physical, while the other properties are tested here so that this
# one crash does not mask their own failures.
depths = st.one_of(st.just(0.0), st.floats(min_value=1e-150, max_value=10.0))
velocities = st.floats(min_value=-10.0, max_value=10.0)
positions = st.floats(min_value=-30.0, max_value=30.0)


def velocity_scale(hl, ul, hr, ur, g=G):
    return abs(ul) + abs(ur) + math.sqrt(g * hl) + math.sqrt(g * hr)


def depth_scale(hl, ul, hr, ur, g=G):
    return max(hl, hr) + velocity_scale(hl, ul, hr, ur, g) ** 2 / g


# --------------------------------------------------------------------------------------------
# Independent reference: Toro's depth function solved by bracketing (brentq)
# --------------------------------------------------------------------------------------------
def toro_f(h, hk, g):
    """Toro (2001) ch. 5 depth function: rarefaction branch for h <= h_K, shock branch else."""
    if h <= hk:
        return 2.0 * (math.sqrt(g * h) - math.sqrt(g * hk))
    return (h - hk) * math.sqrt(0.5 * g * (h + hk) / (h * hk))


def reference_star(hl, ul, hr, ur, g=G, xtol=1e-15):
    """Star state by brentq on f_L(h) + f_R(h) + u_R - u_L = 0 (wet data, wet star region).

    brentq stops when the bracket is below xtol + 4 eps |h|: 1e-15 m is machine precision for
    the O(1 m) depths of the parametrised cases."""
    def depth_function(h):
        return toro_f(h, hl, g) + toro_f(h, hr, g) + ur - ul

    lower = 0.0
    assert depth_function(lower) < 0.0, "reference called for a dry-middle problem"
    upper = max(hl, hr)
    while depth_function(upper) <= 0.0:
        upper *= 2.0
    h = brentq(depth_function, lower, upper, xtol=xtol, rtol=4.0 * EPS, maxiter=500)
    u = 0.5 * (ul + ur) + 0.5 * (toro_f(h, hr, g) - toro_f(h, hl, g))
    return h, u


# --------------------------------------------------------------------------------------------
# 1. Stoker's table
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("hl, hr, h_star, u_star", [
    (1.0, 0.1, 0.396175, 2.321355),
    (10.0, 1.0, 3.961748, 7.340769),
])
def test_star_state_stoker_table(hl, hr, h_star, u_star):
    # Reference: Stoker (1957) dam break, g = 9.81, quoted to 6 decimals: the table value is the
    # exact one rounded, so the difference is at most half a unit of the 6th decimal:
    # abs=5e-7 (+1e-12 for the float evaluation), rel=0 (the quoted digits are absolute).
    h, u = star_state(hl, 0.0, hr, 0.0, G)
    assert h == pytest.approx(h_star, rel=0.0, abs=5e-7 + 1e-12)
    assert u == pytest.approx(u_star, rel=0.0, abs=5e-7 + 1e-12)


def test_stoker_scaling():
    # Reference: Froude scaling of the shallow-water equations (h -> 10 h, u -> sqrt(10) u) maps
    # the two rows of Stoker's table onto each other.  Both are computed by Newton to machine
    # precision, so rel=1e-13 (a few ulps each, amplified by the sqrt(10) product), abs=0.
    h1, u1 = star_state(1.0, 0.0, 0.1, 0.0, G)
    h10, u10 = star_state(10.0, 0.0, 1.0, 0.0, G)
    assert h10 == pytest.approx(10.0 * h1, rel=1e-13, abs=0.0)
    assert u10 == pytest.approx(math.sqrt(10.0) * u1, rel=1e-13, abs=0.0)


# --------------------------------------------------------------------------------------------
# 2. Independent brentq reference over every wave pattern
# --------------------------------------------------------------------------------------------
# (hl, ul, hr, ur, left wave, right wave, transcritical?)  "transcritical": a fan straddles xi=0.
WAVE_CASES = [
    pytest.param(1.0, 2.0, 1.0, -2.0, "shock", "shock", False, id="two-shocks-symmetric"),
    pytest.param(1.5, 3.0, 1.0, -2.0, "shock", "shock", False, id="two-shocks"),
    pytest.param(0.3, 4.0, 1.0, -3.0, "shock", "shock", False, id="two-strong-shocks"),
    pytest.param(1.0, -1.0, 1.0, 1.0, "rarefaction", "rarefaction", False,
                 id="two-rarefactions-symmetric"),
    pytest.param(2.0, -3.0, 0.7, 1.2, "rarefaction", "rarefaction", False, id="two-rarefactions"),
    pytest.param(1.0, 2.0, 1.0, 4.0, "rarefaction", "rarefaction", True,
                 id="two-rarefactions-transcritical"),
    pytest.param(1.0, -8.0, 1.0, -5.0, "rarefaction", "rarefaction", False,
                 id="two-rarefactions-supercritical"),
    pytest.param(0.1, 0.0, 1.0, 0.0, "shock", "rarefaction", True, id="left-shock-right-fan"),
    pytest.param(0.5, 1.0, 3.0, 2.0, "shock", "rarefaction", False, id="left-shock-right-fan-2"),
    pytest.param(1.0, 0.0, 0.1, 0.0, "rarefaction", "shock", True, id="stoker-transcritical"),
    pytest.param(3.0, 0.5, 1.0, -0.3, "rarefaction", "shock", False, id="left-fan-right-shock"),
    pytest.param(10.0, 0.0, 1e-3, 0.0, "rarefaction", "shock", True, id="depth-ratio-1e4"),
    pytest.param(1.0, 0.0, 1.0 + 1e-6, 0.0, "shock", "rarefaction", False, id="weak-waves"),
    pytest.param(1.0, 5.0, 1.0, 5.0 - 1e-6, "shock", "shock", False, id="weak-shocks-moving"),
    # Found by a random scan: Newton lands on the root (residual exactly 0) and is then pushed off
    # it by the bracketing safeguard; ordinary depths, so h* must still be exact.
    pytest.param(0.49959619628152097, 8.093737008115692, 4.696360104160739, 1.694550365737662,
                 "shock", "rarefaction", False, id="root-hit-exactly"),
    # Thin layers (sub-millimetre films occur next to every wet/dry front, and the Glimm solver
    # keeps depths down to dry_depth = 1e-9 m); found by a random scan against this reference.
    pytest.param(4.5997551430280385e-05, 2.924737924859741, 0.0013658769123996823,
                 -4.424640466504726, "shock", "shock", False, id="thin-two-shocks"),
    pytest.param(1.0, 0.0, 1e-20, 0.0, "rarefaction", "shock", True, id="thin-right-1e-20"),
    pytest.param(1.0, 0.0, 1e-110, 0.0, "rarefaction", "shock", True, id="thin-right-1e-110"),
    pytest.param(8.103100615413167e-05, 7.900599380026819, 1.0846666936311731e-100,
                 -9.637740009923338, "rarefaction", "shock", False, id="thin-right-1e-100"),
]


@pytest.mark.parametrize("hl, ul, hr, ur, left, right, transcritical", WAVE_CASES)
def test_star_state_matches_brentq_reference(hl, ul, hr, ur, left, right, transcritical):
    # Reference: Toro (2001) ch. 5 depth function solved with brentq (xtol=1e-15 m, rtol=4 eps).
    # Both roots are at machine precision and the depth function is well conditioned (f' = O(a/h)),
    # so rel=1e-12 for h*.  u* is a sum of terms of size U and may cancel to 0: rel=1e-12 and
    # abs=1e-12*U.
    # xtol = 1e-15 m is machine precision for O(1 m) depths; it is scaled by the smaller depth
    # (<= 1) so that it stays a machine-precision tolerance for the thin-layer cases.
    h_ref, u_ref = reference_star(hl, ul, hr, ur, xtol=1e-15 * min(1.0, hl, hr))
    # The parametrisation really is the intended wave pattern (checked on the reference).
    assert (h_ref > hl) == (left == "shock")
    assert (h_ref > hr) == (right == "shock")
    a_ref = math.sqrt(G * h_ref)
    left_fan_transonic = left == "rarefaction" and ul - math.sqrt(G * hl) < 0.0 < u_ref - a_ref
    right_fan_transonic = right == "rarefaction" and u_ref + a_ref < 0.0 < ur + math.sqrt(G * hr)
    assert (left_fan_transonic or right_fan_transonic) == transcritical

    h, u = star_state(hl, ul, hr, ur, G)
    assert h == pytest.approx(h_ref, rel=1e-12, abs=0.0)
    assert u == pytest.approx(u_ref, rel=1e-12, abs=1e-12 * velocity_scale(hl, ul, hr, ur))


@pytest.mark.parametrize("hl, ul, hr, ur, left, right, transcritical",
                         [c for c in WAVE_CASES if c.values[6]])
def test_transcritical_fan_is_critical_at_origin(hl, ul, hr, ur, left, right, transcritical):
    # Reference: Toro (2001) ch. 5, rarefaction fans: inside a fan xi = u -+ a, so at xi = 0 the
    # flow is critical, |u| = sqrt(g h).  Closed-form fan, a few ulps: rel=1e-13, abs=1e-13*U.
    h, u = sample(hl, ul, hr, ur, 0.0, G)
    assert h > 0.0
    assert abs(u) == pytest.approx(math.sqrt(G * h), rel=1e-13,
                                   abs=1e-13 * velocity_scale(hl, ul, hr, ur))


def test_sample_array_matches_scalar():
    # Same kernel through the array and the scalar path: bit-identical is expected, rel=abs=0.
    xi = np.linspace(-12.0, 12.0, 41).reshape(41, 1)
    h, u = sample(1.0, 0.3, 0.1, -0.2, xi, G)
    assert h.shape == xi.shape and u.shape == xi.shape
    for k, x in enumerate(xi.ravel()):
        hs, us = sample(1.0, 0.3, 0.1, -0.2, float(x), G)
        assert h.ravel()[k] == hs and u.ravel()[k] == us


# --------------------------------------------------------------------------------------------
# 3. Dry beds
# --------------------------------------------------------------------------------------------
# Tolerances for the closed-form fans: the test evaluates the same formulas as the kernel with
# the multiplications in a different order, so results agree to a few ulps: rel=1e-13;
# abs=1e-13*H for depth and 1e-13*U for velocity (cancellation near the dry front / u = 0).
FAN_REL = 1e-13


@pytest.mark.parametrize("hl, ul, ur", [(2.0, 0.5, 3.0), (1.0, 0.0, 0.0), (0.2, -3.0, -7.0)])
def test_dry_right_ritter_fan(hl, ul, ur):
    # Reference: Toro (2001) ch. 5 dry-bed solution / Ritter (1892): front speed uL + 2 aL; in
    # the fan h = (uL + 2 aL - xi)^2 / (9 g), u = (uL + 2 aL + 2 xi) / 3; dry (0, 0) beyond.
    al = math.sqrt(G * hl)
    front = ul + 2.0 * al
    h_star, u_star = star_state(hl, ul, 0.0, ur, G)
    assert h_star == 0.0
    assert u_star == pytest.approx(front, rel=FAN_REL,
                                   abs=FAN_REL * velocity_scale(hl, ul, 0.0, ur))
    H = depth_scale(hl, ul, 0.0, ur)
    U = velocity_scale(hl, ul, 0.0, ur)
    xi = np.linspace(ul - al, front, 33)[1:-1]
    h, u = sample(hl, ul, 0.0, ur, xi, G)
    np.testing.assert_allclose(h, (ul + 2.0 * al - xi) ** 2 / (9.0 * G), rtol=FAN_REL,
                               atol=FAN_REL * H)
    np.testing.assert_allclose(u, (ul + 2.0 * al + 2.0 * xi) / 3.0, rtol=FAN_REL, atol=FAN_REL * U)
    # Undisturbed left of the head, dry beyond the front (dry points carry zero velocity).
    assert sample(hl, ul, 0.0, ur, ul - al - 1e-9, G) == (hl, ul)
    assert sample(hl, ul, 0.0, ur, front + 1e-9, G) == (0.0, 0.0)


def test_ritter_dam_break_at_the_dam():
    # Reference: Ritter (1892): at the dam site (xi = 0) h = 4 h0 / 9 and u = 2/3 sqrt(g h0).
    # Closed form, a few ulps: rel=1e-13, abs=0 (neither value is near zero).
    h0 = 1.7
    h, u = sample(h0, 0.0, 0.0, 0.0, 0.0, G)
    assert h == pytest.approx(4.0 * h0 / 9.0, rel=1e-13, abs=0.0)
    assert u == pytest.approx(2.0 / 3.0 * math.sqrt(G * h0), rel=1e-13, abs=0.0)


@pytest.mark.parametrize("hr, ur, ul", [(2.0, -0.5, -3.0), (1.0, 0.0, 0.0), (0.2, 3.0, 7.0)])
def test_dry_left_mirror_fan(hr, ur, ul):
    # Reference: Toro (2001) ch. 5 dry-bed solution, dry bed on the left: front uR - 2 aR; in
    # the fan h = (-uR + 2 aR + xi)^2 / (9 g), u = (uR - 2 aR + 2 xi) / 3.  Tolerances: FAN_REL.
    ar = math.sqrt(G * hr)
    front = ur - 2.0 * ar
    h_star, u_star = star_state(0.0, ul, hr, ur, G)
    assert h_star == 0.0
    assert u_star == pytest.approx(front, rel=FAN_REL,
                                   abs=FAN_REL * velocity_scale(0.0, ul, hr, ur))
    H = depth_scale(0.0, ul, hr, ur)
    U = velocity_scale(0.0, ul, hr, ur)
    xi = np.linspace(front, ur + ar, 33)[1:-1]
    h, u = sample(0.0, ul, hr, ur, xi, G)
    np.testing.assert_allclose(h, (-ur + 2.0 * ar + xi) ** 2 / (9.0 * G), rtol=FAN_REL,
                               atol=FAN_REL * H)
    np.testing.assert_allclose(u, (ur - 2.0 * ar + 2.0 * xi) / 3.0, rtol=FAN_REL, atol=FAN_REL * U)
    assert sample(0.0, ul, hr, ur, ur + ar + 1e-9, G) == (hr, ur)
    assert sample(0.0, ul, hr, ur, front - 1e-9, G) == (0.0, 0.0)


@pytest.mark.parametrize("hl, ul, hr, ur", [
    (1.0, -6.0, 0.5, 6.0),
    (2.0, -10.0, 2.0, 10.0),
    (0.01, 0.0, 0.04, 2.0),
])
def test_dry_middle(hl, ul, hr, ur):
    # Reference: Toro (2001) ch. 5, dry bed generated in the middle: when uR - uL >= 2 (aL + aR)
    # two rarefactions leave a dry region between the fronts uL + 2 aL and uR - 2 aR.
    # Tolerances as FAN_REL above.
    al = math.sqrt(G * hl)
    ar = math.sqrt(G * hr)
    assert ur - ul >= 2.0 * (al + ar)  # the case is a dry middle
    left_front = ul + 2.0 * al
    right_front = ur - 2.0 * ar
    h_star, u_star = star_state(hl, ul, hr, ur, G)
    assert h_star == 0.0
    H = depth_scale(hl, ul, hr, ur)
    U = velocity_scale(hl, ul, hr, ur)
    # The returned velocity is the mid-speed of the dry gap (documented in star_state).
    assert u_star == pytest.approx(0.5 * (left_front + right_front), rel=FAN_REL,
                                   abs=FAN_REL * U)
    gap = np.linspace(left_front, right_front, 9)[1:-1]
    h, u = sample(hl, ul, hr, ur, gap, G)
    assert np.all(h == 0.0) and np.all(u == 0.0)
    xi = np.linspace(ul - al, left_front, 17)[1:-1]
    h, u = sample(hl, ul, hr, ur, xi, G)
    np.testing.assert_allclose(h, (ul + 2.0 * al - xi) ** 2 / (9.0 * G), rtol=FAN_REL,
                               atol=FAN_REL * H)
    np.testing.assert_allclose(u, (ul + 2.0 * al + 2.0 * xi) / 3.0, rtol=FAN_REL, atol=FAN_REL * U)
    xi = np.linspace(right_front, ur + ar, 17)[1:-1]
    h, u = sample(hl, ul, hr, ur, xi, G)
    np.testing.assert_allclose(h, (-ur + 2.0 * ar + xi) ** 2 / (9.0 * G), rtol=FAN_REL,
                               atol=FAN_REL * H)
    np.testing.assert_allclose(u, (ur - 2.0 * ar + 2.0 * xi) / 3.0, rtol=FAN_REL, atol=FAN_REL * U)


def test_star_depth_vanishes_continuously_at_the_dry_middle_threshold():
    # Reference: Toro (2001) ch. 5, two-rarefaction solution (exact when h* <= hL, hR): just
    # below the threshold h* = (0.5 (aL + aR) - 0.25 (uR - uL))^2 / g -> 0.  With
    # uR - uL = 2 (aL + aR)(1 - e), h* = (aL + aR)^2 e^2 / (4 g).  Rounding of uR - uL (1 ulp
    # of U ~ 2e-15 m/s) against the gap (aL + aR) e / 2 ~ 2.6e-6 m/s gives rel ~ 1e-9 in a*,
    # hence rel=1e-8, abs=0.
    hl, hr, e = 1.0, 0.5, 1e-6
    al, ar = math.sqrt(G * hl), math.sqrt(G * hr)
    ul = -(al + ar) * (1.0 - e)
    ur = (al + ar) * (1.0 - e)
    h, _ = star_state(hl, ul, hr, ur, G)
    assert h == pytest.approx((al + ar) ** 2 * e * e / (4.0 * G), rel=1e-8, abs=0.0)


@pytest.mark.parametrize("scale", [1e-3, 1e-9, 1e-50, 1e-100, 1e-155, 1e-200, 1e-300,
                                   1e3, 1e50, 1e100])
def test_froude_scaling_of_stoker_case(scale):
    # Reference: the shallow-water equations are invariant under h -> s h, u -> sqrt(s) u, so
    # the Stoker problem (1, 0 | 0.1, 0) scaled by s has the scaled star state.  Newton to
    # machine precision in both: rel=1e-12, abs=0 (nothing is near zero relative to its scale).
    # Every scale here is a representable problem whose answer is representable.
    h1, u1 = star_state(1.0, 0.0, 0.1, 0.0, G)
    h, u = star_state(scale, 0.0, 0.1 * scale, 0.0, G)
    assert h == pytest.approx(scale * h1, rel=1e-12, abs=0.0)
    assert u == pytest.approx(math.sqrt(scale) * u1, rel=1e-12, abs=0.0)


# Down to 1e-300 m; not subnormal depths (5e-324): there g hr itself keeps only a few bits, so no
# rel=1e-12 answer exists to compare with.
@pytest.mark.parametrize("hr", [1e-60, 1e-100, 1e-110, 1e-150, 1e-200, 1e-300])
def test_thin_layer_shock_asymptotics(hr):
    # Reference: Toro's depth function for a shock running onto a layer hr << h* << hl:
    # f_R(h) = h sqrt(g / (2 hr)) (1 + O(hr/h)), f_L(h) = -2 aL + 2 sqrt(g h), so
    #   h* = 2 sqrt(2 hl hr) (1 + O(sqrt(h*/hl))),   u* = 2 aL (1 + O(sqrt(h*/hl))).
    # For hr <= 1e-60 the O() terms are below 1e-14, so rel=1e-12 (Newton to machine
    # precision), abs=0.  (The limit hr -> 0 is the dry-bed front speed uL + 2 aL.)
    hl = 1.0
    h, u = star_state(hl, 0.0, hr, 0.0, G)
    assert h == pytest.approx(2.0 * math.sqrt(2.0 * hl * hr), rel=1e-12, abs=0.0)
    assert u == pytest.approx(2.0 * math.sqrt(G * hl), rel=1e-12, abs=0.0)


@pytest.mark.parametrize("ul, ur", [(0.0, 0.0), (3.0, -2.0), (-1.0, 4.0)])
def test_both_dry_is_zero(ul, ur):
    # Exact by construction (no arithmetic): rel=abs=0.
    assert star_state(0.0, ul, 0.0, ur, G) == (0.0, 0.0)
    h, u = sample(0.0, ul, 0.0, ur, np.array([-30.0, -1.0, 0.0, 2.5, 30.0]), G)
    assert np.all(h == 0.0) and np.all(u == 0.0)


# --------------------------------------------------------------------------------------------
# 4. Property tests over random states
# --------------------------------------------------------------------------------------------
@HYPOTHESIS
@given(hl=all_depths, ul=velocities, hr=all_depths, ur=velocities, xi=positions)
def test_sample_is_physical(hl, ul, hr, ur, xi):
    # Depth >= 0 and never NaN, velocity finite, everywhere (exact checks, no tolerance).
    h_star, u_star = star_state(hl, ul, hr, ur, G)
    assert math.isfinite(h_star) and h_star >= 0.0
    assert math.isfinite(u_star)
    xis = np.array([xi, -30.0, -3.0, 0.0, 3.0, 30.0, u_star])
    h, u = sample(hl, ul, hr, ur, xis, G)
    assert np.all(np.isfinite(h)) and np.all(h >= 0.0)
    assert np.all(np.isfinite(u))
    hs, us = sample(hl, ul, hr, ur, xi, G)
    assert math.isfinite(hs) and hs >= 0.0 and math.isfinite(us)


def _shocks(hl, ul, hr, ur, h_star, u_star):
    """(side, data depth, data velocity, shock speed S, xi on the data side, xi in the star
    region or None) for each shock.  The star-side point is the midpoint of the contact u* and
    S; None when S - u* is below 1e-12 U: S is computed (here and in the kernel, in different
    orders) to a few ulps of U, so a narrower star region is not resolved by the rounding and
    which state is returned there is immaterial (a shock onto a layer h_K < 1e-12 h*)."""
    out = []
    if hl > 0.0 and hr > 0.0 and h_star > 0.0:
        al = math.sqrt(G * hl)
        ar = math.sqrt(G * hr)
        resolved = 1e-12 * velocity_scale(hl, ul, hr, ur)
        if h_star > hl:
            s = ul - al * math.sqrt((h_star + hl) * h_star / (2.0 * hl * hl))
            out.append(("left", hl, ul, s, s - 1e-9 * max(1.0, abs(s)),
                        0.5 * (s + u_star) if u_star - s > resolved else None))
        if h_star > hr:
            s = ur + ar * math.sqrt((h_star + hr) * h_star / (2.0 * hr * hr))
            out.append(("right", hr, ur, s, s + 1e-9 * max(1.0, abs(s)),
                        0.5 * (s + u_star) if s - u_star > resolved else None))
    return out


@HYPOTHESIS
@given(hl=depths, ul=velocities, hr=depths, ur=velocities)
def test_rankine_hugoniot_across_sampled_shocks(hl, ul, hr, ur):
    # Reference: Toro (2001) ch. 5 (shock relations), the conservation-law jump conditions
    #   mass:      S (h* - hK)         = h* u* - hK uK
    #   momentum:  S (h* u* - hK uK)   = h* u*^2 + g h*^2/2 - hK uK^2 - g hK^2/2
    # with S_L = uL - aL sqrt((h* + hL) h* / (2 hL^2)) and
    #      S_R = uR + aR sqrt((h* + hR) h* / (2 hR^2)), on the states sampled either side of S.
    # Residuals are compared with the rounding scale: the sum of the magnitudes of the terms,
    # each velocity (u*, S, uK) taken as |v| + U because it carries an absolute rounding error
    # of a few eps U (u* is a sum of terms of size U and may cancel to ~0).  With h*, u* at
    # machine precision each side is a handful of float64 operations, so the residual is
    # O(10 eps) of that scale (a scan of 2e4 random problems with a correct root gives a median
    # of 1e-16); rel=1e-12 (abs=0 beyond that scale) leaves a wide margin while still failing
    # for any error in h* or u* above ~1e-12 relative.
    h_star, u_star = star_state(hl, ul, hr, ur, G)
    for side, hk, uk, s, xi_data, xi_star in _shocks(hl, ul, hr, ur, h_star, u_star):
        h_a, u_a = sample(hl, ul, hr, ur, xi_data, G)
        assert (h_a, u_a) == (hk, uk), side
        if xi_star is not None:
            assert sample(hl, ul, hr, ur, xi_star, G) == (h_star, u_star), side
        h_b, u_b = h_star, u_star
        mass_l = s * (h_b - h_a)
        mass_r = h_b * u_b - h_a * u_a
        U = velocity_scale(hl, ul, hr, ur)
        vs, va, vb = abs(s) + U, abs(u_a) + U, abs(u_b) + U
        mass_scale = vs * (h_b + h_a) + h_b * vb + h_a * va
        assert abs(mass_l - mass_r) <= 1e-12 * mass_scale, side
        mom_l = s * (h_b * u_b - h_a * u_a)
        mom_r = (h_b * u_b ** 2 + 0.5 * G * h_b ** 2) - (h_a * u_a ** 2 + 0.5 * G * h_a ** 2)
        mom_scale = (vs * (h_b * vb + h_a * va) + h_b * vb ** 2 + h_a * va ** 2
                     + 0.5 * G * (h_b ** 2 + h_a ** 2))
        assert abs(mom_l - mom_r) <= 1e-12 * mom_scale, side


@HYPOTHESIS
@given(hl=depths, ul=velocities, hr=depths, ur=velocities, xi=positions)
def test_reflection_symmetry(hl, ul, hr, ur, xi):
    # Reference: invariance of the shallow-water equations under x -> -x, u -> -u.
    # The mirrored problem runs the same formulas in a different order (other Newton start and
    # iterates), so results agree to Newton's machine-precision convergence, not bit for bit:
    # rel=1e-12 for h and u; abs=1e-12*H for h (the fan depth near a dry front is a difference of
    # O(U) speeds, squared) and abs=1e-12*U for u (it can cancel to 0).
    # Sampling points exactly on a wave (where the solution jumps) are excluded by construction:
    # xi is moved off any discontinuity by more than the rounding of its position.
    H = depth_scale(hl, ul, hr, ur)
    U = velocity_scale(hl, ul, hr, ur)
    h_star, u_star = star_state(hl, ul, hr, ur, G)
    hm, um = star_state(hr, -ur, hl, -ul, G)
    assert hm == pytest.approx(h_star, rel=1e-12, abs=1e-12 * H)
    assert -um == pytest.approx(u_star, rel=1e-12, abs=1e-12 * U)
    # Discontinuities of (h, u): shocks and dry fronts (where u jumps to 0).
    jumps = [s for _, _, _, s, _, _ in _shocks(hl, ul, hr, ur, h_star, u_star)]
    if hl > 0.0:
        jumps.append(ul + 2.0 * math.sqrt(G * hl))
    if hr > 0.0:
        jumps.append(ur - 2.0 * math.sqrt(G * hr))
    for s in jumps:
        if abs(xi - s) <= 1e-9 * (1.0 + abs(s)):
            xi = s + 2e-9 * (1.0 + abs(s))
    h, u = sample(hl, ul, hr, ur, xi, G)
    hm, um = sample(hr, -ur, hl, -ul, -xi, G)
    assert hm == pytest.approx(h, rel=1e-12, abs=1e-12 * H)
    assert -um == pytest.approx(u, rel=1e-12, abs=1e-12 * U)


def _fan_edges(hl, ul, hr, ur, h_star, u_star):
    """(xi of a rarefaction head or tail or a dry front, whether u is continuous there, the
    half-width of the neighbourhood that holds no other edge or wave)."""
    edges = []
    al = math.sqrt(G * hl)
    ar = math.sqrt(G * hr)
    # A fan ending at a dry front spans 3 a_K (head uK -+ aK, front uK +- 2 aK); the depth is
    # continuous on both sides of the front (dry ground or the other side's fan), u is not.
    if hl > 0.0 and (hr <= 0.0 or h_star <= 0.0):
        edges += [(ul - al, True, 1.5 * al), (ul + 2.0 * al, False, math.inf)]
    if hr > 0.0 and (hl <= 0.0 or h_star <= 0.0):
        edges += [(ur + ar, True, 1.5 * ar), (ur - 2.0 * ar, False, math.inf)]
    if hl > 0.0 and hr > 0.0 and h_star > 0.0:
        # The star region extends at least a* beyond a tail before the next wave, so a*/4 keeps
        # both samples of a head or a tail clear of the other waves.
        a_star = math.sqrt(G * h_star)
        if h_star <= hl:
            edges += [(ul - al, True, 0.25 * a_star), (u_star - a_star, True, 0.25 * a_star)]
        if h_star <= hr:
            edges += [(ur + ar, True, 0.25 * a_star), (u_star + a_star, True, 0.25 * a_star)]
    return edges


@HYPOTHESIS
@given(hl=depths, ul=velocities, hr=depths, ur=velocities)
# A fan 1e-15 m/s wide (hl 1e-32 m) next to u = 2 m/s: narrower than a few ulps of xi, so no
# sample can fall inside it (found by hypothesis; the edge is skipped, not the bound loosened).
@example(hl=1.0878933733880022e-32, ul=2.0, hr=0.0, ur=0.0)
def test_continuity_across_rarefaction_edges(hl, ul, hr, ur):
    # Reference: Toro (2001) ch. 5, rarefaction fans: a fan joins its neighbours continuously,
    # with |dh/dxi| = 2a/(3g) <= 2 a_max/(3g) and |du/dxi| = 2/3 inside it, and u = 0 on the
    # dry side of a dry front by the module's convention (depth only is continuous there).
    # Samples at xi -+ d differ by at most the Lipschitz bound times 2d, plus rounding: the fan
    # evaluated at the tail reproduces h*, u* only through the Riemann invariant
    # uK +- 2aK = u* +- 2a*, i.e. to a few ulps of U: rel=0 (a difference), abs = 1e-12*H for h
    # and 1e-12*U for u.
    h_star, u_star = star_state(hl, ul, hr, ur, G)
    H = depth_scale(hl, ul, hr, ur)
    U = velocity_scale(hl, ul, hr, ur)
    a_max = math.sqrt(G * max(hl, hr))
    for x, velocity_continuous, half_width in _fan_edges(hl, ul, hr, ur, h_star, u_star):
        if half_width < 64.0 * EPS * max(1.0, abs(x)):
            # xi -+ d cannot both stay inside a neighbourhood a few ulps of xi wide
            continue
        d = min(1e-7 * max(1.0, abs(x)), half_width)
        (h0, h1), (u0, u1) = sample(hl, ul, hr, ur, np.array([x - d, x + d]), G)
        assert abs(h1 - h0) <= 2.0 * a_max / (3.0 * G) * 2.0 * d * (1.0 + 1e-9) + 1e-12 * H, x
        if velocity_continuous:
            assert abs(u1 - u0) <= 2.0 / 3.0 * 2.0 * d * (1.0 + 1e-9) + 1e-12 * U, x


def _data(h, u):
    """The state a sample returns in an undisturbed region: dry points carry zero velocity."""
    return (h, u) if h > 0.0 else (0.0, 0.0)


@HYPOTHESIS
@given(hl=depths, ul=velocities, hr=depths, ur=velocities)
def test_far_field_is_the_data(hl, ul, hr, ur):
    # Exact: far from the waves the sample returns the data themselves (rel=abs=0).  |xi| = 1e3
    # m/s lies beyond every wave (asserted through max_wave_speed, itself tested below).
    h_star, u_star = star_state(hl, ul, hr, ur, G)
    assert max_wave_speed_kernel(hl, ul, hr, ur, h_star, u_star, G) < 1e3
    assert sample(hl, ul, hr, ur, -1e3, G) == _data(hl, ul)
    assert sample(hl, ul, hr, ur, 1e3, G) == _data(hr, ur)


# --------------------------------------------------------------------------------------------
# 5. The maximum wave speed bounds every non-constant part of the solution
# --------------------------------------------------------------------------------------------
def _check_beyond_max_wave_speed(hl, ul, hr, ur):
    # Exact (rel=abs=0): two ulps beyond +-max speed the sample is the data state itself.
    h_star, u_star = star_state(hl, ul, hr, ur, G)
    speed = max_wave_speed_kernel(hl, ul, hr, ur, h_star, u_star, G)
    assert math.isfinite(speed) and speed >= 0.0
    beyond = np.nextafter(np.nextafter(speed, math.inf), math.inf)
    assert sample(hl, ul, hr, ur, -beyond, G) == _data(hl, ul)
    assert sample(hl, ul, hr, ur, beyond, G) == _data(hr, ur)
    h, u = sample(hl, ul, hr, ur, np.array([-beyond, -2.0 * beyond - 1.0]), G)
    assert np.all(h == _data(hl, ul)[0]) and np.all(u == _data(hl, ul)[1])


@HYPOTHESIS
@given(hl=depths, ul=velocities, hr=depths, ur=velocities)
def test_max_wave_speed_bounds_the_waves(hl, ul, hr, ur):
    _check_beyond_max_wave_speed(hl, ul, hr, ur)


@pytest.mark.parametrize("hl, ul, hr, ur", [
    # A shock onto a layer 1e-19 of h* thin: S and u* coincide to rounding, and the computed S
    # lies a few ulps on the wrong side of u*.  The sample (which compares xi with u* first)
    # then returns the star state a few ulps beyond max_wave_speed = |S|.
    (1.175494351e-38, 7.0, 1.0, 0.0),
    (1.0, 1.0, 1.175494351e-38, 0.0),
])
def test_max_wave_speed_bounds_the_waves_thin_layer(hl, ul, hr, ur):
    _check_beyond_max_wave_speed(hl, ul, hr, ur)


@pytest.mark.parametrize("hl, ul, hr, ur", [
    (1.0, 0.0, 0.1, 0.0),     # right shock fastest
    (0.1, 0.0, 1.0, 0.0),     # left shock fastest
    (2.0, 0.5, 0.0, 0.0),     # dry front fastest
    (1.0, -8.0, 1.0, -5.0),   # left rarefaction head fastest
])
def test_max_wave_speed_is_attained(hl, ul, hr, ur):
    # The bound is exact, not an estimate: just inside +-max speed (1e-9 relative, far above
    # rounding) the sample differs from the data on the side of the fastest wave.
    h_star, u_star = star_state(hl, ul, hr, ur, G)
    speed = max_wave_speed_kernel(hl, ul, hr, ur, h_star, u_star, G)
    inside = speed * (1.0 - 1e-9)
    left = sample(hl, ul, hr, ur, -inside, G)
    right = sample(hl, ul, hr, ur, inside, G)
    assert left != _data(hl, ul) or right != _data(hr, ur)


# --------------------------------------------------------------------------------------------
# 6. Argument checking
# --------------------------------------------------------------------------------------------
GOOD = dict(hl=1.0, ul=0.0, hr=0.5, ur=0.0, g=G)


def _call(function, **changes):
    args = dict(GOOD, **changes)
    if function is sample:
        return sample(args["hl"], args["ul"], args["hr"], args["ur"], args.get("xi", 0.0),
                      args["g"])
    return star_state(args["hl"], args["ul"], args["hr"], args["ur"], args["g"])


@pytest.mark.parametrize("function", [star_state, sample])
@pytest.mark.parametrize("name", ["hl", "hr"])
@pytest.mark.parametrize("value", [-1.0, -1e-300, math.nan, math.inf, -math.inf])
def test_bad_depth_rejected_with_its_name(function, name, value):
    with pytest.raises(ValueError, match=rf"^{name}\b") as info:
        _call(function, **{name: value})
    other = "hr" if name == "hl" else "hl"
    assert other not in str(info.value)


@pytest.mark.parametrize("function", [star_state, sample])
@pytest.mark.parametrize("name", ["ul", "ur"])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_velocity_rejected(function, name, value):
    with pytest.raises(ValueError, match=rf"^{name}\b.*finite"):
        _call(function, **{name: value})


@pytest.mark.parametrize("function", [star_state, sample])
@pytest.mark.parametrize("g", [0.0, -9.81, math.nan, math.inf])
def test_bad_gravity_rejected(function, g):
    with pytest.raises(ValueError, match=r"^g\b"):
        _call(function, g=g)


@pytest.mark.parametrize("xi", [math.nan, math.inf, np.array([0.0, math.nan])])
def test_non_finite_xi_rejected(xi):
    with pytest.raises(ValueError, match=r"xi"):
        _call(sample, xi=xi)


def test_zero_depth_and_minus_zero_accepted():
    # Depth 0 (and -0.0, which compares equal to 0) is a valid dry state, not an error.
    assert star_state(0.0, 0.0, -0.0, 0.0, G) == (0.0, 0.0)
    assert sample(1.0, 0.0, -0.0, 0.0, 1e3, G) == (0.0, 0.0)


# ---- the bulk face solver of the Glimm step ------------------------------------------------
def _face_record(hl, ul, hr, ur, gravity):
    """The face record of a step for the problems given, solved as _solve_faces solves it
    (_solve_face_record: _star_faces for all, _face_solution for the faces it hands back), and
    which faces the four-at-a-time solver kept."""
    from sloshing import _kernels as k
    faces = np.zeros((k.N_FACE_FIELDS, hl.size))
    faces[k.FACE_HL], faces[k.FACE_UL], faces[k.FACE_HR], faces[k.FACE_UR] = hl, ul, hr, ur
    faces[k.FACE_G] = gravity
    k._solve_face_record(0, hl.size, faces)
    return faces, faces[k.FACE_FALLBACK] == 0.0


def _problem_mix(rng, n):
    """Weak waves (sloshing), strong ones (depth ratio 10, 3 m/s) and dry sides, in one array."""
    third = n // 3
    hl = np.concatenate([4.0 * (1 + 0.01 * rng.uniform(-1, 1, third)),
                         4.0 * 10 ** rng.uniform(-1, 0, third), rng.uniform(0, 6, n - 2 * third)])
    hr = np.concatenate([4.0 * (1 + 0.01 * rng.uniform(-1, 1, third)),
                         4.0 * 10 ** rng.uniform(-1, 0, third), rng.uniform(0, 6, n - 2 * third)])
    ul = np.concatenate([rng.uniform(-0.05, 0.05, third), rng.uniform(-3, 3, n - third)])
    ur = np.concatenate([rng.uniform(-0.05, 0.05, third), rng.uniform(-3, 3, n - third)])
    dry = 2 * third + np.arange(0, n - 2 * third, 4)
    hl[dry] = 0.0
    ul[dry] = 0.0
    hr[dry + 1] = 0.0
    ur[dry + 1] = 0.0
    return hl, ul, hr, ur


def test_bulk_face_solver_matches_the_exact_solver():
    """The four-at-a-time face solver (_star_faces, its first-order corrected second Newton step,
    and the faces it hands to _face_solution) against star_state_kernel and
    max_wave_speed_kernel on 3000 problems. Reference: the exact solver itself; rtol 1e-14
    (a few tens of ulps: the two evaluate the same root along different rounding paths), and
    the bulk path must take every weak-wave problem (it is what makes the Glimm step fast)."""
    from sloshing import _kernels as k
    rng = np.random.default_rng(20261215)
    hl, ul, hr, ur = _problem_mix(rng, 3000)
    faces, bulk = _face_record(hl, ul, hr, ur, G)
    assert bulk[:1000].all()
    assert not bulk[hl == 0.0].any() and not bulk[hr == 0.0].any()
    for f in range(hl.size):
        h_ref, u_ref = k.star_state_kernel(hl[f], ul[f], hr[f], ur[f], G)
        speed_ref = k.max_wave_speed_kernel(hl[f], ul[f], hr[f], ur[f], h_ref, u_ref, G)
        assert faces[k.FACE_HS, f] == pytest.approx(h_ref, rel=1e-14, abs=1e-14)
        assert faces[k.FACE_US, f] == pytest.approx(u_ref, rel=1e-14, abs=1e-14)
        assert faces[k.FACE_SPEED, f] == pytest.approx(speed_ref, rel=1e-14, abs=1e-14)


def test_sampled_face_record_matches_the_exact_sample():
    """_sample_record (branch-free, from the face record) against sample() at x/t spread over
    every wave of 3000 problems. Reference: the exact self-similar solution; atol 1e-12 m and
    m/s (rounding of the fans, below 1e-13 of the speeds), and the rare point within 1e-9 of a
    wave front is skipped (there the two sides of the front are both right)."""
    from sloshing import _kernels as k
    rng = np.random.default_rng(7)
    hl, ul, hr, ur = _problem_mix(rng, 3000)
    faces, _ = _face_record(hl, ul, hr, ur, G)
    fronts = faces[[k.FACE_LEFT_LO, k.FACE_LEFT_HI, k.FACE_RIGHT_LO, k.FACE_RIGHT_HI]]
    checked = 0
    for f in range(hl.size):
        for xi in np.linspace(-1.2, 1.2, 9) * max(faces[k.FACE_SPEED, f], 1.0):
            if np.min(np.abs(fronts[:, f] - xi)) < 1e-9:
                continue
            h, u = k._face_sample(faces, f, xi)
            h_ref, u_ref = sample(hl[f], ul[f], hr[f], ur[f], xi, G)
            assert h == pytest.approx(h_ref, abs=1e-12)
            assert u == pytest.approx(u_ref, abs=1e-12)
            checked += 1
    assert checked > 0.99 * 9 * hl.size


def _toro_f(h, h_side, g=G):
    """Toro's f_K(h*) (rarefaction or shock branch), depth form."""
    if h <= h_side:
        return 2.0 * (math.sqrt(g * h) - math.sqrt(g * h_side))
    return (h - h_side) * math.sqrt(0.5 * g * (h + h_side) / (h * h_side))


def test_bulk_face_solver_near_the_shock_threshold():
    """Problems built so that the star depth lies just above or just below one side's depth
    (a vanishing shock or rarefaction, relative offsets 1e-9 to 1e-3): where the branch of a
    side is decided, the bulk solver's star state and fastest speed must still be the exact
    ones (rtol 1e-13) or the face must go to the one-at-a-time solver. Reference: the data are
    made from the chosen star depth with Toro's f_K, so u_R = u_L - f_L(h*) - f_R(h*) exactly."""
    from sloshing import _kernels as k
    problems = []
    for hr in (0.5, 0.9, 1.0, 1.3, 2.0):
        for offset in (-1e-3, -1e-6, -1e-9, 1e-9, 1e-6, 1e-3):
            for side_depth in (1.0, hr):
                h_star = side_depth * (1.0 + offset)
                ur = 0.0 - _toro_f(h_star, 1.0) - _toro_f(h_star, hr)
                problems.append((1.0, 0.0, hr, ur, h_star))
    hl, ul, hr, ur, h_star = (np.array(column) for column in zip(*problems))
    faces, _ = _face_record(hl, ul, hr, ur, G)
    for f in range(hl.size):
        h_ref, u_ref = k.star_state_kernel(hl[f], ul[f], hr[f], ur[f], G)
        assert h_ref == pytest.approx(h_star[f], rel=1e-12)
        speed_ref = k.max_wave_speed_kernel(hl[f], ul[f], hr[f], ur[f], h_ref, u_ref, G)
        assert faces[k.FACE_HS, f] == pytest.approx(h_ref, rel=1e-13)
        assert faces[k.FACE_US, f] == pytest.approx(u_ref, rel=1e-13, abs=1e-13)
        assert faces[k.FACE_SPEED, f] == pytest.approx(speed_ref, rel=1e-13)
