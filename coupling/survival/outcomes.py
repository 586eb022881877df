"""What a damaged run in waves comes to: water on deck and in the hold, heel, capsize.

A flooding run keeps a ``FloodRecord`` (every archive row: time, roll, the water volume of
every compartment). ``flooding_outcomes`` reduces it:

* water on deck: the compartments whose role is a deck (the case's ``role = "deck"``; left
  out, the shallow-water ones, swe1d and swe2d), their total volume (m3) and mean height -
  volume over plan area (m);
* water in the hold: the other compartments' total volume (m3);
* the analysed window ("the stationary part of the record"): the second half of the record
  between the damage (the first opening time) and the end of the run, or its capsize. Over it,
  the asymptotic mean height of water on deck (the window's mean of the mean height) and the
  mean heel (deg). Steady-state check: the means of the window's two halves must agree within
  ``STEADY_TOLERANCE`` (20 %) of the asymptotic height, or 1 cm; a run that fails it has not
  reached a steady state and says so (``steady_state``), which flags a surviving run as
  unreliable (``coupling.dynamics.trust``);
* exposure: the time after the damage the ship was exposed to the sea (to the end of the run, or
  its capsize). A survival verdict needs ``MSC141_EXPOSURE_S`` (1800 s) of it: MSC.141(76)
  asks for 30 min (full scale) after the damage; ``short_exposure`` says when a run that did
  not capsize fell short of that, which is then no survival verdict;
* capsize: whether the run ended capsized (its status, ``coupling.survival.capsize``), the time
  (s from the start) and the time after the damage; the mean height of water on deck over the
  last ``CAPSIZE_LOOKBACK_S`` (60 s) before it.
"""
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import trapezoid

STEADY_TOLERANCE = 0.2
STEADY_FLOOR_M = 0.01
CAPSIZE_LOOKBACK_S = 60.0
# MSC.141(76)'s exposure after the damage of a survival model test: 30 min at full scale.
MSC141_EXPOSURE_S = 1800.0

# Root attributes of a flooding run's archive (and the survival sweep's rows): name -> meaning;
# units in the names.
OUTCOME_ATTRIBUTES = {
    "damage_time_s": "first opening time (the damage), s from the start",
    "capsized": "1 if the run ended capsized (its status), else 0",
    "capsize_time_s": "time of capsize, s from the start (nan: survived)",
    "time_to_capsize_s": "time of capsize after the damage, s (nan: survived)",
    "deck_water_height_asymptotic_m": "mean height of water on deck (volume over plan area of "
                                      "the shallow-water compartments) averaged over the "
                                      "analysed window",
    "deck_water_height_before_capsize_m": "mean height of water on deck over the last 60 s "
                                          "before the capsize (nan: survived)",
    "deck_water_volume_max_m3": "largest volume of water on deck",
    "deck_water_volume_final_m3": "volume of water on deck at the end of the record",
    "hold_water_volume_final_m3": "volume of water in the quasi-static compartments at the end",
    "mean_heel_deg": "mean roll over the analysed window (+ starboard down)",
    "roll_max_deg": "largest |roll| in the record",
    "exposure_after_damage_s": "time the ship was exposed after the damage: to the end of the "
                               "record, or the capsize",
    "short_exposure": "none, or why a run in waves that did not capsize is no survival verdict: "
                      "its exposure after the damage was under MSC.141(76)'s 30 min",
    "outcome_window_start_s": "start of the analysed window",
    "outcome_window_end_s": "end of the analysed window (the end of the record or the capsize)",
    "capsize_rule": "what ended a capsized run: roll (|roll| beyond the limit at once), mean "
                    "heel (over the criterion's window), vanishing angle (the intact ship's); "
                    "empty: survived",
    "capsize_heel_sign": "the side the ship capsized to: +1 starboard down, -1 port down, 0 "
                         "survived",
    "capsize_towards_damage": "1 if it capsized towards the side of the damage (the first "
                              "opening to the sea), 0 away from it, nan: survived or the "
                              "damage on the centre line",
}
# The capsize criterion's and the intact ship's status words, and the rule each names.
# How a status that leaned on a safeguard goes on (coupling.dynamics.trust.Trust.status).
UNRELIABLE_MARK = " (unreliable: "
_CAPSIZE_RULES = (("beyond the vanishing angle", "vanishing angle"), ("(mean heel", "mean heel"),
                  ("(roll", "roll"))


@dataclass
class FloodRecord:
    """The flooding state at every archive row of a run."""
    names: tuple                     # compartment names
    deck: tuple                      # True for a deck (its water is water on deck)
    plan_area: tuple                 # m2, the water's surface: permeability x plan area
    time: list = field(default_factory=list)
    roll: list = field(default_factory=list)
    volume: list = field(default_factory=list)

    def append(self, t, roll, volumes):
        self.time.append(float(t))
        self.roll.append(float(roll))
        self.volume.append(np.array(volumes, dtype=float))

    def deck_volume(self):
        volume = np.array(self.volume).reshape(len(self.time), len(self.names))
        return volume[:, np.array(self.deck, dtype=bool)].sum(axis=1)

    def hold_volume(self):
        volume = np.array(self.volume).reshape(len(self.time), len(self.names))
        return volume[:, ~np.array(self.deck, dtype=bool)].sum(axis=1)

    def deck_area(self):
        return float(sum(a for a, s in zip(self.plan_area, self.deck) if s))


