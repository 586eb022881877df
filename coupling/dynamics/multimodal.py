"""Linear multimodal sloshing in a rectangular tank (fluid model ``multimodal``): the first
``modes`` antisymmetric transverse modes of linear potential flow, exact finite-depth
dispersion, as an equivalent mechanical model of sliders and a rigid part (Graham & Rodriguez
1952), which is the linear modal theory of a 2-D rectangular tank in sway and roll (Faltinsen &
Timokha, "Sloshing", 2009, ch. 5) rewritten in mechanical coordinates.

Modal theory (per metre of tank, then times its length l). Tank coordinates y' across from the
tank's centre line, zeta up from the floor, still surface at zeta = h, O its centre; odd n only
(the symmetric modes are neither forced by sway and roll nor load the ship in sway or roll, and
started at rest they stay so, also under heave-modulated gravity, so they are left out):

    k_n = n pi / b,  t_n = tanh(k_n h),  omega_n^2 = g k_n t_n,  n = 1, 3, ..., 2 modes - 1,
    eta(y', t) = sum R_n(t) sin(k_n y'),
    Phi = u_O y' + w_O (zeta - h) + phi_d Psi_D + sum p_n sin(k_n y') cosh(k_n zeta) / cosh(k_n h),

Psi_D the Stokes-Joukowski potential of the roll about O with Psi_D = 0 on the still surface
(``impulsive_roll_inertia``: J' = rho integral |grad Psi_D|^2), orthogonal in kinetic energy
to the modes. The kinematic surface condition gives p_n = (R_n_d - a_n phi_d) / (k_n t_n) with
a_n = -(8 s_n / (k_n^2 b)) (1 - 1 / cosh(k_n h)), s_n = (-1)^((n-1)/2), and the Lagrangian is
(u = u_O, mu_n = rho b / (2 k_n t_n), lambda_n = 2 rho s_n / k_n^2 = rho integral y' sin(k_n y'))

    T = m'(u^2 + w^2)/2 + u phi_d A + J' phi_d^2 / 2
        + sum_n [u lambda_n (R_n_d - a_n phi_d) + mu_n (R_n_d - a_n phi_d)^2 / 2]
        + sum_(n > N) [-u lambda_n a_n phi_d + mu_n a_n^2 phi_d^2 / 2]    (modes above N frozen)
    V = V_block + sum_n [g lambda_n phi R_n + mu_n omega_n^2 R_n^2 / 2],

m' = rho b h; A = m' h / 2 + sum_(all n) lambda_n a_n (the water's horizontal momentum is m'
times its centroid's velocity). Its modal equations, rolling about G with O at z_s above G and
G swaying at Y:

    R_n_dd + 2 zeta_n omega_n R_n_d + omega_n^2 R_n = a_n phi_dd - (lambda_n / mu_n) (Y_dd - z_s
    phi_dd) - g (lambda_n / mu_n) phi

(the damping zeta_n = ``damping_ratio`` for every mode is the model's one added term).

Mechanical form, term by term the same Lagrangian (the mass-weighted displacement m_n x_n =
lambda_n R_n is the centroid shift of the mode's surface): mode n is a slider of mass

    m_n = 8 rho l t_n / (k_n^3 b) = m 8 tanh(k_n h) / (n^3 pi^3 h / b)

sliding along the deck at zeta_n = h - (2 / k_n) tanh(k_n h / 2) above the floor on a spring
k_n = m_n omega_n^2; the rest, m_0 = m - sum m_n, is rigid at the height that keeps the water's
centre of mass at h / 2, with its own roll inertia

    I_0 = J' + sum_(n > N) mu_n a_n^2 l - m_0 (zeta_0 - h)^2,

which is positive (the truncated kinetic energy is). For N = 1 this is ``OscillatorWater``
except for the frozen modes' inertia sum_(n > 1) mu_n a_n^2 l, which the oscillator leaves out
(it gives its fixed part J' alone, the impulsive limit in which every mode's surface moves;
here the modes above N are frozen, the standard truncation of modal theory and the right one
below their resonances: 1.4 % of J' at 4 m and 3.5 % at 16 m in de Kat's 31.76 m tank). The
static moment of the tilted surface, sum m_n g^2 / omega_n^2 phi = rho g l b^3 phi sum_n 8 /
(n pi)^4, tends to rho g i_t phi (i_t = l b^3 / 12) with a relative deficit 2 / (pi^4 N^3)
for large N.

Slider n obeys, with f_y and G the apparent accelerations along and normal to the deck at its
position (docs/conventions.md; the rigid-body kinematics exact, as the oscillator's):

    x_n_dd = f_y(y_c + x_n, z_n) - omega_n^2 (G_s / g) x_n - 2 zeta_n omega_n x_n_d

and the ship takes the spring and damper force k_n (G_s / g) x_n + c_n x_n_d along the deck at
z_n and the slider's apparent weight m_n G(y_c + x_n, z_n, x_n_d) (Coriolis included) normal
to it, at its displaced position; the fixed part's loads are those of a rigid body.

Heave-modulated gravity (``heave_modulation``, on by default): the model is linear in the
sloshing amplitudes about rest, and the effective gravity normal to the deck at the centre of
the still surface, G_s = g cos(phi) + a_Oz + phi_dd y_c - phi_d^2 z_s, multiplies the modal
stiffness (the surface term rho integral G eta^2 / 2 of the potential energy): the standard
parametric term, exact for a steady heave acceleration and giving a level surface at a steady
heel (x_n = -(g / omega_n^2) tan(phi)). Its reaction on the ship (cubic in the amplitudes) and
the mode coupling by phi_dd y' (odd x odd x y') are left out, so with it on the water and ship
together conserve energy only up to terms of order (G_s / g - 1) times the sloshing energy.
Off, and with one mode, the slider is exactly ``OscillatorWater``'s.
"""
import logging
import math

