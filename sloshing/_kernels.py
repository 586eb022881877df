"""Compiled kernels of the water model: everything numba compiles lives here, nothing else does.

Every function takes only arrays, floats and ints. They are kept in one module on purpose: numba's
on-disk cache (``cache=True``) keys a function on its own source file only, so a kernel that called
a kernel in another module would keep running a stale copy after that module was edited.

Contents
--------
* the generalised van der Corput sequence (Glimm's sampling numbers);
* Toro's exact Riemann solver for the 1-D shallow-water equations with a passively advected
  tangential velocity: ``star_state_kernel``, ``sample_star_kernel``, ``sample_kernel``,
  ``max_wave_speed_kernel``;
* the apparent accelerations felt by the water in the ship-fixed frame (``forcing_fields``);
* the 1-D Glimm random-choice time loop (``advance_glimm1d``) with its well-balanced treatment of
  the forcing and the conservative volume correction;
* the loads of the water on the ship (``pressure_loads``, ``momentum_loads``).

Status codes returned by ``advance_glimm1d`` are listed in ``STATUS_MESSAGES`` of ``glimm1d.py``.
"""
import math

import numpy as np
from numba import njit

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

# Largest factor by which carrying a neighbour's discharge into a thinner column may raise its
# velocity (see _neighbour_in_frame).
MAX_VELOCITY_GAIN = 1.25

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
# Newton stops once its last correction is below this fraction of the depth. The iteration
# converges quadratically and monotonically (f is increasing and concave), so the error left after
# a correction of relative size 1e-8 is of order 1e-16: machine precision without a wasted step.
_NEWTON_RELATIVE_STEP = 1e-8
_NEWTON_MAX_ITERATIONS = 60


