"""Compiled kernels of the 1-D water model and the exact Riemann solver.

Every function takes only arrays, floats and ints. numba's on-disk cache (``cache=True``) keys a
function on its own source file only, so a kernel that inlines a kernel of another module keeps
running a stale copy after that module is edited. The 1-D kernels therefore live in this one
module; the 2-D sweeps (``_kernels2d.py``) inline the face solver from here and guard against the
stale cache with a digest of this file (see there).

Contents
--------
* the generalised van der Corput sequence (Glimm's sampling numbers);
* Toro's exact Riemann solver for the 1-D shallow-water equations with a passively advected
  tangential velocity: ``star_state_kernel``, ``sample_star_kernel``, ``sample_kernel``,
  ``max_wave_speed_kernel``;
* the apparent accelerations felt by the water in the ship-fixed frame (``forcing_fields``);
* the 1-D Glimm random-choice time loop (``advance_glimm1d``): one exact Riemann problem per face
  on hydrostatically reconstructed face states (``_reconstruct``), solved in bulk four faces at a
  time (``_star_faces``), a sampled update whose
  expectation is conservative and well balanced, bed friction, and the volume correction that
  keeps the volume equal to its initial value plus the water through open boundaries;
* the loads of the water on the ship (``pressure_loads``, ``momentum_loads``).

Status codes returned by ``advance_glimm1d`` are listed in ``STATUS_MESSAGES`` of ``glimm1d.py``.
"""
import math

import numpy as np
from numba import njit, prange

# Indices of the motion table columns (one row per time).
MOTION_TIME, MOTION_ROLL, MOTION_RATE, MOTION_ACC, MOTION_SWAY_ACC, MOTION_HEAVE_ACC = range(6)

# Indices of the term-weight vector (1.0 = term on, 0.0 = off).
TERM_HEEL_GRAVITY = 0        # g sin(phi) along the deck, g cos(phi) normal (off: g normal, none along)
TERM_TRANSLATION = 1         # sway/heave acceleration of G: -a_Oy along, +a_Oz normal
TERM_ROLL_ACC_TANGENTIAL = 2  # +roll_acc * z along the deck
TERM_ROLL_ACC_NORMAL = 3     # +roll_acc * y normal to the deck (the variation of G across the tank)
TERM_CENTRIPETAL = 4         # +rate^2 * y along, -rate^2 * z normal
TERM_CORIOLIS = 5            # +2 rate v normal (the 2 rate w along the deck is zero in shallow water)
N_TERMS = 6

BOUNDARY_WALL = 0
BOUNDARY_OPEN = 1

# Face ground of the hydrostatic reconstruction: centred between the two cells' grounds when both
# columns are at least this many ground jumps deep, moving to the upper ground as the thinner one
# vanishes (see face_states).
CENTRED_GROUND_DEPTH_RATIO = 2.0

STATUS_OK = 0
STATUS_NONPOSITIVE_NORMAL_GRAVITY = 1
STATUS_NONFINITE_STATE = 2
STATUS_STEP_LIMIT = 3


# --------------------------------------------------------------------------------------------
# Sampling sequence
# --------------------------------------------------------------------------------------------
@njit(cache=True)
def van_der_corput_kernel(n, k1, k2):
    """Generalised van der Corput number: the base-k1 digits of n, each multiplied by k2 mod k1,
    mirrored about the radix point. (k1, k2) = (5, 3) gives 0.6, 0.2, 0.8, 0.4, 0.12, ...

    While k1**digits <= 2**53 the number is an integer ratio divided once, so it is correctly
    rounded (0.6, not 0.6000000000000001); beyond, it is summed from the last digit inwards, which
    is within an ulp or two and never overflows (any non-negative int64 n)."""
    numerator = 0
    denominator = 1
    m = n
    while m > 0 and denominator <= 9007199254740992 // k1:
        numerator = numerator * k1 + (k2 * (m % k1)) % k1
        denominator *= k1
        m //= k1
    if m == 0:
        return numerator / denominator
    digits = np.empty(64, dtype=np.int64)
    count = 0
    m = n
    while m > 0:
        digits[count] = (k2 * (m % k1)) % k1
        count += 1
        m //= k1
    theta = 0.0
    for j in range(count - 1, -1, -1):
        theta = (digits[j] + theta) / k1
    return theta


# --------------------------------------------------------------------------------------------
# Exact Riemann solver (Toro 2001, "Shock-capturing methods for free-surface shallow flows", ch. 5)
# --------------------------------------------------------------------------------------------
# The star state is found in the celerity c = sqrt(g h*): there the rarefaction branch of Toro's
# f_K is linear, 2 (c - a_K), and the shock branch (h - h_K) sqrt(g (h + h_K) / (2 h h_K)) reads
#     f_K(c) = c (r - 1/r) R,   r = c / a_K >= 1,   R = sqrt((1 + 1/r^2) / 2),
# which costs one square root and one division (derivative included) against the depth form's one
# and three, leaves the rarefaction side free, and forms no product of two depths or celerities,
# so extreme (valid) states neither under- nor overflow. F(c) = f_L + f_R + u_R - u_L is
# increasing and convex, so Newton from the two-rarefaction root (an upper bound) descends
# monotonically onto the root. It stops once its last correction is below this fraction of c:
# the error left is then of order (1e-8)^2, machine precision without a wasted step.
_NEWTON_RELATIVE_STEP = 1e-8
_NEWTON_MAX_ITERATIONS = 60
STRONG_SHOCK_RATIO = 8.0
_ONE_THIRD = 1.0 / 3.0


@njit(cache=True, inline="always")
def _celerity_function(c, inverse_c, ak, inverse_ak):
    """f_K and df_K/dc at star celerity c (its inverse given) for the side of celerity ak (its
    inverse given): rarefaction branch for c <= ak, shock branch otherwise, with
    rho = 1/r = ak / c: f = c (r - rho) R, df/dc = (r (2 + rho^2) + rho^3) / (2 R)."""
    if c <= ak:
        return 2.0 * (c - ak), 2.0
    rho = ak * inverse_c
    r = c * inverse_ak
    rho2 = rho * rho
    root = math.sqrt(0.5 * (1.0 + rho2))
    return c * (r - rho) * root, (r * (2.0 + rho2) + rho * rho2) * 0.5 / root


@njit(cache=True)
def star_state_kernel(depth_left, velocity_left, depth_right, velocity_right, gravity):
    """Exact star-region depth and velocity of the shallow-water Riemann problem.

    Dry cases return depth 0 and, as velocity, the speed of the wet/dry front (dry left or right),
    the mid-speed of the dry gap (dry middle), or 0 (both dry). No argument checking: the Python
    entry point ``sloshing.riemann.star_state`` checks.
    """
    hl = depth_left
    hr = depth_right
    ul = velocity_left
    ur = velocity_right
    if hl <= 0.0 and hr <= 0.0:
        return 0.0, 0.0
    if hl <= 0.0:
        return 0.0, ur - 2.0 * math.sqrt(gravity * hr)
    if hr <= 0.0:
        return 0.0, ul + 2.0 * math.sqrt(gravity * hl)
    if hl == hr and ul == ur:
        return hl, ul
    h, u, _, _ = _star_state_wet(hl, ul, hr, ur, math.sqrt(gravity * hl),
                                 math.sqrt(gravity * hr), gravity)
    return h, u


@njit(cache=True, inline="always")
def _star_state_wet(hl, ul, hr, ur, al, ar, gravity):
    """``star_state_kernel`` for two wet states whose celerities al = sqrt(g hl), ar = sqrt(g hr)
    the caller already has (the Glimm step needs them for its time step too); also returns the
    star celerity sqrt(g h*) (0 for a dry middle) and the number of evaluations of F the Newton
    iteration took (0 for the closed forms; the benchmarks count them)."""
    du = ur - ul
    if du >= 2.0 * (al + ar):
        # Depth positivity fails: two rarefactions with a dry bed between them.
        return 0.0, 0.5 * ((ul + 2.0 * al) + (ur - 2.0 * ar)), 0.0, 0
    # Two-rarefaction depth: exact when it lies below both data depths, and an upper bound on the
    # true star depth otherwise (the shock branch of f_K lies above the rarefaction branch).
    a_tr = 0.5 * (al + ar) - 0.25 * du
    a_min = al if al < ar else ar
    if a_tr <= a_min:
        return a_tr * a_tr / gravity, 0.5 * (ul + ur) + al - ar, a_tr, 0
    # At least one shock: the root lies in (a_min, a_tr], and Newton starts from a_tr, tight for
    # the weak and moderate waves of a sloshing tank. Far above the root F grows like c^2 and
    # Newton only halves c per step, so for a shock onto a much thinner layer (celerities more
    # than STRONG_SHOCK_RATIO apart) or a collision much faster than both celerities it starts
    # from Toro's two-shock estimate instead, which has the right order of magnitude there
    # (h* ~ 2 sqrt(2 h_L h_R) onto a thin layer).
    lower = a_min
    upper = a_tr
    c = a_tr
    a_max = al if al > ar else ar
    if a_max > STRONG_SHOCK_RATIO * a_min or a_tr > STRONG_SHOCK_RATIO * a_max:
        h_tr = a_tr * a_tr / gravity
        # g_K = sqrt(g (h + h_K) / (2 h h_K)) as sqrt((h + h_K) / (2 h)) g / a_K: the product
        # h h_K would underflow for extreme (valid) depths.
        gl = math.sqrt(0.5 * (h_tr + hl) / h_tr) * gravity / al
        gr = math.sqrt(0.5 * (h_tr + hr) / h_tr) * gravity / ar
        h_ts = (gl * hl + gr * hr - du) / (gl + gr)
        c_ts = math.sqrt(gravity * h_ts) if h_ts > 0.0 else 0.0
        if c_ts > lower and c_ts < upper:
            c = c_ts
    # c stays in the bracket, below a_tr: a side at least as fast stays on its rarefaction
    # branch and never needs its inverse celerity.
    inverse_al = 1.0 / al if al < a_tr else 0.0
    inverse_ar = 1.0 / ar if ar < a_tr else 0.0
    passes = 0
    for _ in range(_NEWTON_MAX_ITERATIONS):
        passes += 1
        inverse_c = 1.0 / c
        fl, dfl = _celerity_function(c, inverse_c, al, inverse_al)
        fr, dfr = _celerity_function(c, inverse_c, ar, inverse_ar)
        residual = fl + fr + du
        if residual == 0.0:
            break
        if residual > 0.0:
            upper = c
        else:
            lower = c
        step = residual / (dfl + dfr)
        c_new = c - step
        newton = True
        if not (c_new >= lower and c_new <= upper):
            # Safeguard (rounding near the root only, as Newton descends monotonically): stay in
            # the bracket, geometric bisection when it spans decades. Only a Newton step may end
            # the iteration.
            newton = False
            if upper > 4.0 * lower:
                c_new = math.sqrt(lower) * math.sqrt(upper)
            else:
                c_new = 0.5 * (lower + upper)
            step = c - c_new
        if c_new == c:
            break
        c = c_new
        if newton and abs(step) <= _NEWTON_RELATIVE_STEP * c:
            # f_R - f_L at the new celerity from the derivatives already at hand: the neglected
            # term is O(step^2), below rounding, and it saves a third evaluation of f.
            return (c * c / gravity, 0.5 * (ul + ur) + 0.5 * ((fr - fl) - (dfr - dfl) * step),
                    c, passes)
    fl, _ = _celerity_function(c, 1.0 / c, al, inverse_al)
    fr, _ = _celerity_function(c, 1.0 / c, ar, inverse_ar)
    return c * c / gravity, 0.5 * (ul + ur) + 0.5 * (fr - fl), c, passes


