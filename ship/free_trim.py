"""Free-trim stability of a loaded hull whose centre of gravity moves with heel and trim (water
whose level stays horizontal, a shifting cargo): the GZ curve with the trim found at every heel,
and GM from that curve's slope.

``centre_of_gravity(heel, trim)`` gives G = (x from amidships, y to port, z above the keel; m)
in hull axes; heel and trim in rad. The hull must float with free trim and sinkage
(``StationHull.floating_position``); ``free_trim_hull`` turns a prism into two identical stations,
which is exact.
"""
import logging
import math

import numpy as np

logger = logging.getLogger(__name__)

# Heel of the slope estimate of GM (and twice it): GZ / sin(heel) = GM + c heel^2 + ...
SLOPE_HEEL_DEG = 1.0
# Fixed-point iterations on the trim (G's centroid depends on it) and their tolerance, rad.
TRIM_ITERATIONS = 30
TRIM_TOLERANCE = 1e-12


def free_trim_hull(hull, name):
    """``hull`` itself if it floats with free trim and sinkage (``floating_position``), else the
    prism as two identical stations named ``name`` (exact)."""
    if hasattr(hull, "floating_position"):
        return hull
    return hull.as_stations(name=name)


def free_trim_gz(hull, mass, centre_of_gravity, heels, rho):
    """GZ (m) at ``heels`` (rad) of ``mass`` (kg) with free trim and sinkage, G at
    ``centre_of_gravity(heel, trim)``: at each heel the trim is iterated until the G it gives
    yields it back. Returns (gz m, trim rad, draft m) arrays."""
    gz, trims, drafts = (np.empty(len(heels)) for _ in range(3))
    trim = 0.0
    for k, heel in enumerate(heels):
        for _ in range(TRIM_ITERATIONS):
            x, y, z = centre_of_gravity(float(heel), trim)
            position = hull.floating_position(mass, z, x, heel=float(heel), rho=rho, tcg=y)
            change, trim = abs(position.trim - trim), position.trim
            if change <= TRIM_TOLERANCE:
                break
        else:
            logger.warning("heel %.1f deg: the trim moved %.3g rad in the last of %d iterations",
                           math.degrees(heel), change, TRIM_ITERATIONS)
        gz[k], trims[k], drafts[k] = position.gz, position.trim, position.draft
    return gz, trims, drafts


def slope_gm(hull, mass, centre_of_gravity, rho, heel_deg=SLOPE_HEEL_DEG):
    """GM (m) from the GZ curve's slope: s(h) = GZ(h) / sin(h) at h and 2h, Richardson's
    (4 s(h) - s(2h)) / 3 (the heel^2 term gone). Returns (GM, |s(2h) - s(h)| / 3): the second
    is the size of the heel^2 term at h that the extrapolation removed."""
    heels = np.radians([heel_deg, 2.0 * heel_deg])
    gz = free_trim_gz(hull, mass, centre_of_gravity, heels, rho)[0]
    s1, s2 = gz / np.sin(heels)
    return (4.0 * s1 - s2) / 3.0, abs(s2 - s1) / 3.0
