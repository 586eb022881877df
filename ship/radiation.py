"""Linear 2-D radiation and diffraction of a ship section in deep water (Frank close-fit method).

A cross-section floats upright in water of infinite depth. Its wetted contour is divided into
flat panels, each carrying a constant density of pulsating sources whose potential is the
deep-water free-surface Green function (Frank 1967, "Oscillation of cylinders in or below the
free surface of deep fluids", NSRDC report 2375; Wehausen & Laitone 1960, eq. 13.31). The
strengths follow from the body boundary condition at the panel midpoints; pressure integration
gives, per metre of hull and at each frequency,

* added mass A and radiation damping B (3 x 3, modes sway, heave, roll),
* the wave exciting force of regular beam waves, from the Haskind relations (``excitation``)
  and, independently, from the solved diffraction problem (``excitation_direct``),
* its Froude-Krylov part (incident-wave pressure only).

Irregular frequencies, at which the plain source method has no unique solution (the interior
of the section, closed by the waterplane, has a sloshing-like eigenmode there), are removed by
extending the source distribution over the interior waterplane, the "lid" (Ohmatsu 1975; Lee,
Newman & Zhu 1996 for the extended boundary integral equation). On the lid the interior flow
is made to satisfy a damped free-surface condition, d(phi)/dz = K (1 + i eps) phi: its imaginary
part forbids interior eigenmodes (see ``LID_DAMPING``), while for eps -> 0 it returns the plain
method, whose accuracy it keeps below the irregular frequency. Without the lid a warning is
logged from the first irregular frequency on.

Conventions (the project's, see ``section_hydrodynamics``): SI units; y to port, z up, calm
waterline at z = 0; complex amplitudes with time factor exp(+i omega t); the incident wave
zeta = zeta_a cos(omega t - k y) travels toward +y (it comes from starboard).

The Green function used, for a source at (eta, zeta) below or on z = 0, field point (y, z), with
K = omega^2 / g and u = K (z + zeta) - i K |y - eta|:

    G = ln r - ln r' - 2 Re[exp(u) E1(u)] + 2 pi i exp(u)

(r, r': distances to the source and to its image above the surface). It satisfies
G_z = K G on z = 0, is smooth across y = eta, and behaves as 2 pi i exp(u), an outgoing wave on
both sides, far away. E1 is scipy's complex exponential integral.
"""
import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy.special import exp1

from .constants import GRAVITY, RHO_SEA
from ._checks import finite_positive
from ._kernels import clip_below
from .hydrostatics import HullError

log = logging.getLogger(__name__)

MIN_PANELS = 8
# The fewest panels per wavelength of the shortest wave solved for that the BEM is held to
# resolve (its own bound, ship.memory's grid is sized to it).
PANELS_PER_WAVELENGTH = 8
MAX_PANELS = 2000
# A vertex where the contour turns by more than this is a corner: panel ends are put on it and
# panels are clustered toward it, since the potential varies fastest there.
CORNER_ANGLE = math.radians(15.0)
# Share of cosine spacing in the panel distribution of each smooth stretch (0: uniform, 1: full
# cosine). Half and half keeps the panels at the ends about 5x shorter than in the middle
# without making neighbours differ by more than a factor ~2.
CLUSTERING = 0.5
# Gauss points per panel for the smooth part of the wave term of the Green function (its
# log-singular part is integrated exactly): two change the coefficients by < 1e-4 of themselves
# against eight, far below the discretisation error of the constant-strength panels.
GAUSS_POINTS = 2
# Beyond this distance below the surface (in units of 1/K) exp(u) E1(u) is taken from its
# asymptotic series: exp(u) underflows against E1(u) overflowing near Re u = -700, and the
# series is exact to rounding long before that.
ASYMPTOTIC_DEPTH = 40.0
EULER_GAMMA = 0.5772156649015329
# eps of the lid condition d(phi)/dz = K (1 + i eps) phi for the interior flow. With Dirichlet
# data on the hull, Green's identity gives (1 + i eps) K times the integral of |phi|^2 over the
# lid = a real number, so a homogeneous interior solution vanishes on the lid and then
# everywhere: the source strengths are unique at every frequency for any eps != 0. A rigid lid
# (eps -> infinity) or phi = 0 conflict with the exterior free-surface condition where the lid
# meets the hull and converge only to first order there (measured: sway added mass 10 % off at
# 64 panels); small eps keeps that conflict small but leaves a sharper, weaker trace of each
# irregular frequency, about +-eps/2 wide in omega. Measured on the 47.2 m x 16 m box with 64
# panels over omega = 0.4 to 1.25 rad/s against 768 panels: eps = 0.2 keeps every coefficient
# within 0.7 % of its largest value over the range (eps = 1: 1.4 %; no lid: 7 %, at the
# irregular frequencies).
LID_DAMPING = 0.2


