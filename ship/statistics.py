"""Statistics of an irregular-sea record: spectrum, m0, significant values, maximum, RAO estimate.

A record is a uniformly sampled signal x(t) (roll in deg, heave in m, the wave elevation in m,
...). Its start-up transient is dropped first: by default the first ``TRANSIENT_FRACTION``
(10 %) of the record or ``TRANSIENT_PERIODS`` (5) peak periods of the sea, whichever is longer
(the ship starts at rest in a sea that is switched on at t = 0).

Conventions (stated because they differ between texts):

* the spectrum S(omega) is one-sided and per rad/s: units^2 s/rad, so that
  m0 = integral_0^inf S(omega) d omega is the variance of x about its mean. It is Welch's
  estimate (``scipy.signal.welch``: Hann window, half-overlapping segments, the mean of each
  segment removed) converted from per Hz to per rad/s (S_omega = S_f / 2 pi);
* the segment length is ``segment_duration`` s, by default a quarter of the analysed record
  (seven half-overlapping segments, a resolution of 2 pi / segment rad/s): long enough to
  resolve a roll resonance of a few per cent damping in an hour's record, short enough to
  average seven segments;
* ``significant_height`` = 4 sqrt(m0) is the significant DOUBLE amplitude (crest to trough;
  Hs of a wave record); ``significant_amplitude`` = 2 sqrt(m0) is half of it (the mean of the
  highest third of the single amplitudes of a narrow-band Gaussian record);
* ``maximum`` is the largest |x| in the analysed record (about zero, not about the mean);
* the response amplitude operator estimate is |H(omega)| = sqrt(S_response / S_wave) at the
  frequencies where the wave spectrum is significant (above ``SIGNIFICANT_FRACTION``, 1 %, of
  its peak), NaN elsewhere: outside that band the ratio divides leakage by leakage.
"""
import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.signal import welch

TRANSIENT_FRACTION = 0.1
TRANSIENT_PERIODS = 5.0
SEGMENTS_PER_RECORD = 4          # segment length = analysed record / 4 (7 half-overlapping)
SIGNIFICANT_FRACTION = 0.01      # of the wave spectrum's peak, for the RAO estimate
MIN_SAMPLES = 64


@dataclass(frozen=True)
class RecordStatistics:
    """Statistics of one record after its start-up transient. ``units`` is the signal's unit
    (u below)."""
    name: str                       # what the record is ("roll", "heave", "wave elevation")
    units: str                      # u
    start: float                    # s, first time analysed (the transient before it dropped)
    duration: float                 # s, length of the analysed record
    sample_interval: float          # s
    segment_duration: float         # s, Welch segment length
    mean: float                     # u
    omega: np.ndarray               # rad/s, frequencies of the spectrum
    spectrum: np.ndarray            # u^2 s/rad, one-sided
    m0: float                       # u^2, integral of the spectrum (variance about the mean)
    significant_height: float       # u, 4 sqrt(m0): significant double amplitude
    significant_amplitude: float    # u, 2 sqrt(m0): significant single amplitude
    maximum: float                  # u, largest |x| in the analysed record
    rao: np.ndarray = None          # u per wave unit (u/m) at omega, NaN where the wave
                                    # spectrum is not significant; None without a wave record
    wave_units: str = ""            # unit of the wave record the RAO is against

    @property
    def rao_units(self):
        return f"{self.units}/{self.wave_units}" if self.rao is not None else ""


def analysis_start(time, peak_period=None, transient=None):
    """First time (s) analysed: ``transient`` s after the record's start if given, else the
    longer of TRANSIENT_FRACTION of the record and TRANSIENT_PERIODS peak periods (the latter
    only with ``peak_period``)."""
    t0, t1 = float(time[0]), float(time[-1])
    if transient is None:
        transient = TRANSIENT_FRACTION * (t1 - t0)
        if peak_period is not None:
            transient = max(transient, TRANSIENT_PERIODS * float(peak_period))
    if not (math.isfinite(transient) and transient >= 0.0):
        raise ValueError(f"transient = {transient!r} s: must be finite and >= 0")
    return t0 + transient