import numpy as np

from ship.constants import GRAVITY
from ship.integrate import rk4_step
from sloshing import TankMotion
from sloshing.motion import forcing_coefficients
from sloshing.periods import linear_first_mode_period

from coupling.dynamics.fluids import (ALL_TERMS, SlidingMassWater, impulsive_roll_inertia,
                                      ship_to_earth)

logger = logging.getLogger(__name__)

DEFAULT_MODES = 8
FROZEN_TAIL_MODES = 4000      # modes summed for the frozen modes' inertia (terms fall as n^-5)


def mode_numbers(modes):
    """The antisymmetric mode numbers n = 1, 3, ..., 2 modes - 1."""
    return 2.0 * np.arange(1, modes + 1) - 1.0


def modal_coefficients(breadth, depth, density, length, numbers):
    """For the mode numbers n (array): k_n (1/m), mu_n (modal mass, kg), lambda_n (first moment
    of the mode's surface, rho l integral y' sin(k_n y') dy', kg/m) and a_n (the surface flux of
    the roll potential Psi_D in mode n, 1/m) of the module docstring, the tank's length l
    included in mu_n and lambda_n."""
    b, h = breadth, depth
    k = numbers * math.pi / b
    t = np.tanh(k * h)
    sign = np.where(np.round((numbers - 1.0) / 2.0) % 2 == 0, 1.0, -1.0)
    mu = density * length * b / (2.0 * k * t)
    lam = density * length * 2.0 * sign / k ** 2
    # 1 - 1 / cosh(k h) without overflow
    a = -(8.0 * sign / (k ** 2 * b)) * (1.0 - 2.0 * np.exp(-k * h) / (1.0 + np.exp(-2.0 * k * h)))
    return k, mu, lam, a