@njit(cache=True)
def sample_star_kernel(hl, ul, vl, hr, ur, vr, h_star, u_star, xi, gravity):
    """State (depth, normal velocity, tangential velocity) at x/t = xi of the Riemann problem whose
    star state (from ``star_state_kernel``) is given. The tangential velocity is carried passively:
    the left value left of the contact (x/t = u*), the right value right of it. Dry points return
    zero velocities."""
    if hl <= 0.0 and hr <= 0.0:
        return 0.0, 0.0, 0.0
    if hl == hr and ul == ur and vl == vr:
        return hl, ul, vl
    if hr <= 0.0:
        al = math.sqrt(gravity * hl)
        if xi <= ul - al:
            return hl, ul, vl
        if xi < ul + 2.0 * al:
            a = (ul + 2.0 * al - xi) / 3.0
            return a * a / gravity, (ul + 2.0 * al + 2.0 * xi) / 3.0, vl
        return 0.0, 0.0, 0.0
    if hl <= 0.0:
        ar = math.sqrt(gravity * hr)
        if xi >= ur + ar:
            return hr, ur, vr
        if xi > ur - 2.0 * ar:
            a = (-ur + 2.0 * ar + xi) / 3.0
            return a * a / gravity, (ur - 2.0 * ar + 2.0 * xi) / 3.0, vr
        return 0.0, 0.0, 0.0
    return _sample_wet(hl, ul, vl, hr, ur, vr, math.sqrt(gravity * hl), math.sqrt(gravity * hr),
                       h_star, u_star, xi, gravity)


@njit(cache=True, inline="always")
def _wave_fronts(hl, ul, hr, ur, al, ar, h_star, u_star, a_star):
    """The x/t edges of the two waves of a problem with two wet sides (celerities al, ar; star
    celerity a_star): (left_lo, left_hi, right_lo, right_hi). A shock has both edges at its
    speed; a rarefaction runs from its head to its tail; with a dry middle the fans end at the
    dry fronts."""
    if h_star <= 0.0:
        return ul - al, ul + 2.0 * al, ur - 2.0 * ar, ur + ar
    if h_star > hl:
        left_lo = ul - al * math.sqrt(0.5 * (h_star + hl) * h_star) / hl
        left_hi = left_lo
    else:
        left_lo = ul - al
        left_hi = u_star - a_star
    if h_star > hr:
        right_hi = ur + ar * math.sqrt(0.5 * (h_star + hr) * h_star) / hr
        right_lo = right_hi
    else:
        right_lo = u_star + a_star
        right_hi = ur + ar
    return left_lo, left_hi, right_lo, right_hi


@njit(cache=True, inline="always")
def _sample_fronts(hl, ul, vl, hr, ur, vr, al, ar, h_star, u_star, left_lo, left_hi, right_lo,
                   right_hi, xi, gravity):
    """The solution at x/t = xi of a problem with two wet sides from its star state and wave
    fronts (``_wave_fronts``): no square root is left to take but in the fans."""
    if xi <= u_star:
        if xi <= left_lo:
            return hl, ul, vl
        if xi >= left_hi:
            if h_star <= 0.0:
                return 0.0, 0.0, 0.0
            return h_star, u_star, vl
        a = (ul + 2.0 * al - xi) / 3.0
        return a * a / gravity, (ul + 2.0 * al + 2.0 * xi) / 3.0, vl
    if xi >= right_hi:
        return hr, ur, vr
    if xi <= right_lo:
        if h_star <= 0.0:
            return 0.0, 0.0, 0.0
        return h_star, u_star, vr
    a = (-ur + 2.0 * ar + xi) / 3.0
    return a * a / gravity, (ur - 2.0 * ar + 2.0 * xi) / 3.0, vr


@njit(cache=True, inline="always")
def _sample_wet(hl, ul, vl, hr, ur, vr, al, ar, h_star, u_star, xi, gravity):
    """``sample_star_kernel`` for two wet states with their celerities al, ar at hand."""
    left_lo, left_hi, right_lo, right_hi = _wave_fronts(hl, ul, hr, ur, al, ar, h_star, u_star,
                                                        math.sqrt(gravity * h_star))
    return _sample_fronts(hl, ul, vl, hr, ur, vr, al, ar, h_star, u_star, left_lo, left_hi,
                          right_lo, right_hi, xi, gravity)


@njit(cache=True)
def sample_kernel(hl, ul, vl, hr, ur, vr, xi, gravity):
    """Exact self-similar solution at x/t = xi: (depth, normal velocity, tangential velocity)."""
    h_star, u_star = star_state_kernel(hl, ul, hr, ur, gravity)
    return sample_star_kernel(hl, ul, vl, hr, ur, vr, h_star, u_star, xi, gravity)


@njit(cache=True)
def max_wave_speed_kernel(hl, ul, hr, ur, h_star, u_star, gravity):
    """Largest |x/t| reached by any wave of the Riemann problem (shock, rarefaction head or tail,
    dry front). Used for the time step, so it is exact rather than estimated."""
    if hl <= 0.0 and hr <= 0.0:
        return 0.0
    if hr <= 0.0:
        al = math.sqrt(gravity * hl)
        return max(abs(ul - al), abs(ul + 2.0 * al))
    if hl <= 0.0:
        ar = math.sqrt(gravity * hr)
        return max(abs(ur + ar), abs(ur - 2.0 * ar))
    return _wave_speed_wet(hl, ul, hr, ur, math.sqrt(gravity * hl), math.sqrt(gravity * hr),
                           h_star, u_star, gravity)


@njit(cache=True, inline="always")
def _fastest_front(h_star, u_star, hl, hr, left_lo, left_hi, right_lo, right_hi):
    """Largest |x/t| of the wave fronts. On a shock side |u*| is included: in exact arithmetic u*
    lies between the shock speeds, but for a shock onto a very thin layer rounding can put the
    computed shock speed a few ulps past."""
    speed = max(max(abs(left_lo), abs(left_hi)), max(abs(right_lo), abs(right_hi)))
    if h_star > 0.0 and (h_star > hl or h_star > hr):
        speed = max(speed, abs(u_star))
    return speed


@njit(cache=True, inline="always")
def _wave_speed_wet(hl, ul, hr, ur, al, ar, h_star, u_star, gravity):
    """``max_wave_speed_kernel`` for two wet states with their celerities al, ar at hand."""
    left_lo, left_hi, right_lo, right_hi = _wave_fronts(hl, ul, hr, ur, al, ar, h_star, u_star,
                                                        math.sqrt(gravity * h_star))
    return _fastest_front(h_star, u_star, hl, hr, left_lo, left_hi, right_lo, right_hi)


@njit(cache=True)
def sample_many_kernel(hl, ul, hr, ur, xi, gravity, depth_out, velocity_out):
    """Exact solutions for arrays of Riemann problems (one xi each); throughput and plotting."""
    for i in range(xi.shape[0]):
        h_star, u_star = star_state_kernel(hl[i], ul[i], hr[i], ur[i], gravity)
        h, u, _ = sample_star_kernel(hl[i], ul[i], 0.0, hr[i], ur[i], 0.0, h_star, u_star,
                                     xi[i], gravity)
        depth_out[i] = h
        velocity_out[i] = u


# --------------------------------------------------------------------------------------------
# Apparent accelerations in the ship-fixed frame (docs/conventions.md)
# --------------------------------------------------------------------------------------------
@njit(cache=True)
def interpolate_motion(table, time, row_hint):
    """Linear interpolation of the motion table at ``time``; returns (roll, rate, acc, sway_acc,
    heave_acc, row) where row is a hint for the next call. Constant outside the table."""
    n_rows = table.shape[0]
    if n_rows == 1 or time <= table[0, MOTION_TIME]:
        return (table[0, 1], table[0, 2], table[0, 3], table[0, 4], table[0, 5], 0)
    if time >= table[n_rows - 1, MOTION_TIME]:
        r = n_rows - 1
        return (table[r, 1], table[r, 2], table[r, 3], table[r, 4], table[r, 5], r)
    row = row_hint
    if row < 0 or row >= n_rows - 1 or table[row, MOTION_TIME] > time:
        row = 0
    while table[row + 1, MOTION_TIME] < time:
        row += 1
    t0 = table[row, MOTION_TIME]
    t1 = table[row + 1, MOTION_TIME]
    w = (time - t0) / (t1 - t0)
    return ((1.0 - w) * table[row, 1] + w * table[row + 1, 1],
            (1.0 - w) * table[row, 2] + w * table[row + 1, 2],
            (1.0 - w) * table[row, 3] + w * table[row + 1, 3],
            (1.0 - w) * table[row, 4] + w * table[row + 1, 4],
            (1.0 - w) * table[row, 5] + w * table[row + 1, 5],
            row)


