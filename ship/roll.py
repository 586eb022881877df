"""One-degree-of-freedom nonlinear roll about G with a fixed-step integrator.

    (I + A) phi_dd + B1 phi_d + B2 phi_d |phi_d| + Delta g GZ(phi) = M_ext(t, phi, phi_d)

The external moment (N m, +roll sense) is evaluated every step: the coupling will supply the
water's moment there. Fixed-step classical Runge-Kutta (4th order) so that loads can be exchanged
at every step; capsize (|phi| beyond the angle of vanishing stability) ends a run with a status,
never an exception.
"""
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import PchipInterpolator

from .constants import GRAVITY, RHO_SEA
from .hydrostatics import HullError
from .integrate import rk4_step, step_count


@dataclass(frozen=True)
class GZCurve:
    """Righting lever GZ (m) against heel (rad) for heel >= 0, extended as an odd function;
    monotone-preserving cubic interpolation (PCHIP) between the tabulated points."""
    heel: np.ndarray
    gz: np.ndarray
    _interpolant: object = field(init=False, repr=False, compare=False)
    _vanishing: float = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        heel = np.asarray(self.heel, dtype=float)
        gz = np.asarray(self.gz, dtype=float)
        if heel.ndim != 1 or heel.shape != gz.shape or heel.size < 3:
            raise HullError("GZ curve: heel and gz must be 1-D of equal length (at least 3)")
        if not (np.all(np.isfinite(heel)) and np.all(np.isfinite(gz))):
            raise HullError("GZ curve: heel and gz must be finite")
        if heel[0] != 0.0 or np.any(np.diff(heel) <= 0.0):
            raise HullError("GZ curve: heel must start at 0 rad and increase strictly")
        if gz[0] != 0.0:
            raise HullError(f"GZ curve: GZ(0) = {gz[0]!r} m: an upright symmetric ship has GZ = 0")
        if not gz[1] > 0.0:
            raise HullError(f"GZ curve: GZ = {gz[1]!r} m at {math.degrees(heel[1]):.3g} deg: the "
                            "ship must be stable upright (positive GM)")
        both_heel = np.concatenate([-heel[:0:-1], heel])
        both_gz = np.concatenate([-gz[:0:-1], gz])
        object.__setattr__(self, "heel", heel)
        object.__setattr__(self, "gz", gz)
        object.__setattr__(self, "_interpolant", PchipInterpolator(both_heel, both_gz,
                                                                   extrapolate=True))
        # asked after every step of a run (the capsize check)
        object.__setattr__(self, "_vanishing", self._first_zero_beyond_maximum())

    @classmethod
    def from_hull(cls, hull, displacement, vcg, rho=RHO_SEA, max_heel=math.radians(90.0),
                  points=91, fixed_trim=None):
        """The hull's GZ table from 0 to ``max_heel`` (``points`` heels): free trim where the
        hull has it (``hull.gz``), or the trim held at ``fixed_trim`` (rad; a ``StationHull``'s
        ``gz_fixed_trim``)."""
        heel = np.linspace(0.0, max_heel, points)
        if fixed_trim is None:
            levers = hull.gz(heel[1:], displacement, vcg, rho=rho)
        else:
            levers = hull.gz_fixed_trim(heel[1:], displacement, vcg, trim=fixed_trim, rho=rho)
        return cls(heel, np.concatenate([[0.0], levers]))

    def __call__(self, heel):
        return self._interpolant(heel)

    def integral(self, heel):
        """Integral of GZ from 0 to ``heel`` (m rad), exact for the interpolant."""
        return float(self._interpolant.integrate(0.0, heel))

    @property
    def vanishing_angle(self):
        """Angle of vanishing stability (rad): the first heel beyond the maximum where GZ falls
        to zero; inf if GZ stays positive over the table."""
        return self._vanishing

    def _first_zero_beyond_maximum(self):
        negative = np.flatnonzero(self.gz[1:] <= 0.0)
        if negative.size == 0:
            return math.inf
        k = negative[0] + 1
        h0, h1 = self.heel[k - 1], self.heel[k]
        g0, g1 = self.gz[k - 1], self.gz[k]
        return float(h0 + (h1 - h0) * g0 / (g0 - g1))


