"""The capsize criterion watched during a run.

A damaged ship is taken as capsized when, at any instant, its roll exceeds ``roll_limit_deg``
(30 deg) to either side, or when its mean heel - the running mean of the roll over the last
``mean_window_s`` (180 s) - exceeds ``mean_heel_limit_deg`` (20 deg). These are the criteria
of the model tests of the Stockholm Agreement (IMO, 1995 SOLAS Conference, Resolution 14,
model test method: "roll angles of more than 30 deg ... or a steady heel of more than 20 deg
for more than 3 minutes full scale"), the reference against which damaged Ro-Ro ships are
judged in waves. Why a fixed angle rather than the flooded ship's angle of vanishing stability:
that angle moves as the water comes and goes (the water on deck and its trim change it from one
wave group to the next), while past 30 deg the vehicle deck is deep in the water on the low side
and the ship does not come back in practice. The run also ends at the intact ship's own angle
of vanishing stability (``ship.dynamics``), which lies beyond 30 deg for the built-in ships.

The mean heel needs a full window: it is not tested before ``mean_window_s`` of record.
"""
import math
from collections import deque
from dataclasses import dataclass, field

ROLL_LIMIT_DEG = 30.0
MEAN_HEEL_LIMIT_DEG = 20.0
MEAN_WINDOW_S = 180.0


@dataclass
class CapsizeCriterion:
    """Watches (t, roll) step by step; ``check`` returns "" while the ship survives, else the
    reason (the run's status)."""
    roll_limit_deg: float = ROLL_LIMIT_DEG
    mean_heel_limit_deg: float = MEAN_HEEL_LIMIT_DEG
    mean_window_s: float = MEAN_WINDOW_S
    _samples: deque = field(default_factory=deque, init=False, repr=False)
    _area: float = field(default=0.0, init=False, repr=False)
    _start: float = field(default=math.nan, init=False, repr=False)

    def __post_init__(self):
        for name in ("roll_limit_deg", "mean_heel_limit_deg", "mean_window_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} = {value!r}: must be > 0")

    def describe(self):
        return (f"capsized when |roll| > {self.roll_limit_deg:g} deg, or the mean heel (running "
                f"mean of the roll over {self.mean_window_s:g} s) > "
                f"{self.mean_heel_limit_deg:g} deg (Stockholm Agreement model-test criteria), "
                "or past the intact ship's angle of vanishing stability")

    def check(self, t, roll):
        """The roll (rad) at time t (s, increasing): "" or why the ship has capsized."""
        if abs(roll) > math.radians(self.roll_limit_deg):
            return (f"capsized at t = {t:.3f} s (roll {math.degrees(roll):+.1f} deg beyond "
                    f"{self.roll_limit_deg:g} deg)")
        samples = self._samples
        if samples:
            t_last, roll_last = samples[-1]
            self._area += 0.5 * (roll + roll_last) * (t - t_last)
        else:
            self._start = t
        samples.append((t, roll))
        # Keep the trapezoidal area of the last window exactly (drop whole intervals only).
        while len(samples) > 2 and samples[1][0] <= t - self.mean_window_s:
            (t0, r0), (t1, r1) = samples[0], samples[1]
            self._area -= 0.5 * (r0 + r1) * (t1 - t0)
            samples.popleft()
        span = t - samples[0][0]
        if t - self._start < self.mean_window_s or span <= 0.0:
            return ""
        mean = self._area / span
        if abs(mean) > math.radians(self.mean_heel_limit_deg):
            return (f"capsized at t = {t:.3f} s (mean heel {math.degrees(mean):+.1f} deg over "
                    f"the last {span:.0f} s beyond {self.mean_heel_limit_deg:g} deg)")
        return ""
