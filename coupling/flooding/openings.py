"""Openings: their shapes, the distribution of their area over height, and the hydraulic flow.

The hydraulic (Bernoulli) model: through an area element dA at earth height eta the water runs
with the speed sqrt(2 |P_a - P_b| / rho) from the side of higher pressure, contracted by the
discharge coefficient Cd,

    dQ = Cd sign(P_a - P_b) sqrt(2 |P_a - P_b| / rho) dA,

where P_k(eta) = p_k + rho g max(L_k - eta, 0) is the gauge pressure on side k: its air pressure
p_k (0 at the sea and in vented compartments; Boyle's law in trapped air, ``graph``) plus the
hydrostatic head below its water level L_k. With p_k = 0 this is dQ = Cd sign(h_a - h_b)
sqrt(2 g |h_a - h_b|) dA. Water flows only where the upstream side is wet (eta < L_upstream):
above both levels nothing passes, under both the head difference is constant over the opening
(a submerged opening), between them it varies with height (a partly submerged one). The flow
reverses smoothly as the head difference changes sign.

Geometry. An opening is a plane shape with in-plane coordinates (u, v) centred on the centre of
its bounding box: ``rectangular`` (width along u, height along v), ``circular`` (diameter) or
``trapezoidal`` (the SOLAS side-damage shape: width at the bottom edge v = -height/2, the sides
flaring outward at ``side_angle`` to the v axis, so the top edge is width + 2 height tan(angle)
wide) or ``triangular`` (base ``width`` on the edge v = -height/2, apex at v = +height/2 on the
centre line u = 0: in a deck, a penetration notch with its base on the starboard shell and its
apex ``height`` inboard). Its earth height is linear over the plane, eta = eta0 + g_u u + g_v v (``Opening.height``:
the plane and the heel decide the gradient), so with s the in-plane distance along the gradient
(eta = eta0 + |grad| s) the flow is the one-dimensional integral

    Q = integral over s of q(eta0 + |grad| s) w(s) ds,     w(s) the chord of the shape at s.

It is split at every kink - the polygon's vertices, the two water levels and the heights where
the pressure difference changes sign - so each piece is a chord that is linear (polygons) or a
half-ellipse (the circle) times the square root of a linear function, and each piece is
integrated by Gauss-Legendre in t with s = s1 + (s2 - s1)(1 - cos(pi t))/2, which removes the
square-root end-point behaviour of the chord (the circle's ends); where one side is dry the
pressure difference is linear and vanishes at a height s0 at or beyond the piece, and the
piece is first mapped by s = s0 +- sigma^2, which turns its square root into sigma (so a level
just outside the opening does not slow the rule down). 12 nodes a piece give ~1e-13 relative
against the closed form of the rectangle and ~1e-11 against direct quadrature (tests).
"""
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ship.constants import GRAVITY, RHO_SEA

SHAPES = ("rectangular", "circular", "trapezoidal", "triangular")
PLANES = ("side", "transverse", "horizontal")
# In-plane axes of each plane (ship axes): side - x along, z up (the side shell, a longitudinal
# bulkhead); transverse - y along, z up (a transverse bulkhead); horizontal - x along, y across
# (a deck, floor or tank top).
PLANE_AXES = {"side": ("x", "z"), "transverse": ("y", "z"), "horizontal": ("x", "y")}
SOLAS_SIDE_ANGLE_DEG = 15.0      # trapezoidal damage: sides at 15 deg to the vertical
GAUSS_NODES = 12

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(GAUSS_NODES)
_T = 0.5 * (_NODES + 1.0)                      # nodes on [0, 1]
# s = s1 + L (1 - cos(pi t)) / 2, ds = L (pi / 2) sin(pi t) dt; weights on [0, 1] are w / 2
_S_FRACTION = 0.5 * (1.0 - np.cos(np.pi * _T))
_S_WEIGHT = 0.5 * _WEIGHTS * 0.5 * np.pi * np.sin(np.pi * _T)