@njit(cache=True, inline="always")
def forcing_coefficients(roll, rate, acc, sway_acc, heave_acc, gravity, weights):
    """The apparent acceleration is affine in the position (y, z) and the velocity v along the
    deck; its coefficients (along_0, along_y, along_z, normal_0, normal_y, normal_z, normal_v) for
    one instant, so a step evaluates the trigonometry once, not once per cell."""
    s = math.sin(roll)
    c = math.cos(roll)
    a_oy = sway_acc * c + heave_acc * s
    a_oz = -sway_acc * s + heave_acc * c
    w_heel = weights[TERM_HEEL_GRAVITY]
    rate2 = rate * rate
    along_0 = -w_heel * gravity * s - weights[TERM_TRANSLATION] * a_oy
    along_y = weights[TERM_CENTRIPETAL] * rate2
    along_z = weights[TERM_ROLL_ACC_TANGENTIAL] * acc
    normal_0 = gravity * (w_heel * c + (1.0 - w_heel)) + weights[TERM_TRANSLATION] * a_oz
    normal_y = weights[TERM_ROLL_ACC_NORMAL] * acc
    normal_z = -weights[TERM_CENTRIPETAL] * rate2
    normal_v = weights[TERM_CORIOLIS] * 2.0 * rate
    return along_0, along_y, along_z, normal_0, normal_y, normal_z, normal_v


@njit(cache=True)
def apparent_acceleration(y, z, v, roll, rate, acc, sway_acc, heave_acc, gravity, weights):
    """Apparent acceleration felt by water at ship-frame point (y, z) moving at v along the deck.

    Returns (along, normal): ``along`` is f_y (positive toward +y), ``normal`` is G, the effective
    gravity pressing the water onto the deck (positive toward the deck). With
    a_Oy = Ydd cos(phi) + Zdd sin(phi) and a_Oz = -Ydd sin(phi) + Zdd cos(phi):
        f_y = -g sin(phi) - a_Oy + phi_dd z + phi_d^2 y
        G   =  g cos(phi) + a_Oz + phi_dd y - phi_d^2 z + 2 phi_d v
    each term scaled by its weight (TERM_* indices).
    """
    a0, ay, az, n0, ny, nz, nv = forcing_coefficients(roll, rate, acc, sway_acc, heave_acc,
                                                      gravity, weights)
    return a0 + ay * y + az * z, n0 + ny * y + nz * z + nv * v


@njit(cache=True)
def forcing_fields(depth, velocity, cell_y, floor_z, roll, rate, acc, sway_acc, heave_acc,
                   gravity, weights, along_out, normal_out):
    """Cell values of f_y and G, evaluated at each column's mid-depth z = floor_z + h/2 (the
    exact depth average of the terms linear in z). Returns False if G <= 0 anywhere."""
    coefficients = forcing_coefficients(roll, rate, acc, sway_acc, heave_acc, gravity, weights)
    ok = True
    for i in range(depth.shape[0]):
        along, normal = _column_forcing(depth[i], velocity[i], cell_y[i], floor_z, coefficients)
        along_out[i] = along
        normal_out[i] = normal
        if not normal > 0.0:
            ok = False
    return ok


@njit(cache=True, inline="always")
def _column_forcing(h, u, y, floor_z, coefficients):
    """(f_y, G) of a water column of depth h moving at u at y, at its mid-depth
    z = floor_z + h/2 (the exact depth average of the terms linear in z)."""
    a0, ay, az, n0, ny, nz, nv = coefficients
    z = floor_z + 0.5 * h
    return a0 + ay * y + az * z, n0 + ny * y + nz * z + nv * u


# --------------------------------------------------------------------------------------------
# 1-D Glimm scheme, non-staggered (Toro 2001, section 7.3), one Riemann problem per face
# --------------------------------------------------------------------------------------------
# Equations: dh/dt + d(hv)/dy = 0, d(hv)/dt + d(hv^2 + G h^2/2)/dy = h f_y, with the effective
# gravity G(y) normal to the deck and the along-deck acceleration f_y(y) from ``forcing_fields``.
#
# Equilibria. At rest the momentum equation reads d(G h^2/2)/dy = h f_y. With s = h sqrt(G) this is
# s ds/dy = s f_y / sqrt(G), i.e. s + B = const on the wet part, where the "ground"
#     B(y) = -integral of q dy,   q = f_y / sqrt(G),
# is the apparent potential of the steady forcing in units of s. It is discretised per step as
# B_0 = 0, B_i = B_(i-1) - dy (q_(i-1) + q_i) / 2 (trapezoidal).
#
# Face states (hydrostatic reconstruction, Audusse et al. 2004, in the variable s). At face
# i+1/2 between cells L = i and R = i+1, with the ground jump D = B_R - B_L, the face ground is
#     B_f = max(B_L, B_R) - w |D| / 2,   w = min(1, min(s_L, s_R) / (2 |D|)),
# i.e. the mean of the two grounds (a centred, second-order source) where both columns are at
# least two jumps deep, and Audusse's upper ground as the thinner column vanishes, so that a dry
# cell never lends water and a face depth never exceeds 1.25 times its cell's (with the mean
# ground everywhere the shoreline cell of a heeled wedge, its face depth six times its own,
# turned rounding into 0.2 m/s of sloshing within 20 s). The face gravity is
# G_f = ((sqrt(G_L) + sqrt(G_R)) / 2)^2, and the face depths are
#     h_L^f = max(0, s_L + B_L - B_f) / sqrt(G_f),   h_R^f = max(0, s_R + B_R - B_f) / sqrt(G_f),
# each side keeping its cell velocity. In equilibrium s + B is the same on both sides, so the two
# face states are equal (or both dry) and the face problem is trivial: any steady mix of heel,
# sway/heave acceleration, roll rate and roll acceleration, with G varying across the tank, stays
# at rest to rounding, plane or wedge. One exact Riemann problem is solved per face and step, with
# gravity G_f, and both cells beside the face sample the same solution.
#
# Sampled update without volume bias. Cell i draws one point of its half-cell next to the face the
# step's theta picks, and adds to its conserved state U = (h, h v) the departure of the face
# solution there from its own face state U_i^f:
#     U_i^new = U_i + (W_f(xi) - U_i^f) - dt/dy (A(U_i^+) - A(U_i^-)),     A(U) = (h v, h v^2),
# where U_i^- and U_i^+ are cell i's face states on its left and right faces. Over theta uniform on
# [0, 1) the mean of W_f - U_i^f on a half-cell is (2 dt/dy)(F*_f - F(U_i^f)) by the integral form
# of the conservation law on that half-cell (the waves stay inside it at Courant <= 1/2), so
#     E[U_i^new] = U_i - dt/dy (F*_(i+1/2) - F*_(i-1/2))
#                  + dt/dy (G_(i+1/2) (h_i^+)^2 / 2 - G_(i-1/2) (h_i^-)^2 / 2) e_momentum:
# the hydrostatic-reconstruction finite-volume scheme (conservative mass; a well-balanced
# momentum source, the difference of s^2/2 = G h^2/2 between the cell's two face states, equal to
# h f_y dy to second order with the centred ground), which the sample equals in expectation.
# Without the advective correction the mean would carry the spurious mass flux
# dt/dy v_i (h_i^+ - h_i^-), which does not vanish with the cell size; sampling the face state
# itself instead of its departure would add dy (h_i^f - h_i)/2 of volume per sample. Either would
# be a volume bias, as the first kernel (each cell solving both its faces in its own frame) had.
# At no forcing U_i^f = U_i and the update is Glimm's.
#
# Time step: every wave of every face problem (its exact speeds: shocks, rarefaction heads and
# tails, dry fronts) crosses at most ``cfl`` of a cell, and the steps left to t_end share the
# remaining time equally. Equal sharing matters: ending each output or coupling interval on a
# short step made the short step periodic in the step count, so it always drew theta from the
# same part of the structured sequence (in a resonant forced roll of the de Kat compartment, 4 m
# fill, 4000 output intervals, that drained 19 % of the volume in the first kernel).
#
# Bed friction (off by default) is a split step after the sample, implicit in the velocity so a
# thin layer slows down but never reverses: v <- v / (1 + dt (G n^2 |v| / h^(4/3) + 3 nu / h^2)),
# with Manning's n (s/m^(1/3)) and the laminar (Poiseuille film) drag 3 nu v / h^2 (nu the
# kinematic viscosity, m^2/s).

# Layout of the solver-state vector ``diagnostics`` shared with the Python class.
(DIAG_STEPS, DIAG_VOLUME_ADDED, DIAG_MAX_COURANT, DIAG_TIME, DIAG_LAST_DT, DIAG_STATUS,
 DIAG_BOUNDARY_INFLOW, DIAG_CLIPPED_VOLUME, DIAG_OPENING_VOLUME) = range(9)
N_DIAGNOSTICS = 9

# Column of the across-deck (y) component in the entry velocities of cell sources
# (``sloshing.sources.CellSources``: (along x, across y)).
SOURCE_VELOCITY_ACROSS = 1


@njit(cache=True)
def volume_of(depth, cell_width):
    total = 0.0
    for i in range(depth.shape[0]):
        total += depth[i]
    return total * cell_width


@njit(cache=True, error_model="numpy")
def _cells_emptied(depth, level_change):
    """How many wet cells a change of level by ``level_change`` (m) would empty."""
    count = 0
    for i in range(depth.shape[0]):
        count += depth[i] > 0.0 and depth[i] + level_change <= 0.0
    return count


@njit(cache=True, error_model="numpy")
def _change_level(depth, level_change):
    """Every wet cell's depth changed by ``level_change`` (m), none emptied by it."""
    for i in range(depth.shape[0]):
        depth[i] = depth[i] + level_change if depth[i] > 0.0 else depth[i]


