"""Radiation memory: the Cummins equation for sway, heave and roll about G.

With frequency-dependent added mass A(omega) and damping B(omega) (3 x 3 about G, whole ship),
the linear radiation force in the time domain is (Cummins 1962; Ogilvie 1964)

    F_rad(t) = -A_inf x_dd(t) + mu(t),      mu(t) = -integral_0^t K(t - tau) x_d(tau) dtau,

with the retardation functions and the infinite-frequency added mass

    K(t) = (2 / pi) integral_0^inf B(omega) cos(omega t) d omega,
    B(omega) = integral_0^inf K(t) cos(omega t) dt,
    A(omega) = A_inf - (1 / omega) integral_0^inf K(t) sin(omega t) dt        (Ogilvie).

``RadiationMemory`` holds A_inf and a table of K(t) (3 x 3) from t = 0 to a cutoff; it is made
from a table of A(omega), B(omega) (``from_coefficients``; ``ship.strip`` solves the 2-D BEM on
``memory_frequencies``), from a kernel table, or as constant coefficients (``constant``:
K = 2 B delta(t), kept as an instantaneous damping -B x_d, which is today's constant-coefficient
model exactly). ``MemoryConvolution`` evaluates mu at the stages of the fixed-step RK4 of
``ship.dynamics.ShipIntegrator`` from the velocities stored at its accepted steps.

How K is computed from the table (``from_coefficients``), each choice measured on the de Kat box
(47.2 m x 16 m, G 10 m above the keel, 64 panels, L = 261.8 m; see tests/test_memory.py):

* B(omega) between the table's frequencies: a cubic spline through (0, 0) and the table (B
  vanishes at zero frequency for every mode of a 2-D section: heave ~ omega, sway and roll
  ~ omega^5), natural at 0 and matching the tail's slope at the top frequency W. Its cosine
  transform is taken exactly for the spline sampled on 16 sub-intervals per table interval and
  joined linearly (transform of a piecewise-linear function in closed form): piecewise-linear
  interpolation of the table itself puts a kink at every node, whose transform shows as a
  revival of K near t = 2 pi / d omega and left B back-transformed 1.4 % off at 0.25 rad/s;
* above W: B(omega) = B(W) (W / omega)^n (``TAIL_POWER`` n = 3), one power for the whole matrix so
  the tail stays positive semi-definite, continuous with the table at W and integrated
  analytically (cosine and sine integrals). n = 3 is the deep-water high-frequency limit of a
  wall-sided section: the wave radiated per unit motion tends to a constant (the piston
  wavemaker, amplitude ratio 2 per side), and B = rho g^2 sum |R|^2 / (2 omega^3). The BEM's own
  last points decay more slowly (local power ~0.5 between 1.8 and 2.2 rad/s for roll, ~1.5
  between 4 and 6 rad/s where 64 panels no longer resolve the waves), so the tail is an
  assumption. It holds 14 % of K(0) in sway and roll; A_inf below absorbs most of its effect at
  the wave frequencies: n = 2 or 4 instead of 3 moves K(0) by +14 % or -5 % but B between 0.45
  and 0.79 rad/s by 1e-6 and A by < 1e-4 in roll, < 0.8 % in sway;
* the cutoff: K is truncated at the first time T_c after which every entry stays below
  ``KERNEL_TOLERANCE`` = 1e-3 of its own largest |K| (scanned to ``MAX_CUTOFF`` s). Sway and roll
  decay within 30 s (to 1e-3); heave, with B33 ~ c omega at low frequency, has the slow 2-D tail
  K33 ~ -(2 / pi) c / t^2 and sets T_c = 112 s. The truncated kernel has a small heave damping
  at zero frequency, integral_0^T_c K33 dt = (2 / pi) c / T_c (3.4e6 N s/m, 4 % of the heave
  peak), harmless and stabilising; it leaves B back-transformed 1-6 % off in heave below 0.07
  rad/s (periods over 90 s). The back-transforms below are those of the truncated kernel, which
  is what the time domain sees;
* A_inf (Ogilvie): A(omega) + (1 / omega) integral_0^T_c K sin(omega t) dt at each table frequency
  in the upper half of the table (W/2 <= omega <= W: there the sine transform is smallest and
  least touched by the truncation, and the BEM still resolves the waves), averaged. The spread
  of these values is the Kramers-Kronig consistency of the BEM table (``consistency``); measured
  on the de Kat box: within 0.26 % (sway), 0.13 % (sway-roll), 0.05 % (heave, roll) of
  sqrt(A_inf,ii A_inf,jj), and the A(omega) rebuilt from A_inf and K within 0.3 % of the larger of
  that scale and the local one from 0.1 rad/s up. The BEM's A at the top frequency is still 1 %
  below A_inf in roll: the added mass approaches its limit slowly, so the BEM at the top
  frequency would be a poorer A_inf;
* the table: K sampled every ``TABLE_STEP`` = 0.025 s from 0 to T_c, interpolated by a cubic
  spline for other times.

The convolution (``MemoryConvolution``): with velocities v_k stored at the accepted steps t_k =
t_0 + k dt (k = 0..n) and a stage at t = t_n + c dt with velocity v_s,

    mu = -dt [K((n + c) dt) v_0 / 2 + sum_{k=1}^{n-1} K((n - k + c) dt) v_k + K(c dt) v_n / 2]
         - (c dt / 2) [K(c dt) v_n + K(0) v_s],

the trapezoid rule over the stored history plus a trapezoid over the current part-interval with
the stage velocity at its end (second order in dt). RK4 asks for c = 0, 1/2, 1: the history sums
for the three are one matrix-vector product per step, made once and reused by the stages; the
stage term K(0) v_s is added per stage. The history starts at the integrator's start (the ship
at rest before it: a decay released from a held heel starts with no memory force). Stages at
other c (a caller asking for accelerations in between) are evaluated the slow way, with K at
those offsets (docs/costs.md gives what a step costs).
"""
import logging
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import simpson
from scipy.interpolate import CubicSpline
from scipy.special import sici

