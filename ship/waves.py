"""Beam-sea waves and the linear wave excitation of a prismatic hull.

Conventions (docs/conventions.md): earth axes Y across (to port), Z up, calm water at Z = 0;
a wave component is zeta(Y, t) = a cos(omega t - k Y + epsilon), i.e. it travels towards +Y
(coming from starboard). Complex amplitudes use the time factor e^{i omega t}: a force with
complex amplitude X per metre of wave amplitude is F(t) = Re[X a e^{i(omega t + epsilon)}],
referred to the wave elevation at the ship's mean position Y = 0.

Excitation per metre of wave amplitude is a complex 3-vector (sway force N/m, heave force N/m,
roll moment about G N m/m) for the whole ship. Three sources share one small contract,
``coefficients(omega) -> (n, 3) complex``:

* ``FroudeKrylovExcitation``: the incident-wave pressure integrated in closed form over the
  wetted polygon of the upright section (exact for the polygon, deep or finite depth), times the
  hull length. No diffraction: on a hull as wide as the de Kat tanker it overpredicts the roll
  moment near resonance;
* ``ExcitationTable``: amplitude and phase against period, as a BEM code gives them (or as
  ``ship.radiation`` computes them for the section, diffraction included);
* anything else with the same method.

``WaveForcing`` turns a ``Sea`` (one regular component or a seeded JONSWAP superposition) and an
excitation into the time signal of the three loads.

A sea may start from calm (``Sea.ramp_duration``, s, 0 by default: at full height from t = 0):
its elevation everywhere, and so the excitation, is multiplied by the half-cosine ramp
r(t) = (1 - cos(pi t / T_r)) / 2 for 0 <= t < T_r (1 after, 0 before t = 0; a sea without a ramp is at
full height at every t), which starts with
zero slope and meets 1 with zero slope, so the ship is not kicked by a wave switched on at full
amplitude (the start-up transient that sets a free ship drifting).
"""
import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import brentq

from .constants import GRAVITY, RHO_SEA
from ._checks import finite_positive
from ._kernels import clip_below


class WaveError(ValueError):
    """Wave or excitation data that cannot be used (the message names the field)."""


def _positive(name, value, unit):
    return finite_positive(name, value, unit, WaveError)


def wavenumber(omega, depth=math.inf, g=GRAVITY):
    """Wavenumber k (rad/m) of the linear dispersion relation omega^2 = g k tanh(k depth)."""
    omega = _positive("omega", omega, "rad/s")
    deep = omega * omega / g
    if math.isinf(depth):
        return deep
    depth = _positive("depth", depth, "m")
    if deep * depth > 20.0:                      # tanh = 1 to 1e-17
        return deep
    # k tanh(k h) increases with k. Since tanh(x) <= min(1, x), both the deep- and the
    # shallow-water wavenumbers lie below the root; deep / tanh(deep h) lies above it.
    lower = max(deep, omega / math.sqrt(g * depth))
    upper = deep / math.tanh(deep * depth)
    return brentq(lambda k: g * k * math.tanh(k * depth) - omega * omega,
                  lower, max(upper, lower), xtol=1e-15, rtol=1e-14)


# ---------------------------------------------------------------------------------------------
# Seas
# ---------------------------------------------------------------------------------------------
def jonswap_spectrum(omega, significant_height, peak_period, gamma=3.3):
    """JONSWAP spectral density S(omega) (m^2 s/rad), DNV-RP-C205 (2010) section 3.5.5:
    S = A_gamma S_PM gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)), sigma 0.07 below
    the peak and 0.09 above, A_gamma = 1 - 0.287 ln(gamma) (normalises m0 to Hs^2 / 16 within
    about 1 % for 1 <= gamma <= 7)."""
    omega = np.asarray(omega, dtype=float)
    omega_p = 2.0 * math.pi / peak_period
    ratio = np.where(omega > 0.0, omega / omega_p, np.inf)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        pierson_moskowitz = np.where(
            omega > 0.0,
            5.0 / 16.0 * significant_height ** 2 * omega_p ** 4 * omega ** -5.0
            * np.exp(-1.25 * ratio ** -4.0), 0.0)
    sigma = np.where(omega <= omega_p, 0.07, 0.09)
    peak = gamma ** np.exp(-0.5 * ((omega - omega_p) / (sigma * omega_p)) ** 2)
    return (1.0 - 0.287 * math.log(gamma)) * pierson_moskowitz * peak


def jonswap_peak_period(zero_crossing_period, gamma=3.3):
    """Peak period from the mean zero-crossing period, DNV-RP-C205 (2010) eq. 3.5.5.2:
    Tz / Tp = 0.6673 + 0.05037 gamma - 0.006230 gamma^2 + 0.0003341 gamma^3."""
    return zero_crossing_period / (0.6673 + 0.05037 * gamma - 0.006230 * gamma ** 2
                                   + 0.0003341 * gamma ** 3)