@dataclass(frozen=True)
class SectionHydrodynamics:
    """Hydrodynamic coefficients of a section per metre of hull length (SI units throughout).

    Modes j = 0, 1, 2 are sway (m, +y to port), heave (m, +z up) and roll (rad, right-handed
    about +x, positive lifting the port side) of the reference point (0, reference_z) - the
    roll axis, on the centre line at height reference_z above the keel.

    omega:      (n,) wave frequencies, rad/s.
    wavenumber: (n,) deep-water wave numbers omega**2 / g, 1/m.
    added_mass: (n, 3, 3) A[j, k]: kg/m (j, k translations), kg m/m (one translation, roll),
                kg m^2/m (roll, roll).
    damping:    (n, 3, 3) B[j, k], the same units per second.
                The radiation force on the body in mode j is F_j = -A_jk xdd_k - B_jk xd_k.
    excitation: (n, 3) complex wave exciting force (N/m) and roll moment (N m/m) per metre of
                wave amplitude on the body held fixed, from the Haskind relations: the force is
                Re[X_j zeta_a exp(i omega t)] when the incident elevation is
                zeta_a cos(omega t - k y) (crest at y = 0 at t = 0). Roll moment about the
                reference point: M = y F_z - (z - z_ref) F_y.
    excitation_direct: (n, 3) complex, the same from the diffraction potential (a check).
    froude_krylov: (n, 3) complex, the incident-wave pressure alone over the mean wetted surface.
    radiated_waves: (n, 3, 2) complex far-field wave elevation per unit motion amplitude (m per m,
                m per rad): motion Re[xi_j exp(i omega t)] radiates
                zeta -> Re[xi_j R exp(i (omega t - k |y|))], R = radiated_waves[:, j, side],
                side 0 toward starboard (y -> -inf), side 1 toward port (y -> +inf).
    draft, reference_z: m above the keel (as given); rho: kg/m^3; g: m/s^2.
    first_irregular_frequency: rad/s, the estimate (pi/b) coth(pi T/b) = omega^2/g for the
                waterline beam b and draft T, where the plain source method would fail.
    panels: number of panels on the wetted contour (the lid panels not counted).
    """
    omega: np.ndarray
    wavenumber: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    excitation: np.ndarray
    excitation_direct: np.ndarray
    froude_krylov: np.ndarray
    radiated_waves: np.ndarray
    draft: float
    reference_z: float
    rho: float
    g: float
    first_irregular_frequency: float
    panels: int


# ---- geometry -------------------------------------------------------------------------------

@dataclass(frozen=True)
class _Panels:
    """Flat panels from ``start`` to ``end`` ((n, 2) arrays of earth (y, z), m)."""
    start: np.ndarray
    end: np.ndarray

    @property
    def length(self):
        return np.hypot(*(self.end - self.start).T)

    @property
    def tangent(self):
        return (self.end - self.start) / self.length[:, None]

    @property
    def normal(self):
        """Unit normal pointing into the fluid (to the right of the travel direction, which for
        the counter-clockwise section runs from the starboard waterline under the keel to the
        port waterline)."""
        t = self.tangent
        return np.column_stack([t[:, 1], -t[:, 0]])

    @property
    def midpoint(self):
        return 0.5 * (self.start + self.end)

    def gauss(self, points):
        """Quadrature points (n, points, 2) and weights (n, points) along each panel."""
        x, w = np.polynomial.legendre.leggauss(points)
        fraction = 0.5 * (1.0 + x)
        span = (self.end - self.start)[:, None, :]
        where = self.start[:, None, :] + fraction[None, :, None] * span
        return where, 0.5 * w[None, :] * self.length[:, None]