@njit(cache=True)
def correct_volume(depth, velocity, cell_width, target_volume, total_depth=-1.0, n_wet=-1):
    """Restore the volume to ``target_volume`` (m^3 per m) by a uniform change of level over the
    wet cells (a level change keeps a surface that is in equilibrium in equilibrium). A lowering
    that empties a cell is repeated over the cells still wet until the target is met: every
    repetition empties at least one more cell, so there are at most as many as cells (a thin
    layer spreading over a dry floor can need more than a few). ``total_depth`` (sum of the
    depths, m) and ``n_wet`` may be given when the caller has just formed them. Returns the
    volume added (m^3 per m)."""
    added = 0.0
    for _ in range(depth.shape[0] + 1):
        if n_wet < 0:
            total_depth = 0.0
            n_wet = 0
            for i in range(depth.shape[0]):
                total_depth += depth[i]
                if depth[i] > 0.0:
                    n_wet += 1
        deficit = target_volume - total_depth * cell_width
        if deficit == 0.0 or n_wet == 0:
            break
        level_change = deficit / (n_wet * cell_width)
        if _cells_emptied(depth, level_change) == 0:
            # The usual case, no cell empties: one pass the compiler does four cells at a time.
            _change_level(depth, level_change)
            added += level_change * cell_width * n_wet
            break
        emptied = False
        for i in range(depth.shape[0]):
            if depth[i] > 0.0:
                new_depth = depth[i] + level_change
                if new_depth <= 0.0:
                    added -= depth[i] * cell_width
                    depth[i] = 0.0
                    velocity[i] = 0.0
                    emptied = True
                else:
                    added += level_change * cell_width
                    depth[i] = new_depth
        if not emptied:
            break
        n_wet = -1
    return added


@njit(cache=True, inline="always")
def _opening_source(h, u, discharge, entry_velocity, dt, cell_size):
    """A cell's (depth, velocity) after a source of ``discharge`` (volume per unit time per
    ``cell_size``: m^2/s per metre in 1-D with the cell width, m^3/s in 2-D with the cell area)
    over dt, and the volume that passed (+ in). Inflow brings the momentum discharge x
    entry_velocity; outflow leaves at the cell's own velocity and never takes more than the
    cell holds. The same as a mass and momentum flux through a wall face."""
    volume = discharge * dt
    if volume < -h * cell_size:
        volume = -h * cell_size
    depth = h + volume / cell_size
    if depth <= 0.0:
        return 0.0, 0.0, volume
    if volume > 0.0:
        return depth, (h * u + volume / cell_size * entry_velocity) / depth, volume
    return depth, u, volume


@njit(cache=True)
def apply_sources(depth, velocity, cells, weights, offsets, rates, entry_velocities, dt,
                  cell_width, passed):
    """The cell sources (``sloshing.sources``) over dt on a 1-D layer, group by group in order;
    adds each group's passed volume (m^3 per m, + in) to ``passed`` and returns the total."""
    total = 0.0
    for group in range(rates.shape[0]):
        rate = rates[group]
        if rate == 0.0:
            continue
        entry = entry_velocities[group, SOURCE_VELOCITY_ACROSS]
        group_total = 0.0
        for m in range(offsets[group], offsets[group + 1]):
            cell = cells[m]
            depth[cell], velocity[cell], volume = _opening_source(
                depth[cell], velocity[cell], rate * weights[m], entry, dt, cell_width)
            group_total += volume
        passed[group] += group_total
        total += group_total
    return total


@njit(cache=True)
def _steps_to(remaining, dt_max):
    """Length of equal steps, none longer than dt_max, that end exactly after ``remaining``."""
    n = math.ceil(remaining / dt_max * (1.0 - 1e-12))
    if n < 1:
        n = 1
    return remaining / n


@njit(cache=True, inline="always")
def _face_solution(hl, ul, hr, ur, gravity):
    """Star state, fastest wave speed |x/t| (exact), the two celerities (0 on a dry side) and the
    four wave fronts of one face problem, solved one at a time (the face passes solve most faces
    in ``_star_faces`` and come here for the rest). The fronts are those of ``_wave_fronts``, and
    for a dry side the fans' edges with the dry front as the star edge, so that ``_sample_record``
    samples every kind of problem from the same record."""
    if hl > 0.0 and hr > 0.0:
        al = math.sqrt(gravity * hl)
        ar = math.sqrt(gravity * hr)
        if hl == hr and ul == ur:
            return hl, ul, abs(ul) + al, al, ar, ul - al, ul - al, ul + al, ul + al
        hs, us, cs, _ = _star_state_wet(hl, ul, hr, ur, al, ar, gravity)
        ll, lh, rl, rh = _wave_fronts(hl, ul, hr, ur, al, ar, hs, us, cs)
        return (hs, us, _fastest_front(hs, us, hl, hr, ll, lh, rl, rh), al, ar,
                ll, lh, rl, rh)
    if hl > 0.0:
        al = math.sqrt(gravity * hl)
        front = ul + 2.0 * al
        return 0.0, front, max(abs(ul - al), abs(front)), al, 0.0, ul - al, front, front, front
    if hr > 0.0:
        ar = math.sqrt(gravity * hr)
        front = ur - 2.0 * ar
        return 0.0, front, max(abs(ur + ar), abs(front)), 0.0, ar, front, front, front, ur + ar
    return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0


# Rows of the per-face record of a step (one column per face, so that the face loops run over
# contiguous rows, four faces at a time in the vector units): reconstructed data, face gravity,
# star state, celerities of the two sides, the wave fronts, the fastest wave speed and whether
# the face was left to the one-at-a-time solver.
(FACE_HL, FACE_UL, FACE_HR, FACE_UR, FACE_G, FACE_HS, FACE_US, FACE_AL, FACE_AR, FACE_LEFT_LO,
 FACE_LEFT_HI, FACE_RIGHT_LO, FACE_RIGHT_HI, FACE_SPEED, FACE_FALLBACK) = range(15)
N_FACE_FIELDS = 15
# Rows of the per-cell record: effective gravity G, sqrt(G), q = f_y / sqrt(G), s = h sqrt(G),
# and the depth the update clipped.
CELL_NORMAL, CELL_ROOT, CELL_Q, CELL_S, CELL_CLIPPED = range(5)
N_CELL_FIELDS = 5


# Face problems in bulk. Most faces of a sloshing tank or a dam break have two wet sides and
# weak waves. ``_star_faces`` takes every face through the same arithmetic, without a branch, so
# the compiler runs four faces at a time in the vector units: the two-rarefaction celerity (the
# root itself when no side is a shock), moved by a step on a weak-shock model of the shock
# branch, then one Newton step; it marks the faces it cannot vouch for (a dry side, a dry middle,
# a Newton step above _NEWTON_RELATIVE_STEP, i.e. strong waves), and ``_solve_faces`` solves
# those again one at a time (``_face_solution``). Square roots and divisions are what a face
# costs, so the Newton step is taken on c F(c), which has the same root for c > 0 and no 1/c:
# per side, c f_K is
#     shock (c > a_K):  (c^2 - a_K^2) S_K / a_K,   S_K = sqrt((c^2 + a_K^2) / 2),
#                       d/dc = c (3 c^2 + a_K^2) / (2 a_K S_K),
#     rarefaction:      2 c (c - a_K),             d/dc = 4 c - 2 a_K,
# and the step of both sides takes one division. The shock speeds
# u_K -+ a_K sqrt((h* + h_K) h* / 2) / h_K are u_K -+ c S_K / a_K. After the step,
# u* = (u_L + u_R + f_R - f_L) / 2 and c S_K are taken from the evaluation before it, corrected
# to first order in the step: the error left is of order step^2 <= (1e-8 c)^2, i.e. rounding,
# and a second evaluation (two square roots per face) is saved. Per face: 4 square roots and 4
# divisions. Star states and fastest speeds agree with ``star_state_kernel`` and
# ``max_wave_speed_kernel`` to a few ulps (tests/test_riemann.py).
@njit(cache=True, inline="always")
def _side_terms(c, ak, inverse_ak):
    """(c f_K, P_K, S_K) at star celerity c for the side of celerity ak (its inverse given), with
    d(c f_K)/dc = P_K / (2 S_K) (S_K = 1/2 on the rarefaction branch, as a placeholder)."""
    root = math.sqrt(0.5 * (c * c + ak * ak))
    if c > ak:
        return (c * c - ak * ak) * root * inverse_ak, c * (3.0 * c * c + ak * ak) * inverse_ak, root
    return 2.0 * c * (c - ak), 4.0 * c - 2.0 * ak, 0.5


