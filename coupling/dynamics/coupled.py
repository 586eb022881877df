"""The coupled time loop: ship state -> tank motion -> water -> loads -> ship, every step.

Scheme (one water solve per ship step, second order in the step):

1. predictor: a ship RK4 step from (t_n, s_n) with the dynamic water's load extrapolated
   linearly from t_n-1 and t_n (held on the first step), giving the predicted motion and
   accelerations at t_n+1 - accurate to O(dt^2), so the water is driven along a path whose
   error does not spoil the second order (holding the load instead measured first order);
2. the water is advanced from t_n to t_n+1 along the motion interpolated linearly between the
   motion at t_n and the predicted motion at t_n+1 (roll, rate and the accelerations);
3. corrector: the ship RK4 step is repeated from s_n with the water load interpolated linearly
   between t_n and t_n+1 (the load at t_n+1 from the advanced water and the predicted motion);
4. the water's load at t_n+1 is re-evaluated with the corrected motion for the next step.

The water's rigid-body inertia is on the ship's side of the equation, solved implicitly (see
``coupling.dynamics.fluids``); instantaneous models (frozen, quasi-static) are evaluated at every
RK stage and need no predictor. Accelerations passed to the water are those of the ship's
equations at the same instant.

Ship and water keep their centre of mass. The only horizontal force on the water in a tank is
the ship's, so the dynamic water's sway reaction beyond its rigid block's should be exactly
-D_dd, D the water's first moment beyond the block's (``FluidModel.departure_moment``, kg m).
The exchanged sway load (its wall pressures) is not quite that: the depth-averaged pressure
has no share of the water's vertical acceleration and no Coriolis force, and Glimm's random
sampling moves water, and its momentum, that no pressure pushed (the dekat-4m decay's ship had
crept 1.25 m by 300 s, still moving at 2.4 mm/s). The loop keeps the account: the defect
E = D - D_0 + X, X the double time integral of the departure sway load the ship has been given
(the exchanged sway load less the rigid block's centripetal part), is zero when every impulse
the ship got is one the water's centre of mass lost. A correction force on the ship, constant
over each step, -(omega_c^2 E_f + 2 omega_c dE_f/dt), with E_f the defect low-passed over
``CENTRE_FILTER_TIME`` (Glimm's coherent sampling moves the water's centre by up to a cell in
one step: differenced, that would be a force far larger than the sloshing's), drives the
defect back to zero, critically damped with the period ``CENTRE_SERVO_PERIOD`` (60 s, six times
the de Kat tanker's roll period; the low-pass of 5 s passes a third of the defect at the 10 s
roll period), so it acts below the roll and wave frequencies and leaves the exchanged load's
phase there alone. A steady mismatch b then leaves the centre of mass at b / (omega_c^2 M) off
its start instead of drifting; at the roll frequency the mismatch of the depth-averaged model
stays, a bounded oscillation of the centre of mass (about +-1 to 3 cm in the de Kat 4 m tank
rolled from 10 deg; docs/model-ladder.md).

Flood water (``coupling.flooding.FloodWater``, optional): before the step its graph is
integrated along the pose predicted from the state and accelerations at t_n; during the step its
compartments act as quasi-static water at every RK stage with their volumes interpolated
linearly over the step; after it the flooding state is committed (``coupling.flooding.water``).
Its swe1d compartments are dynamic water inside it: advanced with the graph before the step
along the same predicted pose, their loads exchanged once a step (interpolated between t_n and
the predicted t_n+1) with their rigid mass implicit, like the dynamic tanks.
"""
import logging
import math
from dataclasses import dataclass

import numpy as np

from ship.dynamics import (HEAVE, ROLL, SWAY, ShipIntegrator, ShipLeftHydrostaticRange,
                           StageLoads, left_range_status)
from ship.integrate import step_count
from sloshing import TankMotion

from coupling.dynamics.fluids import FluidModel

logger = logging.getLogger(__name__)