def _validated_section(section):
    try:
        points = np.asarray(section, dtype=float)
    except (TypeError, ValueError):
        raise HullError("section: must be an (n, 2) array of (y, z) vertices in m") from None
    if points.ndim != 2 or points.shape[1] != 2 or points.shape[0] < 3 \
            or not np.all(np.isfinite(points)):
        raise HullError("section: must be at least 3 finite (y, z) vertices, in m")
    y, z = points.T
    area = 0.5 * np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z)
    if not area > 0.0:
        raise HullError(f"section area = {area:g} m2: vertices must run counter-clockwise and "
                        "enclose an area")
    return points


def _wetted_contour(section, draft):
    """Vertices (earth y, z; z = 0 at the waterline) of the wetted contour, from the starboard
    waterline point round the keel to the port one."""
    clipped_y, clipped_z = clip_below(np.ascontiguousarray(section[:, 0]),
                                      np.ascontiguousarray(section[:, 1]), float(draft))
    immersed = np.column_stack([clipped_y, clipped_z])
    # Drop repeated points (a vertex on the waterline is emitted twice by the clipping).
    keep = np.any(np.abs(immersed - np.roll(immersed, 1, axis=0)) > 0.0, axis=1)
    immersed = immersed[keep]
    count = len(immersed)
    on_waterline = immersed[:, 1] == draft
    waterline_edges = set(np.flatnonzero(on_waterline & np.roll(on_waterline, -1)).tolist())
    # Consecutive waterline edges (a vertex on the waterline) merge into one stretch.
    starts = [k for k in sorted(waterline_edges) if (k - 1) % count not in waterline_edges]
    if len(starts) != 1:
        raise HullError(f"draft = {draft!r} m: the waterline must cross the section exactly twice "
                        f"(one hull); it bounds {len(starts)} separate wetted parts")
    last = starts[0]
    while last in waterline_edges:
        last = (last + 1) % count
    # The wetted chain runs from the end of the waterline stretch round to its start.
    order = (last + np.arange(count - len(waterline_edges))) % count
    chain = immersed[np.append(order, starts[0])]
    return chain - np.array([0.0, draft])


def _cumulative_length(chain):
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(chain, axis=0).T))])


def _corner_indices(chain):
    """Indices of the chain's ends and of its vertices where the direction turns sharply."""
    edges = np.diff(chain, axis=0)
    heading = np.arctan2(edges[:, 1], edges[:, 0])
    turn = np.abs(np.angle(np.exp(1j * np.diff(heading))))
    return np.concatenate([[0], np.flatnonzero(turn > CORNER_ANGLE) + 1, [len(chain) - 1]])


def _split(total, weights):
    """Integers >= 1 proportional to ``weights`` summing to about ``total`` (largest remainder)."""
    share = total * np.asarray(weights) / np.sum(weights)
    counts = np.maximum(1, np.floor(share).astype(int))
    for k in np.argsort(counts - share)[: max(0, total - counts.sum())]:
        counts[k] += 1
    return counts


def _clustered(n):
    """n + 1 fractions of a stretch, clustered toward both ends."""
    u = np.linspace(0.0, 1.0, n + 1)
    return (1.0 - CLUSTERING) * u + CLUSTERING * 0.5 * (1.0 - np.cos(math.pi * u))


def _body_panels(chain, panels):
    arc = _cumulative_length(chain)
    corners = _corner_indices(chain)
    stretch_ends = arc[corners]
    counts = _split(panels, np.diff(stretch_ends))
    nodes = [stretch_ends[0]]
    for (s0, s1), n in zip(zip(stretch_ends[:-1], stretch_ends[1:]), counts):
        nodes.extend(s0 + (s1 - s0) * _clustered(n)[1:])
    nodes = np.array(nodes)
    points = np.column_stack([np.interp(nodes, arc, chain[:, 0]),
                              np.interp(nodes, arc, chain[:, 1])])
    # Corners exactly (interpolation at a vertex is exact only up to rounding).
    points[np.concatenate([[0], np.cumsum(counts)])] = chain[corners]
    points[:, 1] = np.minimum(points[:, 1], 0.0)
    return _Panels(points[:-1], points[1:])


