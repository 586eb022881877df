"""Hulls from offsets: stations along the ship, one closed section polygon at each, with exact
large-angle hydrostatics at any heel, free trim and sinkage.

Axes and attitude (as ``ship.boxes``): ship axes x forward from amidships, y to
port, z up from the keel. Heel phi positive lifts port, trim theta positive puts the bow (+x)
down, earth <- ship = R_y(theta) R_x(phi) (roll applied after trim), so a ship point (x, y, z)
is at the earth height

    eta = -x sin(theta) + cos(theta) (y sin(phi) + z cos(phi)),

its earth transverse offset is Y = y cos(phi) - z sin(phi) and its earth longitudinal offset
X = x cos(theta) + sin(theta) (y sin(phi) + z cos(phi)). The sea surface is the earth plane
eta = ``level`` (m, relative to the keel point at amidships, (0, 0, 0)). At each x the section is
clipped by the line y sin(phi) + z cos(phi) <= l(x), l(x) = (level + x sin(theta)) / cos(theta),
by ``ship._kernels.submerged_section`` (exact polygon clipping and shoelace sums).

The hull between stations - the integration rule, stated as a geometry. The offsets say nothing
about the hull between two stations; this module takes the hull there to be the sections'
*properties* interpolated in x at a common waterline: at a given waterline the section area and
its moments at x are sum_j L_j(x) P_j(l), L_j the Lagrange basis of the panel's stations and P_j
the exact property of station j's polygon. Equivalently the hull is a solid whose density at
(x, y, z) is sum_j L_j(x) [(y, z) inside section j]; every hydrostatic quantity below is the exact
integral of that one solid, so volume, centroid, waterplane and metacentre are mutually
consistent (GZ'(0) = GM, the trim under a moved weight -> d / GM_L) at every heel and trim.

* ``rule="trapezoidal"`` (default): linear interpolation between neighbouring stations (density
  in [0, 1]). Upright and at even keel this is the trapezoidal rule on the exact section
  properties. It is exact for a prism (a box given by two identical stations is exact at any
  heel and trim); a property that varies linearly in x (the area of a wall-sided section whose
  breadth tapers linearly) is integrated exactly, one that does not (that section's b^3
  inertia) with the trapezoidal error -(h^2 / 12) * integral of P'' over the hull (e.g. the
  Wigley hull's volume comes out (1 - 1/N^2) of the exact one with N equal intervals).
* ``rule="simpson"``: quadratic interpolation over pairs of intervals (needs an odd number of
  stations; spacing may differ between the two halves of a pair). Upright this is Simpson's rule
  (exact for section properties cubic in x: the Wigley volume and waterplane area are exact in
  x, the waterplane inertia ~ h^4). For smooth hulls; across a knuckle in x (a box with a
  tapered end) the parabola overshoots (the interpolated density leaves [0, 1]), use the
  trapezoidal rule there.

Under heel and trim the waterline l(x) moves along the panel: a station's properties are
polynomials in l (area quadratic, moments cubic) between the heights of its vertices, so each
panel is split where l(x) passes a vertex height of one of its stations and each piece is
integrated by 3-point Gauss-Legendre, exact for the degree-5 integrands (basis x moment x
polynomial). So the solid above is integrated to round-off at any attitude; the only
approximation is the interpolation rule itself (and the polygons' chords).

Free trim: ``equilibrium`` solves the sinkage (level) and trim at which buoyancy equals weight
and B and G lie on one earth vertical in the x-z sense (X_B = X_G), at a given heel, by Newton's
method on the 2-D residual (finite-difference Jacobian, Broyden updates, backtracking; nested
brentq as a fallback), to |force| and |moment| residuals below 1e-12 of Delta and Delta L.

Offsets files (``read_offsets``): CSV with columns station_x_m, y_m, z_m, one polygon per
station, rows in polygon order (counter-clockwise in (y, z)), consecutive rows with the same
station_x_m forming one station; or TOML with ``[[stations]]`` tables ``x_m = ..., y_m = [...],
z_m = [...]`` (optional top-level ``name`` and ``rule``). ``StationHull.from_table`` takes the
same structure as an inline table.
"""
import csv
import math
from bisect import bisect_left, bisect_right
import tomllib
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from .constants import RHO_SEA
from ._kernels import station_heel_tables, submerged_section, trimmed_station_integrals
from .hydrostatics import HullError, Hydrostatics, waterline_chords

__all__ = ["FloatingPosition", "Hydrostatics", "StationHull", "read_offsets",
           "wigley_hull", "write_offsets"]

_EPS = np.finfo(float).eps
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(3)
_GAUSS_X_LIST, _GAUSS_W_LIST = _GAUSS_X.tolist(), _GAUSS_W.tolist()
_RULES = ("trapezoidal", "simpson")
# Newton's stopping test (relative force and moment residuals) and the acceptance bound: the
# residuals are round-off (~1e-16) at convergence, 1e-12 leaves margin for large hulls.
_NEWTON_TOL = 1e-13
_ACCEPT_TOL = 1e-12


@dataclass(frozen=True)
class FloatingPosition:
    """A free-floating position at a given heel: the sea plane at earth height ``level`` (m,
    relative to the keel point at amidships), the ``trim`` (rad, bow down +) and the centre of
    buoyancy. ``draft`` = level / cos(trim) is the waterline's height above the keel point at
    amidships measured in the heeled section (the amidships draft when upright; the centre-line
    draft at amidships is draft / cos(heel)). Residuals are relative: (rho V - Delta) / Delta and
    (rho V X_B - Delta X_G) / (Delta L)."""
    heel: float
    level: float
    trim: float
    draft: float
    volume: float
    buoyancy_centre: tuple           # (x, y, z), ship axes, m
    buoyancy_earth_y: float          # Y_B, earth transverse offset from the keel point, m
    force_residual: float
    moment_residual: float
    gz: float                        # Y_G - Y_B, m (positive righting)


