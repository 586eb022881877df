"""Motion of a tank in the ship-fixed frame, and the switches of the apparent-acceleration terms."""
import math
from dataclasses import dataclass

import numpy as np

from . import _kernels as k

# The apparent acceleration in the tank, for the fluid models outside this package that
# evaluate it as the solvers do (the compiled kernels themselves, not copies): the number of its
# terms (``ForcingTerms``), its value at a point and its affine coefficients at one instant.
N_TERMS = k.N_TERMS
apparent_acceleration = k.apparent_acceleration
forcing_coefficients = k.forcing_coefficients

# Units of the fields of the motion records, for their messages.
_MOTION_UNITS = {"roll": "rad", "roll_rate": "rad/s", "roll_acc": "rad/s2", "pitch": "rad",
                 "pitch_rate": "rad/s", "pitch_acc": "rad/s2", "sway_acc": "m/s2",
                 "heave_acc": "m/s2", "surge_acc": "m/s2"}


def _finite_fields(record):
    """Every field of a frozen motion record as a finite float, or ValueError naming it."""
    # (the field names straight from the class: this runs for every motion of a coupled step)
    for name in type(record).__dataclass_fields__:
        value = getattr(record, name)
        if type(value) is float and math.isfinite(value):
            continue
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{type(record).__name__}.{name} = {value!r}: must be a number "
                             f"({_MOTION_UNITS[name]})") from None
        if not math.isfinite(number):
            raise ValueError(f"{type(record).__name__}.{name} = {value!r}: must be finite "
                             f"({_MOTION_UNITS[name]})")
        object.__setattr__(record, name, number)


@dataclass(frozen=True)
class TankMotion:
    """Instantaneous motion of the ship carrying the tank (docs/conventions.md).

    roll (rad), roll_rate (rad/s), roll_acc (rad/s2): roll of the ship, positive lifting port (+y).
    sway_acc, heave_acc (m/s2): acceleration of G in earth axes (Y across, Z up).
    """
    roll: float = 0.0
    roll_rate: float = 0.0
    roll_acc: float = 0.0
    sway_acc: float = 0.0
    heave_acc: float = 0.0

    def __post_init__(self):
        _finite_fields(self)

    def as_row(self, time=0.0):
        return (time, self.roll, self.roll_rate, self.roll_acc, self.sway_acc, self.heave_acc)


@dataclass(frozen=True)
class DeckMotion:
    """Instantaneous motion of the ship carrying a deck or long compartment (docs/conventions.md),
    for the 2-D solver ``Glimm2D``.

    roll (rad), roll_rate (rad/s), roll_acc (rad/s2): roll, positive lifting port (+y).
    pitch (rad), pitch_rate (rad/s), pitch_acc (rad/s2): pitch, right-handed about the ship's
        y axis (to port), so positive pitch puts the bow (+x) down. The attitude is roll applied
        after pitch (Z-Y-X Euler angles with no yaw): earth -> ship axes is R_x(roll)^T
        R_y(pitch)^T, and the body angular velocity is (roll_rate, pitch_rate cos(roll),
        -pitch_rate sin(roll)).
    surge_acc, sway_acc, heave_acc (m/s2): acceleration of G in earth axes (X forward, Y across,
        Z up).
    With pitch, pitch_rate, pitch_acc and surge_acc zero it is the TankMotion of the same roll,
    sway and heave.
    """
    roll: float = 0.0
    roll_rate: float = 0.0
    roll_acc: float = 0.0
    pitch: float = 0.0
    pitch_rate: float = 0.0
    pitch_acc: float = 0.0
    sway_acc: float = 0.0
    heave_acc: float = 0.0
    surge_acc: float = 0.0

    def __post_init__(self):
        _finite_fields(self)

    @classmethod
    def from_tank_motion(cls, motion):
        """The DeckMotion of a TankMotion (no pitch, no surge)."""
        return cls(roll=motion.roll, roll_rate=motion.roll_rate, roll_acc=motion.roll_acc,
                   sway_acc=motion.sway_acc, heave_acc=motion.heave_acc)

    def as_row(self, time=0.0):
        """A row of the 2-D motion table: (t, roll, roll_rate, roll_acc, pitch, pitch_rate,
        pitch_acc, surge_acc, sway_acc, heave_acc)."""
        return (time, self.roll, self.roll_rate, self.roll_acc, self.pitch, self.pitch_rate,
                self.pitch_acc, self.surge_acc, self.sway_acc, self.heave_acc)