@njit(cache=True, error_model="numpy")
def _star_faces(count, depth_left, velocity_left, depth_right, velocity_right, face_gravity,
                h_star, u_star, celerity_left, celerity_right, left_lo_out, left_hi_out,
                right_lo_out, right_hi_out, speed_out, fallback):
    """Star states, celerities, wave fronts and fastest speeds of ``count`` faces, branch-free,
    from and into the face record's rows (views starting at the first face: as separate arrays
    and from 0, so the compiler can prove that the rows do not overlap); ``fallback`` is 1 where
    the result must be redone one at a time. Returns how many faces that is."""
    n_fallback = 0
    for f in range(count):
        hl = depth_left[f]
        ul = velocity_left[f]
        hr = depth_right[f]
        ur = velocity_right[f]
        gravity = face_gravity[f]
        wet = hl > 0.0 and hr > 0.0
        al = math.sqrt(gravity * (hl if wet else 1.0))
        ar = math.sqrt(gravity * (hr if wet else 1.0))
        du = ur - ul
        a_two_rarefaction = 0.5 * (al + ar) - 0.25 * du
        c = max(a_two_rarefaction, 0.5 * min(al, ar))
        inverse_product = 1.0 / (al * ar)
        inverse_al = ar * inverse_product
        inverse_ar = al * inverse_product
        # Start: the two-rarefaction celerity moved by one Newton step on the weak-shock model
        # f_K = 2 (c - a_K) + 3 (c - a_K)^3 / (4 a_K c) of each side faster than a_K there
        # (the series of f_K in c/a_K - 1 is 2 e + 3/4 e^3 - 3/4 e^4 + 0.73 e^5 ...): its error
        # is of order e^5, so for the waves of a sloshing tank one Newton step ends at the root.
        excess_l = max(c - al, 0.0)
        excess_r = max(c - ar, 0.0)
        cubic = excess_l * excess_l * excess_l * inverse_al + excess_r * excess_r * excess_r \
            * inverse_ar
        square = excess_l * excess_l * inverse_al + excess_r * excess_r * inverse_ar
        c1 = max(c - 0.75 * cubic / (4.0 * c + 2.25 * square), 0.5 * min(al, ar))
        # The Newton step, and the star state and shock speeds after it to first order in the
        # step (what is left is of order step^2 <= (1e-8 c)^2: rounding), from one evaluation
        # at c1 and with one division for 1/c1 and both 1/S_K.
        gl, pl, sl = _side_terms(c1, al, inverse_al)
        gr, pr, sr = _side_terms(c1, ar, inverse_ar)
        reciprocal = 1.0 / (2.0 * sl * sr * c1)
        inverse_c1 = 2.0 * sl * sr * reciprocal
        half_inverse_sl = sr * c1 * reciprocal
        half_inverse_sr = sl * c1 * reciprocal
        dgl = pl * half_inverse_sl
        dgr = pr * half_inverse_sr
        step = (gl + gr + du * c1) / (dgl + dgr + du)
        c = c1 - step
        fl = gl * inverse_c1
        fr = gr * inverse_c1
        dfl = (dgl - fl) * inverse_c1
        dfr = (dgr - fr) * inverse_c1
        us = 0.5 * (ul + ur) + 0.5 * ((fr - fl) - (dfr - dfl) * step)
        shock_l = c > al
        shock_r = c > ar
        # Shock speeds u_K -+ c S_K / a_K, with d(c S_K)/dc = S_K + c^2 / (2 S_K).
        moved_l = c1 * sl - step * (sl + c1 * c1 * half_inverse_sl)
        moved_r = c1 * sr - step * (sr + c1 * c1 * half_inverse_sr)
        shock_speed_l = ul - moved_l * inverse_al
        shock_speed_r = ur + moved_r * inverse_ar
        left_lo = shock_speed_l if shock_l else ul - al
        left_hi = shock_speed_l if shock_l else us - c
        right_lo = shock_speed_r if shock_r else us + c
        right_hi = shock_speed_r if shock_r else ur + ar
        speed = max(max(abs(left_lo), abs(left_hi)), max(abs(right_lo), abs(right_hi)))
        if shock_l or shock_r:
            speed = max(speed, abs(us))
        # c^2 / G without a division: G = a_L^2 / h_L.
        ratio = c * inverse_al
        h_star[f] = hl * ratio * ratio
        u_star[f] = us
        celerity_left[f] = al
        celerity_right[f] = ar
        left_lo_out[f] = left_lo
        left_hi_out[f] = left_hi
        right_lo_out[f] = right_lo
        right_hi_out[f] = right_hi
        speed_out[f] = speed
        # The start can lie a little below the root (the model's e^5 term is above the true
        # one); a side whose branch the step then changes was evaluated on the other branch, so
        # its terms above do not hold: such a face goes one at a time too.
        same_branches = (c1 > al) == shock_l and (c1 > ar) == shock_r
        solved = (wet and a_two_rarefaction > 0.0 and same_branches
                  and abs(step) <= _NEWTON_RELATIVE_STEP * c)
        fallback[f] = 0.0 if solved else 1.0
        n_fallback += not solved
    return n_fallback


@njit(cache=True, inline="always")
def _sample_record(hl, ul, vl, hr, ur, vr, gravity, h_star, u_star, al, ar, left_lo, left_hi,
                   right_lo, right_hi, xi):
    """The solution at x/t = xi of a face problem from its record (``_face_solution`` or
    ``_star_faces``): (depth, normal velocity, tangential velocity), every kind of problem, no
    branch (it is ``_sample_fronts`` for two wet sides and ``sample_star_kernel`` for a dry one, as
    selections, so that cells are updated four at a time)."""
    star_wet = h_star > 0.0
    star_h = h_star if star_wet else 0.0
    star_u = u_star if star_wet else 0.0
    on_left = xi <= u_star
    # The fan of the side sampled: c = (u_L + 2 a_L - xi) / 3, u = (u_L + 2 a_L + 2 xi) / 3 on the
    # left, c = (-u_R + 2 a_R + xi) / 3, u = (u_R - 2 a_R + 2 xi) / 3 on the right; one division.
    invariant = ul + 2.0 * al if on_left else ur - 2.0 * ar
    fan_celerity = (invariant - xi if on_left else xi - invariant) * _ONE_THIRD
    h_fan = fan_celerity * fan_celerity / gravity
    u_fan = (invariant + 2.0 * xi) * _ONE_THIRD
    outside = xi <= left_lo if on_left else xi >= right_hi
    in_star = xi >= left_hi if on_left else xi <= right_lo
    h_side = hl if on_left else hr
    u_side = ul if on_left else ur
    v = vl if on_left else vr
    h = h_side if outside else (star_h if in_star else h_fan)
    u = u_side if outside else (star_u if in_star else u_fan)
    if not outside and in_star and not star_wet:
        v = 0.0
    if hl == hr and ul == ur and vl == vr:
        return hl, ul, vl
    return h, u, v


# The helpers below take and return scalars only: written as inline functions taking the state
# arrays, the same passes ran up to 25 times slower (numba then counts references to every array
# on every call).


@njit(cache=True, inline="always")
def _ghost(h, u, kind):
    """The state beyond a boundary cell (h, u): mirrored at a wall, copied when open."""
    if kind == BOUNDARY_WALL:
        return h, -u
    return h, u


@njit(cache=True, inline="always")
def _reconstruct(h_left, s_left, q_left, root_left, u_left, h_right, s_right, q_right, root_right,
                 u_right, cell_width):
    """Face data (hl, ul, hr, ur, G_f) between two cells from their s = h sqrt(G),
    q = f_y / sqrt(G), sqrt(G) and velocities (the scheme note above). The ground jump
    D = B_R - B_L = -dy (q_L + q_R) / 2 is formed per face, not from a running sum, so equal
    neighbours give bit-equal face problems anywhere in the tank. Where nothing varies (no
    along-deck forcing, the same G) the face data are the cells' own, exactly."""
    return _reconstruct_jump(-0.5 * cell_width * (q_left + q_right), h_left, s_left, root_left,
                             u_left, h_right, s_right, root_right, u_right)


@njit(cache=True, inline="always")
def _reconstruct_jump(jump, h_left, s_left, root_left, u_left, h_right, s_right, root_right,
                      u_right):
    """``_reconstruct`` for a given ground jump D = B_R - B_L (in units of s = h sqrt(G)): the
    2-D sweeps add the floor elevation's share to the forcing's. Written as selections, without
    a branch, so that faces are reconstructed four at a time."""
    # Face ground above each cell's own: the upper ground (the jump, on the lower side), less up
    # to half the jump where both columns are deep against it (centred ground).
    size = abs(jump)
    depth_ratio = min(s_left, s_right) / (CENTRED_GROUND_DEPTH_RATIO * size)
    centring = 0.5 * size * min(1.0, depth_ratio) if size > 0.0 and depth_ratio > 0.0 else 0.0
    s_left_face = s_left - (max(jump, 0.0) - centring)
    s_right_face = s_right - (max(-jump, 0.0) - centring)
    # Face gravity from the mean celerity scale (no square root per face; any face gravity
    # common to both sides keeps the equilibria trivial).
    root_face = 0.5 * (root_left + root_right)
    inverse_root = 1.0 / root_face
    wet_left = s_left_face > 0.0
    wet_right = s_right_face > 0.0
    hl = s_left_face * inverse_root if wet_left else 0.0
    ul = u_left if wet_left else 0.0
    hr = s_right_face * inverse_root if wet_right else 0.0
    ur = u_right if wet_right else 0.0
    if jump == 0.0 and root_left == root_right:
        # Nothing varies: the cells' own data, exactly.
        return h_left, u_left, h_right, u_right, root_left * root_left
    return hl, ul, hr, ur, root_face * root_face


@njit(cache=True, inline="always")
def _sampled_state(h_i, u_i, h_own, u_own, h_sample, u_sample, h_minus, u_minus, h_plus,
                   u_plus, dt_over_dy, dry_depth):
    """A cell's new (depth, velocity) from its sample (the scheme note above), and the depth a
    dry threshold or a negative depth clipped (m); no branch, so cells go four at a time."""
    q_minus = h_minus * u_minus
    q_plus = h_plus * u_plus
    h = h_i + (h_sample - h_own) - dt_over_dy * (q_plus - q_minus)
    momentum = h_i * u_i + (h_sample * u_sample - h_own * u_own) \
        - dt_over_dy * (q_plus * u_plus - q_minus * u_minus)
    # A negative depth can only come from the advective correction or the face gravity at a thin
    # shoreline cell; it is counted, not hidden.
    wet = h >= dry_depth
    return (h if wet else 0.0), (momentum / h if wet else 0.0), (0.0 if wet else -h)


@njit(cache=True, inline="always")
def _friction(h, u, normal, dt, manning2, laminar):
    """Bed friction as an implicit split step (the scheme note above); h > 0."""
    drag = normal * manning2 * abs(u) / h ** (4.0 / 3.0) + laminar / (h * h)
    return u / (1.0 + dt * drag)