def _window(time, signal, peak_period, transient):
    time = np.asarray(time, dtype=float)
    signal = np.asarray(signal, dtype=float)
    if time.ndim != 1 or signal.shape != time.shape:
        raise ValueError("time and signal must be 1-D of one length")
    if time.size < 2:
        raise ValueError(f"a record of {time.size} samples: no statistics")
    steps = np.diff(time)
    dt = float(np.mean(steps))
    if not (dt > 0.0 and np.allclose(steps, dt, rtol=1e-6, atol=1e-9 * dt)):
        raise ValueError("the record must be sampled at a uniform interval")
    start = analysis_start(time, peak_period, transient)
    keep = time >= start - 1e-9 * dt
    if int(np.sum(keep)) < MIN_SAMPLES:
        raise ValueError(f"{int(np.sum(keep))} samples after the transient (from t = "
                         f"{start:.6g} s to {time[-1]:.6g} s): the statistics need at least "
                         f"{MIN_SAMPLES}")
    if not np.all(np.isfinite(signal[keep])):
        raise ValueError("the record holds non-finite values")
    return time[keep], signal[keep], dt


def _segment(samples, dt, segment_duration):
    if segment_duration is None:
        n = samples // SEGMENTS_PER_RECORD
    else:
        if not (math.isfinite(segment_duration) and segment_duration > 0.0):
            raise ValueError(f"segment_duration = {segment_duration!r} s: must be > 0")
        n = int(round(segment_duration / dt))
    return int(min(max(n, 16), samples))


def record_statistics(time, signal, name="", units="", peak_period=None, transient=None,
                      segment_duration=None):
    """Statistics of ``signal`` (units ``units``) sampled at ``time`` (s, uniform), from the
    end of the start-up transient (``analysis_start``); ``segment_duration`` (s) the Welch
    segment length (default: a quarter of the analysed record)."""
    t, x, dt = _window(time, signal, peak_period, transient)
    n = _segment(t.size, dt, segment_duration)
    frequency, density = welch(x, fs=1.0 / dt, window="hann", nperseg=n, noverlap=n // 2,
                               detrend="constant", scaling="density")
    omega = 2.0 * math.pi * frequency
    spectrum = density / (2.0 * math.pi)
    # welch's one-sided density integrates to the variance with the sum times the bin width
    m0 = float(np.sum(spectrum) * (omega[1] - omega[0]))
    return RecordStatistics(name, units, float(t[0]), float(t[-1] - t[0]), dt, n * dt,
                            float(np.mean(x)), omega, spectrum, m0, 4.0 * math.sqrt(m0),
                            2.0 * math.sqrt(m0), float(np.max(np.abs(x))))


def response_statistics(time, signal, wave, name="", units="", wave_units="m",
                        peak_period=None, transient=None, segment_duration=None,
                        significant=SIGNIFICANT_FRACTION):
    """``record_statistics`` of a response with its RAO estimate against the wave record
    ``wave`` (sampled at the same ``time``): |H| = sqrt(S_response / S_wave) where S_wave is
    above ``significant`` times its peak, NaN elsewhere. Returns (response, wave) statistics,
    both on the same window and segments."""
    response = record_statistics(time, signal, name, units, peak_period, transient,
                                 segment_duration)
    waves = record_statistics(time, wave, "wave elevation", wave_units, peak_period, transient,
                              segment_duration)
    return with_rao(response, waves, significant), waves


def with_rao(response, wave, significant=SIGNIFICANT_FRACTION):
    """``response`` with its RAO estimate against ``wave`` (statistics of one window)."""
    if response.omega.shape != wave.omega.shape or not np.allclose(response.omega, wave.omega):
        raise ValueError("the response and wave statistics must share their frequencies (same "
                         "window, sampling and segment length)")
    floor = significant * float(np.max(wave.spectrum)) if wave.spectrum.size else 0.0
    ok = wave.spectrum > floor
    rao = np.full(wave.spectrum.shape, np.nan)
    rao[ok] = np.sqrt(response.spectrum[ok] / wave.spectrum[ok])
    return replace(response, rao=rao, wave_units=wave.units)


__all__ = ["RecordStatistics", "record_statistics", "response_statistics", "with_rao",
           "analysis_start", "TRANSIENT_FRACTION", "TRANSIENT_PERIODS"]
