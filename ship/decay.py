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


# A final mean heel smaller than this fraction of the first peak is taken as none (the record
# of a symmetric ship then is analysed about 0, bit for bit as before).
MEAN_HEEL_FRACTION = 0.01
# Without three extrema, the final mean heel is the record's mean over its last quarter.
MEAN_HEEL_TAIL = 0.25


@dataclass(frozen=True)
class DecayAnalysis:
    period: float                 # s, mean of the full periods between up-crossings
    periods: np.ndarray           # s, each full period (between successive up-crossings)
    peak_times: np.ndarray        # s
    peaks: np.ndarray             # rad, absolute values of the half-cycle extrema about the heel
    a: float                      # linear decrement coefficient (-)
    b: float                      # quadratic decrement coefficient (1/rad)
    mean_heel: float = 0.0        # rad, the final mean heel the record is analysed about

    @property
    def first_period(self):
        """Mean of the first two full periods (s): the period of the large-amplitude start,
        which a record with a slow tail (a sloshing mode) can differ from ``period``."""
        return float(np.mean(self.periods[:2]))

    @property
    def negative_damping(self):
        """True if the fit's linear or quadratic term is negative: the decay is not that of one
        damped mode (beats, energy handed back by the water); a and b need care."""
        return self.a < 0.0 or self.b < 0.0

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


def _final_mean(t, phi):
    """The record's final mean heel from its last three extrema p1, p2, p3 (alternating):
    (p1 + 2 p2 + p3) / 4, in which a geometric decay of ratio r leaves (1 - r)^2 / 4 of the
    last amplitude (the plain mid-point of two extrema leaves (1 - r) / 2); the plain mean of
    the last quarter when the record has fewer than three extrema."""
    slope = np.sign(np.diff(phi))
    turns = np.flatnonzero(slope[:-1] * slope[1:] < 0.0) + 1
    if turns.size < 3:
        tail = t >= t[0] + (1.0 - MEAN_HEEL_TAIL) * (t[-1] - t[0])
        return float(np.mean(phi[tail]))
    p1, p2, p3 = phi[turns[-3:]]
    return float(0.25 * (p1 + 2.0 * p2 + p3))


def analyse_decay(time, roll, min_peaks=4):
    """Analyse a free roll decay: ``time`` (s) and ``roll`` (rad), equally or unequally spaced,
    at least a few cycles. The record is analysed about its final mean heel (from its last three
    extrema, ``_final_mean``; a ship with an off-centre weight settles at a list) when that
    exceeds
    MEAN_HEEL_FRACTION of the first peak, else about 0. Raises DecayError if fewer than
    ``min_peaks`` half-cycle peaks exist."""
    t = np.asarray(time, dtype=float)
    phi = np.asarray(roll, dtype=float)
    if t.ndim != 1 or t.shape != phi.shape or t.size < 5:
        raise DecayError("time and roll must be 1-D arrays of the same length (at least 5)")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(phi))):
        raise DecayError("time and roll must be finite")
    if np.any(np.diff(t) <= 0.0):
        raise DecayError("time must increase strictly")
    mean_heel = _final_mean(t, phi)
    if abs(mean_heel) <= MEAN_HEEL_FRACTION * float(np.max(np.abs(phi))):
        mean_heel = 0.0
    phi = phi - mean_heel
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
                         peaks=peaks, a=float(a), b=float(b), mean_heel=mean_heel)
