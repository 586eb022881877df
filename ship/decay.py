"""Roll-decay analysis: natural period and the half-cycle decrement fit (validation README).

With the half-cycle peaks phi_k (rad, absolute values of successive extrema), the decrement
dphi = phi_k - phi_(k+1) at the mean amplitude phi_m = (phi_k + phi_(k+1)) / 2 is fitted as
    dphi = a phi_m + b phi_m^2.
For I phi_dd + B1 phi_d + B2 phi_d |phi_d| + C phi = 0 an energy balance over a half cycle gives
a = pi zeta (zeta = B1 / (2 omega (I + A))) and b = (4/3) B2 / (I + A); the equivalent linear
damping at amplitude phi_a is B_e = B1 + (8 / (3 pi)) omega phi_a B2.
"""
import math
from dataclasses import dataclass

import numpy as np


class DecayError(ValueError):
    """A roll record that cannot be analysed as a decay (the message says why)."""


@dataclass(frozen=True)
class DecayAnalysis:
    period: float                 # s, mean of the full periods between up-crossings
    periods: np.ndarray           # s, each full period (between successive up-crossings)
    peak_times: np.ndarray        # s
    peaks: np.ndarray             # rad, absolute values of the half-cycle extrema
    a: float                      # linear decrement coefficient (-)
    b: float                      # quadratic decrement coefficient (1/rad)

    @property
    def damping_ratio(self):
        """Linear damping ratio zeta = a / pi."""
        return self.a / math.pi

    @property
    def omega(self):
        return 2.0 * math.pi / self.period

    def linear_damping(self, inertia):
        """B1 (N m s/rad) for the total roll inertia I + A (kg m^2)."""
        return 2.0 * self.damping_ratio * self.omega * inertia

    def quadratic_damping(self, inertia):
        """B2 (N m s^2/rad^2) for the total roll inertia I + A (kg m^2)."""
        return 0.75 * self.b * inertia

    def equivalent_linear_damping(self, inertia, amplitude):
        """B_e = B1 + (8 / (3 pi)) omega phi_a B2 at roll amplitude ``amplitude`` (rad)."""
        return self.linear_damping(inertia) + 8.0 / (3.0 * math.pi) * self.omega * amplitude \
            * self.quadratic_damping(inertia)

    @property
    def p(self):
        """ITTC p-q form with angles in degrees: dphi_deg = p phi_m,deg + q phi_m,deg^2; p = a."""
        return self.a

    @property
    def q_per_degree(self):
        """The q of the p-q form, 1/deg (= b pi / 180)."""
        return self.b * math.pi / 180.0


def _crossings(time, signal):
    up = np.flatnonzero((signal[:-1] < 0.0) & (signal[1:] >= 0.0))
    return time[up] - signal[up] * (time[up + 1] - time[up]) / (signal[up + 1] - signal[up])


def analyse_decay(time, roll, min_peaks=4):
    """Analyse a free roll decay: ``time`` (s) and ``roll`` (rad), equally or unequally spaced,
    at least a few cycles. Raises DecayError if fewer than ``min_peaks`` half-cycle peaks exist."""
    t = np.asarray(time, dtype=float)
    phi = np.asarray(roll, dtype=float)
    if t.ndim != 1 or t.shape != phi.shape or t.size < 5:
        raise DecayError("time and roll must be 1-D arrays of the same length (at least 5)")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(phi))):
        raise DecayError("time and roll must be finite")
    if np.any(np.diff(t) <= 0.0):
        raise DecayError("time must increase strictly")
    # Half cycles lie between zero crossings; each peak is refined by a parabola through the
    # largest sample of its half cycle and its two neighbours.
    sign = np.signbit(phi)
    edges = np.flatnonzero(sign[1:] != sign[:-1]) + 1
    bounds = np.concatenate([[0], edges, [phi.size]])
    peak_times, peaks = [], []
    for start, stop in zip(bounds[:-1], bounds[1:]):
        if stop - start < 3:
            continue
        k = start + int(np.argmax(np.abs(phi[start:stop])))
        if k == 0 or k == phi.size - 1:
            continue
        y0, y1, y2 = np.abs(phi[k - 1:k + 2])
        t0, t1, t2 = t[k - 1:k + 2]
        denominator = (y0 - 2.0 * y1 + y2)
        if denominator < 0.0 and abs(t2 - t1 - (t1 - t0)) < 1e-9 * (t2 - t0):
            shift = 0.5 * (y0 - y2) / denominator
            peak_times.append(t1 + shift * (t1 - t0))
            peaks.append(y1 - 0.25 * (y0 - y2) * shift)
        else:
            peak_times.append(t1)
            peaks.append(y1)
    peaks = np.array(peaks)
    peak_times = np.array(peak_times)
    if peaks.size < min_peaks:
        raise DecayError(f"{peaks.size} half-cycle peaks found: a decay needs at least "
                         f"{min_peaks}")
    ups = _crossings(t, phi)
    if ups.size < 2:
        raise DecayError("fewer than two up-crossings: no full period in the record")
    periods = np.diff(ups)
    decrement = peaks[:-1] - peaks[1:]
    mean_amplitude = 0.5 * (peaks[:-1] + peaks[1:])
    basis = np.column_stack([mean_amplitude, mean_amplitude ** 2])
    (a, b), *_ = np.linalg.lstsq(basis, decrement, rcond=None)
    return DecayAnalysis(period=float(np.mean(periods)), periods=periods, peak_times=peak_times,
                         peaks=peaks, a=float(a), b=float(b))