class StationHull:
    """A hull given by sections at stations (see the module docstring for the rule and axes).

    ``stations``: increasing x (m, from amidships), at least 2; ``sections``: one closed polygon
    per station, an (n_i, 2) array of (y, z) in m, z from the keel, counter-clockwise, n_i >= 3
    (deck edge and bulwark simply part of the polygon). A section of zero area (all vertices on a
    line: a stem or stern post) is allowed; a clockwise one is not. ``rule``: "trapezoidal" or
    "simpson" (odd number of stations). ``assumptions``: lines saying where the hull's numbers
    come from (the built-in equivalent hulls give them; archives record them). ``span``:
    (x_lo, x_hi) m within the stations, the solid between them only (the first and last panels
    cut there, their interpolation unchanged: ``ship.spaces`` cuts compartments this way)."""

    def __init__(self, stations, sections, name="", rule="trapezoidal", assumptions=(),
                 span=None):
        if not isinstance(name, str):
            raise HullError(f"name = {name!r}: must be a string")
        self.assumptions = tuple(str(line) for line in assumptions)
        if rule not in _RULES:
            raise HullError(f"rule = {rule!r}: must be one of {', '.join(_RULES)}")
        try:
            x = np.array(stations, dtype=float)
        except (TypeError, ValueError):
            raise HullError(f"stations = {stations!r}: must be numbers (m)") from None
        if x.ndim != 1 or x.size < 2:
            raise HullError(f"stations: {x.size} value(s): need at least 2 stations (x in m) "
                            "to enclose a length")
        for k, value in enumerate(x.tolist()):
            if not math.isfinite(value):
                raise HullError(f"stations[{k}] = {value!r} m: must be finite")
            if k and not value > x[k - 1]:
                raise HullError(f"stations[{k}] = {value!r} m after {float(x[k - 1])!r} m: "
                                "stations must increase strictly")
        sections = list(sections)
        if len(sections) != x.size:
            raise HullError(f"sections: {len(sections)} polygon(s) for {x.size} stations: need "
                            "one per station")
        if rule == "simpson" and x.size % 2 == 0:
            raise HullError(f"rule = 'simpson' with {x.size} stations: needs an odd number "
                            "(pairs of intervals)")
        polygons, areas = [], []
        for k, section in enumerate(sections):
            where = f"sections[{k}] (x = {x[k]:g} m)"
            try:
                polygon = np.array(section, dtype=float)
            except (TypeError, ValueError):
                raise HullError(f"{where}: must be an (n, 2) array of (y, z) numbers in m") \
                    from None
            if polygon.ndim != 2 or polygon.shape[1] != 2:
                raise HullError(f"{where}: shape {polygon.shape}: must be (n, 2), (y, z) in m")
            if polygon.shape[0] < 3:
                raise HullError(f"{where}: {polygon.shape[0]} vertices: need at least 3")
            bad = np.argwhere(~np.isfinite(polygon))
            if bad.size:
                i, j = bad[0]
                raise HullError(f"{where}: vertex {i} {'yz'[j]} = {float(polygon[i, j])!r} m: "
                                "must be finite")
            area = _shoelace(polygon)
            scale = float(np.ptp(polygon[:, 0]) + np.ptp(polygon[:, 1])) ** 2
            if area < -1e-12 * scale:
                raise HullError(f"{where}: area {area:.6g} m2: vertices run clockwise, must run "
                                "counter-clockwise")
            polygon.setflags(write=False)
            polygons.append(polygon)
            areas.append(max(area, 0.0))
        if not max(areas) > 0.0:
            raise HullError("sections: every section has zero area: the hull encloses no volume")
        x.setflags(write=False)
        self._stations = x
        self._sections = tuple(polygons)
        self.name = name
        self.rule = rule
        self._y = [np.ascontiguousarray(p[:, 0]) for p in polygons]
        self._z = [np.ascontiguousarray(p[:, 1]) for p in polygons]
        self._z_min = float(min(p[:, 1].min() for p in polygons))
        self._z_max = float(max(p[:, 1].max() for p in polygons))
        self._span = self._check_span(span, x)
        # Panels: (station indices, x_lo, x_hi, basis nodes); a span cuts the end panels (their
        # basis stays the whole panel's: the hull between the stations is the same solid).
        step = 2 if rule == "simpson" else 1
        self._panels = []
        for k in range(0, x.size - 1, step):
            lo, hi = max(float(x[k]), self._span[0]), min(float(x[k + step]), self._span[1])
            if hi > lo:
                self._panels.append((tuple(range(k, k + step + 1)), lo, hi,
                                     x[k:k + step + 1].copy()))
        # Exact moments of each station's basis function: w[p][j] = integral of x^p L_j(x) dx.
        weights = np.zeros((3, x.size))
        for indices, lo, hi, nodes in self._panels:
            half = 0.5 * (hi - lo)
            gx = 0.5 * (lo + hi) + half * _GAUSS_X
            basis = _lagrange(nodes, gx)                     # (n_nodes, 3)
            for p in range(3):
                weights[p, list(indices)] += basis @ (half * _GAUSS_W * gx ** p)
        self._weights = weights
        # Each panel's Gauss points and basis x Gauss weights, for a waterline crossing no
        # vertex height along it (one piece).
        self._panel_gauss = []
        for indices, lo, hi, nodes in self._panels:
            mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
            points = [mid + half * g for g in _GAUSS_X_LIST]
            basis = [[half * w * b for w, b in zip(_GAUSS_W_LIST, row)]
                     for row in _lagrange_rows(nodes, points)]
            self._panel_gauss.append((points, basis))
        self._heel_cache = (None, None)
        # The same, flat, for the compiled integrals at a trim (``trimmed_station_integrals``).
        widest = max(len(indices) for indices, *_ in self._panels)
        gauss_basis = np.zeros((len(self._panels), widest, _GAUSS_X.size))
        for p, (_, basis) in enumerate(self._panel_gauss):
            gauss_basis[p, :len(basis)] = basis
        self._flat = (
            np.concatenate(self._y), np.concatenate(self._z),
            np.cumsum([0] + [len(y) for y in self._y]).astype(np.int64),
            np.ascontiguousarray(x, dtype=float),
            np.array([indices[0] for indices, *_ in self._panels], dtype=np.int64),
            np.array([len(indices) for indices, *_ in self._panels], dtype=np.int64),
            np.array([lo for _, lo, _, _ in self._panels], dtype=float),
            np.array([hi for _, _, hi, _ in self._panels], dtype=float),
            np.array([points for points, _ in self._panel_gauss], dtype=float), gauss_basis,
            _GAUSS_X.copy(), _GAUSS_W.copy())

    @staticmethod
    def _check_span(span, x):
        """(x_lo, x_hi) of the solid along x: the stations' range, or a part of it."""
        ends = (float(x[0]), float(x[-1]))
        if span is None:
            return ends
        try:
            lo, hi = (float(v) for v in span)
        except (TypeError, ValueError):
            raise HullError(f"span = {span!r}: must be (x_lo, x_hi) in m") from None
        if not (ends[0] <= lo < hi <= ends[1]):
            raise HullError(f"span = ({lo!r}, {hi!r}) m: must be increasing and lie within the "
                            f"stations' {ends[0]:g} to {ends[1]:g} m")
        return lo, hi

    # ---- construction ---------------------------------------------------------------------------
    @classmethod
    def from_table(cls, table, name=None, rule=None, where="table"):
        """A hull from an inline table: a mapping with ``stations`` = a list of mappings
        ``{x_m, y_m, z_m}`` (as the TOML offsets file; optional ``name`` and ``rule``), or that
        list itself."""
        if isinstance(table, dict):
            unknown = sorted(set(table) - {"stations", "name", "rule"})
            if unknown:
                raise HullError(f"{where}: unknown key {unknown[0]!r}: allowed are stations, "
                                "name, rule")
            if "stations" not in table:
                raise HullError(f"{where}: stations missing: need a list of "
                                "{x_m, y_m, z_m} tables")
            name = table.get("name", "") if name is None else name
            rule = table.get("rule", "trapezoidal") if rule is None else rule
            entries = table["stations"]
        else:
            entries = table
        if not isinstance(entries, (list, tuple)):
            raise HullError(f"{where}: stations = {entries!r}: must be a list of "
                            "{x_m, y_m, z_m} tables")
        xs, sections = [], []
        for k, entry in enumerate(entries):
            field = f"{where}: stations[{k}]"
            if not isinstance(entry, dict):
                raise HullError(f"{field} = {entry!r}: must be a table with x_m, y_m, z_m")
            for key in ("x_m", "y_m", "z_m"):
                if key not in entry:
                    raise HullError(f"{field}.{key} missing")
            unknown = sorted(set(entry) - {"x_m", "y_m", "z_m"})
            if unknown:
                raise HullError(f"{field}: unknown key {unknown[0]!r}: allowed are x_m, y_m, z_m")
            x = _number(f"{field}.x_m", entry["x_m"])
            if xs and not x > xs[-1]:
                raise HullError(f"{field}.x_m = {x!r} m after {xs[-1]!r} m: stations must "
                                "increase strictly")
            ys, zs = entry["y_m"], entry["z_m"]
            for key, values in (("y_m", ys), ("z_m", zs)):
                if not isinstance(values, (list, tuple)):
                    raise HullError(f"{field}.{key} = {values!r}: must be a list of numbers (m)")
            if len(ys) != len(zs):
                raise HullError(f"{field}: y_m has {len(ys)} values, z_m {len(zs)}: must be "
                                "equal (one (y, z) vertex each)")
            if len(ys) < 3:
                raise HullError(f"{field}: {len(ys)} vertices: need at least 3")
            y = [_number(f"{field}.y_m[{i}]", v) for i, v in enumerate(ys)]
            z = [_number(f"{field}.z_m[{i}]", v) for i, v in enumerate(zs)]
            area = _shoelace(np.column_stack([y, z]))
            scale = (np.ptp(y) + np.ptp(z)) ** 2
            if area < -1e-12 * scale:
                raise HullError(f"{field}: area {area:.6g} m2: vertices run clockwise, must run "
                                "counter-clockwise")
            xs.append(x)
            sections.append(np.column_stack([y, z]))
        try:
            return cls(xs, sections, name="" if name is None else name,
                       rule="trapezoidal" if rule is None else rule)
        except HullError as error:
            raise HullError(f"{where}: {error}") from None

    # ---- geometry -------------------------------------------------------------------------------
    @property
    def stations(self):
        """Station x (m, from amidships), read-only."""
        return self._stations

    @property
    def sections(self):
        """The section polygons, (n_i, 2) read-only arrays of (y, z) in m."""
        return self._sections

    @property
    def length(self):
        """Length of the solid along x (m): over the stations, or the span given."""
        return self._span[1] - self._span[0]

    @property
    def span(self):
        """(x_lo, x_hi) m: where the solid begins and ends along x."""
        return self._span

    @property
    def depth(self):
        """Highest section point above the keel (m)."""
        return self._z_max

    def __repr__(self):
        return (f"StationHull(name={self.name!r}, {self._stations.size} stations "
                f"{self._stations[0]:g}..{self._stations[-1]:g} m, rule={self.rule!r})")

    def _heel_data(self, heel):
        """Per station: the sorted vertex heights y sin(heel) + z cos(heel) (the waterline
        heights where its properties change polynomial, a list), their range, and the whole
        section's area and first moments in heeled axes; then the same as flat arrays for the
        compiled integrals (``ship._kernels.station_heel_tables``, which makes them)."""
        if self._heel_cache[0] == heel:
            return self._heel_cache[1]
        all_y, all_z, vertex_offsets = self._flat[:3]
        flat = station_heel_tables(all_y, all_z, vertex_offsets, heel)
        heights, offsets, ranges, whole = flat
        data = ([heights[a:b].tolist() for a, b in zip(offsets[:-1], offsets[1:])],
                [tuple(r) for r in ranges.tolist()], [tuple(w) for w in whole.tolist()], flat)
        self._heel_cache = (heel, data)
        return data

    def _level_range(self, heel, trim):
        """Earth heights of the hull's lowest and highest vertices at this attitude."""
        ranges = self._heel_data(heel)[1]
        st, ct = math.sin(trim), math.cos(trim)
        low = min(-x * st + ct * r[0] for x, r in zip(self._stations.tolist(), ranges))
        high = max(-x * st + ct * r[1] for x, r in zip(self._stations.tolist(), ranges))
        return low, high

    def level_range(self, heel, trim=0.0):
        """Earth heights (m, relative to the axes' origin) of the lowest and highest section
        vertices at ``heel`` and ``trim`` (rad): the solid lies between them (stations just
        beyond a span count too, so the range may be a little wider)."""
        return self._level_range(float(heel), float(trim))

    def _station_moments(self, j, heel, line, ranges, whole):
        """Area and first moments (heeled axes) of station j's section below ``line``."""
        low, high = ranges[j]
        if line <= low:
            return 0.0, 0.0, 0.0
        if line >= high:
            return whole[j]
        a, cy, cz = submerged_section(self._y[j], self._z[j], 0.0, heel, 0.0, line)
        return a, a * cy, a * cz

    def _integrals(self, level, heel, trim, compiled=True):
        """Volume and first moments (x, Y', Z') of the solid below the earth plane at ``level``:
        x ship-axis, (Y', Z') the heeled section axes (Y' = y cos phi - z sin phi, the earth
        transverse offset; Z' = y sin phi + z cos phi). At a trim the compiled kernel
        (``ship._kernels.trimmed_station_integrals``) does the loop below to the same bits;
        ``compiled=False`` runs the loop here, the reference it is tested against."""
        station_heights, ranges, whole, _ = self._heel_data(heel)
        moments = self._station_moments
        ys, zs = self._y, self._z
        if trim == 0.0:
            values = np.array([moments(j, heel, level, ranges, whole)
                               for j in range(len(self._y))])
            w0, w1 = self._weights[0], self._weights[1]
            return (float(w0 @ values[:, 0]), float(w1 @ values[:, 0]),
                    float(w0 @ values[:, 1]), float(w0 @ values[:, 2]))
        if compiled:
            heights, height_offsets, range_table, whole_table = self._heel_data(heel)[3]
            (all_y, all_z, vertex_offsets, stations, panel_first, panel_count, panel_lo,
             panel_hi, gauss_points, gauss_basis, gauss_x, gauss_w) = self._flat
            return trimmed_station_integrals(
                level, heel, trim, all_y, all_z, vertex_offsets, stations, heights,
                height_offsets, range_table, whole_table, panel_first, panel_count, panel_lo,
                panel_hi, gauss_points, gauss_basis, gauss_x, gauss_w)
        st, ct = math.sin(trim), math.cos(trim)
        volume = moment_x = moment_y = moment_z = 0.0
        for (indices, lo, hi, nodes), full in zip(self._panels, self._panel_gauss):
            # Waterline heights at the panel's ends; the vertex heights of a station strictly
            # between them are where its properties change polynomial: cut its integral there.
            l_lo, l_hi = (level + lo * st) / ct, (level + hi * st) / ct
            if l_lo > l_hi:
                l_lo, l_hi = l_hi, l_lo
            for row, j in enumerate(indices):
                area_j, my_j, mz_j = whole[j]
                if area_j == 0.0:
                    continue                                   # a zero-area section
                low, high = ranges[j]
                if l_hi <= low:
                    continue                                   # dry along the whole panel
                heights = station_heights[j]
                first, last = bisect_right(heights, l_lo), bisect_left(heights, l_hi)
                if first >= last:
                    points, weights = full[0], full[1][row]
                else:
                    cuts = sorted(x for x in ((h * ct - level) / st
                                              for h in heights[first:last]) if lo < x < hi)
                    edges = [lo] + cuts + [hi]
                    points, gauss_weights = [], []
                    for a, b in zip(edges[:-1], edges[1:]):
                        mid, half = 0.5 * (a + b), 0.5 * (b - a)
                        if half > 0.0:
                            points += [mid + half * g for g in _GAUSS_X_LIST]
                            gauss_weights += [half * g for g in _GAUSS_W_LIST]
                    weights = [w * b for w, b in
                               zip(gauss_weights, _basis_row(nodes, row, points))]
                y_j, z_j = ys[j], zs[j]
                for x, w in zip(points, weights):
                    line = (level + x * st) / ct
                    if line <= low:
                        continue
                    if line >= high:
                        wa = w * area_j
                        volume += wa
                        moment_x += wa * x
                        moment_y += w * my_j
                        moment_z += w * mz_j
                        continue
                    a, cy, cz = submerged_section(y_j, z_j, 0.0, heel, 0.0, line)
                    wa = w * a
                    volume += wa
                    moment_x += wa * x
                    moment_y += wa * cy
                    moment_z += wa * cz
        return volume, moment_x, moment_y, moment_z

    def submerged(self, level, heel=0.0, trim=0.0):
        """Volume (m3) and centroid (x, y, z; ship axes, m) of the hull below the earth plane at
        height ``level`` (m, relative to the keel point at amidships) at ``heel`` and ``trim``
        (rad). Centroid (nan, nan, nan) if nothing is submerged."""
        heel, trim, level = float(heel), float(trim), float(level)
        _check_trim(trim)
        volume, mx, my, mz = self._integrals(level, heel, trim)
        if not volume > 0.0:
            return 0.0, (math.nan, math.nan, math.nan)
        s, c = math.sin(heel), math.cos(heel)
        yb, zb = my / volume, mz / volume          # heeled section axes
        return volume, (mx / volume, yb * c + zb * s, -yb * s + zb * c)

    @property
    def even_keel_weights(self):
        """Integration weights (m) of the stations at even keel: any section property P at a
        common waterline integrates to sum_k w_k P_k along the length (the rule's)."""
        return self._weights[0].copy()

    # ---- upright hydrostatics -------------------------------------------------------------------
    def _even_keel_volume(self, level):
        return float(self._weights[0] @ [submerged_section(y, z, 0.0, 0.0, 0.0, level)[0]
                                         for y, z in zip(self._y, self._z)])

    @cached_property
    def capacity(self):
        """Volume of the whole hull (m3): the trapezoidal / Simpson sum of the section areas
        (the sections are read-only, so it is summed once)."""
        return float(self._weights[0] @ [_shoelace(p) for p in self._sections])

    def draft(self, displacement, rho=RHO_SEA):
        """Upright, even-keel draft (m) for a mass ``displacement`` (kg)."""
        volume = self._volume(displacement, rho)
        lo, hi = self._z_min, self._z_max
        return brentq(lambda lv: self._even_keel_volume(lv) - volume, lo, hi,
                      xtol=4 * _EPS * max(abs(lo), abs(hi)), rtol=4 * _EPS, maxiter=200)

    def hydrostatics(self, draft):
        """Upright, even-keel hydrostatics at ``draft`` (m above the keel) - a ``Hydrostatics``.
        lcb, lcf from amidships; kb, km, kml above the keel; bm (transverse, about the
        waterplane's centre line of flotation), bml (about the LCF); tcb to port."""
        draft = _finite("draft", draft, "m")
        if not self._z_min < draft < self._z_max:
            raise HullError(f"draft = {draft!r} m: must lie between the lowest ({self._z_min:g} "
                            f"m) and highest ({self._z_max:g} m) points of the sections")
        n = len(self._y)
        area, my, mz, width, s1, s2 = (np.empty(n) for _ in range(6))
        for j in range(n):
            a, cy, cz = submerged_section(self._y[j], self._z[j], 0.0, 0.0, 0.0, draft)
            area[j], my[j], mz[j] = a, a * cy, a * cz
            width[j], s1[j], s2[j] = waterline_chords(self._y[j], self._z[j], draft)
        w0, w1, w2 = self._weights
        volume = float(w0 @ area)
        if not volume > 0.0:
            raise HullError(f"draft = {draft!r} m: no section is immersed")
        waterplane = float(w0 @ width)
        lcf = float(w1 @ width) / waterplane if waterplane > 0.0 else 0.0
        tcf = float(w0 @ s1) / waterplane if waterplane > 0.0 else 0.0
        inertia_t = float(w0 @ s2) - waterplane * tcf ** 2
        inertia_l = float(w2 @ width) - waterplane * lcf ** 2
        kb = float(w0 @ mz) / volume
        bm, bml = inertia_t / volume, inertia_l / volume
        return Hydrostatics(draft=draft, volume=volume, lcb=float(w1 @ area) / volume, kb=kb,
                            bm=bm, km=kb + bm, waterplane_area=waterplane, lcf=lcf, bml=bml,
                            kml=kb + bml, tcb=float(w0 @ my) / volume)

    def hydrostatics_table(self, drafts):
        """``hydrostatics`` at each draft (m): a list of ``Hydrostatics``."""
        return [self.hydrostatics(d) for d in np.atleast_1d(np.asarray(drafts, dtype=float))]

    def upright(self, displacement, vcg, rho=RHO_SEA):
        """As ``PrismaticHull.upright``: draft, KB, BM, GM, BML, GML (m) and waterplane_area
        (m2) at the upright even-keel draft of ``displacement`` (kg), G at ``vcg`` (m)."""
        h = self.hydrostatics(self.draft(displacement, rho))
        return {"draft": h.draft, "KB": h.kb, "BM": h.bm, "GM": h.km - vcg, "BML": h.bml,
                "GML": h.kml - vcg, "waterplane_area": h.waterplane_area}

    # ---- free floating ------------------------------------------------------------------------
    def _volume(self, displacement, rho):
        volume = _positive("displacement", displacement, "kg") / _positive("rho", rho, "kg/m3")
        if not volume < self.capacity:
            raise HullError(f"displacement = {displacement!r} kg: the volume {volume:g} m3 must "
                            f"lie below the hull's {self.capacity:g} m3 (the ship would sink)")
        return volume

    def _target(self, displacement, rho, lcg):
        volume = self._volume(displacement, rho)
        if lcg is None:
            lcg = self.hydrostatics(self.draft(displacement, rho)).lcb
        else:
            lcg = _finite("lcg", lcg, "m")
            if not self._stations[0] < lcg < self._stations[-1]:
                raise HullError(f"lcg = {lcg!r} m: must lie between the end stations "
                                f"({self._stations[0]:g} and {self._stations[-1]:g} m)")
        return volume, lcg

    def floating_position(self, displacement, vcg, lcg=None, heel=0.0, rho=RHO_SEA, tcg=0.0,
                          trim=None):
        """The free-floating position (``FloatingPosition``) at ``heel`` (rad) of a ship of mass
        ``displacement`` (kg), G at (lcg, tcg, vcg) (m, ship axes); ``lcg=None``: the LCB of the
        upright even-keel position at that displacement. ``trim`` (rad) given: trim held there,
        only the sinkage found."""
        volume, lcg = self._target(displacement, rho, lcg)
        vcg = _finite("vcg", vcg, "m")
        tcg = _finite("tcg", tcg, "m")
        heel = _finite("heel", heel, "rad")
        if trim is not None:
            trim = _finite("trim", trim, "rad")
            _check_trim(trim)
            return self._fixed_trim(volume, heel, trim, lcg, vcg, tcg)
        return self._free(volume, heel, lcg, vcg, tcg, None)[0]

    def equilibrium(self, displacement, vcg, lcg=None, heel=0.0, rho=RHO_SEA, tcg=0.0):
        """(draft, trim): the free-trim equilibrium at ``heel`` (rad) - draft (m) = level /
        cos(trim), the waterline's height above the keel point at amidships in the heeled
        section (the amidships draft when upright), trim (rad, bow down +). See
        ``floating_position`` for the arguments and the full result."""
        position = self.floating_position(displacement, vcg, lcg, heel, rho, tcg)
        return position.draft, position.trim

    def gz(self, heel, displacement, vcg, lcg=None, rho=RHO_SEA):
        """Righting lever GZ (m, positive righting) at the heel angles (rad), at constant
        displacement (kg), with free sinkage and trim at every heel: GZ = Y_G - Y_B, the earth
        transverse distance between the weight and buoyancy lines; G at (lcg, 0, vcg),
        ``lcg=None`` the upright even-keel LCB (so the upright ship floats at even keel)."""
        return self._gz_curve(heel, displacement, vcg, lcg, rho, None)

    def gz_fixed_trim(self, heel, displacement, vcg, trim=0.0, rho=RHO_SEA):
        """GZ (m) with free sinkage but the trim held at ``trim`` (rad): the fixed-trim curve
        (the longitudinal moment is then not balanced unless the hull is fore-aft symmetric)."""
        trim = _finite("trim", trim, "rad")
        _check_trim(trim)
        return self._gz_curve(heel, displacement, vcg, None, rho, trim)

    def kn(self, heel, displacement, rho=RHO_SEA, lcg=None, vcg=0.0):
        """Cross curves KN (m): the earth transverse lever of buoyancy about the keel point K
        at amidships, KN = -Y_B = GZ + KG sin(heel) (tcg = 0), with free trim and sinkage.
        The trim balance depends on KG (B and G must share an earth vertical, and G's height
        enters X_G once trimmed); the curves are computed with G at height ``vcg`` (default 0:
        G at the keel, the usual tabulation), so GZ = KN - KG sin(heel) is exact for KG = vcg
        and, for other KG, off by the GZ change of the trim change (small: 7 mm of 1.4 m at 50
        deg for a trimmed 40 m barge with KG 3 m, tests/test_hull_offsets.py)."""
        heel_array = np.atleast_1d(np.asarray(heel, dtype=float))
        gz = np.atleast_1d(self.gz(heel_array, displacement, vcg, lcg, rho))
        out = gz + vcg * np.sin(heel_array)
        return out if np.ndim(heel) else float(out[0])

    def _gz_curve(self, heel, displacement, vcg, lcg, rho, trim):
        heel_array = np.atleast_1d(np.asarray(heel, dtype=float))
        if not np.all(np.isfinite(heel_array)):
            raise HullError(f"heel = {heel!r} rad: must be finite")
        vcg = _finite("vcg", vcg, "m")
        out = np.empty(heel_array.shape)
        if trim is not None:
            volume = self._volume(displacement, rho)
            for k, phi in np.ndenumerate(heel_array):
                out[k] = self._fixed_trim(volume, float(phi), trim, 0.0, vcg, 0.0).gz
        else:
            volume, lcg = self._target(displacement, rho, lcg)
            state = None
            for k, phi in np.ndenumerate(heel_array):
                position, state = self._free(volume, float(phi), lcg, vcg, 0.0, state)
                out[k] = position.gz
        return out if np.ndim(heel) else float(out.reshape(-1)[0])

    def _position(self, volume, heel, level, trim, lcg, vcg, tcg, integrals):
        v, mx, my, mz = integrals
        s, c = math.sin(heel), math.cos(heel)
        st, ct = math.sin(trim), math.cos(trim)
        zg = tcg * s + vcg * c
        yb, zb = my / v, mz / v
        return FloatingPosition(
            heel=heel, level=level, trim=trim, draft=level / ct, volume=v,
            buoyancy_centre=(mx / v, yb * c + zb * s, -yb * s + zb * c), buoyancy_earth_y=yb,
            force_residual=v / volume - 1.0,
            moment_residual=((mx * ct + mz * st) - volume * (lcg * ct + zg * st))
            / (volume * self.length),
            gz=(tcg * c - vcg * s) - yb)

    def _solve_level(self, volume, heel, trim):
        """Earth level at which the hull displaces ``volume`` at this heel and trim (brentq)."""
        low, high = self._level_range(heel, trim)
        return brentq(lambda lv: self._integrals(lv, heel, trim)[0] - volume, low, high,
                      xtol=4 * _EPS * max(abs(low), abs(high), high - low), rtol=4 * _EPS,
                      maxiter=200)

    def _fixed_trim(self, volume, heel, trim, lcg, vcg, tcg):
        level = self._solve_level(volume, heel, trim)
        return self._position(volume, heel, level, trim, lcg, vcg, tcg,
                              self._integrals(level, heel, trim))

    def _free(self, volume, heel, lcg, vcg, tcg, state):
        """Free-trim equilibrium: damped Newton on (level, trim) from ``state`` = (level, trim,
        Jacobian) of a neighbouring heel (or a fresh start), nested brentq if Newton fails.
        Returns (FloatingPosition, state)."""
        s, c = math.sin(heel), math.cos(heel)
        zg = tcg * s + vcg * c
        scale_l = max(self._z_max - self._z_min, self.length)

        def residual(u):
            integrals = self._integrals(u[0], heel, u[1])
            v, mx, _, mz = integrals
            st, ct = math.sin(u[1]), math.cos(u[1])
            return np.array([v / volume - 1.0,
                             ((mx * ct + mz * st) - volume * (lcg * ct + zg * st))
                             / (volume * self.length)]), integrals

        def jacobian(u, r):
            return level_trim_jacobian(residual, u, r, scale_l)

        if state is None or abs(state[3] - heel) > 0.2:
            # Fresh start: the trim that moves B over G at the upright GM_L estimate, the level
            # found at that trim.
            trim0 = 0.0
            hydro = self.hydrostatics(self.draft(volume, 1.0))
            gml = hydro.kml - vcg
            if gml > 0.0:
                trim0 = float(np.clip((lcg - hydro.lcb) / gml, -0.5, 0.5))
            if abs(heel) < 0.05:
                # Near upright: the waterplane trimmed about the LCF at the even-keel draft.
                level0 = hydro.draft * math.cos(trim0) - hydro.lcf * math.sin(trim0)
            else:
                level0 = self._solve_level(volume, heel, trim0)
            u = np.array([level0, trim0])
            jac = None
        else:
            u = np.array(state[:2])
            jac = state[2]
            # Predictor: extrapolate the last positions (up to three, quadratic) in heel, if
            # the new heel is no farther from the last than their spacing.
            history = [p for p in state[4] if p[2] != heel]
            heels = [p[2] for p in history]
            if len(history) >= 2 and len(set(heels)) == len(heels) \
                    and abs(heel - heels[-1]) <= 2.0 * abs(heels[-1] - heels[-2]):
                basis = _basis_rows(heels, heel)
                u = sum(b * np.array(p[:2]) for b, p in zip(basis, history))
        u, r, integrals, jac, converged = newton_level_trim(
            residual, u, jac, scale_l, admissible=lambda integrals: integrals[0] > 0.0)
        fell_back = not (converged and np.max(np.abs(r)) <= _ACCEPT_TOL)
        if fell_back:
            u, integrals = self._nested(volume, heel, lcg, zg)
            jac = None
        position = self._position(volume, heel, float(u[0]), float(u[1]), lcg, vcg, tcg,
                                  integrals)
        if max(abs(position.force_residual), abs(position.moment_residual)) > _ACCEPT_TOL:
            raise HullError(f"heel = {heel!r} rad: no free-trim equilibrium found (force "
                            f"residual {position.force_residual:.3g}, moment "
                            f"{position.moment_residual:.3g} of Delta L)")
        if jac is None:
            jac = jacobian(np.array([position.level, position.trim]),
                           np.array([position.force_residual, position.moment_residual]))
        history = [] if state is None or fell_back else list(state[4][-2:])
        history.append((position.level, position.trim, heel))
        return position, (position.level, position.trim, jac, heel, history)

    def _nested(self, volume, heel, lcg, zg):
        """Fallback: brentq on the trim of the moment residual, the level found by brentq at
        each trim."""
        def moment(trim):
            level = self._solve_level(volume, heel, trim)
            _, mx, _, mz = self._integrals(level, heel, trim)
            st, ct = math.sin(trim), math.cos(trim)
            return ((mx * ct + mz * st) - volume * (lcg * ct + zg * st)) / (volume * self.length)

        bound, found = 0.02, False
        while bound < 1.5:
            if moment(-bound) < 0.0 < moment(bound):
                found = True
                break
            bound *= 2.0
        if not found:
            raise HullError(f"heel = {heel!r} rad: no free-trim equilibrium within +-1.5 rad "
                            "of trim")
        trim = brentq(moment, -bound, bound, xtol=1e-15, rtol=4 * _EPS, maxiter=200)
        level = self._solve_level(volume, heel, trim)
        return np.array([level, trim]), self._integrals(level, heel, trim)