@njit(cache=True, inline="always")
def _depth_function(h, hk, ak, g_over_ak, gravity):
    """Toro's f_K(h) and its derivative: rarefaction branch 2 (sqrt(g h) - a_K) for h <= h_K,
    shock branch (h - h_K) g_K with g_K = sqrt((h + h_K) / (2 h)) g / a_K (the form in which
    h h_K cannot under- or overflow) otherwise."""
    if h <= hk:
        a = math.sqrt(gravity * h)
        return 2.0 * (a - ak), gravity / a
    gk = math.sqrt(0.5 * (h + hk) / h) * g_over_ak
    return (h - hk) * gk, gk - gravity * ((h - hk) / h) / (4.0 * h * gk)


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
    al = math.sqrt(gravity * hl)
    ar = math.sqrt(gravity * hr)
    du = ur - ul
    if du >= 2.0 * (al + ar):
        # Depth positivity fails: two rarefactions with a dry bed between them.
        return 0.0, 0.5 * ((ul + 2.0 * al) + (ur - 2.0 * ar))
    # Two-rarefaction depth: exact when it lies below both data depths, and an upper bound on the
    # true star depth otherwise (the shock branch of f_K lies above the rarefaction branch).
    a_tr = 0.5 * (al + ar) - 0.25 * du
    h_tr = a_tr * a_tr / gravity
    h_min = hl if hl < hr else hr
    if h_tr <= h_min:
        return h_tr, 0.5 * (ul + ur) + al - ar
    # At least one shock: the root lies in (h_min, h_tr]. Start from Toro's two-shock estimate.
    # g_K = sqrt(g (h + h_K) / (2 h h_K)) written as sqrt((h + h_K) / (2 h)) g / a_K: the product
    # h h_K would underflow or overflow for extreme (but valid) depths.
    g_over_al = gravity / al
    g_over_ar = gravity / ar
    gl = math.sqrt(0.5 * (h_tr + hl) / h_tr) * g_over_al
    gr = math.sqrt(0.5 * (h_tr + hr) / h_tr) * g_over_ar
    h = (gl * hl + gr * hr - du) / (gl + gr)
    lower = h_min
    upper = h_tr
    if not (h > lower and h <= upper):
        # With one shock and one rarefaction the two-shock estimate can overshoot the bound;
        # h_TR itself is then the better start (tight for weak waves).
        h = upper
    for _ in range(_NEWTON_MAX_ITERATIONS):
        fl, dfl = _depth_function(h, hl, al, g_over_al, gravity)
        fr, dfr = _depth_function(h, hr, ar, g_over_ar, gravity)
        residual = fl + fr + du
        if residual == 0.0:
            break
        if residual > 0.0:
            upper = h
        else:
            lower = h
        step = residual / (dfl + dfr)
        h_new = h - step
        newton = True
        if not (h_new >= lower and h_new <= upper):
            # Safeguard: stay in the bracket (geometric bisection when it spans decades, as it
            # does for a shock onto a very thin layer). Only a Newton step may end the iteration.
            newton = False
            if upper > 4.0 * lower:
                h_new = math.sqrt(lower) * math.sqrt(upper)
            else:
                h_new = 0.5 * (lower + upper)
            step = h - h_new
        if h_new == h:
            break
        h = h_new
        if newton and abs(step) <= _NEWTON_RELATIVE_STEP * h:
            # f_R - f_L at the new depth from the derivatives already at hand: the neglected
            # term is O(step^2), below rounding, and it saves a third evaluation of f.
            return h, 0.5 * (ul + ur) + 0.5 * ((fr - fl) - (dfr - dfl) * step)
    fl, _ = _depth_function(h, hl, al, g_over_al, gravity)
    fr, _ = _depth_function(h, hr, ar, g_over_ar, gravity)
    return h, 0.5 * (ul + ur) + 0.5 * (fr - fl)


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
    al = math.sqrt(gravity * hl)
    ar = math.sqrt(gravity * hr)
    if h_star <= 0.0:
        # Dry middle: a left and a right rarefaction, each ending at a dry front.
        if xi <= ul - al:
            return hl, ul, vl
        if xi < ul + 2.0 * al:
            a = (ul + 2.0 * al - xi) / 3.0
            return a * a / gravity, (ul + 2.0 * al + 2.0 * xi) / 3.0, vl
        if xi >= ur + ar:
            return hr, ur, vr
        if xi > ur - 2.0 * ar:
            a = (-ur + 2.0 * ar + xi) / 3.0
            return a * a / gravity, (ur - 2.0 * ar + 2.0 * xi) / 3.0, vr
        return 0.0, 0.0, 0.0
    if xi <= u_star:
        if h_star > hl:
            shock_speed = ul - al * math.sqrt(0.5 * (h_star + hl) * h_star) / hl
            if xi <= shock_speed:
                return hl, ul, vl
            return h_star, u_star, vl
        if xi <= ul - al:
            return hl, ul, vl
        a_star = math.sqrt(gravity * h_star)
        if xi >= u_star - a_star:
            return h_star, u_star, vl
        a = (ul + 2.0 * al - xi) / 3.0
        return a * a / gravity, (ul + 2.0 * al + 2.0 * xi) / 3.0, vl
    if h_star > hr:
        shock_speed = ur + ar * math.sqrt(0.5 * (h_star + hr) * h_star) / hr
        if xi >= shock_speed:
            return hr, ur, vr
        return h_star, u_star, vr
    if xi >= ur + ar:
        return hr, ur, vr
    a_star = math.sqrt(gravity * h_star)
    if xi <= u_star + a_star:
        return h_star, u_star, vr
    a = (-ur + 2.0 * ar + xi) / 3.0
    return a * a / gravity, (ur - 2.0 * ar + 2.0 * xi) / 3.0, vr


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
    al = math.sqrt(gravity * hl)
    ar = math.sqrt(gravity * hr)
    if h_star <= 0.0:
        return max(max(abs(ul - al), abs(ul + 2.0 * al)), max(abs(ur + ar), abs(ur - 2.0 * ar)))
    # On a shock side |u*| is included: in exact arithmetic u* lies between the shock speeds, but
    # for a shock onto a very thin layer rounding can put the computed shock speed a few ulps past.
    if h_star > hl:
        left = max(abs(ul - al * math.sqrt(0.5 * (h_star + hl) * h_star) / hl), abs(u_star))
    else:
        left = max(abs(ul - al), abs(u_star - math.sqrt(gravity * h_star)))
    if h_star > hr:
        right = max(abs(ur + ar * math.sqrt(0.5 * (h_star + hr) * h_star) / hr), abs(u_star))
    else:
        right = max(abs(ur + ar), abs(u_star + math.sqrt(gravity * h_star)))
    return max(left, right)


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
# Apparent accelerations in the ship-fixed frame (DESIGN.md section 3)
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
    s = math.sin(roll)
    c = math.cos(roll)
    a_oy = sway_acc * c + heave_acc * s
    a_oz = -sway_acc * s + heave_acc * c
    w_heel = weights[TERM_HEEL_GRAVITY]
    along = (-w_heel * gravity * s
             - weights[TERM_TRANSLATION] * a_oy
             + weights[TERM_ROLL_ACC_TANGENTIAL] * acc * z
             + weights[TERM_CENTRIPETAL] * rate * rate * y)
    normal = (gravity * (w_heel * c + (1.0 - w_heel))
              + weights[TERM_TRANSLATION] * a_oz
              + weights[TERM_ROLL_ACC_NORMAL] * acc * y
              - weights[TERM_CENTRIPETAL] * rate * rate * z
              + weights[TERM_CORIOLIS] * 2.0 * rate * v)
    return along, normal