def _lid_panels(chain, count):
    """Panels on the interior waterplane z = 0, starboard to port (their normal points down,
    into the body), clustered toward the hull."""
    starboard, port = chain[0, 0], chain[-1, 0]
    y = starboard + (port - starboard) * _clustered(count)
    points = np.column_stack([y, np.zeros_like(y)])
    return _Panels(points[:-1], points[1:])


# ---- influence integrals --------------------------------------------------------------------

def _log_integrals(field, panels, self_panel=None):
    """Over each panel j of the integral of ln|p - q| ds_q: its value at each field point p
    (m, n) and its gradient with respect to p (m, n, 2). ``self_panel[i]`` names the panel whose
    midpoint field point i is (or -1): there the normal part of the gradient is the one-sided
    limit pi from the fluid side, not the ambiguous value on the panel itself."""
    t = panels.tangent[None, :, :]
    m = panels.normal[None, :, :]
    length = panels.length[None, :]
    relative = field[:, None, :] - panels.start[None, :, :]
    a = np.sum(relative * t, axis=2)          # along the panel from its start
    h = np.sum(relative * m, axis=2)          # off the panel, positive on the normal's side
    habs = np.abs(h)

    def primitive(u):
        # d/du of this is ln sqrt(u^2 + h^2); written so that h = 0 and u = 0 are harmless.
        r2 = u * u + h * h
        with np.errstate(divide="ignore", invalid="ignore"):
            u_log = np.where(r2 > 0.0, 0.5 * u * np.log(np.where(r2 > 0.0, r2, 1.0)), 0.0)
        return u_log - u + habs * np.arctan2(u, habs)

    value = primitive(a) - primitive(a - length)
    r_start2 = a * a + h * h
    r_end2 = (a - length) ** 2 + h * h
    along = 0.5 * np.log(r_start2 / r_end2)
    across = np.arctan2(h * length, a * (a - length) + h * h)   # angle the panel subtends
    if self_panel is not None:
        rows = np.flatnonzero(self_panel >= 0)
        across[rows, self_panel[rows]] = math.pi
        along[rows, self_panel[rows]] = 0.0
    gradient = along[:, :, None] * t + across[:, :, None] * m
    return value, gradient


def _reflected(panels):
    flip = np.array([1.0, -1.0])
    return _Panels(panels.start * flip, panels.end * flip)


def _exp_e1(u):
    """exp(u) E1(u) for Re u <= 0 (scipy's principal branch), with the asymptotic series deep
    down where the product of the two factors would overflow."""
    deep = u.real < -ASYMPTOTIC_DEPTH
    out = np.empty_like(u)
    shallow = ~deep
    out[shallow] = np.exp(u[shallow]) * exp1(u[shallow])
    if np.any(deep):
        ud = u[deep]
        term = 1.0 / ud
        total = term.copy()
        for n in range(1, 16):
            term = -term * n / ud
            total += term
        out[deep] = total
    return out


def _wave_part(field, where, weights, wavenumber):
    """Integrals over each panel of the wave part H = G - ln r - ln r' of the Green function:
    values (m, n) and gradients with respect to the field point (m, n, 2), the latter without
    the term 2 K ln r' of dH/dz (log-singular where a field point meets a source's image; the
    caller adds it from the exact panel integral of ln r'). ``where``/``weights`` are the
    panels' Gauss points and weights."""
    dy = field[:, None, None, 0] - where[None, :, :, 0]
    depth_sum = field[:, None, None, 1] + where[None, :, :, 1]
    u = wavenumber * (depth_sum - 1j * np.abs(dy))
    at_image = u == 0.0
    safe = np.where(at_image, -1.0, u)
    # exp(u) E1(u) + ln u is finite at u = 0 (-Euler's gamma): the smooth part of H.
    regular = np.where(at_image, -EULER_GAMMA, _exp_e1(safe) + np.log(safe))
    wave = 2j * math.pi * np.exp(u)
    value = -2.0 * regular.real + 2.0 * math.log(wavenumber) + wave
    # dH/dy = K sign(dy) (-2 Im[exp(u) E1(u)] + 2 pi exp(u)): smooth, zero at dy = 0.
    imag_f = np.where(at_image, 0.0, (regular - np.log(safe)).imag)
    grad_y = wavenumber * np.sign(dy) * (-2.0 * imag_f - 1j * wave)
    grad_z = wavenumber * (-2.0 * regular.real + 2.0 * math.log(wavenumber) + wave)
    w = weights[None, :, :]
    return (np.sum(value * w, axis=2),
            np.stack([np.sum(grad_y * w, axis=2), np.sum(grad_z * w, axis=2)], axis=-1))