@dataclass(frozen=True)
class Sea:
    """A sum of regular beam-wave components. amplitudes (m), omegas (rad/s), phases (rad);
    depth (m, inf for deep water); ``description`` says how it was made (kept in archives);
    ``band`` (rad/s, low, high) the frequency band the components were drawn from (an irregular
    sea: the same for every seed), or None."""
    amplitudes: np.ndarray
    omegas: np.ndarray
    phases: np.ndarray
    depth: float = math.inf
    g: float = GRAVITY
    description: str = ""
    band: tuple = None
    ramp_duration: float = 0.0
    wavenumbers: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        arrays = [np.atleast_1d(np.asarray(getattr(self, n), dtype=float))
                  for n in ("amplitudes", "omegas", "phases")]
        if len({a.shape for a in arrays}) != 1 or arrays[0].ndim != 1:
            raise WaveError("sea: amplitudes, omegas and phases must be 1-D of equal length")
        for name, values in zip(("amplitudes", "omegas", "phases"), arrays):
            if not np.all(np.isfinite(values)):
                raise WaveError(f"sea: {name} must be finite")
        if np.any(arrays[0] < 0.0) or np.any(arrays[1] <= 0.0):
            raise WaveError("sea: amplitudes must be >= 0 m and omegas > 0 rad/s")
        if not (math.isinf(self.depth) or (math.isfinite(self.depth) and self.depth > 0)):
            raise WaveError(f"depth = {self.depth!r} m: must be > 0 (inf for deep water)")
        if not (math.isfinite(self.ramp_duration) and self.ramp_duration >= 0.0):
            raise WaveError(f"ramp_duration = {self.ramp_duration!r} s: must be finite and >= 0")
        for name, values in zip(("amplitudes", "omegas", "phases"), arrays):
            object.__setattr__(self, name, values)
        object.__setattr__(self, "wavenumbers", np.array(
            [wavenumber(w, self.depth, self.g) for w in arrays[1]]))

    @classmethod
    def regular(cls, height, period, phase=0.0, depth=math.inf, g=GRAVITY):
        """One regular wave: height H = 2 a (m), period (s), phase epsilon (rad)."""
        height = _positive("wave_height", height, "m")
        period = _positive("wave_period", period, "s")
        return cls(np.array([0.5 * height]), np.array([2.0 * math.pi / period]),
                   np.array([float(phase)]), depth, g,
                   f"regular beam wave, H = {height:g} m, T = {period:g} s")

    @classmethod
    def jonswap(cls, significant_height, peak_period=None, zero_crossing_period=None,
                gamma=3.3, seed=0, components=200, omega_range=(0.2, 5.0),
                depth=math.inf, g=GRAVITY):
        """Irregular JONSWAP sea by superposition: ``components`` equal frequency bins over
        omega_range x omega_p, each at a frequency drawn uniformly inside its bin (so the record
        does not repeat after 2 pi / d_omega) with amplitude sqrt(2 S d_omega) and a uniform
        random phase; both drawn from numpy's PCG64 generator seeded with ``seed``, so the same
        seed gives the same sea bit for bit."""
        significant_height = _positive("significant_height", significant_height, "m")
        if (peak_period is None) == (zero_crossing_period is None):
            raise WaveError("JONSWAP: give exactly one of peak_period and zero_crossing_period")
        if not (math.isfinite(gamma) and 1.0 <= gamma <= 7.0):
            raise WaveError(f"gamma = {gamma!r}: must lie between 1 and 7 (DNV-RP-C205)")
        if peak_period is None:
            peak_period = jonswap_peak_period(
                _positive("zero_crossing_period", zero_crossing_period, "s"), gamma)
        peak_period = _positive("peak_period", peak_period, "s")
        if not (isinstance(components, int) and components >= 1):
            raise WaveError(f"components = {components!r}: must be an integer >= 1")
        if not (isinstance(seed, int) and seed >= 0):
            raise WaveError(f"seed = {seed!r}: must be an integer >= 0")
        omega_p = 2.0 * math.pi / peak_period
        low, high = omega_range[0] * omega_p, omega_range[1] * omega_p
        if not 0.0 < low < high:
            raise WaveError(f"omega_range = {omega_range!r}: must be 0 < low < high (x omega_p)")
        rng = np.random.default_rng(seed)
        d_omega = (high - low) / components
        omegas = low + d_omega * (np.arange(components) + rng.uniform(0.0, 1.0, components))
        phases = rng.uniform(0.0, 2.0 * math.pi, components)
        amplitudes = np.sqrt(2.0 * jonswap_spectrum(omegas, significant_height, peak_period,
                                                    gamma) * d_omega)
        return cls(amplitudes, omegas, phases, depth, g,
                   f"JONSWAP Hs = {significant_height:g} m, Tp = {peak_period:.4g} s, "
                   f"gamma = {gamma:g}, {components} components, seed {seed}",
                   band=(float(low), float(high)))

    def ramped(self, duration):
        """The same sea started from calm over ``duration`` s (the module's half-cosine ramp;
        0: at full height from t = 0); its description says so."""
        duration = float(duration)
        description = self.description
        if duration > 0.0:
            description += f", ramped up from calm over {duration:.4g} s (half-cosine)"
        return replace(self, ramp_duration=duration, description=description)

    def ramp(self, t):
        """The ramp factor r(t) (-) at time t (s); t may be an array."""
        t = np.asarray(t, dtype=float)
        if self.ramp_duration <= 0.0:
            return np.ones_like(t) if t.ndim else 1.0
        inside = 0.5 * (1.0 - np.cos(math.pi * np.clip(t, 0.0, self.ramp_duration)
                                     / self.ramp_duration))
        return inside if t.ndim else float(inside)

    def elevation(self, y, t):
        """Free-surface elevation (m) at Y = y (m) and time t (s), the ramp included; t may be
        an array."""
        t = np.asarray(t, dtype=float)
        phase = np.multiply.outer(t, self.omegas) - self.wavenumbers * y + self.phases
        return (np.cos(phase) @ self.amplitudes) * self.ramp(t)

    @property
    def is_regular(self):
        return self.amplitudes.size == 1

    @property
    def height(self):
        """Wave height H = 2 a (m) of a regular sea."""
        self._require_regular("height")
        return 2.0 * float(self.amplitudes[0])

    @property
    def period(self):
        self._require_regular("period")
        return 2.0 * math.pi / float(self.omegas[0])

    @property
    def wavelength(self):
        self._require_regular("wavelength")
        return 2.0 * math.pi / float(self.wavenumbers[0])

    @property
    def steepness(self):
        """H / lambda of a regular sea (-)."""
        return self.height / self.wavelength

    def _require_regular(self, what):
        if not self.is_regular:
            raise WaveError(f"{what} is defined for a regular sea only ({self.description})")