# The centre-of-mass servo of the dynamic water (module docstring): its period (s; critically
# damped) and the time constant (s) of the low-pass on the defect it acts on.
CENTRE_SERVO_PERIOD = 60.0
CENTRE_FILTER_TIME = 5.0


class MotionPath:
    """Ship motion between two instants, linear in every column (roll, rate, accelerations),
    in the vectorised ``table(times)`` form that the water models accept."""

    def __init__(self, t_start, start, t_end, end):
        self.t_start, self.t_end = t_start, t_end
        self.start = np.asarray(start.as_row(t_start), dtype=float)
        self.end = np.asarray(end.as_row(t_end), dtype=float)

    def table(self, times):
        times = np.asarray(times, dtype=float)
        span = self.t_end - self.t_start
        weight = (times - self.t_start) / span if span > 0 else np.zeros_like(times)
        rows = self.start + np.multiply.outer(weight, self.end - self.start)
        rows[:, 0] = times
        return rows

    def __call__(self, time):
        return TankMotion(*self.table([time])[0, 1:])


def tank_motion(state, acceleration):
    """TankMotion of the ship from its state vector and accelerations (Y_dd, Z_dd, phi_dd)."""
    return TankMotion(roll=state[ROLL], roll_rate=state[3 + ROLL], roll_acc=acceleration[ROLL],
                      sway_acc=acceleration[SWAY], heave_acc=acceleration[HEAVE])


@dataclass(frozen=True)
class CoupledHistory:
    time: np.ndarray               # s
    state: np.ndarray              # (n, 6): sway m, heave m, roll rad, their rates
    fluid_loads: np.ndarray        # (n, 3): water on ship, earth axes, N, N, N m about G
    fluid_volume: np.ndarray       # (n,) m^3, all tanks
    energies: np.ndarray           # (n, 5) J: ship, ship + water, water's sloshing energy,
                                   # and since the start: work taken out by the ship's damping,
                                   # work done by the waves (CoupledShip.energies)
    status: str