@njit(cache=True)
def forcing_fields(depth, velocity, cell_y, floor_z, roll, rate, acc, sway_acc, heave_acc,
                   gravity, weights, along_out, normal_out):
    """Cell values of f_y and G, evaluated at each column's mid-depth z = floor_z + h/2 (the
    exact depth average of the terms linear in z). Returns False if G <= 0 anywhere."""
    ok = True
    for i in range(depth.shape[0]):
        along, normal = apparent_acceleration(cell_y[i], floor_z + 0.5 * depth[i], velocity[i],
                                              roll, rate, acc, sway_acc, heave_acc, gravity,
                                              weights)
        along_out[i] = along
        normal_out[i] = normal
        if not normal > 0.0:
            ok = False
    return ok


# --------------------------------------------------------------------------------------------
# 1-D Glimm scheme, non-staggered (Toro 2001, section 7.3), well balanced
# --------------------------------------------------------------------------------------------
# The equations are dh/dt + d(hv)/dy = 0 and d(hv)/dt + d(hv^2 + G h^2/2)/dy = h f_y with G(y)
# and f_y(y) from ``forcing_fields``. At rest they balance when d(G h^2/2)/dy = h f_y, i.e. when
#     s = h sqrt(G)   satisfies   ds/dy = f_y / sqrt(G) =: q.
# Each cell i is advanced in its own frame: the neighbour j is replaced by the state that is in
# equilibrium with it at cell i (s_j shifted by the trapezoidal integral of q from y_j to y_i,
# divided by sqrt(G_i), carrying its discharge h v), and the Riemann problem is solved with
# gravity G_i. An equilibrium then gives identical left and right states, the Riemann problem is
# trivial, and the sample returns the cell's own state: the scheme is well balanced, wet or partly
# dry, for every steady combination of forcing terms. Out of equilibrium the jump seen by the
# Riemann problem is the departure from equilibrium, so the forcing acts through the exact wave
# dynamics rather than a split source step. A dry neighbour is dry ground: a wall for a wet cell
# whose surface lies below that ground; otherwise only the layer above it spills onto it.

