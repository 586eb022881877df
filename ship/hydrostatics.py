"""The hull types' common ground: the error every hull raises, the upright particulars every
hull returns, and the waterline chords of a section polygon. Below every hull module
(``hull``, ``offsets``, ``seed_hulls``, ``catalogue``), so that none of them imports another
to reach these.
"""
from dataclasses import dataclass

import numpy as np

from ._kernels import clip_below


class HullError(ValueError):
    """Hull data that cannot describe a floating ship (the message names the field)."""


@dataclass(frozen=True)
class Hydrostatics:
    """Upright, even-keel hydrostatics at one draft (SI). Heights kb, km, kml above the keel;
    lcb, lcf from amidships (+ forward); tcb to port; bm = I_T / volume with I_T the
    waterplane's transverse inertia about its centre line of flotation, bml = I_L / volume
    about the LCF; km = kb + bm, kml = kb + bml."""
    draft: float             # m
    volume: float            # m3
    lcb: float               # m
    kb: float                # m
    bm: float                # m
    km: float                # m
    waterplane_area: float   # m2
    lcf: float               # m
    bml: float               # m
    kml: float               # m
    tcb: float               # m


def waterline_chords(section_y, section_z, level):
    """Width (m), first moment (m2) and second moment (m3) about y = 0 of the cut of the
    section polygon (counter-clockwise (y, z)) by the line z = level: the integrals of 1, y and
    y^2 dy over the waterline chords (several for a non-convex section). From the clipped
    polygon's edges lying on the level (counter-clockwise, the cut runs towards -y)."""
    clipped_y, clipped_z = clip_below(np.ascontiguousarray(section_y, dtype=float),
                                      np.ascontiguousarray(section_z, dtype=float), level)
    if clipped_y.size < 2:
        return 0.0, 0.0, 0.0
    on = clipped_z == level
    start = np.flatnonzero(on & np.roll(on, -1))
    ya, yb = clipped_y[start], clipped_y[(start + 1) % clipped_y.size]
    return (float(np.sum(ya - yb)), float(np.sum(ya ** 2 - yb ** 2)) / 2.0,
            float(np.sum(ya ** 3 - yb ** 3)) / 3.0)