# ---- the solver -----------------------------------------------------------------------------

def _check_positive(name, value, unit):
    return finite_positive(name, value, unit, HullError)


def _validated_frequencies(omega):
    try:
        frequencies = np.atleast_1d(np.asarray(omega, dtype=float))
    except (TypeError, ValueError):
        raise HullError(f"omega = {omega!r}: must be a 1-D array of frequencies in rad/s") from None
    if frequencies.ndim != 1 or frequencies.size == 0:
        raise HullError(f"omega: must be a non-empty 1-D array of frequencies in rad/s, got shape "
                        f"{frequencies.shape}")
    bad = np.flatnonzero(~(np.isfinite(frequencies) & (frequencies > 0.0)))
    if bad.size:
        raise HullError(f"omega[{bad[0]}] = {frequencies[bad[0]]!r} rad/s: every frequency must "
                        "be finite and > 0")
    return frequencies


def first_irregular_frequency(beam, draft, g=GRAVITY):
    """First irregular frequency (rad/s) of a rectangle of waterline beam b and draft T (m):
    the lowest interior sloshing-like eigenvalue K = (pi/b) coth(pi T/b), omega = sqrt(g K)."""
    return math.sqrt(g * math.pi / beam / math.tanh(math.pi * draft / beam))


def longest_panel(section, draft, panels):
    """Length (m) of the longest of the ``panels`` panels on the wetted contour of ``section``
    upright at ``draft`` (as ``section_hydrodynamics`` lays them)."""
    return float(_body_panels(_wetted_contour(_validated_section(section), float(draft)),
                              int(panels)).length.max())


def shortest_wave(omega, g=GRAVITY):
    """The deep-water wavelength (m) at the frequency ``omega`` (rad/s): 2 pi g / omega^2."""
    return 2.0 * math.pi * g / float(omega) ** 2