class OpeningError(ValueError):
    """Opening data that cannot describe an opening: the constructor's ``argument`` (its name
    there), its ``value`` (in ``unit``) and what is ``allowed``, for callers that name the
    argument their own way (``coupling.case``)."""

    def __init__(self, argument, value, allowed, unit=""):
        super().__init__(argument, value, allowed, unit)
        self.argument, self.value, self.allowed, self.unit = argument, value, allowed, unit

    def __str__(self):
        unit_text = f" {self.unit}" if self.unit else ""
        return f"{self.argument} = {self.value!r}{unit_text}: {self.allowed}"


def _positive_length(value):
    return math.isfinite(value) and value > 0.0


# Every rule of a Shape or Opening argument: (holds for the value, what is allowed, the unit
# of the value shown).
_RULES = {
    "kind": (lambda kind: kind in SHAPES, f"must be one of {', '.join(SHAPES)}", ""),
    "width": (_positive_length, "must be > 0", "m"),
    "height": (_positive_length, "must be > 0", "m"),
    "diameter": (_positive_length, "must be > 0", "m"),
    "side_angle": (lambda angle: 0.0 <= angle < math.radians(80.0),
                   "must lie in [0, 80) (trapezoid sides flaring outward going up)", "deg"),
    "plane": (lambda plane: plane in PLANES, f"must be one of {', '.join(PLANES)}", ""),
    "cd": (lambda cd: math.isfinite(cd) and 0.0 < cd <= 1.5, "must lie in (0, 1.5]", ""),
    "cd_inflow_dry": (lambda cd: cd is None or (math.isfinite(cd) and 0.0 < cd <= 1.5),
                      "must lie in (0, 1.5] (or be left out: the discharge coefficient)", ""),
    "cd_outflow_dry": (lambda cd: cd is None or (math.isfinite(cd) and 0.0 < cd <= 1.5),
                       "must lie in (0, 1.5] (or be left out: the discharge coefficient)", ""),
    "opens_at": (lambda time: math.isfinite(time) and time >= 0.0,
                 "must be >= 0 (the time the opening opens)", "s"),
}


def check_argument(argument, value):
    """Raise OpeningError unless ``value`` is allowed for the ``Shape`` or ``Opening`` argument
    of that name (lengths m, the side angle rad, shown in deg; times s): the constructors'
    rules, for a caller that checks its data in its own order."""
    holds, allowed, unit = _RULES[argument]
    if not holds(value):
        shown = math.degrees(value) if argument == "side_angle" else value
        raise OpeningError(argument, shown, allowed, unit)


@dataclass(frozen=True)
class Shape:
    """A plane opening shape, lengths in m, angle in rad, centred on its bounding box."""
    kind: str
    width: float = 0.0            # rectangular, trapezoidal (at the bottom edge), triangular (base)
    height: float = 0.0           # rectangular, trapezoidal, triangular (base to apex)
    diameter: float = 0.0         # circular
    side_angle: float = math.radians(SOLAS_SIDE_ANGLE_DEG)    # trapezoidal

    def __post_init__(self):
        check_argument("kind", self.kind)
        for name in ("diameter",) if self.kind == "circular" else ("width", "height"):
            check_argument(name, getattr(self, name))
        # whatever the kind: an angle out of range is a mistake even where it is not used
        check_argument("side_angle", self.side_angle)

    @cached_property
    def polygon(self):
        """The corners (n, 2) in (u, v), anticlockwise from the bottom left; None for the
        circle."""
        if self.kind == "circular":
            return None
        w, h = 0.5 * self.width, 0.5 * self.height
        if self.kind == "triangular":
            return np.array([(-w, -h), (w, -h), (0.0, h)])
        flare = self.height * math.tan(self.side_angle) if self.kind == "trapezoidal" else 0.0
        return np.array([(-w, -h), (w, -h), (w + flare, h), (-w - flare, h)])

    @cached_property
    def _following(self):
        """Every corner's next one along the outline."""
        return None if self.polygon is None else np.roll(self.polygon, -1, axis=0)

    @property
    def area(self):
        if self.kind == "circular":
            return 0.25 * math.pi * self.diameter ** 2
        if self.kind == "triangular":
            return 0.5 * self.width * self.height
        top = self.width + 2.0 * self.height * math.tan(self.side_angle) \
            if self.kind == "trapezoidal" else self.width
        return 0.5 * (self.width + top) * self.height

    @property
    def half_extent(self):
        """(half size along u, half size along v) of the bounding box."""
        if self.kind == "circular":
            return 0.5 * self.diameter, 0.5 * self.diameter
        return float(np.abs(self.polygon[:, 0]).max()), 0.5 * self.height

    def breakpoints(self, direction):
        """Distances s along the unit ``direction`` (in-plane) of the shape's corners: its span
        is their min to max; between them the chord is smooth."""
        if self.polygon is None:
            r = 0.5 * self.diameter
            return np.array([-r, r])
        return np.sort(self.polygon @ direction)

    def chord(self, direction, s):
        """Chord length (m) of the shape across the line at distance ``s`` along ``direction``
        (unit in-plane vector); s an array."""
        s = np.asarray(s, dtype=float)
        if self.polygon is None:
            r = 0.5 * self.diameter
            return 2.0 * np.sqrt(np.maximum(r * r - s * s, 0.0))
        normal = np.array([-direction[1], direction[0]])
        a0, a1 = self.polygon @ direction, self._following @ direction
        c0, c1 = self.polygon @ normal, self._following @ normal
        span = a1 - a0
        crossing = np.abs(span) > 1e-15 * (np.abs(a0).max() + 1e-300)
        safe = np.where(crossing, span, 1.0)
        fraction = (s[..., None] - a0) / safe
        inside = crossing & (fraction >= 0.0) & (fraction <= 1.0)
        t = c0 + fraction * (c1 - c0)
        high = np.where(inside, t, -np.inf).max(axis=-1)
        low = np.where(inside, t, np.inf).min(axis=-1)
        return np.where(np.isfinite(high) & np.isfinite(low), np.maximum(high - low, 0.0), 0.0)