@njit(cache=True, inline="always")
def _cell_values(h, u, y, floor_z, coefficients, root_uniform):
    """(G, sqrt(G), q = f_y / sqrt(G), s = h sqrt(G)) of one cell; G <= 0 returns G alone
    meaningful. ``root_uniform`` > 0 is sqrt(G) when G is the same everywhere."""
    along, normal = _column_forcing(h, u, y, floor_z, coefficients)
    if not normal > 0.0:
        return normal, 0.0, 0.0, 0.0
    if root_uniform > 0.0:
        # As _cell_pass forms it, to the bit (chunks recompute the cell left of their first face).
        return normal, root_uniform, along * (1.0 / root_uniform), h * root_uniform
    root = math.sqrt(normal)
    return normal, root, along / root, h * root


@njit(cache=True, inline="always")
def _store_face(faces, f, hl, ul, hr, ur, gravity):
    faces[FACE_HL, f] = hl
    faces[FACE_UL, f] = ul
    faces[FACE_HR, f] = hr
    faces[FACE_UR, f] = ur
    faces[FACE_G, f] = gravity


@njit(cache=True, error_model="numpy")
def _cell_pass(count, depth, velocity, cell_y, floor_z, coefficients, root_uniform, normal_out,
               root_out, q_out, s_out):
    """``_cell_values`` of ``count`` cells into the cell record's rows (views from the first cell;
    separate arrays and a loop from 0 let the compiler do four cells at a time). Returns False if
    G <= 0 in one of them."""
    positive = True
    if root_uniform > 0.0:
        # G the same everywhere: no square root, and q by a product.
        inverse_root = 1.0 / root_uniform
        for i in range(count):
            along, normal = _column_forcing(depth[i], velocity[i], cell_y[i], floor_z,
                                            coefficients)
            normal_out[i] = normal
            root_out[i] = root_uniform
            q_out[i] = along * inverse_root
            s_out[i] = depth[i] * root_uniform
        return True
    for i in range(count):
        along, normal = _column_forcing(depth[i], velocity[i], cell_y[i], floor_z, coefficients)
        root = math.sqrt(normal)
        positive = positive & (normal > 0.0)
        normal_out[i] = normal
        root_out[i] = root
        q_out[i] = along / root
        s_out[i] = depth[i] * root
    return positive


@njit(cache=True, error_model="numpy")
def _face_pass(count, cell_width, depth_left, velocity_left, s_left, q_left, root_left,
               depth_right, velocity_right, s_right, q_right, root_right, hl_out, ul_out, hr_out,
               ur_out, gravity_out):
    """``_reconstruct`` of ``count`` interior faces from the cell record's rows (views: the cells
    left of the faces, the cells right of them) into the face record's rows."""
    for f in range(count):
        hl, ul, hr, ur, g_face = _reconstruct(
            depth_left[f], s_left[f], q_left[f], root_left[f], velocity_left[f], depth_right[f],
            s_right[f], q_right[f], root_right[f], velocity_right[f], cell_width)
        hl_out[f] = hl
        ul_out[f] = ul
        hr_out[f] = hr
        ur_out[f] = ur
        gravity_out[f] = g_face


@njit(cache=True, error_model="numpy")
def _fastest(speeds):
    """The largest of the face speeds. Four running maxima side by side: one alone is a chain of
    dependent comparisons, and a maximum is exact in any order."""
    m0 = 0.0
    m1 = 0.0
    m2 = 0.0
    m3 = 0.0
    n = speeds.shape[0]
    for f in range(0, n - 3, 4):
        m0 = max(m0, speeds[f])
        m1 = max(m1, speeds[f + 1])
        m2 = max(m2, speeds[f + 2])
        m3 = max(m3, speeds[f + 3])
    for f in range(n - n % 4, n):
        m0 = max(m0, speeds[f])
    return max(max(m0, m1), max(m2, m3))


@njit(cache=True, error_model="numpy")
def _solve_face_record(start, stop, faces):
    """Exact solutions of faces start..stop-1 of a face record whose data rows (FACE_HL, FACE_UL,
    FACE_HR, FACE_UR, FACE_G) are filled: four at a time (``_star_faces``), then one at a time
    for the faces it hands back. Returns the fastest wave speed."""
    n_fallback = _star_faces(
        stop - start, faces[FACE_HL, start:stop], faces[FACE_UL, start:stop],
        faces[FACE_HR, start:stop], faces[FACE_UR, start:stop], faces[FACE_G, start:stop],
        faces[FACE_HS, start:stop], faces[FACE_US, start:stop], faces[FACE_AL, start:stop],
        faces[FACE_AR, start:stop], faces[FACE_LEFT_LO, start:stop],
        faces[FACE_LEFT_HI, start:stop], faces[FACE_RIGHT_LO, start:stop],
        faces[FACE_RIGHT_HI, start:stop], faces[FACE_SPEED, start:stop],
        faces[FACE_FALLBACK, start:stop])
    for f in range(start, stop if n_fallback > 0 else start):
        if faces[FACE_FALLBACK, f] != 0.0:
            hs, us, speed, al, ar, ll, lh, rl, rh = _face_solution(
                faces[FACE_HL, f], faces[FACE_UL, f], faces[FACE_HR, f], faces[FACE_UR, f],
                faces[FACE_G, f])
            faces[FACE_HS, f] = hs
            faces[FACE_US, f] = us
            faces[FACE_AL, f] = al
            faces[FACE_AR, f] = ar
            faces[FACE_LEFT_LO, f] = ll
            faces[FACE_LEFT_HI, f] = lh
            faces[FACE_RIGHT_LO, f] = rl
            faces[FACE_RIGHT_HI, f] = rh
            faces[FACE_SPEED, f] = speed
    return _fastest(faces[FACE_SPEED, start:stop])


@njit(cache=True, error_model="numpy")
def _solve_faces(start, stop, depth, velocity, cell_y, floor_z, coefficients, cell_width,
                 boundary_left, boundary_right, cells, faces):
    """The first pass of a step over faces start..stop-1 (face f lies left of cell f): the
    forcing of the cells start..min(stop, n)-1, then each face's data and exact solution
    (boundary faces pose the cell's own state and gravity against its ghost). The cell left of
    the first face is recomputed, not read, so that chunks never read what another writes.
    Returns the fastest wave speed, or -1 if G <= 0 in a cell."""
    n = depth.shape[0]
    n0, ny, nz, nv = coefficients[3], coefficients[4], coefficients[5], coefficients[6]
    root_uniform = math.sqrt(n0) if ny == 0.0 and nz == 0.0 and nv == 0.0 and n0 > 0.0 else 0.0
    last = min(stop, n)
    if last > start and not _cell_pass(
            last - start, depth[start:last], velocity[start:last], cell_y[start:last], floor_z,
            coefficients, root_uniform, cells[CELL_NORMAL, start:last],
            cells[CELL_ROOT, start:last], cells[CELL_Q, start:last], cells[CELL_S, start:last]):
        return -1.0
    first = max(start, 1)
    if first < last:
        # The face left of this chunk's first cell: its left cell belongs to the previous chunk.
        f = first
        normal_l, root_l, q_l, s_l = _cell_values(depth[f - 1], velocity[f - 1], cell_y[f - 1],
                                                  floor_z, coefficients, root_uniform)
        if not normal_l > 0.0:
            return -1.0
        hl, ul, hr, ur, g_face = _reconstruct(
            depth[f - 1], s_l, q_l, root_l, velocity[f - 1], depth[f], cells[CELL_S, f],
            cells[CELL_Q, f], cells[CELL_ROOT, f], velocity[f], cell_width)
        _store_face(faces, f, hl, ul, hr, ur, g_face)
    if first + 1 < last:
        lo = first
        hi = last - 1
        _face_pass(hi - lo, cell_width, depth[lo:hi], velocity[lo:hi], cells[CELL_S, lo:hi],
                   cells[CELL_Q, lo:hi], cells[CELL_ROOT, lo:hi], depth[lo + 1:hi + 1],
                   velocity[lo + 1:hi + 1], cells[CELL_S, lo + 1:hi + 1],
                   cells[CELL_Q, lo + 1:hi + 1], cells[CELL_ROOT, lo + 1:hi + 1],
                   faces[FACE_HL, lo + 1:hi + 1], faces[FACE_UL, lo + 1:hi + 1],
                   faces[FACE_HR, lo + 1:hi + 1], faces[FACE_UR, lo + 1:hi + 1],
                   faces[FACE_G, lo + 1:hi + 1])
    if start == 0:
        hl, ul = _ghost(depth[0], velocity[0], boundary_left)
        _store_face(faces, 0, hl, ul, depth[0], velocity[0], cells[CELL_NORMAL, 0])
    if stop == n + 1:
        if start == n:
            g_face, _, _, _ = _cell_values(depth[n - 1], velocity[n - 1], cell_y[n - 1], floor_z,
                                           coefficients, root_uniform)
            if not g_face > 0.0:
                return -1.0
        else:
            g_face = cells[CELL_NORMAL, n - 1]
        hr, ur = _ghost(depth[n - 1], velocity[n - 1], boundary_right)
        _store_face(faces, n, depth[n - 1], velocity[n - 1], hr, ur, g_face)
    return _solve_face_record(start, stop, faces)


@njit(cache=True)
def _face_sample(faces, f, xi):
    """The solution (depth, normal velocity) of face f of a step's face record at x/t = xi (the
    boundary fluxes)."""
    h, u, _ = _sample_record(faces[FACE_HL, f], faces[FACE_UL, f], 0.0, faces[FACE_HR, f],
                             faces[FACE_UR, f], 0.0, faces[FACE_G, f], faces[FACE_HS, f],
                             faces[FACE_US, f], faces[FACE_AL, f], faces[FACE_AR, f],
                             faces[FACE_LEFT_LO, f], faces[FACE_LEFT_HI, f],
                             faces[FACE_RIGHT_LO, f], faces[FACE_RIGHT_HI, f], xi)
    return h, u