class MultimodalWater(SlidingMassWater):
    """``modes`` antisymmetric linear sloshing modes with the exact finite-depth dispersion,
    the rest of the water rigid with the potential-flow inertia of the frozen modes (see the
    module docstring for the equations). ``damping_ratio``: linear modal damping of every mode;
    ``heave_modulation``: the effective gravity normal to the deck multiplies the modal
    stiffness; ``steps_per_period``: RK4 substeps per period of the highest mode."""
    name = "multimodal"

    def __init__(self, tank, g=GRAVITY, modes=DEFAULT_MODES, damping_ratio=0.02,
                 heave_modulation=True, steps_per_period=50):
        super().__init__(tank, g)
        if int(modes) != modes or modes < 1:
            raise ValueError(f"multimodal water: modes must be a positive integer, got {modes!r}")
        if steps_per_period < 4:
            raise ValueError("multimodal water: steps_per_period must be at least 4")
        self.modes = int(modes)
        self.damping_ratio = damping_ratio
        self.heave_modulation = bool(heave_modulation)
        self.steps_per_period = steps_per_period
        b, h = tank.breadth, tank.fill_depth
        n = mode_numbers(self.modes)
        self.numbers = n
        # The oscillator's own expressions, mode by mode (b / n for b): bit-identical at n = 1.
        self.omega = np.array([2.0 * math.pi / linear_first_mode_period(b / ni, h, g) for ni in n])
        self.slosh_mass = np.array([tank.mass * 8.0 * math.tanh(ni * math.pi * h / b)
                                    / (ni ** 3 * math.pi ** 3 * h / b) for ni in n])
        self.slosh_z = np.array([tank.floor_z + h - 2.0 * (b / ni) / math.pi
                                 * math.tanh(0.5 * (ni * math.pi * h / b)) for ni in n])
        self.fixed_mass = tank.mass - float(np.sum(self.slosh_mass))
        if not self.fixed_mass > 0.0:
            raise ValueError(f"multimodal water: {self.modes} modes leave no rigid mass")
        self.fixed_z = ((tank.floor_z + 0.5 * h) * tank.mass
                        - float(np.sum(self.slosh_z * self.slosh_mass))) / self.fixed_mass
        surface = tank.floor_z + h
        self.surface_z = surface
        self.impulsive_inertia = impulsive_roll_inertia(b, h, tank.density, tank.length)
        tail = mode_numbers(FROZEN_TAIL_MODES)[self.modes:]
        _, mu, _, a = modal_coefficients(b, h, tank.density, tank.length, tail)
        self.frozen_inertia = float(np.sum(mu * a ** 2))
        self.fixed_inertia = (self.impulsive_inertia + self.frozen_inertia
                              - self.fixed_mass * (self.fixed_z - surface) ** 2)
        if self.fixed_inertia < 0.0:
            # The truncated kinetic energy is positive definite; only rounding can get here.
            logger.warning("multimodal water%s: fixed-part roll inertia %.3g kg m2 < 0, set to 0",
                           f" ({tank.name})" if tank.name else "", self.fixed_inertia)
            self.fixed_inertia = 0.0
        self.displacement = np.zeros(self.modes)
        self.velocity = np.zeros(self.modes)

    # ---- forcing -------------------------------------------------------------------------------
    def _coefficients(self, motion):
        return forcing_coefficients(motion.roll, motion.roll_rate, motion.roll_acc,
                                    motion.sway_acc, motion.heave_acc, self.g, ALL_TERMS)

    def _stiffness_factor(self, coefficients):
        """G_s / g: the effective gravity at the centre of the still surface over g (1 with the
        heave modulation off)."""
        if not self.heave_modulation:
            return 1.0
        _, _, _, n0, ny, nz, _ = coefficients
        return (n0 + ny * self.tank.center_y + nz * self.surface_z) / self.g

    def _rate(self, coefficients, x, v):
        a0, ay, az = coefficients[:3]
        omega = self.omega
        along = a0 + ay * (self.tank.center_y + x) + az * self.slosh_z
        stiffness = omega ** 2 * self._stiffness_factor(coefficients)
        return along - stiffness * x - 2 * self.damping_ratio * omega * v

    # ---- FluidModel contract -------------------------------------------------------------------
    def start(self, motion):
        # At rest in the initial heel: each spring balances the along-deck gravity.
        coefficients = self._coefficients(TankMotion(roll=motion.roll))
        a0, ay, az = coefficients[:3]
        along = a0 + ay * self.tank.center_y + az * self.slosh_z
        self.displacement = along / (self.omega ** 2 * self._stiffness_factor(coefficients))
        self.velocity = np.zeros(self.modes)

    def advance(self, t_start, t_end, path):
        # RK4 substeps of at most 1 / steps_per_period of the highest mode's period.
        highest = float(np.max(self.omega))
        n = max(1, int(math.ceil((t_end - t_start) * highest / (2 * math.pi)
                                 * self.steps_per_period)))
        times = np.linspace(t_start, t_end, 2 * n + 1)
        rows = path.table(times)
        coefficients = [self._coefficients(TankMotion(*row[1:])) for row in rows]
        step = (t_end - t_start) / n
        m = self.modes

        def rate(t, state):
            c = coefficients[int(round((t - t_start) / step * 2.0))]
            return np.concatenate((state[m:], self._rate(c, state[:m], state[m:])))

        state = np.concatenate((self.displacement, self.velocity))
        for i in range(n):
            state = rk4_step(rate, t_start + i * step, state, step)
        self.displacement, self.velocity = state[:m].copy(), state[m:].copy()

    def amplitudes(self):
        """The surface's modal amplitudes R_n (m): eta(y') = sum R_n sin(k_n y'), y' across
        from the tank's centre line."""
        _, _, lam, _ = modal_coefficients(self.tank.breadth, self.tank.fill_depth,
                                          self.tank.density, self.tank.length, self.numbers)
        return self.slosh_mass * self.displacement / lam

    def elevation(self, y):
        """Linear surface elevation (m) above the still level, tank axes, at ``y`` (m across
        from the tank's centre line)."""
        k = self.numbers * math.pi / self.tank.breadth
        return np.sin(np.multiply.outer(np.asarray(y, dtype=float), k)) @ self.amplitudes()

    def loads(self, motion):
        # Fixed part: rigid body. Sliders: spring and damper along the deck, their apparent
        # weight normal to it (each is held on its track), in ship axes, then rotated.
        fixed = self._fixed_loads(motion)
        coefficients = self._coefficients(motion)
        _, _, _, n0, ny, nz, nv = coefficients
        y = self.tank.center_y + self.displacement
        omega = self.omega
        spring = self.slosh_mass * omega * (omega * self._stiffness_factor(coefficients)
                                            * self.displacement
                                            + 2 * self.damping_ratio * self.velocity)
        normal = -self.slosh_mass * (n0 + ny * y + nz * self.slosh_z + nv * self.velocity)
        force_y = float(np.sum(spring))
        force_z = float(np.sum(normal))
        moment = float(np.sum(y * normal - self.slosh_z * spring))
        earth_y, earth_z = ship_to_earth(motion.roll, force_y, force_z)
        return fixed + np.array([earth_y, earth_z, moment])