# inline="always": as separate functions taking arrays, numba would not inline these and each call
# paid reference counting on its arrays (measured: 25 % of a step).
@njit(cache=True, inline="always")
def _neighbour_in_frame(h_j, u_j, root_g_j, q_j, h_i, u_i, root_g_i, q_i, y_i_minus_y_j,
                        subcritical):
    """State (h, u) of neighbour j as seen from cell i's frame, and the depth of cell i's water
    that lies below a dry neighbour's ground (0 unless j is dry ground lower than i's surface).
    A dry neighbour whose ground is at or above cell i's surface returns the reflected state."""
    shift = y_i_minus_y_j * 0.5 * (q_i + q_j)
    if h_j <= 0.0:
        if h_i > 0.0 and shift > 0.0:
            # Dry ground standing `step` above cell i's floor: a wall for the water below it; only
            # the layer above it can spill (see _face_problem).
            step = shift / root_g_i
            if step >= h_i:
                return h_i, -u_i, 0.0
            return 0.0, 0.0, step
        return 0.0, 0.0, 0.0
    # In supercritical flow the transform would apply the forcing with the wrong sign (see
    # moving_water_source); there the neighbour is taken as it is and the whole source is explicit.
    s = h_j * root_g_j + (shift if subcritical else 0.0)
    if s <= 0.0:
        return 0.0, 0.0, 0.0
    h = s / root_g_i
    # The discharge h u, not the velocity, is carried over: the mass flux through the face is
    # then the same whichever cell's frame solves it, and mass is conserved to first order in the
    # frame shift. (Keeping u instead makes the two frames disagree by (shift) * u per face, which
    # summed over the tank does not vanish with the cell size: at resonance, where the forcing and
    # the flow are in phase, it pumped half the volume into the tank in ten roll periods.)
    u = h_j * u_j / h
    if h * MAX_VELOCITY_GAIN < h_j:
        # Carried onto a much thinner column (the shoreline cell of a wedge, above a deeper
        # neighbour: there h_j / h >= 2 always) the discharge turns into a velocity many times the
        # neighbour's, and that gain made rounding grow at the shoreline of a wedge at rest until
        # it sloshed at 0.1-0.4 m/s within 1600 s. The velocity gain is therefore capped. Measured
        # on five wedges (heel 5 and 10 deg, with and without a sway acceleration, 64 and 128
        # cells) run for 8000 s at rest: cap 2 and 1.5 still grew in some (to 0.3 m/s), 1.25
        # stays below 4e-13 m/s in all; a resonant 1 m run gave the same volumes with caps 2, 1.5
        # and 1.25. (Gain 1 on every step up, i.e. keeping the velocity, is stable as well but
        # let that run's volume drift 2.5 times as much.)
        u = MAX_VELOCITY_GAIN * u_j
    return h, u, 0.0


@njit(cache=True, inline="always")
def _face_problem(depth, velocity, root_g, ratio, subcritical, i, left_face, cell_width,
                  boundary):
    """Riemann data (hl, ul, hr, ur, blocked) on the left or right face of cell i, in cell i's
    frame. ``blocked`` > 0 when the neighbour is dry ground lower than cell i's surface: then the
    problem is posed for the layer of cell i above that ground only (it spills onto the dry bed),
    and the ``blocked`` depth below it is added back to the sample. Posing the whole column as a
    dam break instead would let cell i pour out its whole depth while the neighbour, seeing only
    the layer above its ground, could receive no more than that layer."""
    n = depth.shape[0]
    h_i = depth[i]
    u_i = velocity[i]
    j = i - 1 if left_face else i + 1
    blocked = 0.0
    if 0 <= j < n:
        hn, un, blocked = _neighbour_in_frame(depth[j], velocity[j], root_g[j], ratio[j], h_i,
                                              u_i, root_g[i], ratio[i],
                                              cell_width if left_face else -cell_width,
                                              subcritical[i])
    elif boundary == BOUNDARY_WALL:
        hn, un = h_i, -u_i
    else:
        hn, un = h_i, u_i
    h_own = h_i - blocked
    if left_face:
        return hn, un, h_own, u_i, blocked
    return h_own, u_i, hn, un, blocked


@njit(cache=True)
def volume_of(depth, cell_width):
    total = 0.0
    for i in range(depth.shape[0]):
        total += depth[i]
    return total * cell_width


@njit(cache=True)
def correct_volume(depth, velocity, cell_width, target_volume):
    """Restore the volume by a uniform change of level over the wet cells (a level change keeps a
    surface that is in equilibrium in equilibrium). Returns the volume added (m^3 per m)."""
    added = 0.0
    for _ in range(4):
        deficit = target_volume - volume_of(depth, cell_width)
        if deficit == 0.0:
            break
        n_wet = 0
        for i in range(depth.shape[0]):
            if depth[i] > 0.0:
                n_wet += 1
        if n_wet == 0:
            break
        level_change = deficit / (n_wet * cell_width)
        for i in range(depth.shape[0]):
            if depth[i] > 0.0:
                new_depth = depth[i] + level_change
                if new_depth <= 0.0:
                    added -= depth[i] * cell_width
                    depth[i] = 0.0
                    velocity[i] = 0.0
                else:
                    added += level_change * cell_width
                    depth[i] = new_depth
        if abs(deficit) <= 1e-15 * abs(target_volume):
            break
    return added