def _window_mean(time, values, start, end):
    """Time mean (trapezoidal) of ``values`` over [start, end] (the samples inside it)."""
    inside = (time >= start - 1e-9) & (time <= end + 1e-9)
    if np.count_nonzero(inside) < 2:
        return math.nan
    t, v = time[inside], values[inside]
    return float(trapezoid(v, t) / (t[-1] - t[0]))


def capsize_time(status):
    """The time (s) in a "capsized at t = ... s ..." status, else nan."""
    if not status.startswith("capsized at t = "):
        return math.nan
    return float(status[len("capsized at t = "):].split()[0])


def capsize_rule(status):
    """Which rule a "capsized ..." status names (``_CAPSIZE_RULES``), "" for any other."""
    if not status.startswith("capsized"):
        return ""
    verdict = status.split(UNRELIABLE_MARK)[0]     # the rule's words, not the flag's reasons
    return next((rule for words, rule in _CAPSIZE_RULES if words in verdict), "roll")


def short_exposure(exposure, minimum=MSC141_EXPOSURE_S):
    """"" when ``exposure`` (s after the damage) reaches ``minimum``, else why surviving it
    is no survival verdict."""
    if exposure >= minimum:
        return ""
    return (f"{max(exposure, 0.0):g} s of exposure after the damage, under the {minimum:g} s a "
            "survival verdict needs (MSC.141(76): 30 min after the damage)")


def flooding_outcomes(record, status, damage_time, damage_heel_sign=0, minimum_exposure=None):
    """(attributes, steady-state text: "" when steady or not applicable, else why not) of a
    flooding run's ``record`` ending with ``status``; ``damage_time`` the first opening time;
    ``damage_heel_sign`` the sign of a heel towards the damage (+1: starboard, -1: port, 0:
    on the centre line or unknown). ``minimum_exposure`` (s after the damage; None: a run
    whose survival is not judged, such as a damaged ship in calm water): a run that did not
    capsize within less says so in ``short_exposure``."""
    time = np.array(record.time)
    roll = np.degrees(np.array(record.roll))
    deck = record.deck_volume()
    area = record.deck_area()
    height = deck / area if area > 0.0 else np.full(time.shape, math.nan)
    capsized = status.startswith("capsized")
    end = time[-1]
    start = damage_time + 0.5 * max(end - damage_time, 0.0)
    out = {"damage_time_s": float(damage_time), "capsized": int(capsized),
           "capsize_time_s": capsize_time(status) if capsized else math.nan,
           "exposure_after_damage_s": float(max(end - damage_time, 0.0)),
           "outcome_window_start_s": float(start), "outcome_window_end_s": float(end),
           "roll_max_deg": float(np.max(np.abs(roll))),
           "deck_water_volume_max_m3": float(np.max(deck)) if area > 0.0 else math.nan,
           "deck_water_volume_final_m3": float(deck[-1]) if area > 0.0 else math.nan,
           "hold_water_volume_final_m3": float(record.hold_volume()[-1])}
    if capsized and math.isnan(out["capsize_time_s"]):
        out["capsize_time_s"] = float(end)
    out["time_to_capsize_s"] = out["capsize_time_s"] - damage_time if capsized else math.nan
    side = int(np.sign(roll[-1])) if capsized else 0
    out["capsize_rule"] = capsize_rule(status)
    out["capsize_heel_sign"] = side
    out["capsize_towards_damage"] = (float(side == damage_heel_sign)
                                     if capsized and damage_heel_sign != 0 else math.nan)
    out["short_exposure"] = ((short_exposure(out["exposure_after_damage_s"], minimum_exposure)
                              if minimum_exposure is not None and not capsized else "")
                             or "none")
    out["deck_water_height_asymptotic_m"] = _window_mean(time, height, start, end)
    out["mean_heel_deg"] = _window_mean(time, roll, start, end)
    out["deck_water_height_before_capsize_m"] = (
        _window_mean(time, height, end - CAPSIZE_LOOKBACK_S, end) if capsized else math.nan)
    steady = ""
    asymptotic = out["deck_water_height_asymptotic_m"]
    if not capsized and area > 0.0 and math.isfinite(asymptotic):
        middle = 0.5 * (start + end)
        first, second = (_window_mean(time, height, start, middle),
                         _window_mean(time, height, middle, end))
        allowed = max(STEADY_TOLERANCE * asymptotic, STEADY_FLOOR_M)
        if not (abs(second - first) <= allowed):
            steady = (f"the water on deck had not settled: its mean height was "
                      f"{first:.3f} m over {start:.0f}-{middle:.0f} s and {second:.3f} m over "
                      f"{middle:.0f}-{end:.0f} s (allowed difference {allowed:.3f} m); run "
                      "longer for the asymptotic height")
    return out, steady
