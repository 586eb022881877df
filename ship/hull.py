"""Prismatic hull: a constant cross-section extruded over a length, with exact hydrostatics.

Section geometry is a closed polygon in section coordinates (y across, to port; z up from the
keel). Hydrostatics at any heel come from clipping the polygon, rotated into earth axes, by the
waterline and integrating the submerged polygon exactly (shoelace formulas), so the righting
lever GZ is exact to any angle for the polygon: deck-edge immersion and bilge emergence included.
The wall-sided formula is a small-angle cross-check, not the model.
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .constants import RHO_SEA
from ._kernels import clip_below, submerged_section
from .hydrostatics import HullError, Hydrostatics, waterline_chords
from .offsets import StationHull


def _area_centroid(points):
    """Area and centroid of a simple polygon (counter-clockwise positive)."""
    return submerged_section(points[:, 0], points[:, 1], 0.0, 0.0, 0.0, math.inf)


@dataclass(frozen=True)
class PrismaticHull:
    """A hull of constant section over ``length`` (m); ``section`` is an (n, 2) array of (y, z)
    vertices in m, z from the keel, counter-clockwise, closed implicitly."""
    length: float
    section: np.ndarray

    def __post_init__(self):
        if not (math.isfinite(self.length) and self.length > 0.0):
            raise HullError(f"length = {self.length!r} m: must be finite and > 0")
        section = np.asarray(self.section, dtype=float)
        if section.ndim != 2 or section.shape[1] != 2 or section.shape[0] < 3 \
                or not np.all(np.isfinite(section)):
            raise HullError("section: must be at least 3 finite (y, z) vertices, in m")
        area, _, _ = _area_centroid(section)
        if not area > 0.0:
            raise HullError(f"section area = {area:g} m2: vertices must run counter-clockwise "
                            "and enclose an area")
        object.__setattr__(self, "section", section)

    @classmethod
    def box(cls, length, breadth, depth, bilge_radius=0.0, arc_points=24):
        """Rectangular section breadth x depth (m), optionally with bilge arcs of the given
        radius (m) at both lower corners, each arc drawn with ``arc_points`` straight segments."""
        for name, value in (("length", length), ("breadth", breadth), ("depth", depth)):
            if not (math.isfinite(value) and value > 0.0):
                raise HullError(f"{name} = {value!r} m: must be finite and > 0")
        if not (math.isfinite(bilge_radius) and 0.0 <= bilge_radius <= min(0.5 * breadth, depth)):
            raise HullError(f"bilge_radius = {bilge_radius!r} m: must lie between 0 and "
                            f"{min(0.5 * breadth, depth):g} m (half the breadth and the depth)")
        half = 0.5 * breadth
        r = bilge_radius
        if r == 0.0:
            section = [(-half, 0.0), (half, 0.0), (half, depth), (-half, depth)]
        else:
            section = []
            # starboard bilge: centre (-half + r, r), from angle pi to 3pi/2
            for a in np.linspace(math.pi, 1.5 * math.pi, arc_points + 1):
                section.append((-half + r + r * math.cos(a), r + r * math.sin(a)))
            # port bilge: centre (half - r, r), from -pi/2 to 0
            for a in np.linspace(-0.5 * math.pi, 0.0, arc_points + 1):
                section.append((half - r + r * math.cos(a), r + r * math.sin(a)))
            section += [(half, depth), (-half, depth)]
        return cls(float(length), np.array(section))

    # ---- upright hydrostatics ----------------------------------------------------------------
    @property
    def section_area(self):
        return _area_centroid(self.section)[0]

    def _submerged(self, heel, level):
        """Area and centroid (earth axes, origin at the keel) below ``level`` at ``heel``."""
        return submerged_section(self.section[:, 0], self.section[:, 1], 0.0, heel, 0.0, level)

    def _level_for(self, heel, area):
        c, s = math.cos(heel), math.sin(heel)
        y, z = self.section[:, 0], self.section[:, 1]
        heights = y * s + z * c
        low, high = float(heights.min()), float(heights.max())
        if not 0.0 < area < self.section_area:
            raise HullError(f"displaced area {area:g} m2: must lie between 0 and the section "
                            f"area {self.section_area:g} m2 (the ship would sink or fly)")
        return brentq(lambda lv: self._submerged(heel, lv)[0] - area, low, high,
                      xtol=1e-13 * (high - low), rtol=4 * np.finfo(float).eps, maxiter=200)

    def submerged_centroid(self, heel, area):
        """Centroid (Y, Z) in earth axes, origin at the section's (0, 0) point, of the part of
        the section below the level plane that holds ``area`` (m2) at ``heel`` (rad)."""
        _, centroid_y, centroid_z = self._submerged(heel, self._level_for(heel, area))
        return centroid_y, centroid_z

    def draft(self, displacement, rho=RHO_SEA):
        """Upright equilibrium draft (m) for a mass ``displacement`` (kg)."""
        return self._level_for(0.0, displacement / (rho * self.length))

    def gz(self, heel, displacement, vcg, lcg=None, rho=RHO_SEA):
        """Righting lever GZ (m, positive when righting) at the heel angles (rad), at constant
        displacement (kg), G at height ``vcg`` (m) above the keel on the centre line.

        ``lcg`` (m from mid-length): None or 0 - the prism is fore-aft symmetric, so it floats
        at even keel at every heel and this is the exact 2-D section computation; any other lcg
        trims the prism, and the free-trim GZ of ``as_stations()`` is returned (the same
        signature as ``StationHull.gz``)."""
        if lcg is not None:
            if isinstance(lcg, bool) or not isinstance(lcg, (int, float, np.integer,
                                                              np.floating)) \
                    or not (math.isfinite(lcg) and abs(lcg) < 0.5 * self.length):
                raise HullError(f"lcg = {lcg!r} m: must be a finite number within half the "
                                f"length ({0.5 * self.length:g} m) of mid-length")
            if lcg != 0.0:
                return self.as_stations().gz(heel, displacement, vcg, lcg=lcg, rho=rho)
        heel_array = np.atleast_1d(np.asarray(heel, dtype=float))
        area = displacement / (rho * self.length)
        out = np.empty_like(heel_array)
        for k, phi in enumerate(heel_array):
            level = self._level_for(phi, area)
            _, y_b, _ = self._submerged(phi, level)
            # G in earth axes: (-vcg sin(phi), vcg cos(phi)); GZ = Y_G - Y_B.
            out[k] = -vcg * math.sin(phi) - y_b
        return out if np.ndim(heel) else float(out[0])

    def upright(self, displacement, vcg, rho=RHO_SEA):
        """Upright particulars: draft T, KB, BM, GM (m), the longitudinal BML and GML (m; the
        waterplane's inertia about its mid-length, width L^3 / 12, over the volume) and the
        waterplane area (m2)."""
        area = displacement / (rho * self.length)
        level = self._level_for(0.0, area)
        _, _, z_b = self._submerged(0.0, level)
        # The clipped section's vertices on the waterline are its ends there.
        clipped_y, clipped_z = clip_below(np.ascontiguousarray(self.section[:, 0]),
                                          np.ascontiguousarray(self.section[:, 1]), level)
        on_waterline = clipped_y[clipped_z == level]
        width = float(on_waterline.max() - on_waterline.min())
        inertia = self.length * width ** 3 / 12.0
        volume = area * self.length
        bm = inertia / volume
        bml = width * self.length ** 3 / 12.0 / volume
        return {"draft": level, "KB": z_b, "BM": bm, "GM": z_b + bm - vcg, "BML": bml,
                "GML": z_b + bml - vcg, "waterplane_area": self.length * width}

    def hydrostatics(self, draft):
        """Upright, even-keel ``Hydrostatics`` at ``draft`` (m above the keel): volume L A,
        lcb = lcf = 0 (mid-length), KB, BM about the waterline's centre line of flotation,
        BML = w L^3 / (12 V) (w the waterline width), tcb (port +)."""
        if isinstance(draft, bool) or not isinstance(draft, (int, float, np.integer,
                                                              np.floating)) \
                or not math.isfinite(draft):
            raise HullError(f"draft = {draft!r} m: must be a finite number")
        draft = float(draft)
        low, high = float(self.section[:, 1].min()), float(self.section[:, 1].max())
        if not low < draft < high:
            raise HullError(f"draft = {draft!r} m: must lie between the section's lowest "
                            f"({low:g} m) and highest ({high:g} m) points")
        area, y_b, z_b = self._submerged(0.0, draft)
        width, first, second = waterline_chords(self.section[:, 0], self.section[:, 1], draft)
        volume = area * self.length
        tcf = first / width if width > 0.0 else 0.0
        bm = self.length * (second - width * tcf ** 2) / volume
        bml = width * self.length ** 3 / 12.0 / volume
        return Hydrostatics(draft=draft, volume=volume, lcb=0.0, kb=z_b, bm=bm, km=z_b + bm,
                            waterplane_area=self.length * width, lcf=0.0, bml=bml,
                            kml=z_b + bml, tcb=y_b)

    def as_stations(self, name=""):
        """The same hull as a ``StationHull``: two identical stations at -L/2 and +L/2 (exact,
        the section properties being constant along the length)."""
        half = 0.5 * self.length
        return StationHull([-half, half], [self.section, self.section], name=name)