@njit(cache=True, error_model="numpy")
def _sampled_cells(count, use_left_face, xi, dt_over_dy, dry_depth, depth, velocity, clipped, hl,
                   ul, hr, ur, gravity, h_star, u_star, al, ar, left_lo, left_hi, right_lo,
                   right_hi):
    """``_sampled_state`` of ``count`` cells from the face record's rows (views starting at the
    face left of the first cell). The rows come as separate contiguous arrays and every loop
    starts at 0: given the 2-D record, or a loop from a run-time start, the compiler could not
    prove that the cells do not overlap and updated them one at a time."""
    offset = 0 if use_left_face else 1
    for i in range(count):
        f = i + offset
        h_sample, u_sample, _ = _sample_record(hl[f], ul[f], 0.0, hr[f], ur[f], 0.0, gravity[f],
                                               h_star[f], u_star[f], al[f], ar[f], left_lo[f],
                                               left_hi[f], right_lo[f], right_hi[f], xi)
        h_own = hr[f] if use_left_face else hl[f]
        u_own = ur[f] if use_left_face else ul[f]
        h, u, cut = _sampled_state(depth[i], velocity[i], h_own, u_own, h_sample, u_sample,
                                   hr[i], ur[i], hl[i + 1], ul[i + 1], dt_over_dy, dry_depth)
        depth[i] = h
        velocity[i] = u
        clipped[i] = cut


@njit(cache=True, error_model="numpy")
def _update_cells(start, stop, use_left_face, xi, dt, dt_over_dy, depth, velocity, cells, faces,
                  dry_depth, manning2, laminar):
    """Sampled update of cells start..stop-1. Returns the depth clipped (m), the sum of the new
    depths (m) and the number of wet cells, all over those cells, and whether every new state is
    finite."""
    end = stop + 1
    _sampled_cells(stop - start, use_left_face, xi, dt_over_dy, dry_depth, depth[start:stop],
                   velocity[start:stop], cells[CELL_CLIPPED, start:stop], faces[FACE_HL, start:end],
                   faces[FACE_UL, start:end], faces[FACE_HR, start:end], faces[FACE_UR, start:end],
                   faces[FACE_G, start:end], faces[FACE_HS, start:end], faces[FACE_US, start:end],
                   faces[FACE_AL, start:end], faces[FACE_AR, start:end],
                   faces[FACE_LEFT_LO, start:end], faces[FACE_LEFT_HI, start:end],
                   faces[FACE_RIGHT_LO, start:end], faces[FACE_RIGHT_HI, start:end])
    if manning2 > 0.0 or laminar > 0.0:
        for i in range(start, stop):
            if depth[i] > 0.0:
                velocity[i] = _friction(depth[i], velocity[i], cells[CELL_NORMAL, i], dt,
                                        manning2, laminar)
    return _cell_sums(depth[start:stop], velocity[start:stop], cells[CELL_CLIPPED, start:stop])


@njit(cache=True, error_model="numpy")
def _cell_sums(depth, velocity, clipped):
    """(sum of clipped depths, sum of depths, wet cells, all finite) over a chunk of cells, in a
    loop of its own and in four interleaved partial sums: a single floating-point sum is a chain
    of dependent additions, and in the update loop it would keep the cells from being updated
    four at a time. A NaN or infinite depth or velocity makes its partial sum non-finite."""
    n = depth.shape[0]
    d0 = d1 = d2 = d3 = 0.0
    v0 = v1 = v2 = v3 = 0.0
    c0 = c1 = c2 = c3 = 0.0
    n_wet = 0
    for i in range(0, n - 3, 4):
        d0 += depth[i]
        d1 += depth[i + 1]
        d2 += depth[i + 2]
        d3 += depth[i + 3]
        v0 += velocity[i]
        v1 += velocity[i + 1]
        v2 += velocity[i + 2]
        v3 += velocity[i + 3]
        c0 += clipped[i]
        c1 += clipped[i + 1]
        c2 += clipped[i + 2]
        c3 += clipped[i + 3]
    for i in range(n - n % 4, n):
        d0 += depth[i]
        v0 += velocity[i]
        c0 += clipped[i]
    for i in range(n):
        n_wet += depth[i] > 0.0
    total_depth = (d0 + d1) + (d2 + d3)
    velocity_total = (v0 + v1) + (v2 + v3)
    clipped_total = (c0 + c1) + (c2 + c3)
    finite = math.isfinite(total_depth) and math.isfinite(velocity_total)
    return clipped_total, total_depth, n_wet, finite


# A step has two passes, each over fixed chunks of PARALLEL_CHUNK cells: the forcing and face
# solutions from the old state, then the cells' updates. Every cell and face depends on the old
# state alone, and what is summed over the cells (the clipped depth, the volume) is summed chunk
# by chunk in chunk order, so a step gives bit-identical results with any number of threads,
# and serially (the default: below about 2000 cells starting the threads costs more than the
# work they share).
PARALLEL_CHUNK = 512
# Columns of the parallel passes' per-chunk scratch (allocated once per call, not per step).
CHUNK_FASTEST, CHUNK_CLIPPED, CHUNK_TOTAL = range(3)
CHUNK_WET, CHUNK_FINITE = range(2)


@njit(cache=True, error_model="numpy", parallel=True)
def _first_pass_parallel(depth, velocity, cell_y, floor_z, coefficients, cell_width,
                         boundary_left, boundary_right, cells, faces, chunk_values):
    """``_solve_faces`` over all faces, chunk by chunk on numba's threads (``chunk_values``:
    the step's scratch, one row per chunk of faces)."""
    n = depth.shape[0]
    n_chunks = (n + PARALLEL_CHUNK) // PARALLEL_CHUNK
    fastest = chunk_values[:n_chunks, CHUNK_FASTEST]
    for chunk in prange(n_chunks):
        fastest[chunk] = _solve_faces(chunk * PARALLEL_CHUNK,
                                      min(n + 1, (chunk + 1) * PARALLEL_CHUNK), depth, velocity,
                                      cell_y, floor_z, coefficients, cell_width, boundary_left,
                                      boundary_right, cells, faces)
    if fastest.min() < 0.0:
        return -1.0
    return fastest.max()


@njit(cache=True, error_model="numpy")
def _second_pass_serial(use_left_face, xi, dt, dt_over_dy, depth, velocity, cells, faces,
                        dry_depth, manning2, laminar):
    """``_update_cells`` over all cells on one thread, summed chunk by chunk like the parallel
    pass, so that both give the same bits."""
    n = depth.shape[0]
    clipped_sum = 0.0
    total_sum = 0.0
    n_wet = 0
    finite = True
    for start in range(0, n, PARALLEL_CHUNK):
        clipped, total, wet, good = _update_cells(
            start, min(n, start + PARALLEL_CHUNK), use_left_face, xi, dt, dt_over_dy, depth,
            velocity, cells, faces, dry_depth, manning2, laminar)
        clipped_sum += clipped
        total_sum += total
        n_wet += wet
        finite = finite and good
    return clipped_sum, total_sum, n_wet, finite


@njit(cache=True, error_model="numpy", parallel=True)
def _second_pass_parallel(use_left_face, xi, dt, dt_over_dy, depth, velocity, cells, faces,
                          dry_depth, manning2, laminar, chunk_values, chunk_counts):
    """``_update_cells`` over all cells, chunk by chunk on numba's threads (into the step's
    scratch rows); the sums are formed in chunk order."""
    n = depth.shape[0]
    n_chunks = (n + PARALLEL_CHUNK - 1) // PARALLEL_CHUNK
    clipped = chunk_values[:n_chunks, CHUNK_CLIPPED]
    total = chunk_values[:n_chunks, CHUNK_TOTAL]
    wet = chunk_counts[:n_chunks, CHUNK_WET]
    finite = chunk_counts[:n_chunks, CHUNK_FINITE]
    for chunk in prange(n_chunks):
        clipped[chunk], total[chunk], wet[chunk], finite[chunk] = _update_cells(
            chunk * PARALLEL_CHUNK, min(n, (chunk + 1) * PARALLEL_CHUNK), use_left_face, xi, dt,
            dt_over_dy, depth, velocity, cells, faces, dry_depth, manning2, laminar)
    clipped_sum = 0.0
    total_sum = 0.0
    for chunk in range(n_chunks):
        clipped_sum += clipped[chunk]
        total_sum += total[chunk]
    return clipped_sum, total_sum, wet.sum(), np.all(finite == 1)


@njit(cache=True, inline="always")
def any_rate(rates):
    """Whether any source group has a nonzero rate (then every step applies the sources)."""
    for group in range(rates.shape[0]):
        if rates[group] != 0.0:
            return True
    return False


@njit(cache=True, inline="always")
def sources_and_correction(depth, velocity, cell_width, dt, has_openings, source_cells,
                           source_weights, source_offsets, source_rates, source_velocities,
                           source_passed, volume_correction, target_volume, opening_volume,
                           total_depth, n_wet):
    """The end of a 1-D step (both schemes): the openings' sources, then the volume correction
    to ``target_volume`` (the start volume plus what came through open sides) plus
    ``opening_volume`` (what the openings passed before this step) and what they pass in it.
    ``total_depth`` and ``n_wet`` are the update's sums (out of date once sources acted).
    Returns (the openings' volume after this step, volume the correction added), m^3 per m."""
    if has_openings:
        opening_volume += apply_sources(depth, velocity, source_cells, source_weights,
                                        source_offsets, source_rates, source_velocities, dt,
                                        cell_width, source_passed)
        total_depth = -1.0          # the sums of the update are out of date
        n_wet = -1
    added = 0.0
    if volume_correction:
        added = correct_volume(depth, velocity, cell_width, target_volume + opening_volume,
                               total_depth, n_wet)
    return opening_volume, added


@njit(cache=True, inline="always")
def store_diagnostics(diagnostics, steps, added_volume, max_courant, t, dt, status, inflow,
                      clipped_volume, opening_volume):
    """A 1-D call's totals into its diagnostics (both schemes)."""
    diagnostics[DIAG_STEPS] += steps
    diagnostics[DIAG_VOLUME_ADDED] += added_volume
    diagnostics[DIAG_MAX_COURANT] = max_courant
    diagnostics[DIAG_TIME] = t
    diagnostics[DIAG_LAST_DT] = dt
    diagnostics[DIAG_STATUS] = status
    diagnostics[DIAG_BOUNDARY_INFLOW] += inflow
    diagnostics[DIAG_CLIPPED_VOLUME] += clipped_volume
    diagnostics[DIAG_OPENING_VOLUME] += opening_volume