# Time step: every step, the fastest wave of all Riemann problems of the step (both faces of every
# cell, so dt does not depend on which face theta picks) crosses at most ``cfl`` of a cell, and the
# steps left to t_end share the remaining time equally. Equal sharing matters: ending each output
# or coupling interval on a short step made the short step periodic in the step count, so it
# always drew theta from the same part of the structured sequence; in a resonant forced roll of
# the de Kat compartment (4 m fill, 4000 output intervals) that drained 19 % of the volume.
# (Holding dt fixed for thousands of steps, as in Glimm's own analysis, was also tried: it made no
# measurable difference to the volume drift, so the simpler rule stays.)

# Layout of the solver-state vector ``diagnostics`` shared with the Python class.
DIAG_STEPS, DIAG_VOLUME_ADDED, DIAG_MAX_COURANT, DIAG_TIME, DIAG_LAST_DT, DIAG_STATUS = range(6)
N_DIAGNOSTICS = 6


@njit(cache=True)
def _steps_to(remaining, dt_max):
    """Length of equal steps, none longer than dt_max, that end exactly after ``remaining``."""
    n = math.ceil(remaining / dt_max * (1.0 - 1e-12))
    if n < 1:
        n = 1
    return remaining / n


@njit(cache=True)
def moving_water_source(depth, velocity, normal, along, cell_width, source_out):
    """The part of the forcing that the frame transform misses in moving water, per cell (N/kg
    times depth: m^2/s^2 per m, i.e. the rate of change of h v).

    The transform carries the neighbour's discharge q and shifts its depth by delta, which changes
    the momentum flux q^2/h + G h^2/2 by (G h - v^2) delta: it applies the equilibrium source
    S = h f_y - (h^2/2) dG/dy times (1 - Fr^2), exactly at rest (hence well balanced) and too little
    in moving water (found in review: 14 % too little roll moment at the resonance of the 1 m de Kat
    fill against a second-order finite-volume reference; with this term, within 1.5 % for fills of
    0.3, 1 and 4 m at and off resonance, 128 cells). The remainder Fr^2 S is applied here,
    explicitly. In supercritical cells (Fr >= 1) the transform's share would change sign, so there
    the transform is not applied (see _neighbour_in_frame) and this carries the whole source:
    Fr^2 is capped at 1, which makes the two treatments meet at Fr = 1."""
    n = depth.shape[0]
    for i in range(n):
        h = depth[i]
        if h <= 0.0:
            source_out[i] = 0.0
            continue
        if n == 1:
            gradient = 0.0
        elif i == 0:
            gradient = (normal[1] - normal[0]) / cell_width
        elif i == n - 1:
            gradient = (normal[n - 1] - normal[n - 2]) / cell_width
        else:
            gradient = (normal[i + 1] - normal[i - 1]) / (2.0 * cell_width)
        froude2 = velocity[i] * velocity[i] / (normal[i] * h)
        if froude2 > 1.0:
            froude2 = 1.0
        source_out[i] = froude2 * (h * along[i] - 0.5 * h * h * gradient)