def flux_density(eta, level_a, pressure_a, level_b, pressure_b, cd, rho, g):
    """Volume flux per unit area (m/s, + from side a to side b) at earth heights ``eta``:
    Cd sign(dP) sqrt(2 |dP| / rho), where the upstream side is wet, else 0."""
    p_a = pressure_a + rho * g * np.maximum(level_a - eta, 0.0)
    p_b = pressure_b + rho * g * np.maximum(level_b - eta, 0.0)
    difference = p_a - p_b
    speed = cd * np.sqrt(2.0 * np.abs(difference) / rho)
    forward = (difference > 0.0) & (eta < level_a)
    backward = (difference < 0.0) & (eta < level_b)
    return np.where(forward, speed, 0.0) - np.where(backward, speed, 0.0)


def _height_breakpoints(level_a, pressure_a, level_b, pressure_b, rho, g):
    """Earth heights where the flux density has a kink: the levels, and where the pressure
    difference vanishes with one side dry (it is linear in eta there)."""
    shift = (pressure_a - pressure_b) / (rho * g)
    return (level_a, level_b, level_a + shift, level_b - shift)


def hydraulic_flow(shape, eta0, gradient, level_a, pressure_a, level_b, pressure_b, cd,
                   rho=RHO_SEA, g=GRAVITY, one_side_cd=None):
    """Flow (m3/s, + from side a to side b) through ``shape`` whose earth height is
    eta0 + gradient . (u, v) (m; the gradient is 2 numbers, dimensionless), between side a
    (water level ``level_a`` m, gauge air pressure ``pressure_a`` Pa) and side b.
    Every height on the same datum (e.g. earth heights relative to G). ``cd`` where both sides'
    water reaches the opening; ``one_side_cd`` = (Cd where only side a's water reaches it,
    Cd where only side b's does), None: ``cd`` there too (the situational coefficients of
    Vassalos and Letizia: pure inflow to a dry side differs from flow between two wet ones)."""
    gradient = np.asarray(gradient, dtype=float)
    slope = math.hypot(gradient[0], gradient[1])
    size = max(shape.half_extent)
    if slope * size < 1e-12:
        # A horizontal opening: the whole area at one height.
        if one_side_cd is not None:
            cd = _situational_cd(eta0 < level_a, eta0 < level_b, cd, one_side_cd)
        return float(shape.area * flux_density(eta0, level_a, pressure_a, level_b, pressure_b,
                                               cd, rho, g))
    direction = gradient / slope
    corners = shape.breakpoints(direction)
    s_min, s_max = corners[0], corners[-1]
    kinks = [(h - eta0) / slope for h in _height_breakpoints(level_a, pressure_a, level_b,
                                                              pressure_b, rho, g)
             if math.isfinite(h)]
    # Pieces of zero length (repeated or clipped break points) contribute nothing.
    edges = np.sort(np.clip(np.concatenate([corners, kinks]), s_min, s_max))
    starts, ends = edges[:-1], edges[1:]
    # Where one side is dry the pressure difference is linear in s and vanishes at s_zero,
    # outside the piece or at its end: there s = s_zero +- sigma^2 turns the square root into
    # sigma, so a level just beyond the piece does not spoil the rule.
    mid_eta = eta0 + slope * 0.5 * (starts + ends)
    wet_a, wet_b = mid_eta < level_a, mid_eta < level_b
    shift = (pressure_a - pressure_b) / (rho * g)
    zero_eta = np.where(wet_a, level_a + shift, level_b - shift)
    linear = wet_a != wet_b
    s_zero = np.where(linear, (zero_eta - eta0) / slope, 0.0)
    sign = np.where(s_zero <= 0.5 * (starts + ends), 1.0, -1.0)
    sigma_a = np.sqrt(np.abs(starts - s_zero))
    sigma_b = np.sqrt(np.abs(ends - s_zero))
    sigma = sigma_a[:, None] + (sigma_b - sigma_a)[:, None] * _S_FRACTION
    s_linear = s_zero[:, None] + sign[:, None] * sigma * sigma
    w_linear = (sigma_b - sigma_a)[:, None] * _S_WEIGHT * 2.0 * sign[:, None] * sigma
    s_plain = starts[:, None] + (ends - starts)[:, None] * _S_FRACTION
    w_plain = (ends - starts)[:, None] * _S_WEIGHT
    s = np.where(linear[:, None], s_linear, s_plain)
    weight = np.where(linear[:, None], w_linear, w_plain)
    eta = eta0 + slope * s
    if one_side_cd is not None:
        cd = _situational_cd(wet_a, wet_b, cd, one_side_cd)[:, None]
    q = flux_density(eta, level_a, pressure_a, level_b, pressure_b, cd, rho, g)
    return float(np.sum(weight * q * shape.chord(direction, s)))


