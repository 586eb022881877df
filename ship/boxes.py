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

The kernel (``ship._kernels.box_integrals``) lives with the ship's clipping kernel
``submerged_section`` (also exported here, for the area and centroid of a section below a level),
which clips each section: numba's on-disk cache keys a function on its own file, so kernels
that call each other share one.
"""
import math

import numpy as np
from scipy.optimize import brentq

from ._kernels import box_integrals, box_volume_residual, submerged_section

__all__ = ["box_level", "box_water", "earth_height", "submerged_section"]

_EPS = np.finfo(float).eps


def earth_height(x, y, z, roll, trim):
    """Earth height (m, relative to O) of the ship point (x, y, z) (m, ship axes relative to O)
    at ``roll`` and ``trim`` (rad); scalars or arrays (broadcast)."""
    return -x * np.sin(trim) + np.cos(trim) * (y * np.sin(roll) + z * np.cos(roll))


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
    volume, mx, my, mz = box_integrals(float(x_min), float(x_max), float(y_min), float(y_max),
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
        return brentq(box_volume_residual, low, high, args=args, xtol=xtol, rtol=4 * _EPS,
                      maxiter=200)
    except ValueError:
        # Round-off at a bracket end (a volume within ~1e-30 of empty or full): no sign change.
        if box_volume_residual(low, *args) >= 0.0:
            return low
        return high