class CoupledShip:
    """A ship with water in its tanks. ``fluids`` are ``coupling.dynamics.fluids`` models;
    ``waves`` a ``ship.WaveForcing`` or None; ``external(t, state)`` any further load (earth axes);
    ``flooding`` a ``coupling.flooding.FloodWater`` or None.

    With only dynamic water (no instantaneous model, no flood water, no ``external``) the ship's
    loads over a step are the exchanged load, a function of time, and the water's rigid blocks:
    the integrator takes its compiled step (``ship.dynamics.StageLoads``); ``compiled=False``
    keeps the Python path, the reference it is tested against."""

    def __init__(self, model, fluids, time_step, state=None, waves=None, external=None,
                 flooding=None, compiled=True):
        self.model = model
        self.fluids = list(fluids)
        self.flooding = flooding
        self.dynamic = [f for f in self.fluids if not f.instantaneous]
        self.instant = [f for f in self.fluids if f.instantaneous]
        self.user_external = external
        self.integrator = ShipIntegrator(model, time_step, state, 0.0, waves,
                                         self._external, self._extra_mass,
                                         self._stage_loads(), compiled)
        self._load_start = np.zeros(3)        # dynamic water at t_n (+ rigid-mass correction)
        self._load_previous = None            # the same at t_n-1, for the predictor
        self._load_end = np.zeros(3)
        self._t_start = 0.0
        self.centre_correction = 0.0          # N, on the ship's sway over the coming step
        state0 = self.integrator.state
        # Every model's water at rest upright has the resting block's centroid.
        self._water_energy_at_rest = sum(FluidModel.energy(fluid, np.zeros(6))
                                         for fluid in self.fluids)
        rest = tank_motion(state0, np.zeros(3))
        for fluid in self.fluids:
            fluid.start(rest)
        if flooding is not None:
            flooding.start(self.integrator.time, state0)
            self._water_energy_at_rest += flooding.energy(np.zeros(6))
        self.acceleration = self._settle_acceleration(state0)
        self._dynamic_at_start(state0, self.acceleration)
        # The centre-of-mass account of the dynamic water (module docstring): D at the start,
        # the departure impulse given so far (N s) and its time integral X (N s2), the defect's
        # low-pass and the correction force (N) over the coming step.
        self._departure_start = self._departure(state0)
        self._departure_force = self._departure_load(state0, self._load_start)
        self._departure_impulse = 0.0
        self._departure_integral = 0.0
        self._defect_filtered = 0.0
        # The largest correction force and departure sway load (N) over the accepted steps:
        # how much weight the correction carried (``centre_correction_share``).
        self._largest_correction = 0.0
        self._largest_departure = 0.0
        # Work of the ship's damping and of the waves since the start (J), by the trapezoid
        # over the accepted steps (second order in the step, as the coupling).
        self.damping_work = 0.0
        self.wave_work = 0.0
        self._powers = self.integrator.powers(self.integrator.time, state0)
        # the ship's hydrostatic potential at calm equilibrium, the zero of its energy
        self._calm_potential = model.potential_energy(0.0, 0.0)

    # ---- loads handed to the ship integrator ---------------------------------------------------
    def _stage_loads(self):
        """The ``StageLoads`` that let the integrator compile its step, or None (class
        docstring): the exchanged load alone, and blocks exactly ``FluidModel.rigid_mass``."""
        if self.instant or self.flooding is not None or self.user_external is not None:
            return None
        if any(type(fluid).rigid_mass is not FluidModel.rigid_mass for fluid in self.dynamic):
            return None
        blocks = np.array([(fluid.tank.mass, *fluid.rest_centroid, fluid.centroidal_inertia)
                           for fluid in self.dynamic], dtype=float).reshape(-1, 4)
        return StageLoads(self._exchanged_load, blocks)

    def _exchanged_load(self, t):
        """The dynamic water's load on the ship at t in the current step (earth axes), the
        centre-of-mass correction included: zero without dynamic water."""
        total = np.zeros(3)
        if self.dynamic:
            total += self._interpolated(t, self._load_start, self._load_end)
            total[SWAY] += self.centre_correction
        return total

    def _interpolated(self, t, start, end):
        span = self.integrator.time_step
        w = min(max((t - self._t_start) / span, 0.0), 1.0)
        return (1.0 - w) * start + w * end

    def _departure(self, state):
        """The dynamic water's first moment beyond its rigid blocks' (kg m) at ``state``."""
        return sum(fluid.departure_moment(state[ROLL]) for fluid in self.dynamic)

    def _departure_load(self, state, load):
        """The sway part (N) of the exchanged dynamic ``load`` beyond the rigid blocks'
        centripetal force at ``state``."""
        return load[SWAY] - sum(fluid.rigid_centripetal_sway(state[ROLL], state[3 + ROLL])
                                for fluid in self.dynamic)

    def _account_centre(self, state):
        """Close the step's centre-of-mass account at the accepted ``state`` and set the next
        step's correction force (module docstring)."""
        dt = self.integrator.time_step
        force = self._departure_load(state, self._load_start)
        impulse = 0.5 * dt * (self._departure_force + force) + dt * self.centre_correction
        self._departure_integral += dt * (self._departure_impulse + 0.5 * impulse)
        self._departure_impulse += impulse
        self._departure_force = force
        defect = self._departure(state) - self._departure_start + self._departure_integral
        previous = self._defect_filtered
        self._defect_filtered += dt / CENTRE_FILTER_TIME * (defect - previous)
        omega = 2.0 * math.pi / CENTRE_SERVO_PERIOD
        self.centre_correction = -(omega ** 2 * self._defect_filtered
                                   + 2.0 * omega * (self._defect_filtered - previous) / dt)
        self._largest_correction = max(self._largest_correction, abs(self.centre_correction))
        self._largest_departure = max(self._largest_departure, abs(force))

    @property
    def centre_correction_share(self):
        """The largest centre-of-mass correction force over the run so far against the largest
        departure sway load the dynamic water exchanged with the ship (0 without dynamic water,
        or before any step): the weight the correction carried (``coupling.dynamics.trust``)."""
        if self._largest_departure <= 0.0:
            return 0.0
        return self._largest_correction / self._largest_departure

    def _external(self, t, state):
        total = self._exchanged_load(t)
        if self.instant:
            motion = tank_motion(state, np.zeros(3))
            for fluid in self.instant:
                total += fluid.static_loads(motion)
        if self.flooding is not None:
            total += self.flooding.static_loads(t, state)
        if self.user_external is not None:
            total += np.asarray(self.user_external(t, state), dtype=float)
        return total

    def _extra_mass(self, t, state):
        extra = np.zeros((3, 3))
        if self.flooding is not None:
            extra += self.flooding.instantaneous_mass(t, state[ROLL])
        for fluid in self.instant:
            extra += fluid.instantaneous_mass(state[ROLL])
        for fluid in self.dynamic:
            extra += fluid.rigid_mass(state[ROLL])
        return extra

    def _dynamic_load(self, state, acceleration):
        """Full loads of the dynamic water at the motion, plus its rigid mass times the
        accelerations it was given (the part the ship solves for implicitly)."""
        motion = tank_motion(state, acceleration)
        total = np.zeros(3)
        for fluid in self.dynamic:
            total += fluid.loads(motion) + fluid.rigid_mass(state[ROLL]) @ acceleration
        return total

    def _accelerations(self, t, state):
        return self.integrator.derivative(t, state)[3:]

    def _settle_acceleration(self, state):
        # At t = 0 the dynamic load depends on the acceleration it produces; a few fixed-point
        # passes converge because the rigid part is already implicit.
        acceleration = np.zeros(3)
        for _ in range(4):
            self._dynamic_at_start(state, acceleration)
            acceleration = self._accelerations(self.integrator.time, state)
        return acceleration

    def _dynamic_at_start(self, state, acceleration):
        load = self._dynamic_load(state, acceleration) if self.dynamic else np.zeros(3)
        self._load_start = self._load_end = load
        self._t_start = self.integrator.time

    # ---- stepping ------------------------------------------------------------------------------
    def step(self):
        """One coupled step; False once the run has ended (``status`` says why)."""
        integrator = self.integrator
        if integrator.status != "running":
            return False
        t0, s0 = integrator.time, integrator.state.copy()
        self._t_start = t0
        flooding = self.flooding
        if flooding is not None and not flooding.advance(t0, integrator.time_step, s0,
                                                         self.acceleration):
            integrator.status = flooding.status
            return False
        if self.dynamic:
            # 1. predictor with the dynamic load extrapolated (held on the first step)
            self._load_end = self._load_start if self._load_previous is None else \
                2.0 * self._load_start - self._load_previous
            if not integrator.step():
                return False
            s_pred = integrator.state.copy()
            try:
                a_pred = self._accelerations(integrator.time, s_pred)
            except ShipLeftHydrostaticRange:
                integrator.status = left_range_status(integrator.time)
                return False
            # 2. water along the predicted motion
            path = MotionPath(t0, tank_motion(s0, self.acceleration), integrator.time,
                              tank_motion(s_pred, a_pred))
            for fluid in self.dynamic:
                fluid.advance(t0, integrator.time, path)
            self._load_end = self._dynamic_load(s_pred, a_pred)
            # 3. corrector from the same start
            integrator.rewind(t0, s0)
        if not integrator.step():
            return False
        try:
            self.acceleration = self._accelerations(integrator.time, integrator.state)
            if self.dynamic:
                # 4. the load at t_n+1 with the corrected motion starts the next step
                self._load_previous = self._load_start
                self._load_start = self._dynamic_load(integrator.state, self.acceleration)
                self._load_end = self._load_start
                self._t_start = integrator.time
                self._account_centre(integrator.state)
                self.acceleration = self._accelerations(integrator.time, integrator.state)
            if flooding is not None:
                # (the loads at t_n+1 already had the committed volumes)
                if not flooding.commit(integrator.time, integrator.state, self.acceleration):
                    integrator.status = flooding.status
                    return False
                if flooding.swe:
                    # its swe1d water's load at t_n+1 with the corrected motion (as step 4)
                    self.acceleration = self._accelerations(integrator.time, integrator.state)
        except ShipLeftHydrostaticRange:
            integrator.status = left_range_status(integrator.time)
            return False
        powers = integrator.powers(integrator.time, integrator.state)
        half_step = 0.5 * integrator.time_step
        self.damping_work += half_step * (self._powers[0] + powers[0])
        self.wave_work += half_step * (self._powers[1] + powers[1])
        self._powers = powers
        return True

    @property
    def status(self):
        return "done" if self.integrator.status == "running" else self.integrator.status

    def fluid_loads(self):
        """Loads of all the water on the ship now (earth axes), accelerations included."""
        state = self.integrator.state
        motion = tank_motion(state, self.acceleration)
        total = sum((fluid.loads(motion) for fluid in self.fluids), np.zeros(3))
        if self.flooding is not None:
            total = total + self.flooding.loads(self.integrator.time, state, self.acceleration)
        return total

    def fluid_volume(self):
        """Water on board (m3): the tanks' and the flood water."""
        total = sum(fluid.volume() for fluid in self.fluids)
        if self.flooding is not None:
            total += self.flooding.volume()
        return total

    def energies(self):
        """Diagnostics (J): the ship's mechanical energy, 1/2 v (M + A) v plus the hydrostatic
        potential and the mooring's spring energy (zero at calm equilibrium); the total with the water's kinetic and potential
        energy (earth frame, zero with the water at rest upright), which only damping, wave work
        and bores can change; the kinetic energy of the water relative to its tanks; the energy
        the ship's damping (linear, quadratic, radiation memory) has taken out since the start;
        and the work the waves have done. The water's own dissipation since the start (bores,
        volume correction, the scheme's) is what closes the budget:
        wave work - damping dissipation - (total - total at the start)."""
        state = self.integrator.state
        model = self.model
        ship = (model.kinetic_energy(state)
                + model.potential_energy(state[1], state[2], state[0])
                - self._calm_potential)
        water = sum(fluid.energy(state) for fluid in self.fluids) - self._water_energy_at_rest
        if self.flooding is not None:
            water += self.flooding.energy(state)
        sloshing = sum(fluid.relative_kinetic_energy() for fluid in self.fluids)
        return ship, ship + water, sloshing, -self.damping_work, self.wave_work