@njit(cache=True, error_model="numpy")
def advance_glimm1d(depth, velocity, cell_y, cell_width, floor_z, t_start, t_end, cfl, gravity,
                    weights, motion_table, boundary_left, boundary_right, sequence_index, k1, k2,
                    dry_depth, target_volume, volume_correction, manning, laminar_viscosity,
                    parallel, max_steps, diagnostics, source_cells, source_weights,
                    source_offsets, source_rates, source_velocities, source_passed):
    """Advance the tank from t_start to t_end in place (scheme note above).

    One van der Corput number per step, shared by all cells; theta < 1/2 samples the Riemann
    problem on a cell's left face at x/t = theta dy/dt, otherwise the one on its right face at
    (theta - 1) dy/dt. ``target_volume`` is the volume at t_start (m^3 per m); the water that
    crosses open boundaries is added to it as the exact face fluxes of each step, and with
    ``volume_correction`` every step ends on that target. ``parallel`` runs the passes over
    numba's threads (the same results, see PARALLEL_CHUNK). ``diagnostics``
    (float64[N_DIAGNOSTICS], indices DIAG_*) carries the counters and the last time step from
    call to call. ``source_*``: the cell sources (``sloshing.sources.CellSources.arrays``), held
    over the call, applied after every step (``apply_sources``; each group's passed volume is
    added to ``source_passed``) and added to the volume target. Returns (status, next sequence
    index).
    """
    n = depth.shape[0]
    cells = np.empty((N_CELL_FIELDS, n))
    faces = np.empty((N_FACE_FIELDS, n + 1))
    n_chunks = (n + PARALLEL_CHUNK) // PARALLEL_CHUNK
    chunk_values = np.empty((n_chunks, 3))
    chunk_counts = np.empty((n_chunks, 2), dtype=np.int64)
    manning2 = manning * manning
    laminar = 3.0 * laminar_viscosity
    status = STATUS_OK
    t = t_start
    dt = diagnostics[DIAG_LAST_DT]
    if not dt > 0.0:
        # First call: a provisional step, only to place the first forcing time.
        fastest = 0.0
        for i in range(n):
            speed = abs(velocity[i]) + 2.0 * math.sqrt(gravity * max(depth[i], 0.0))
            if speed > fastest:
                fastest = speed
        dt = cfl * cell_width / fastest if fastest > 0.0 else t_end - t_start
    row = 0
    steps = 0
    added_volume = 0.0
    clipped_volume = 0.0
    inflow = 0.0
    opening_volume = 0.0
    has_openings = any_rate(source_rates)
    max_courant = diagnostics[DIAG_MAX_COURANT]
    while t < t_end:
        if steps >= max_steps:
            status = STATUS_STEP_LIMIT
            break
        remaining = t_end - t
        t_mid = t + 0.5 * min(dt, remaining)
        roll, rate, acc, sway_acc, heave_acc, row = interpolate_motion(motion_table, t_mid, row)
        coefficients = forcing_coefficients(roll, rate, acc, sway_acc, heave_acc, gravity,
                                            weights)
        if parallel:
            fastest = _first_pass_parallel(depth, velocity, cell_y, floor_z, coefficients,
                                           cell_width, boundary_left, boundary_right, cells,
                                           faces, chunk_values)
        else:
            fastest = _solve_faces(0, n + 1, depth, velocity, cell_y, floor_z, coefficients,
                                   cell_width, boundary_left, boundary_right, cells, faces)
        if fastest < 0.0:
            status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
            break
        dt = remaining
        if fastest > 0.0:
            dt = _steps_to(remaining, cfl * cell_width / fastest)
        courant = fastest * dt / cell_width
        if courant > max_courant:
            max_courant = courant
        dt_over_dy = dt / cell_width
        theta = van_der_corput_kernel(sequence_index, k1, k2)
        use_left_face = theta < 0.5
        xi = (theta if use_left_face else theta - 1.0) / dt_over_dy
        # Water through the boundary faces: the exact face flux h u at x/t = 0 (zero at a wall).
        if boundary_left == BOUNDARY_OPEN:
            hb, ub = _face_sample(faces, 0, 0.0)
            inflow += dt * hb * ub
        if boundary_right == BOUNDARY_OPEN:
            hb, ub = _face_sample(faces, n, 0.0)
            inflow -= dt * hb * ub
        if parallel:
            clipped, total_depth, n_wet, finite = _second_pass_parallel(
                use_left_face, xi, dt, dt_over_dy, depth, velocity, cells, faces, dry_depth,
                manning2, laminar, chunk_values, chunk_counts)
        else:
            clipped, total_depth, n_wet, finite = _second_pass_serial(
                use_left_face, xi, dt, dt_over_dy, depth, velocity, cells, faces, dry_depth,
                manning2, laminar)
        if not finite:
            status = STATUS_NONFINITE_STATE
            break
        clipped_volume += clipped * cell_width
        opening_volume, added = sources_and_correction(
            depth, velocity, cell_width, dt, has_openings, source_cells, source_weights,
            source_offsets, source_rates, source_velocities, source_passed, volume_correction,
            target_volume + inflow, opening_volume, total_depth, n_wet)
        added_volume += added
        sequence_index += 1
        steps += 1
        t = t_end if dt == remaining else t + dt
    store_diagnostics(diagnostics, steps, added_volume, max_courant, t, dt, status, inflow,
                      clipped_volume, opening_volume)
    return status, sequence_index


# --------------------------------------------------------------------------------------------
# Loads of the water on the ship
# --------------------------------------------------------------------------------------------
@njit(cache=True)
def _wall_depth(h_cell, root_g_cell, q_cell, distance, normal_wall):
    """Depth at a wall half a cell from the boundary cell centre, by hydrostatic extrapolation
    (s = h sqrt(G) grows at q = f_y / sqrt(G)): at a wall v = 0 and Dv/Dt = 0, so the local
    pressure gradient there is the hydrostatic one."""
    if h_cell <= 0.0:
        return 0.0
    s = h_cell * root_g_cell + distance * q_cell
    if s <= 0.0:
        return 0.0
    return s / math.sqrt(normal_wall)


@njit(cache=True)
def pressure_loads(depth, velocity, cell_y, cell_width, floor_z, wall_left, wall_right, roll,
                   rate, acc, sway_acc, heave_acc, gravity, weights, density):
    """Force (y, z) and roll moment about G exerted by the water on the tank, per metre of tank
    length, ship axes, from the pressure on the floor (rho G h) and on the two side walls
    (rho G h^2 / 2, acting at h/3 above the floor); an open side (``wall_left`` or ``wall_right``
    False) has no wall force. Returns (force_y, force_z, roll_moment, wall_depth_left,
    wall_depth_right)."""
    n = depth.shape[0]
    force_y = 0.0
    force_z = 0.0
    moment = 0.0
    for i in range(n):
        h = depth[i]
        if h <= 0.0:
            continue
        _, normal = apparent_acceleration(cell_y[i], floor_z + 0.5 * h, velocity[i], roll, rate,
                                          acc, sway_acc, heave_acc, gravity, weights)
        floor_force = density * normal * h * cell_width
        force_z -= floor_force
        moment -= floor_force * cell_y[i]
    h_left = 0.0
    h_right = 0.0
    for side in range(2):
        if (wall_left if side == 0 else wall_right):
            i = 0 if side == 0 else n - 1
            h = depth[i]
            along, normal = apparent_acceleration(cell_y[i], floor_z + 0.5 * h, velocity[i], roll,
                                                  rate, acc, sway_acc, heave_acc, gravity, weights)
            distance = -0.5 * cell_width if side == 0 else 0.5 * cell_width
            y_wall = cell_y[i] + distance
            _, normal_wall = apparent_acceleration(y_wall, floor_z + 0.5 * h, 0.0, roll, rate, acc,
                                                   sway_acc, heave_acc, gravity, weights)
            root_g = math.sqrt(normal)
            h_wall = _wall_depth(h, root_g, along / root_g, distance, normal_wall)
            wall_force = 0.5 * density * normal_wall * h_wall * h_wall
            lever = floor_z + h_wall / 3.0
            if side == 0:
                h_left = h_wall
                force_y -= wall_force
                moment += lever * wall_force
            else:
                h_right = h_wall
                force_y += wall_force
                moment -= lever * wall_force
    return force_y, force_z, moment, h_left, h_right


@njit(cache=True)
def momentum_loads(depth, velocity, cell_y, cell_width, floor_z, roll, rate, acc, sway_acc,
                   heave_acc, gravity, weights, density):
    """The same loads from the momentum balance of the water: the apparent body forces on the
    water minus the rate of change of its momentum must be what the water pushes on the ship.
    Returns (body_force_y, body_force_z, body_moment, momentum_y, angular_momentum); the caller
    subtracts the time derivatives of the last two. Angular momentum about G in the ship frame is
    -rho sum z_mean h v dy (shallow water: no vertical velocity)."""
    force_y = 0.0
    force_z = 0.0
    moment = 0.0
    momentum = 0.0
    angular = 0.0
    w_tan = weights[TERM_ROLL_ACC_TANGENTIAL]
    for i in range(depth.shape[0]):
        h = depth[i]
        if h <= 0.0:
            continue
        z_mean = floor_z + 0.5 * h
        along, normal = apparent_acceleration(cell_y[i], z_mean, velocity[i], roll, rate, acc,
                                              sway_acc, heave_acc, gravity, weights)
        mass = density * h * cell_width
        force_y += mass * along
        force_z -= mass * normal
        # Moment of the column: -y * (normal force) - integral of z f_y(z) over the column, where
        # f_y is linear in z through the roll-acceleration term (second moment h^3/12).
        moment += -cell_y[i] * mass * normal - mass * along * z_mean \
            - w_tan * acc * density * cell_width * h * h * h / 12.0
        momentum += mass * velocity[i]
        angular -= mass * z_mean * velocity[i]
    return force_y, force_z, moment, momentum, angular