# ---- offsets files ----------------------------------------------------------------------------
def read_offsets(path, name=None, rule=None):
    """A ``StationHull`` from an offsets file: ``.csv`` (columns station_x_m, y_m, z_m; rows in
    polygon order, consecutive rows of one station_x_m a station; ``#`` lines are comments) or
    ``.toml`` (``[[stations]]`` with x_m, y_m, z_m; optional ``name``, ``rule``). ``name``
    defaults to the file's stem (CSV) or its ``name`` key (TOML)."""
    path = Path(path)
    if not path.is_file():
        raise HullError(f"offsets file {str(path)!r}: not found")
    suffix = path.suffix.lower()
    if suffix == ".toml":
        try:
            table = tomllib.loads(path.read_text())
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
            message = str(error).splitlines()[0]
            raise HullError(f"{path.name}: not valid TOML: {message}") from None
        if name is None:
            name = table.get("name", path.stem)
        return StationHull.from_table(table, name=name, rule=rule, where=path.name)
    if suffix != ".csv":
        raise HullError(f"offsets file {path.name!r}: suffix {path.suffix!r}, must be .csv or "
                        ".toml")
    columns = ("station_x_m", "y_m", "z_m")
    xs, sections = [], []
    with path.open(newline="") as handle:
        lines = [(number, line) for number, line in enumerate(handle, start=1)
                 if line.strip() and not line.lstrip().startswith("#")]
        if not lines:
            raise HullError(f"{path.name}: no header: need columns {', '.join(columns)}")
        header_number, header_line = lines[0]
        header = [h.strip() for h in next(csv.reader([header_line]))]
        for column in columns:
            if column not in header:
                raise HullError(f"{path.name} line {header_number}: column {column!r} missing "
                                f"(header {','.join(header)}): need {', '.join(columns)}")
        where = [header.index(column) for column in columns]
        for number, line in lines[1:]:
            cells = [cell.strip() for cell in next(csv.reader([line]))]
            if len(cells) != len(header):
                raise HullError(f"{path.name} line {number}: {len(cells)} values for "
                                f"{len(header)} columns")
            x, y, z = (_number(f"{path.name} line {number}: {column}", cells[i])
                       for column, i in zip(columns, where))
            if not xs or x != xs[-1]:
                if xs and not x > xs[-1]:
                    raise HullError(f"{path.name} line {number}: station_x_m = {x!r} m after "
                                    f"{xs[-1]!r} m: stations must increase (rows of a station "
                                    "consecutive)")
                xs.append(x)
                sections.append([])
            sections[-1].append((y, z))
    for x, section in zip(xs, sections):
        if len(section) < 3:
            raise HullError(f"{path.name}: station_x_m = {x!r} m: {len(section)} vertices: need "
                            "at least 3")
    try:
        return StationHull(xs, sections, name=path.stem if name is None else name,
                           rule="trapezoidal" if rule is None else rule)
    except HullError as error:
        raise HullError(f"{path.name}: {error}") from None