from .constants import GRAVITY
from .hydrostatics import HullError

log = logging.getLogger(__name__)

TAIL_POWER = 3
KERNEL_TOLERANCE = 1e-3
MAX_CUTOFF = 600.0          # s
TABLE_STEP = 0.025          # s
SUBINTERVALS = 16           # spline samples per table interval for the cosine transform
SCAN_STEP = 0.25            # s, time step of the cutoff scan
# Default frequency grid: GRID_POINTS frequencies evenly spaced up to GRID_TOP in the
# non-dimensional omega sqrt(b / (2 g)), b the waterline beam. De Kat box (b = 47.2 m): 80
# frequencies 0.0242 rad/s apart, 0.0242 to 1.934 rad/s (64 panels, 1.6 m long at most,
# resolve the shortest wave, 16.5 m, with 8 per wavelength, the BEM's own bound; the spacing
# puts the grid's periodic artefact in K at 2 pi / d omega = 260 s, beyond the cutoff). A table
# frequency closer than a quarter of the spacing to a rectangle irregular-frequency estimate is
# left out (the lid removes the irregular frequencies, ship.radiation, and the box's BEM
# coefficients show no trace of them at 0.01 rad/s spacing; the de Kat grid loses 1.160, 1.402
# and 1.620 rad/s, keeping 77; none lies within 0.006 rad/s of the first, 0.911 rad/s).
GRID_TOP = 3.0
GRID_POINTS = 80


def _matrix3(name, value):
    matrix = np.asarray(value, dtype=float)
    if matrix.shape != (3, 3) or not np.all(np.isfinite(matrix)):
        raise HullError(f"{name}: must be a finite 3 x 3 matrix (sway, heave, roll)")
    return matrix