def simulate_coupled(coupled, duration, record_every=1, progress=None, on_record=None,
                     stop=None):
    """Run ``coupled`` for ``duration`` (s), recording every ``record_every`` steps; calls
    ``on_record(time, state, fluid_loads, fluid_volume, energies)`` after each recorded step
    (the archive writer) and ``progress(fraction)`` after every step. ``stop(time, state) ->
    str``, if given, is asked after every step: a non-empty answer ends the run with it as the
    status (e.g. a capsize criterion, ``coupling.survival.capsize``); that step is recorded."""
    n = step_count(coupled.integrator.time_step, duration)
    times, states, loads, volumes, energies = [], [], [], [], []

    def record():
        t = coupled.integrator.time
        state = coupled.integrator.state.copy()
        fluid = coupled.fluid_loads()
        volume = coupled.fluid_volume()
        energy = coupled.energies()
        times.append(t)
        states.append(state)
        loads.append(fluid)
        volumes.append(volume)
        energies.append(energy)
        if on_record is not None:
            on_record(t, state, fluid, volume, energy)

    record()
    for k in range(n):
        running = coupled.step()
        if running and stop is not None:
            reason = stop(coupled.integrator.time, coupled.integrator.state)
            if reason:
                coupled.integrator.status = reason
                running = False
        if running and ((k + 1) % record_every == 0 or k + 1 == n):
            record()
        if progress is not None:
            progress((k + 1) / n)
        if not running:
            if coupled.integrator.steps > 0 and times[-1] < coupled.integrator.time:
                record()
            break
    return CoupledHistory(np.array(times), np.array(states), np.array(loads),
                          np.array(volumes), np.array(energies), coupled.status)