@njit(cache=True)
def advance_glimm1d(depth, velocity, cell_y, cell_width, floor_z, t_start, t_end, cfl, gravity,
                    weights, motion_table, boundary, sequence_index, k1, k2, dry_depth,
                    target_volume, volume_correction, max_steps, diagnostics):
    """Advance the tank from t_start to t_end in place.

    One van der Corput number per step, shared by all cells; theta < 1/2 samples the Riemann
    problem on a cell's left face at x/t = theta dy/dt, otherwise the right face at
    (theta - 1) dy/dt. The time step keeps the fastest wave of all problems within ``cfl``
    (<= 1/2) of a cell per step, so no sample sees two problems' waves.

    ``diagnostics`` (float64[N_DIAGNOSTICS], indices DIAG_*) carries the counters and the last
    time step from call to call. Returns (status, next sequence index).
    """
    n = depth.shape[0]
    along = np.empty(n)
    normal = np.empty(n)
    root_g = np.empty(n)
    ratio = np.empty(n)
    subcritical = np.empty(n, dtype=np.bool_)
    left_h = np.empty(n)
    left_u = np.empty(n)
    right_h = np.empty(n)
    right_u = np.empty(n)
    star_h = np.empty(n)
    star_u = np.empty(n)
    blocked_h = np.empty(n)
    residual_source = np.empty(n)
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
    max_courant = diagnostics[DIAG_MAX_COURANT]
    while t < t_end:
        if steps >= max_steps:
            status = STATUS_STEP_LIMIT
            break
        remaining = t_end - t
        t_mid = t + 0.5 * min(dt, remaining)
        roll, rate, acc, sway_acc, heave_acc, row = interpolate_motion(motion_table, t_mid, row)
        if not forcing_fields(depth, velocity, cell_y, floor_z, roll, rate, acc, sway_acc,
                              heave_acc, gravity, weights, along, normal):
            status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
            break
        for i in range(n):
            root_g[i] = math.sqrt(normal[i])
            ratio[i] = along[i] / root_g[i]
            subcritical[i] = velocity[i] * velocity[i] <= normal[i] * depth[i]
        theta = van_der_corput_kernel(sequence_index, k1, k2)
        use_left_face = theta < 0.5
        fastest = 0.0
        for i in range(n):
            for face in range(2):
                hl, ul, hr, ur, blocked = _face_problem(depth, velocity, root_g, ratio,
                                                        subcritical, i,
                                                        face == 0, cell_width, boundary)
                hs, us = star_state_kernel(hl, ul, hr, ur, normal[i])
                speed = max_wave_speed_kernel(hl, ul, hr, ur, hs, us, normal[i])
                if speed > fastest:
                    fastest = speed
                if (face == 0) == use_left_face:
                    left_h[i] = hl
                    left_u[i] = ul
                    right_h[i] = hr
                    right_u[i] = ur
                    star_h[i] = hs
                    star_u[i] = us
                    blocked_h[i] = blocked
        dt = remaining
        if fastest > 0.0:
            dt = _steps_to(remaining, cfl * cell_width / fastest)
        courant = fastest * dt / cell_width
        if courant > max_courant:
            max_courant = courant
        xi = (theta if use_left_face else theta - 1.0) * cell_width / dt
        moving_water_source(depth, velocity, normal, along, cell_width, residual_source)
        finite = True
        for i in range(n):
            h, u, _ = sample_star_kernel(left_h[i], left_u[i], 0.0, right_h[i], right_u[i], 0.0,
                                         star_h[i], star_u[i], xi, normal[i])
            if blocked_h[i] > 0.0:
                # The water below the dry ground's level keeps its velocity; the layer above it
                # is what the sample returned.
                momentum = h * u + blocked_h[i] * velocity[i]
                h += blocked_h[i]
                u = momentum / h
            if h > 0.0:
                u += dt * residual_source[i] / h
            if h < dry_depth:
                h = 0.0
                u = 0.0
            if not (math.isfinite(h) and math.isfinite(u)):
                finite = False
            depth[i] = h
            velocity[i] = u
        if not finite:
            status = STATUS_NONFINITE_STATE
            break
        if volume_correction:
            added_volume += correct_volume(depth, velocity, cell_width, target_volume)
        sequence_index += 1
        steps += 1
        t = t_end if dt == remaining else t + dt
    diagnostics[DIAG_STEPS] += steps
    diagnostics[DIAG_VOLUME_ADDED] += added_volume
    diagnostics[DIAG_MAX_COURANT] = max_courant
    diagnostics[DIAG_TIME] = t
    diagnostics[DIAG_LAST_DT] = dt
    diagnostics[DIAG_STATUS] = status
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
def pressure_loads(depth, velocity, cell_y, cell_width, floor_z, walls, roll, rate, acc,
                   sway_acc, heave_acc, gravity, weights, density):
    """Force (y, z) and roll moment about G exerted by the water on the tank, per metre of tank
    length, ship axes, from the pressure on the floor (rho G h) and on the two side walls
    (rho G h^2 / 2, acting at h/3 above the floor). ``walls`` False (open ends) keeps the floor
    only. Returns (force_y, force_z, roll_moment, wall_depth_left, wall_depth_right)."""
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
    if walls:
        for side in range(2):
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