def irregular_frequencies(beam, draft, top, g=GRAVITY):
    """Rectangle estimates (rad/s) of the irregular frequencies below ``top``: the interior
    Dirichlet eigenvalues K_n = (n pi / b) coth(n pi T / b), omega_n = sqrt(g K_n), n = 1, 2, ...
    (n = 1 is ``ship.radiation.first_irregular_frequency``)."""
    values = []
    n = 1
    while True:
        k = n * math.pi / beam / math.tanh(n * math.pi * draft / beam)
        omega = math.sqrt(g * k)
        if omega > top:
            return np.array(values)
        values.append(omega)
        n += 1


def memory_frequencies(beam, draft, g=GRAVITY, points=GRID_POINTS, top=GRID_TOP):
    """The default frequency table (rad/s) for a section of waterline ``beam`` and ``draft`` (m):
    ``points`` frequencies k W / points (k = 1..points) up to W = top sqrt(2 g / beam), less those
    within a quarter spacing of an irregular-frequency estimate."""
    top_omega = top * math.sqrt(2.0 * g / beam)
    grid = top_omega * np.arange(1, points + 1) / points
    spacing = top_omega / points
    irregular = irregular_frequencies(beam, draft, top_omega * 1.01, g)
    if irregular.size:
        near = np.min(np.abs(grid[:, None] - irregular[None, :]), axis=1) < 0.25 * spacing
        near[-1] = False                          # keep the top: the tail starts there
        grid = grid[~near]
    return grid


# ---- transforms ------------------------------------------------------------------------------

def _tail_profile(x, power):
    """x^(n-1) integral_x^inf cos(u) u^-n du for x = W t >= 0 (so that the tail's cosine
    transform is B(W) W times this), by the recursion on I_n = x^(n-1) int cos u^-n,
    J_n = x^(n-1) int sin u^-n: I_n = (cos x - x J_(n-1)) / (n-1), J_n = (sin x + x I_(n-1)) /
    (n-1), from I_1 = -Ci(x), J_1 = pi/2 - Si(x)."""
    x = np.asarray(x, dtype=float)
    positive = x > 0.0
    safe = np.where(positive, x, 1.0)
    si, ci = sici(safe)
    cos_term = np.where(positive, -ci, 0.0)           # I_1 (only x * I_1 is used at x = 0)
    sin_term = np.where(positive, 0.5 * math.pi - si, 0.5 * math.pi)
    x_cos = np.where(positive, x * cos_term, 0.0)
    for n in range(2, power + 1):
        cos_next = (np.cos(x) - x * sin_term) / (n - 1)
        sin_next = (np.sin(x) + x_cos) / (n - 1)
        cos_term, sin_term = cos_next, sin_next
        x_cos = x * cos_term
    return cos_term


class _CosineTransform:
    """K(t) = (2/pi) integral_0^inf B cos(omega t) for B a cubic spline through (0, 0) and the
    table up to W, and B(W) (W/omega)^n above."""

    def __init__(self, frequencies, damping, power):
        self.top = float(frequencies[-1])
        self.top_value = damping[-1].reshape(9)
        self.power = int(power)
        nodes = np.concatenate([[0.0], frequencies])
        values = np.concatenate([np.zeros((1, 3, 3)), damping]).reshape(-1, 9)
        spline = CubicSpline(nodes, values, axis=0,
                             bc_type=((2, np.zeros(9)),
                                      (1, -self.power * self.top_value / self.top)))
        fine = np.concatenate([np.linspace(a, b, SUBINTERVALS, endpoint=False)
                               for a, b in zip(nodes[:-1], nodes[1:])] + [[self.top]])
        fine_values = spline(fine)
        self.slopes = np.diff(fine_values, axis=0) / np.diff(fine)[:, None]     # (m, 9)
        self.mid = 0.5 * (fine[1:] + fine[:-1])
        self.half = 0.5 * (fine[1:] - fine[:-1])

    def __call__(self, times, chunk=256):
        times = np.asarray(times, dtype=float)
        out = np.empty((times.size, 9))
        for start in range(0, times.size, chunk):
            t = times[start:start + chunk]
            positive = t > 0.0
            ts = np.where(positive, t, 1.0)[:, None]
            # Each linear piece: s [cos(b t) - cos(a t)] / t^2 = -2 s sin(m t) sin(h t) / t^2.
            piece = np.where(positive[:, None],
                             -2.0 * np.sin(self.mid * ts) * np.sin(self.half * ts) / ts ** 2,
                             -2.0 * self.mid * self.half)
            total = piece @ self.slopes
            x = self.top * t
            edge = np.where(positive, np.sin(x) / ts[:, 0], self.top)      # sin(W t) / t
            total += edge[:, None] * self.top_value
            total += (self.top * _tail_profile(x, self.power))[:, None] * self.top_value
            out[start:start + chunk] = (2.0 / math.pi) * total
        return out.reshape(times.shape + (3, 3))


