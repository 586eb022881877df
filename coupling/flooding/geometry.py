"""Exact hydrostatics of the water in a box compartment under heel and trim.

Ship axes relative to the reference point O: x forward, y to port, z up. Attitude: earth <- ship
is R_y(trim) R_x(roll) (roll applied after pitch); roll positive lifts port, trim positive puts
the bow (+x) down. A ship point (x, y, z) is then at the earth height

    eta = -x sin(trim) + cos(trim) (y sin(roll) + z cos(roll)),

its earth transverse offset is Y = y cos(roll) - z sin(roll) and its earth longitudinal offset
X = x cos(trim) + sin(trim) (y sin(roll) + z cos(roll)).

The water's free surface is a plane horizontal in earth axes at the height ``level``. At each x
the box's section (a rectangle in y, z) is clipped by the line y sin(roll) + z cos(roll) < l(x),
l(x) = (level + x sin(trim)) / cos(trim), linear in x. The clipped section's area is piecewise
quadratic in l and its first moments piecewise cubic, with the pieces joining where l passes a
corner height of the section. [x_min, x_max] is split where l(x) crosses a corner height; on
each piece the area, x times the area and the moments are polynomials of degree <= 3 in x, which
Simpson's rule integrates exactly. So volume and centroid are exact up to round-off with at most
five pieces (eleven section evaluations).

The kernel is compiled here and clips the rectangle itself (closed-form shoelace sums over the
clipped polygon, as ``ship._kernels.submerged_section`` does, but in ship axes and about the
box's centre): it calls no kernel in another module, which numba's on-disk cache could keep
stale after an edit there.
"""
import math

import numpy as np
from numba import njit
from scipy.optimize import brentq

__all__ = ["box_level", "box_water", "earth_height"]

_EPS = np.finfo(float).eps


def earth_height(x, y, z, roll, trim):
    """Earth height (m, relative to O) of the ship point (x, y, z) (m, ship axes relative to O)
    at ``roll`` and ``trim`` (rad); scalars or arrays (broadcast)."""
    return -x * np.sin(trim) + np.cos(trim) * (y * np.sin(roll) + z * np.cos(roll))


@njit(cache=True)
def _section(half_b, half_h, s, c, l):
    """Area and first moments (about the section's centre, ship axes) of the part of the
    rectangle |y| <= half_b, |z| <= half_h with y s + z c <= l."""
    top = half_b * abs(s) + half_h * abs(c)
    if l >= top:
        return 4.0 * half_b * half_h, 0.0, 0.0
    if l <= -top:
        return 0.0, 0.0, 0.0
    ys = (-half_b, half_b, half_b, -half_b)
    zs = (-half_h, -half_h, half_h, half_h)
    area2 = 0.0
    moment_y = 0.0
    moment_z = 0.0
    have_first = False
    first_y = 0.0
    first_z = 0.0
    last_y = 0.0
    last_z = 0.0
    y1 = ys[3]
    z1 = zs[3]
    h1 = y1 * s + z1 * c
    for k in range(4):
        y0, z0, h0 = y1, z1, h1
        y1 = ys[k]
        z1 = zs[k]
        h1 = y1 * s + z1 * c
        inside0 = h0 <= l
        inside1 = h1 <= l
        for emit in range(2):
            if emit == 0:
                if inside0 == inside1:
                    continue
                w = (l - h0) / (h1 - h0)
                py = y0 + w * (y1 - y0)
                pz = z0 + w * (z1 - z0)
            else:
                if not inside1:
                    continue
                py = y1
                pz = z1
            if have_first:
                cross = last_y * pz - py * last_z
                area2 += cross
                moment_y += (last_y + py) * cross
                moment_z += (last_z + pz) * cross
            else:
                have_first = True
                first_y = py
                first_z = pz
            last_y = py
            last_z = pz
    if not have_first:
        return 0.0, 0.0, 0.0
    cross = last_y * first_z - first_y * last_z
    area2 += cross
    moment_y += (last_y + first_y) * cross
    moment_z += (last_z + first_z) * cross
    return 0.5 * area2, moment_y / 6.0, moment_z / 6.0


@njit(cache=True)
def _box_integrals(x_min, x_max, y_min, y_max, floor, ceiling, level, roll, trim):
    """Volume and first moments (x, y, z; about the box's centre, ship axes) of the part of the
    box below the earth height ``level``."""
    sr = math.sin(roll)
    cr = math.cos(roll)
    st = math.sin(trim)
    ct = math.cos(trim)
    xc = 0.5 * (x_min + x_max)
    yc = 0.5 * (y_min + y_max)
    zc = 0.5 * (floor + ceiling)
    half_l = 0.5 * (x_max - x_min)
    half_b = 0.5 * (y_max - y_min)
    half_h = 0.5 * (ceiling - floor)
    # l(x) about the section's centre, xi = x - xc: l = l0 + slope xi.
    l0 = (level + xc * st) / ct - (yc * sr + zc * cr)
    slope = st / ct
    cuts = np.empty(6)
    cuts[0] = -half_l
    n = 1
    if slope != 0.0:
        for k in range(4):
            corner = (half_b if k & 1 else -half_b) * sr + (half_h if k & 2 else -half_h) * cr
            xi = (corner - l0) / slope
            if -half_l < xi < half_l:
                cuts[n] = xi
                n += 1
    cuts[n] = half_l
    n += 1
    for i in range(2, n - 1):            # insertion sort of the interior cuts
        v = cuts[i]
        j = i - 1
        while j >= 1 and cuts[j] > v:
            cuts[j + 1] = cuts[j]
            j -= 1
        cuts[j + 1] = v
    volume = 0.0
    moment_x = 0.0
    moment_y = 0.0
    moment_z = 0.0
    a = cuts[0]
    area_a, my_a, mz_a = _section(half_b, half_h, sr, cr, l0 + slope * a)
    for i in range(1, n):
        b = cuts[i]
        if b <= a:
            continue
        m = 0.5 * (a + b)
        area_m, my_m, mz_m = _section(half_b, half_h, sr, cr, l0 + slope * m)
        area_b, my_b, mz_b = _section(half_b, half_h, sr, cr, l0 + slope * b)
        w = (b - a) / 6.0
        volume += w * (area_a + 4.0 * area_m + area_b)
        moment_x += w * (a * area_a + 4.0 * m * area_m + b * area_b)
        moment_y += w * (my_a + 4.0 * my_m + my_b)
        moment_z += w * (mz_a + 4.0 * mz_m + mz_b)
        a, area_a, my_a, mz_a = b, area_b, my_b, mz_b
    return volume, moment_x, moment_y, moment_z