def section_hydrodynamics(section, draft, omega, reference_z, rho=RHO_SEA, g=GRAVITY, panels=64,
                          remove_irregular_frequencies=True, warn_resolution=True):
    """Added mass, radiation damping and beam-wave exciting forces of an upright section.

    section: (n, 2) polygon as PrismaticHull.section: (y, z) vertices in m, z up from the keel,
        y to port, counter-clockwise.
    draft: m, the waterline height above the keel (upright); only the part of the polygon below
        it is wetted; the waterline itself is not a wetted panel.
    omega: 1-D array of wave frequencies, rad/s, each > 0.
    reference_z: m above the keel, the roll axis (on y = 0); use the height of G.
    rho: water density, kg/m^3; g: m/s^2.
    panels: number of panels on the wetted contour, spread along it in proportion to length
        between corners and clustered toward corners and the waterline (8 to 2000).
    remove_irregular_frequencies: add sources on the interior waterplane (about as many panels
        per metre as on the hull) so that the solution stays unique at every frequency (see
        LID_DAMPING). If False, the plain Frank method, and a warning is logged for
        frequencies at or above the first irregular frequency (rectangle estimate from the
        waterline beam and the draft).
    warn_resolution: log a warning when the longest panel exceeds 1/PANELS_PER_WAVELENGTH of
        the shortest wave solved for; False for a caller that checks the resolution once for a
        whole hull and run (``ship.strip.StripShip.panel_resolution``).

    Returns SectionHydrodynamics (per metre of hull; see its docstring for the units, the sign
    conventions and the time factor exp(+i omega t)). Raises HullError naming the bad argument.
    """
    section = _validated_section(section)
    if isinstance(draft, bool) or not isinstance(draft, (int, float, np.floating, np.integer)) \
            or not math.isfinite(draft):
        raise HullError(f"draft = {draft!r} m: must be a finite number")
    low, high = float(section[:, 1].min()), float(section[:, 1].max())
    if not low < draft < high:
        raise HullError(f"draft = {draft!r} m: must lie strictly between the lowest ({low:g} m) "
                        f"and highest ({high:g} m) points of the section")
    if isinstance(reference_z, bool) or not isinstance(reference_z, (int, float, np.floating,
                                                                      np.integer)) \
            or not math.isfinite(reference_z):
        raise HullError(f"reference_z = {reference_z!r} m: must be a finite height above the keel")
    frequencies = _validated_frequencies(omega)
    rho = _check_positive("rho", rho, "kg/m3")
    g = _check_positive("g", g, "m/s2")
    if isinstance(panels, bool) or not isinstance(panels, (int, np.integer)) \
            or not MIN_PANELS <= panels <= MAX_PANELS:
        raise HullError(f"panels = {panels!r}: must be an integer from {MIN_PANELS} to "
                        f"{MAX_PANELS}")

    chain = _wetted_contour(section, float(draft))
    body = _body_panels(chain, int(panels))
    beam = float(chain[-1, 0] - chain[0, 0])
    depth = float(-chain[:, 1].min())
    irregular = first_irregular_frequency(beam, depth, g)
    above = frequencies >= irregular
    if np.any(above) and not remove_irregular_frequencies:
        log.warning("omega = %.4g rad/s and above reach the first irregular frequency %.4g rad/s "
                    "of the section (beam %.4g m, draft %.4g m): the source method without the "
                    "waterplane lid is unreliable there", frequencies[above].min(), irregular,
                    beam, depth)
    shortest = shortest_wave(frequencies.max(), g)
    if warn_resolution and body.length.max() > shortest / PANELS_PER_WAVELENGTH:
        log.warning("panels = %d: panels up to %.3g m long resolve the shortest wave (%.3g m at "
                    "%.4g rad/s) with fewer than %d per wavelength: increase panels", panels,
                    body.length.max(), shortest, frequencies.max(), PANELS_PER_WAVELENGTH)

    if remove_irregular_frequencies:
        perimeter = float(body.length.sum())
        lid = _lid_panels(chain, max(4, int(round(panels * beam / perimeter))))
        sources = _Panels(np.vstack([body.start, lid.start]), np.vstack([body.end, lid.end]))
    else:
        lid = _Panels(np.zeros((0, 2)), np.zeros((0, 2)))
        sources = body
    n_body, n_lid = len(body.start), len(lid.start)
    field = np.vstack([body.midpoint, lid.midpoint])
    # Lid rows state the damped interior free-surface condition (LID_DAMPING) just below the
    # lid: -d(phi)/dz (their normal points down) + K (1 + i eps) phi = 0.
    field_normal = np.vstack([body.normal, lid.normal])
    own_panel = np.arange(n_body + n_lid)
    # A lid panel is its own image: there too the one-sided limit applies.
    own_image = np.where(own_panel >= n_body, own_panel, -1)

    # Frequency-independent Rankine part ln r + ln r' (source and its image above the surface).
    value, gradient = _log_integrals(field, sources, own_panel)
    image_value, image_gradient = _log_integrals(field, _reflected(sources), own_image)
    rankine_value = value + image_value
    rankine_normal = np.sum((gradient + image_gradient) * field_normal[:, None, :], axis=2)
    # The log-singular part 2 K ln r' of dH/dz (see _wave_part), per unit K.
    image_log_normal = 2.0 * image_value * field_normal[:, None, 1]
    source_where, source_weights = sources.gauss(GAUSS_POINTS)

    normal = body.normal
    y_mid, z_mid = body.midpoint.T
    z_ref = float(reference_z) - float(draft)
    generalized_normal = np.column_stack([normal[:, 0], normal[:, 1],
                                          y_mid * normal[:, 1] - (z_mid - z_ref) * normal[:, 0]])
    # Incident-wave pressure over the panels with 8 Gauss points each: exact to rounding for
    # the polygon, so the Froude-Krylov part carries no discretisation error of its own.
    fk_where, fk_weights = body.gauss(8)
    fk_y, fk_z = fk_where[..., 0], fk_where[..., 1]
    fk_normal = np.stack([np.broadcast_to(normal[:, None, 0], fk_y.shape),
                          np.broadcast_to(normal[:, None, 1], fk_y.shape),
                          fk_y * normal[:, None, 1] - (fk_z - z_ref) * normal[:, None, 0]], axis=-1)

    n_omega = len(frequencies)
    added_mass = np.empty((n_omega, 3, 3))
    damping = np.empty((n_omega, 3, 3))
    excitation = np.empty((n_omega, 3), complex)
    excitation_direct = np.empty((n_omega, 3), complex)
    froude_krylov = np.empty((n_omega, 3), complex)
    radiated = np.empty((n_omega, 3, 2), complex)
    for index, w in enumerate(frequencies):
        k = w * w / g
        wave_value, wave_gradient = _wave_part(field, source_where, source_weights, k)
        potential_all = rankine_value + wave_value
        potential = potential_all[:n_body]
        matrix = (rankine_normal + k * image_log_normal
                  + np.sum(wave_gradient * field_normal[:, None, :], axis=2))
        matrix[n_body:] += k * (1.0 + 1j * LID_DAMPING) * potential_all[n_body:]

        # Incident wave potential per metre of amplitude: (i g / omega) exp(k z - i k y).
        incident = 1j * g / w * np.exp(k * z_mid - 1j * k * y_mid)
        incident_normal = incident * k * (normal[:, 1] - 1j * normal[:, 0])
        rhs = np.zeros((n_body + n_lid, 4), complex)
        rhs[:n_body, :3] = generalized_normal
        rhs[:n_body, 3] = -incident_normal
        strength = np.linalg.solve(matrix, rhs)
        body_potential = potential @ strength                   # (n_body, 4)

        weighted = body.length[:, None] * generalized_normal     # n_j ds per panel
        # A_jk - i B_jk / omega = -rho * integral of phi_k n_j ds (phi_k per unit velocity).
        radiation = -rho * weighted.T @ body_potential[:, :3]
        added_mass[index] = radiation.real
        damping[index] = -w * radiation.imag

        fk = -rho * g * np.sum(np.exp(k * fk_z - 1j * k * fk_y)[..., None] * fk_normal
                               * fk_weights[..., None], axis=(0, 1))
        froude_krylov[index] = fk
        excitation_direct[index] = fk + 1j * w * rho * weighted.T @ body_potential[:, 3]
        # Haskind: X_j = i omega rho (integral of phi_0 n_j - phi_j d(phi_0)/dn), i.e. the
        # Froude-Krylov part minus i omega rho times the integral of phi_j d(phi_0)/dn.
        incident_flux = body.length * incident_normal
        excitation[index] = fk - 1j * w * rho * incident_flux @ body_potential[:, :3]

        # Far field: each source's 2 pi i exp(K (z + zeta) - i K |y - eta|); the elevation per
        # unit motion is (omega^2/g) times the potential's wave amplitude (velocity i omega xi).
        decay = np.exp(k * source_where[..., 1])
        phase = np.exp(1j * k * source_where[..., 0])
        to_starboard = np.sum(decay / phase * source_weights, axis=1) @ strength[:, :3]
        to_port = np.sum(decay * phase * source_weights, axis=1) @ strength[:, :3]
        radiated[index, :, 0] = k * 2j * math.pi * to_starboard
        radiated[index, :, 1] = k * 2j * math.pi * to_port

    return SectionHydrodynamics(
        omega=frequencies, wavenumber=frequencies ** 2 / g, added_mass=added_mass,
        damping=damping, excitation=excitation, excitation_direct=excitation_direct,
        froude_krylov=froude_krylov, radiated_waves=radiated, draft=float(draft),
        reference_z=float(reference_z), rho=rho, g=g, first_irregular_frequency=irregular,
        panels=n_body)