# ---- the memory ------------------------------------------------------------------------------

@dataclass(frozen=True)
class RadiationMemory:
    """Infinite-frequency added mass (3 x 3 about G: kg, kg m, kg m^2), the retardation table
    K(t) ((m, 3, 3): N/m, N, N m per unit velocity and second - N s/m, N s, N m s/rad per s) at
    ``times`` (s, evenly spaced from 0; K is zero beyond the last), and an optional
    instantaneous damping (3 x 3, N s/m, N s, N m s/rad: the part of K that is 2 B delta(t)).
    The table's frequencies, A and B (whole ship) are kept when it was made from them."""
    infinite_added_mass: np.ndarray
    times: np.ndarray
    kernel: np.ndarray
    instantaneous_damping: np.ndarray = None
    frequencies: np.ndarray = None      # rad/s, the A(omega), B(omega) table it came from
    added_mass: np.ndarray = None       # (n, 3, 3)
    damping: np.ndarray = None          # (n, 3, 3)
    tail_power: int = None
    tolerance: float = None
    consistency: dict = None            # diagnostics of from_coefficients
    source: str = ""
    _spline: object = field(init=False, repr=False, compare=False)
    _cache: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        a_inf = _matrix3("infinite_added_mass", self.infinite_added_mass)
        if not np.allclose(a_inf, a_inf.T, rtol=1e-9, atol=0.0):
            raise HullError("infinite_added_mass: must be symmetric (zero-speed radiation)")
        times = np.asarray(self.times, dtype=float).ravel()
        kernel = np.asarray(self.kernel, dtype=float)
        if times.size < 1 or kernel.shape != (times.size, 3, 3) \
                or not (np.all(np.isfinite(times)) and np.all(np.isfinite(kernel))):
            raise HullError("memory: times must be 1-D and kernel (len(times), 3, 3), finite")
        if times[0] != 0.0 or (times.size > 1 and not np.allclose(
                np.diff(times), times[1] - times[0], rtol=1e-9, atol=0.0)) \
                or (times.size > 1 and not times[1] > 0.0):
            raise HullError("memory: times must start at 0 s and be evenly spaced, increasing")
        instant = np.zeros((3, 3)) if self.instantaneous_damping is None else \
            _matrix3("instantaneous_damping", self.instantaneous_damping)
        object.__setattr__(self, "infinite_added_mass", a_inf)
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "kernel", kernel)
        object.__setattr__(self, "instantaneous_damping", instant)
        spline = CubicSpline(times, kernel.reshape(-1, 9), axis=0) if times.size > 3 else None
        object.__setattr__(self, "_spline", spline)
        object.__setattr__(self, "_cache", {})

    # ---- construction ------------------------------------------------------------------------
    @classmethod
    def constant(cls, added_mass, damping):
        """Constant coefficients as memory: A_inf = A and K = 2 B delta(t), kept as the
        instantaneous damping -B x_d (no kernel): today's constant-coefficient equations."""
        return cls(added_mass, np.zeros(1), np.zeros((1, 3, 3)), instantaneous_damping=damping,
                   source="constant coefficients (K = 2 B delta(t))")

    @classmethod
    def from_coefficients(cls, frequencies, added_mass, damping, tail_power=TAIL_POWER,
                          tolerance=KERNEL_TOLERANCE, table_step=TABLE_STEP,
                          max_cutoff=MAX_CUTOFF, source=""):
        """From a table of A(omega), B(omega) ((n, 3, 3) at ``frequencies`` rad/s, increasing, the
        last the top W): K by the cosine transform (spline, analytic tail B(W) (W/omega)^n with
        n = ``tail_power``), truncated where every entry stays below ``tolerance`` of its largest
        |K|, tabulated every ``table_step`` s; A_inf by Ogilvie's relation averaged over
        W/2 <= omega <= W (module docstring)."""
        omega = np.asarray(frequencies, dtype=float).ravel()
        added = np.asarray(added_mass, dtype=float)
        damp = np.asarray(damping, dtype=float)
        if omega.size < 4 or added.shape != (omega.size, 3, 3) or damp.shape != added.shape:
            raise HullError("memory: need at least 4 frequencies and (n, 3, 3) added mass and "
                            "damping")
        if not (np.all(np.isfinite(omega)) and np.all(np.isfinite(added))
                and np.all(np.isfinite(damp))):
            raise HullError("memory: frequencies and coefficients must be finite")
        if not omega[0] > 0.0 or np.any(np.diff(omega) <= 0.0):
            raise HullError("memory: frequencies must be > 0 rad/s and increase strictly")
        if isinstance(tail_power, bool) or int(tail_power) != tail_power or tail_power < 2:
            raise HullError(f"tail_power = {tail_power!r}: must be an integer >= 2 (B ~ "
                            "omega^-n must be integrable)")
        transform = _CosineTransform(omega, damp, int(tail_power))

        # Cutoff: scan coarsely, then tabulate finely up to it.
        scan_times = np.arange(0.0, max_cutoff + 0.5 * SCAN_STEP, SCAN_STEP)
        scan = np.abs(transform(scan_times)).reshape(-1, 9)
        largest = scan.max(axis=0)
        live = largest > 1e-12 * largest.max()
        above = np.flatnonzero(np.any(scan[:, live] > tolerance * largest[live], axis=1))
        last = scan_times[min(above[-1] + 1, scan_times.size - 1)]
        if above[-1] + 1 >= scan_times.size:
            log.warning("radiation memory: |K| has not decayed below %.3g of its largest value "
                        "by %.4g s; truncated there", tolerance, max_cutoff)
        steps = int(math.ceil(last / table_step - 1e-9))
        times = table_step * np.arange(steps + 1)
        kernel = transform(times)

        # Ogilvie: A_inf(omega) = A(omega) + (1/omega) integral K sin(omega t) dt.
        sine = np.array([simpson(kernel * np.sin(w * times)[:, None, None], x=times, axis=0)
                         for w in omega]) / omega[:, None, None]
        estimates = added + sine
        band = omega >= 0.5 * omega[-1]
        a_inf = estimates[band].mean(axis=0)
        a_inf = 0.5 * (a_inf + a_inf.T)
        scale = np.sqrt(np.abs(np.outer(np.diag(a_inf), np.diag(a_inf))))
        scale = np.where(scale > 0.0, scale, 1.0)
        spread = np.max(np.abs(estimates[band] - a_inf) / scale, axis=0)
        memory = cls(a_inf, times, kernel, None, omega, added, damp, int(tail_power),
                     float(tolerance), None, source)
        rebuilt = memory.added_mass_from_kernel(omega)
        damping_back = memory.damping_from_kernel(omega)
        b_scale = np.sqrt(np.abs(np.einsum("nii,njj->nij", damp, damp))).max(axis=0)
        b_scale = np.where(b_scale > 0.0, b_scale, 1.0)
        consistency = {
            "cutoff_s": float(times[-1]),
            "infinite_added_mass_band_rad_s": (float(omega[band][0]), float(omega[-1])),
            "infinite_added_mass_spread": spread,
            "added_mass_rebuilt_error": np.max(np.abs(rebuilt - added) / scale, axis=0),
            "damping_back_error": np.max(np.abs(damping_back - damp) / b_scale, axis=0),
        }
        object.__setattr__(memory, "consistency", consistency)
        return memory

    # ---- the kernel --------------------------------------------------------------------------
    @property
    def cutoff(self):
        """s, the last time of the table: K = 0 beyond."""
        return float(self.times[-1])

    def retardation(self, t):
        """K(t) (shape t.shape + (3, 3)): the table's cubic spline, zero for t < 0 and beyond the
        cutoff."""
        t = np.asarray(t, dtype=float)
        flat = t.ravel()
        out = np.zeros((flat.size, 9))
        if self._spline is None:
            # A table of up to 3 points: linear between them (a single point: K(0) only).
            if self.times.size == 1:
                out[flat == 0.0] = self.kernel[0].reshape(9)
            else:
                for entry in range(9):
                    out[:, entry] = np.interp(flat, self.times,
                                              self.kernel.reshape(-1, 9)[:, entry], 0.0, 0.0)
        else:
            inside = (flat >= 0.0) & (flat <= self.cutoff * (1.0 + 1e-12))
            out[inside] = self._spline(np.minimum(flat[inside], self.cutoff))
        return out.reshape(t.shape + (3, 3))

    def _transform(self, omega, trig):
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        if self.times.size < 2:
            return np.zeros((omega.size, 3, 3))
        return np.array([simpson(self.kernel * trig(w * self.times)[:, None, None],
                                 x=self.times, axis=0) for w in omega])

    def damping_from_kernel(self, omega):
        """B(omega) = integral_0^cutoff K(t) cos(omega t) dt + the instantaneous damping, (n, 3, 3):
        the damping the time domain sees (Simpson on the table)."""
        return self._transform(omega, np.cos) + self.instantaneous_damping

    def added_mass_from_kernel(self, omega):
        """A(omega) = A_inf - (1/omega) integral_0^cutoff K(t) sin(omega t) dt, (n, 3, 3)."""
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        return self.infinite_added_mass - self._transform(omega, np.sin) / omega[:, None, None]

    def steps(self, time_step):
        """K at (m + c) dt for m = 0..M and c = 0, 1/2, 1, shape (M + 1, 3, 3, 3) [m, c, i, j],
        M = the last step within the cutoff; cached per step size."""
        key = float(time_step)
        table = self._cache.get(key)
        if table is None:
            count = int(math.floor(self.cutoff / key + 1e-9)) + 1
            offsets = (np.arange(count)[:, None] + np.array([0.0, 0.5, 1.0])) * key
            table = self.retardation(offsets)
            self._cache[key] = table
        return table