@njit(cache=True)
def _volume_residual(level, x_min, x_max, y_min, y_max, floor, ceiling, roll, trim, volume):
    return _box_integrals(x_min, x_max, y_min, y_max, floor, ceiling, level, roll, trim)[0] - volume


def _check(x_min, x_max, y_min, y_max, floor, ceiling, trim):
    if not (x_max > x_min and y_max > y_min and ceiling > floor and math.cos(trim) > 0.0):
        raise ValueError(f"box x {x_min!r}..{x_max!r}, y {y_min!r}..{y_max!r}, z {floor!r}.."
                         f"{ceiling!r} m must have positive extents and |trim| = {trim!r} rad "
                         "must lie below pi/2")


def _level_range(x_min, x_max, y_min, y_max, floor, ceiling, roll, trim):
    """Earth heights of the box's lowest and highest corners."""
    sr, cr = math.sin(roll), math.cos(roll)
    st, ct = math.sin(trim), math.cos(trim)
    centre = (-0.5 * (x_min + x_max) * st
              + ct * (0.5 * (y_min + y_max) * sr + 0.5 * (floor + ceiling) * cr))
    span = (0.5 * (x_max - x_min) * abs(st)
            + ct * (0.5 * (y_max - y_min) * abs(sr) + 0.5 * (ceiling - floor) * abs(cr)))
    return centre - span, centre + span


def _lowest_point(x_min, x_max, y_min, y_max, floor, ceiling, roll, trim):
    """The limit of the water's centroid as its volume goes to 0: the centroid of the box's
    lowest corners (a corner, the middle of an edge, or the centre of a face)."""
    xs = np.array([x_min, x_max])[:, None, None]
    ys = np.array([y_min, y_max])[None, :, None]
    zs = np.array([floor, ceiling])[None, None, :]
    eta = earth_height(xs, ys, zs, roll, trim)
    scale = max(x_max - x_min, y_max - y_min, ceiling - floor)
    low = eta <= eta.min() + 1e-12 * scale
    x, y, z = np.broadcast_arrays(xs, ys, zs)
    return float(x[low].mean()), float(y[low].mean()), float(z[low].mean())


def box_water(x_min, x_max, y_min, y_max, floor, ceiling, level, roll, trim):
    """Water in a box compartment below the earth height ``level`` (m, relative to O).

    Box: x_min..x_max, y_min..y_max, floor..ceiling (m, ship axes relative to O); ``roll`` and
    ``trim`` in rad. Returns (volume m3, (x, y, z) centroid in ship axes relative to O, m). Exact
    (piecewise Simpson between the x where the plane passes a corner). An empty box gives the
    limit of the centroid as the volume goes to 0 (the centroid of its lowest corners)."""
    _check(x_min, x_max, y_min, y_max, floor, ceiling, trim)
    volume, mx, my, mz = _box_integrals(float(x_min), float(x_max), float(y_min), float(y_max),
                                        float(floor), float(ceiling), float(level), float(roll),
                                        float(trim))
    if volume <= 0.0:
        return 0.0, _lowest_point(x_min, x_max, y_min, y_max, floor, ceiling, roll, trim)
    return volume, (0.5 * (x_min + x_max) + mx / volume, 0.5 * (y_min + y_max) + my / volume,
                    0.5 * (floor + ceiling) + mz / volume)


def box_level(volume, x_min, x_max, y_min, y_max, floor, ceiling, roll, trim):
    """Earth height (m, relative to O) of the horizontal free surface holding ``volume`` m3 in
    the box at ``roll`` and ``trim`` (rad): the lowest box corner's height when empty (or
    below), the highest corner's when full (or above)."""
    _check(x_min, x_max, y_min, y_max, floor, ceiling, trim)
    low, high = _level_range(x_min, x_max, y_min, y_max, floor, ceiling, roll, trim)
    capacity = (x_max - x_min) * (y_max - y_min) * (ceiling - floor)
    if volume <= 0.0:
        return low
    if volume >= capacity:
        return high
    args = (float(x_min), float(x_max), float(y_min), float(y_max), float(floor),
            float(ceiling), float(roll), float(trim), float(volume))
    # The bracket closed to round-off (a few ulp of the corner heights) rather than the 2-D
    # compartment's 1e-13 of the range: with a flat floor the volume grows with the whole plan
    # area from the first millimetre, so a small volume needs the level to ~1e-15 m; this
    # guarantees it instead of relying on brentq's last step (no extra iterations measured).
    xtol = 4 * _EPS * max(abs(low), abs(high), high - low)
    try:
        return brentq(_volume_residual, low, high, args=args, xtol=xtol, rtol=4 * _EPS,
                      maxiter=200)
    except ValueError:
        # Round-off at a bracket end (a volume within ~1e-30 of empty or full): no sign change.
        if _volume_residual(low, *args) >= 0.0:
            return low
        return high