@dataclass(frozen=True)
class ForcingTerms:
    """Which terms of the apparent acceleration act on the water (all but Coriolis on by default).

    heel_gravity: gravity resolved in ship axes, -g sin(phi) along the deck and g cos(phi) normal
        to it; off, the water feels g normal to the deck whatever the roll.
    translation: the acceleration of G (sway and heave), -a_Oy along and +a_Oz normal.
    roll_acceleration: the Euler term along the deck, +phi_dd z.
    normal_roll_acceleration: the Euler term normal to the deck, +phi_dd y: the variation of G
        across the tank (about 11 % of g at the walls of the de Kat compartment).
    centripetal: +phi_d^2 y along, -phi_d^2 z normal.
    coriolis: +2 phi_d v normal to the deck. Off by default: shallow water has no vertical
        velocity, so the along-deck partner 2 phi_d w of this term is missing, and alone it does
        work on the flow; at a steady roll rate of 0.3 rad/s it turned rounding errors in a tank
        at rest into 0.8 m/s of sloshing within 100 s.
    """
    heel_gravity: bool = True
    translation: bool = True
    roll_acceleration: bool = True
    normal_roll_acceleration: bool = True
    centripetal: bool = True
    coriolis: bool = False

    def weights(self):
        w = np.zeros(k.N_TERMS)
        w[k.TERM_HEEL_GRAVITY] = self.heel_gravity
        w[k.TERM_TRANSLATION] = self.translation
        w[k.TERM_ROLL_ACC_TANGENTIAL] = self.roll_acceleration
        w[k.TERM_ROLL_ACC_NORMAL] = self.normal_roll_acceleration
        w[k.TERM_CENTRIPETAL] = self.centripetal
        w[k.TERM_CORIOLIS] = self.coriolis
        return w


@dataclass(frozen=True)
class HarmonicRoll:
    """Prescribed harmonic roll phi = amplitude sin(2 pi t / period + phase), optionally started
    smoothly: over ``ramp_time`` the amplitude grows as (1 - cos(pi t / ramp_time)) / 2, so rate and
    acceleration start from the values of a smooth motion. Angles in rad, times in s."""
    amplitude: float
    period: float
    phase: float = 0.0
    ramp_time: float = 0.0

    def __post_init__(self):
        if not (math.isfinite(self.period) and self.period > 0.0):
            raise ValueError(f"HarmonicRoll.period = {self.period!r}: must be > 0 s")
        if not math.isfinite(self.amplitude):
            raise ValueError(f"HarmonicRoll.amplitude = {self.amplitude!r}: must be finite (rad)")
        if not (math.isfinite(self.ramp_time) and self.ramp_time >= 0.0):
            raise ValueError(f"HarmonicRoll.ramp_time = {self.ramp_time!r}: must be >= 0 s")

    def table(self, times):
        """Rows (t, roll, rate, acc, 0, 0) at the given times, vectorised and exact."""
        t = np.asarray(times, dtype=float)
        omega = 2.0 * math.pi / self.period
        arg = omega * t + self.phase
        base = self.amplitude * np.sin(arg)
        base_d = self.amplitude * omega * np.cos(arg)
        base_dd = -self.amplitude * omega ** 2 * np.sin(arg)
        if self.ramp_time > 0.0:
            nu = math.pi / self.ramp_time
            inside = t < self.ramp_time
            ramp = np.where(inside, 0.5 * (1.0 - np.cos(nu * t)), 1.0)
            ramp_d = np.where(inside, 0.5 * nu * np.sin(nu * t), 0.0)
            ramp_dd = np.where(inside, 0.5 * nu ** 2 * np.cos(nu * t), 0.0)
        else:
            ramp, ramp_d, ramp_dd = 1.0, 0.0, 0.0
        roll = ramp * base
        rate = ramp_d * base + ramp * base_d
        acc = ramp_dd * base + 2.0 * ramp_d * base_d + ramp * base_dd
        zeros = np.zeros_like(t)
        return np.column_stack([t, roll, rate, acc, zeros, zeros])

    def __call__(self, time):
        row = self.table(np.array([time]))[0]
        return TankMotion(*row[1:])


def motion_table(motion, t_start, t_end, spacing):
    """The motion as a table the kernels interpolate linearly: one row for None or a TankMotion,
    rows every ``spacing`` seconds for a callable t -> TankMotion (or an object with a vectorised
    ``table(times)`` method, such as HarmonicRoll)."""
    if motion is None:
        return np.array([TankMotion().as_row()], dtype=float)
    if isinstance(motion, TankMotion):
        return np.array([motion.as_row()], dtype=float)
    if not callable(motion) and not hasattr(motion, "table"):
        raise TypeError(f"motion = {motion!r}: must be None, a TankMotion or a callable "
                        "t -> TankMotion")
    n_intervals = max(1, int(math.ceil((t_end - t_start) / spacing)))
    times = np.linspace(t_start, t_end, n_intervals + 1)
    if hasattr(motion, "table"):
        table = np.asarray(motion.table(times), dtype=float)
    else:
        rows = []
        for t in times:
            m = motion(float(t))
            if not isinstance(m, TankMotion):
                raise TypeError(f"motion({t}) returned {type(m).__name__}: a motion callable must "
                                "return a TankMotion")
            rows.append(m.as_row(float(t)))
        table = np.array(rows, dtype=float)
    if table.ndim != 2 or table.shape[1] != 6 or not np.all(np.isfinite(table)):
        raise ValueError("the motion table must be finite with columns "
                         "(t, roll, roll_rate, roll_acc, sway_acc, heave_acc)")
    return np.ascontiguousarray(table)


def motion_at(motion, time):
    """The TankMotion at ``time`` for any accepted form of motion."""
    if motion is None:
        return TankMotion()
    if isinstance(motion, TankMotion):
        return motion
    return motion(float(time))