@dataclass(frozen=True)
class RollModel:
    """Roll of a ship about G. inertia: I + A (kg m^2); linear_damping B1 (N m s/rad);
    quadratic_damping B2 (N m s^2/rad^2); displacement (kg); gz: GZCurve; g (m/s2)."""
    inertia: float
    linear_damping: float
    quadratic_damping: float
    displacement: float
    gz: GZCurve
    g: float = GRAVITY

    def __post_init__(self):
        if not (math.isfinite(self.inertia) and self.inertia > 0.0):
            raise HullError(f"inertia = {self.inertia!r} kg m2: must be finite and > 0")
        for name in ("linear_damping", "quadratic_damping"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise HullError(f"{name} = {value!r}: must be finite and >= 0")
        if not (math.isfinite(self.displacement) and self.displacement > 0.0):
            raise HullError(f"displacement = {self.displacement!r} kg: must be finite and > 0")

    def acceleration(self, roll, rate, external_moment=0.0):
        restoring = self.displacement * self.g * self.gz(roll)
        damping = self.linear_damping * rate + self.quadratic_damping * rate * abs(rate)
        return (external_moment - damping - restoring) / self.inertia

    def energy(self, roll, rate):
        """Kinetic plus potential energy (J) of the undamped, unforced system (the potential is
        the exact integral of the interpolated GZ curve)."""
        potential = self.displacement * self.g * self.gz.integral(roll)
        return 0.5 * self.inertia * rate ** 2 + potential


@dataclass(frozen=True)
class RollHistory:
    time: np.ndarray        # s
    roll: np.ndarray        # rad
    roll_rate: np.ndarray   # rad/s
    status: str             # "done" or "capsized at t = ... s"


def simulate_roll(model, roll0, rate0, time_step, duration, external_moment=None):
    """Integrate with fixed steps (classical RK4). ``external_moment(t, roll, rate)`` in N m, or
    None. Stops with status "capsized ..." once |roll| exceeds the angle of vanishing stability."""
    n = step_count(time_step, duration)
    moment = external_moment or (lambda t, roll, rate: 0.0)
    limit = model.gz.vanishing_angle

    def derivative(time, state):
        phi, phi_d = state
        return np.array([phi_d, model.acceleration(phi, phi_d, moment(time, phi, phi_d))])

    t = np.arange(n + 1) * time_step
    states = np.empty((n + 1, 2))
    states[0] = roll0, rate0
    status = "done"
    for k in range(n):
        states[k + 1] = rk4_step(derivative, t[k], states[k], time_step)
        if abs(states[k + 1, 0]) > limit:
            status = capsize_status(t[k + 1], states[k + 1, 0], limit)
            n = k + 1
            break
    return RollHistory(t[:n + 1], states[:n + 1, 0].copy(), states[:n + 1, 1].copy(), status)


def capsize_status(time, roll, limit):
    return (f"capsized at t = {time:.3f} s (roll {math.degrees(roll):.1f} deg beyond the "
            f"vanishing angle {math.degrees(limit):.1f} deg)")


def weather_criterion_roll_period(length, breadth, draft, gm):
    """Natural roll period (s) estimated as the IMO weather criterion does (2008 IS Code,
    part A, 2.3.4): T = 2 C B / sqrt(GM), C = 0.373 + 0.023 B/d - 0.043 L/100, lengths in m.
    For a ship whose roll period is not published."""
    for name, value in (("length", length), ("breadth", breadth), ("draft", draft),
                        ("gm", gm)):
        if not (math.isfinite(value) and value > 0.0):
            raise HullError(f"{name} = {value!r} m: must be > 0")
    c = 0.373 + 0.023 * breadth / draft - 0.043 * length / 100.0
    return 2.0 * c * breadth / math.sqrt(gm)