class MemoryConvolution:
    """mu(t) = -integral_0^t K(t - tau) v(tau) dtau for a fixed-step integrator (module
    docstring): ``push`` the velocity of every accepted step, ``pop`` to take the last back
    (a rewound step), ``force(c, v)`` at the stage t_n + c dt with stage velocity v."""

    OFFSETS = np.array([0.0, 0.5, 1.0])

    def __init__(self, memory, time_step, velocity):
        self.memory = memory
        self.time_step = dt = float(time_step)
        table = memory.steps(dt)                             # (M + 1, 3 c, 3, 3)
        self._table = table
        self._count_max = table.shape[0]
        # Rows (c, i), columns (m reversed, j), times dt: one product gives the three sums
        # dt sum_m K((m + c) dt) v_(n-m).
        self._stack = np.ascontiguousarray(
            dt * table[::-1].transpose(1, 2, 0, 3).reshape(9, 3 * self._count_max))
        # Trapezoid corrections: -dt/2 K(c dt) v_n at the newest end (plus the part-interval's
        # +(c dt/2) K(c dt) v_n), -dt/2 K((n + c) dt) v_0 at the oldest while it is in reach.
        self._near = (-0.5 * dt * (1.0 - self.OFFSETS)[:, None, None] * table[0]).reshape(9, 3)
        self._far = -0.5 * dt * table.reshape(self._count_max, 9, 3)
        k0 = memory.retardation(0.0)
        self._k0 = k0
        self._instant = memory.instantaneous_damping
        # Per stage c: (c dt / 2) K(0) + the instantaneous damping, times the stage velocity.
        self._stage = [0.5 * c * dt * k0 + self._instant for c in self.OFFSETS]
        self._stage_table = np.ascontiguousarray(np.array(self._stage))
        self._has_kernel = bool(np.any(table != 0.0))
        self._zero = np.zeros((3, 3))
        self._history = np.empty(3 * 1024)
        self._size = 0
        self._sums = {}
        self.push(velocity)

    def push(self, velocity):
        if 3 * (self._size + 1) > self._history.size:
            grown = np.empty(2 * self._history.size)
            grown[:3 * self._size] = self._history[:3 * self._size]
            self._history = grown
        self._history[3 * self._size:3 * self._size + 3] = velocity
        self._size += 1
        self._sums.pop(self._size - 1, None)

    def pop(self, velocity=None):
        """Drop the last stored velocity; ``velocity``, if given, replaces the one now last."""
        if self._size <= 1:
            raise ValueError("memory: no step to take back")
        self._sums.pop(self._size - 1, None)
        self._size -= 1
        last = self._history[3 * (self._size - 1):3 * self._size]
        if velocity is not None and not np.array_equal(last, velocity):
            last[:] = velocity
            self._sums.pop(self._size - 1, None)

    @property
    def velocities(self):
        """The stored velocities (n + 1, 3), a copy."""
        return self._history[:3 * self._size].reshape(-1, 3).copy()

    def _sums_now(self):
        """(3 c, 3): dt [trapezoid over the history] + (c dt / 2) K(c dt) v_n for c = 0, 1/2, 1."""
        n = self._size - 1
        sums = self._sums.get(n)
        if sums is None:
            if self._has_kernel:
                history = self._history
                length = min(n + 1, self._count_max)
                total = self._stack[:, 3 * (self._count_max - length):] @ \
                    history[3 * (n + 1 - length):3 * (n + 1)]
                total += self._near @ history[3 * n:3 * n + 3]
                if n < self._count_max:
                    total += self._far[n] @ history[0:3]
                sums = total.reshape(3, 3)
            else:
                sums = self._zero
            if len(self._sums) > 1:          # keep this step's and the one before
                self._sums = {key: value for key, value in self._sums.items() if key >= n - 1}
            self._sums[n] = sums
        return sums

    def stage_tables(self):
        """The current step's memory force at the three RK stage times as tables, for the
        compiled step (``ship._kernels.ship_rk4_step``): mu at stage k = -(sums[k] + matrices[k] @ v),
        ``sums`` (3, 3) the history part, ``matrices`` (3, 3, 3); exactly ``force``'s."""
        return np.ascontiguousarray(self._sums_now()), self._stage_table

    def force(self, c, velocity):
        """mu (N, N, N m) at t_n + c dt (0 <= c <= 1) with stage velocity ``velocity``."""
        stage = round(2.0 * c)
        if abs(2.0 * c - stage) < 1e-6 and 0 <= stage <= 2:
            return -(self._sums_now()[stage] + self._stage[stage] @ velocity)
        return -(self._slow_sum(c) + (0.5 * c * self.time_step * self._k0 + self._instant)
                 @ velocity)

    def _slow_sum(self, c):
        """The history part of ``force`` at any c, K evaluated at the offsets (m + c) dt."""
        n = self._size - 1
        if not self._has_kernel:
            return np.zeros(3)
        dt = self.time_step
        length = min(n + 1, self._count_max + 1)       # K is zero beyond the table
        kernel = self.memory.retardation((np.arange(length) + c) * dt)      # (length, 3, 3)
        window = self._history[3 * (n + 1 - length):3 * (n + 1)].reshape(-1, 3)[::-1]
        total = dt * np.einsum("mij,mj->i", kernel, window)
        total -= 0.5 * dt * (1.0 - c) * kernel[0] @ window[0]
        if n < length:
            total -= 0.5 * dt * kernel[n] @ window[n]
        return total