# ---------------------------------------------------------------------------------------------
# Excitation
# ---------------------------------------------------------------------------------------------
def _phi1(beta):
    """(e^beta - 1) / beta for complex beta, with its series near 0."""
    small = np.abs(beta) < 0.05
    safe = np.where(small, 1.0, beta)
    direct = np.expm1(safe) / safe
    series = np.zeros_like(beta)
    term = np.ones_like(beta)
    for n in range(1, 10):             # sum beta^(n-1) / n!
        series = series + term
        term = term * beta / (n + 1)
    return np.where(small, series, direct)


def _phi2(beta):
    """(e^beta (beta - 1) + 1) / beta^2 = integral_0^1 s e^(beta s) ds, series near 0."""
    small = np.abs(beta) < 0.05
    safe = np.where(small, 1.0, beta)
    direct = (np.exp(safe) * (safe - 1.0) + 1.0) / (safe * safe)
    series = np.zeros_like(beta)
    factorial = 1.0
    power = np.ones_like(beta)
    for n in range(0, 10):             # sum beta^n / (n! (n + 2))
        series = series + power / (factorial * (n + 2))
        power = power * beta
        factorial *= n + 1
    return np.where(small, series, direct)


def froude_krylov_section(section, draft, vcg, wavenumber_value, depth=math.inf, rho=RHO_SEA,
                          g=GRAVITY):
    """Froude-Krylov force per unit length and per metre of wave amplitude on the upright
    section (polygon, z from the keel), closed form.

    The incident pressure rho g cosh(k(z + h)) / cosh(k h) e^{-i k y} is a sum of terms
    e^{alpha z - i k y} (alpha = +-k); on a straight edge its integrals, and those of y p and
    z p, are elementary, so the result is exact for the polygon. Returns complex (sway N/m,
    heave N/m, roll moment about G N m/m) per m of wave amplitude.
    """
    section = np.asarray(section, dtype=float)
    y, z = clip_below(np.ascontiguousarray(section[:, 0]),
                      np.ascontiguousarray(section[:, 1]), float(draft))
    z = z - draft                        # earth: calm waterline at 0
    z_g = vcg - draft
    y1, z1 = np.roll(y, -1), np.roll(z, -1)
    wetted = ~((z == 0.0) & (z1 == 0.0))          # the cut along the waterline is not hull
    y0, z0, dy, dz = y[wetted], z[wetted], (y1 - y)[wetted], (z1 - z)[wetted]
    k = float(wavenumber_value)
    if math.isinf(depth):
        terms = [(k, 1.0)]
    else:
        decay = math.exp(-2.0 * k * depth)
        terms = [(k, 1.0 / (1.0 + decay)), (-k, decay / (1.0 + decay))]
    force_y = force_z = moment = 0.0 + 0.0j
    for alpha, weight in terms:
        start = np.exp(alpha * z0 - 1j * k * y0) * weight
        beta = alpha * dz - 1j * k * dy
        p0 = start * _phi1(beta)                 # integral of p over the edge parameter
        p1 = start * _phi2(beta)                 # integral of s p
        integral_y = y0 * p0 + dy * p1
        integral_z = (z0 - z_g) * p0 + dz * p1
        force_y += -np.sum(dz * p0)
        force_z += np.sum(dy * p0)
        moment += np.sum(integral_y * dy + integral_z * dz)
    return rho * g * np.array([force_y, force_z, moment])