def write_offsets(hull, path):
    """Write ``hull`` (a StationHull) as an offsets file, ``.csv`` or ``.toml`` by the suffix
    (floats as repr: reading it back gives the same hull bit for bit; CSV keeps no name/rule)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".csv":
        rows = ["station_x_m,y_m,z_m"]
        for x, section in zip(hull.stations, hull.sections):
            rows += [f"{float(x)!r},{float(y)!r},{float(z)!r}" for y, z in section]
        path.write_text("\n".join(rows) + "\n")
    elif suffix == ".toml":
        text = [f"name = {_toml_string(hull.name)}", f"rule = {_toml_string(hull.rule)}"]
        for x, section in zip(hull.stations, hull.sections):
            text += ["", "[[stations]]", f"x_m = {float(x)!r}",
                     "y_m = [" + ", ".join(repr(float(v)) for v in section[:, 0]) + "]",
                     "z_m = [" + ", ".join(repr(float(v)) for v in section[:, 1]) + "]"]
        path.write_text("\n".join(text) + "\n")
    else:
        raise HullError(f"offsets file {path.name!r}: suffix {path.suffix!r}, must be .csv or "
                        ".toml")


# ---- built-in hulls ---------------------------------------------------------------------------
def wigley_hull(length=100.0, breadth=10.0, draft=6.25, depth=10.0, stations=21, points=64,
                rule="simpson"):
    """The Wigley hull y = (B/2)(1 - (2x/L)^2)(1 - zeta^2), zeta = (T - z)/T the depth below
    the design waterline as a fraction of T, for 0 <= z <= T, wall-sided (vertical) from T to
    the deck at D. ``stations`` equally spaced from -L/2 to L/2 (the ends are zero-area
    sections), ``points`` equal steps in z from the keel to T on each side.

    Closed forms at the design draft T: volume (4/9) L B T, waterplane area (2/3) L B,
    KB = (5/8) T, BM = (3/35) B^2 / T, BML = (3/40) L^2 / T, LCB = LCF = 0. The offsets' errors:
    the polygon's chords lose 1/(4 points^2) of every section's area (volume); with
    ``rule="simpson"`` the volume and waterplane area are exact in x, the waterplane inertia
    has a relative error ~ 6/(stations - 1)^4 (about 6e-5 at 21 stations, BM); with
    "trapezoidal" the volume is (1 - 1/(stations - 1)^2) of the exact one."""
    for field, value in (("length", length), ("breadth", breadth), ("draft", draft),
                         ("depth", depth)):
        _positive(field, value, "m")
    if not depth > draft:
        raise HullError(f"depth = {depth!r} m: must exceed the draft {draft!r} m")
    if not (isinstance(stations, int) and stations >= 2):
        raise HullError(f"stations = {stations!r}: must be an integer >= 2")
    if not (isinstance(points, int) and points >= 1):
        raise HullError(f"points = {points!r}: must be an integer >= 1")
    x = np.linspace(-0.5 * length, 0.5 * length, stations)
    z = np.linspace(0.0, draft, points + 1)
    shape = 1.0 - ((draft - z) / draft) ** 2
    sections = []
    for xk in x:
        half = 0.5 * breadth * max(1.0 - (2.0 * xk / length) ** 2, 0.0)
        port = [(half * f, zk) for f, zk in zip(shape, z)] + [(half, depth)]
        starboard = [(-half, depth)] + [(-half * f, zk) for f, zk in zip(shape[:0:-1], z[:0:-1])]
        sections.append(np.array(port + starboard))
    return StationHull(x, sections, name="wigley", rule=rule)


# ---- helpers ----------------------------------------------------------------------------------
def _shoelace(polygon):
    y, z = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.dot(y, np.roll(z, -1)) - np.dot(np.roll(y, -1), z))


def _lagrange(nodes, x):
    """Lagrange basis of ``nodes`` at the points ``x``: an (n_nodes, n_points) array."""
    x = np.asarray(x, dtype=float)
    if len(nodes) == 2:
        t = (x - nodes[0]) / (nodes[1] - nodes[0])
        return np.stack([1.0 - t, t])
    out = np.ones((len(nodes), x.size))
    for i, xi in enumerate(nodes):
        for j, xj in enumerate(nodes):
            if i != j:
                out[i] *= (x - xj) / (xi - xj)
    return out


def level_trim_jacobian(residual, u, r, scale):
    """Forward-difference Jacobian of ``residual(u) -> (r, data)`` at ``u`` = (level m, trim
    rad) with residual ``r``: steps of 1e-7 of the length ``scale`` (m) and 1e-7 rad."""
    steps = (1e-7 * scale, 1e-7)
    jac = np.empty((2, 2))
    for i in range(2):
        shifted = u.copy()
        shifted[i] += steps[i]
        jac[:, i] = (residual(shifted)[0] - r) / steps[i]
    return jac


def newton_level_trim(residual, u, jac, scale, admissible=None, iterations=60):
    """Damped Newton on a floating body's two balances, ``residual(u) -> (r, data)`` with ``r``
    the relative (force, moment) residuals at ``u`` = (level m, trim rad), from ``u`` and the
    Jacobian ``jac`` (None: a fresh finite-difference one). Each step is limited to a quarter of
    the length ``scale`` (m) and 0.1 rad and halved until the residual falls (and the trial's
    data is ``admissible``, if given); the Jacobian follows Broyden's (good) update and is
    recomputed where a step fails. Returns (u, r, data, jac, converged): converged when the
    residuals fell below 1e-13, or the step to rounding with them below 1e-12."""
    r, data = residual(u)
    fresh = jac is None
    if fresh:
        jac = level_trim_jacobian(residual, u, r, scale)
    converged = False
    for _ in range(iterations):
        if np.max(np.abs(r)) <= _NEWTON_TOL:
            converged = True
            break
        try:
            du = -np.linalg.solve(jac, r)
        except np.linalg.LinAlgError:
            du = None
        if du is None or not np.all(np.isfinite(du)):
            if fresh:
                break
            jac, fresh = level_trim_jacobian(residual, u, r, scale), True
            continue
        du /= max(abs(du[1]) / 0.1, abs(du[0]) / (0.25 * scale), 1.0)
        accepted = False
        step = 1.0
        norm = np.linalg.norm(r)
        for _ in range(30):
            trial = u + step * du
            if abs(trial[1]) < 0.5 * math.pi - 1e-3:
                r_trial, data_trial = residual(trial)
                if (admissible is None or admissible(data_trial)) \
                        and np.linalg.norm(r_trial) < norm:
                    accepted = True
                    break
            step *= 0.5
        if not accepted:
            if fresh:
                break
            jac, fresh = level_trim_jacobian(residual, u, r, scale), True
            continue
        delta = trial - u
        if np.max(np.abs(delta / (scale, 1.0))) < 2 * _EPS:
            u, r, data = trial, r_trial, data_trial
            converged = np.max(np.abs(r)) <= _ACCEPT_TOL
            break
        jac = jac + np.outer((r_trial - r) - jac @ delta, delta) / (delta @ delta)
        fresh = False
        u, r, data = trial, r_trial, data_trial
    return u, r, data, jac, bool(converged)


def _basis_rows(nodes, x):
    """Every Lagrange basis function of ``nodes`` at the one point ``x`` (plain floats)."""
    return [_basis_row(nodes, i, [x])[0] for i in range(len(nodes))]


def _basis_row(nodes, i, points):
    """The Lagrange basis function of node ``i`` at ``points`` (plain floats)."""
    xi = float(nodes[i])
    others = [float(v) for k, v in enumerate(nodes) if k != i]
    out = []
    for x in points:
        value = 1.0
        for xj in others:
            value *= (x - xj) / (xi - xj)
        out.append(value)
    return out


def _lagrange_rows(nodes, points):
    """As ``_lagrange`` for a few points, in plain floats: a list of rows, one per node."""
    nodes = [float(v) for v in nodes]
    rows = []
    for i, xi in enumerate(nodes):
        row = []
        for x in points:
            value = 1.0
            for j, xj in enumerate(nodes):
                if j != i:
                    value *= (x - xj) / (xi - xj)
            row.append(value)
        rows.append(row)
    return rows


def _number(field, value):
    if isinstance(value, bool):
        raise HullError(f"{field} = {value!r}: must be a number (m)")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise HullError(f"{field} = {value!r}: must be a number (m)") from None
    if not math.isfinite(number):
        raise HullError(f"{field} = {value!r}: must be finite")
    return number


def _finite(field, value, unit):
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise HullError(f"{field} = {value!r} {unit}: must be a finite number") from None
    if isinstance(value, bool) or not math.isfinite(number):
        raise HullError(f"{field} = {value!r} {unit}: must be a finite number")
    return number


def _positive(field, value, unit):
    number = _finite(field, value, unit)
    if not number > 0.0:
        raise HullError(f"{field} = {value!r} {unit}: must be > 0")
    return number


def _check_trim(trim):
    if not abs(trim) < 0.5 * math.pi:
        raise HullError(f"trim = {trim!r} rad: |trim| must lie below pi/2")


def _toml_string(text):
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