def _situational_cd(wet_a, wet_b, cd, one_side_cd):
    """The coefficient of each piece of an opening from which sides' water reaches it."""
    only_a, only_b = one_side_cd
    return np.where(wet_a & ~np.asarray(wet_b), only_a,
                    np.where(~np.asarray(wet_a) & wet_b, only_b, cd))


def wetted_area(shape, eta0, gradient, level):
    """Area (m2) of the opening below the earth height ``level``: the same quadrature as the
    flow, with a unit flux density below the level."""
    gradient = np.asarray(gradient, dtype=float)
    slope = math.hypot(gradient[0], gradient[1])
    if slope * max(shape.half_extent) < 1e-12:
        return shape.area if eta0 < level else 0.0
    direction = gradient / slope
    corners = shape.breakpoints(direction)
    edges = np.sort(np.clip(np.append(corners, (level - eta0) / slope), corners[0],
                            corners[-1]))
    starts, lengths = edges[:-1], np.diff(edges)
    s = starts[:, None] + lengths[:, None] * _S_FRACTION
    below = (eta0 + slope * s) < level
    return float(np.sum(lengths[:, None] * _S_WEIGHT * below * shape.chord(direction, s)))


@dataclass(frozen=True)
class Opening:
    """An opening between two sides of the flooding graph (indices into the compartments, or
    SEA = -1 for the sea, which is always side a): positive flow from ``side_a`` to
    ``side_b``, i.e. into the ship or towards the second compartment named.

    ``plane``: one of PLANES; ``center``: (x, y, z) of the bounding-box centre in ship axes
    relative to the graph's reference point (m); ``cd``: discharge coefficient where water
    stands on both sides of the opening; ``cd_inflow_dry`` / ``cd_outflow_dry``: where only
    side a's / only side b's water reaches it (None: ``cd``); ``opens_at`` (s): the opening is
    closed (no flow, no air path) before this time - damage that happens during a run, after
    its start-up transient."""
    name: str
    side_a: int
    side_b: int
    shape: Shape
    plane: str
    center: tuple
    cd: float
    opens_at: float = 0.0
    cd_inflow_dry: float = None
    cd_outflow_dry: float = None

    def __post_init__(self):
        for name in ("plane", "cd", "opens_at", "cd_inflow_dry", "cd_outflow_dry"):
            check_argument(name, getattr(self, name))

    @cached_property
    def one_side_cd(self):
        """(Cd where only side a's water reaches it, Cd where only side b's does), or None
        when both are ``cd`` (the plain orifice law, without the piece-by-piece choice)."""
        pair = tuple(self.cd if c is None else c for c in (self.cd_inflow_dry,
                                                            self.cd_outflow_dry))
        return None if pair == (self.cd, self.cd) else pair

    @property
    def situational(self):
        """Whether a coefficient differs with which side is wet."""
        return self.one_side_cd is not None

    @property
    def largest_cd(self):
        """The largest of its coefficients (the step limits of held flows take it)."""
        return max((self.cd, *(self.one_side_cd or ())))

    def is_open(self, t):
        return t >= self.opens_at

    def height(self, roll, trim=0.0):
        """(eta0, gradient): earth height of the centre relative to the reference point (m) and
        its gradient over the in-plane (u, v), at heel ``roll`` and trim ``trim`` (rad, + bow
        down; roll applied after trim): a point at ship axes (x, y, z) is at
        eta = -x sin(trim) + cos(trim) (y sin(roll) + z cos(roll))."""
        x, y, z = self.center
        s, c = math.sin(roll), math.cos(roll)
        st, ct = math.sin(trim), math.cos(trim)
        gradient = {"side": (-st, ct * c), "transverse": (ct * s, ct * c),
                    "horizontal": (-st, ct * s)}[self.plane]
        return -x * st + ct * (y * s + z * c), gradient

    def flow_cd(self, forward, downstream_wet):
        """The coefficient of a flow from side a to b (``forward``) or back, into water
        (``downstream_wet``) or onto a dry side."""
        if downstream_wet or self.one_side_cd is None:
            return self.cd
        return self.one_side_cd[0 if forward else 1]

    def bottom(self, roll, trim=0.0):
        """Earth height of the opening's lowest point relative to the reference point (m)."""
        return self._extreme(roll, trim, 0)

    def top(self, roll, trim=0.0):
        """Earth height of the opening's highest point relative to the reference point (m)."""
        return self._extreme(roll, trim, -1)

    def _extreme(self, roll, trim, end):
        eta0, gradient = self.height(roll, trim)
        slope = math.hypot(*gradient)
        if slope == 0.0:
            return eta0
        return eta0 + slope * float(self.shape.breakpoints(np.asarray(gradient) / slope)[end])

    def earth_y(self, roll):
        """Earth Y offset of the centre from the reference point (m)."""
        _, y, z = self.center
        return y * math.cos(roll) - z * math.sin(roll)

    def flow(self, roll, level_a, pressure_a, level_b, pressure_b, rho=RHO_SEA, g=GRAVITY,
             trim=0.0):
        eta0, gradient = self.height(roll, trim)
        return hydraulic_flow(self.shape, eta0, gradient, level_a, pressure_a, level_b,
                              pressure_b, self.cd, rho, g, self.one_side_cd)

    def points(self):
        """The shape's outline (the circle as 64 points) in ship axes (n, 3): for boundary
        checks."""
        if self.shape.polygon is None:
            angle = np.linspace(0.0, 2.0 * math.pi, 64, endpoint=False)
            r = 0.5 * self.shape.diameter
            uv = np.column_stack([r * np.cos(angle), r * np.sin(angle)])
        else:
            uv = self.shape.polygon
        axes = PLANE_AXES[self.plane]
        out = np.tile(np.asarray(self.center, dtype=float), (uv.shape[0], 1))
        index = {"x": 0, "y": 1, "z": 2}
        out[:, index[axes[0]]] += uv[:, 0]
        out[:, index[axes[1]]] += uv[:, 1]
        return out