@dataclass(frozen=True)
class FroudeKrylovExcitation:
    """Closed-form Froude-Krylov excitation of a prismatic hull (no diffraction), whole ship."""
    hull: object
    draft: float
    vcg: float
    depth: float = math.inf
    rho: float = RHO_SEA
    g: float = GRAVITY
    source: str = "Froude-Krylov, closed form over the wetted section polygon (no diffraction)"

    def coefficients(self, omega):
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        return np.array([self.hull.length * froude_krylov_section(
            self.hull.section, self.draft, self.vcg, wavenumber(w, self.depth, self.g),
            self.depth, self.rho, self.g) for w in omega])


@dataclass(frozen=True)
class ExcitationTable:
    """Excitation per metre of wave amplitude against wave period, whole ship: ``period`` (s,
    increasing), ``values`` (n, 3) complex (sway N/m, heave N/m, roll moment about G N m/m).
    Between periods, amplitude and unwrapped phase are interpolated linearly; outside the
    table it refuses rather than extrapolates."""
    period: np.ndarray
    values: np.ndarray
    source: str = "user table"

    def __post_init__(self):
        period = np.asarray(self.period, dtype=float)
        values = np.asarray(self.values, dtype=complex)
        if period.ndim != 1 or period.size < 1 or values.shape != (period.size, 3):
            raise WaveError("excitation table: period must be 1-D and values (n, 3)")
        if not (np.all(np.isfinite(period)) and np.all(np.isfinite(values))):
            raise WaveError("excitation table: periods and values must be finite")
        if np.any(period <= 0.0) or np.any(np.diff(period) <= 0.0):
            raise WaveError("excitation table: periods must be > 0 s and increase strictly")
        object.__setattr__(self, "period", period)
        object.__setattr__(self, "values", values)

    @classmethod
    def from_amplitude_phase(cls, period, amplitude, phase, source="user table"):
        """amplitude (n, 3) in N/m, N/m, N m/m per m; phase (n, 3) rad: the load is
        amplitude * a * cos(omega t + phase) for the wave a cos(omega t) at the ship's centre."""
        amplitude = np.asarray(amplitude, dtype=float)
        if np.any(amplitude < 0.0):
            raise WaveError("excitation table: amplitudes must be >= 0")
        return cls(period, amplitude * np.exp(1j * np.asarray(phase, dtype=float)), source)

    def coefficients(self, omega):
        period = 2.0 * math.pi / np.atleast_1d(np.asarray(omega, dtype=float))
        low, high = self.period[0], self.period[-1]
        outside = (period < low * (1 - 1e-12)) | (period > high * (1 + 1e-12))
        if np.any(outside):
            raise WaveError(f"wave period {period[outside][0]:.4g} s: outside the excitation "
                            f"table ({low:g} to {high:g} s, {self.source})")
        if self.period.size == 1:
            return np.repeat(self.values, period.size, axis=0)
        amplitude = np.abs(self.values)
        phase = np.unwrap(np.angle(self.values), axis=0)
        out = np.empty((period.size, 3), dtype=complex)
        for mode in range(3):
            a = np.interp(period, self.period, amplitude[:, mode])
            p = np.interp(period, self.period, phase[:, mode])
            out[:, mode] = a * np.exp(1j * p)
        return out


class WaveForcing:
    """The wave loads on the ship in time: F(t) = r(t) Re[sum_i X(omega_i) a_i e^{i(omega_i t +
    epsilon_i)}] for each of sway force (N), heave force (N) and roll moment about G (N m),
    earth axes, r(t) the sea's ramp (``Sea.ramp``; 1 from t = 0 for a sea without one)."""

    def __init__(self, sea, excitation):
        self.sea = sea
        self.excitation = excitation
        self._complex = (excitation.coefficients(sea.omegas)
                         * (sea.amplitudes * np.exp(1j * sea.phases))[:, None])

    def loads(self, t):
        rotation = np.exp(1j * self.sea.omegas * t)
        return (rotation @ self._complex).real * self.sea.ramp(t)
