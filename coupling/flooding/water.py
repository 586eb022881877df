"""The flood water on the ship: the flooding graph advanced with the ship, its loads returned.

Each compartment's water acts on the ship as ``QuasiStaticWater`` acts for a tank: its weight
at the instantaneous centroid (the box clipped by the earth-horizontal plane holding its volume)
and the reaction of its mass carried as a rigid block there, at every Runge-Kutta stage, the
rigid inertia solved implicitly with the ship's (``coupling.dynamics.fluids``). No free-surface GM
correction is applied on top: the shift of the centroid with heel is the free-surface effect
(docs/conventions.md: mass bookkeeping). Shallow-water compartments (swe1d, swe2d) give the
loads of their own solver, exchanged once a step as for a dynamic tank. The momentum of the
water entering or leaving is not applied to the ship.

Coupling step (``coupling.dynamics.coupled.CoupledShip``), from t0 to t1 = t0 + dt:

1. the graph is integrated over the step along the ship's pose predicted from its state and
   accelerations at t0 (second-order Taylor in sway, heave and roll: the flows see the motion
   with an O(dt^3) error, so the volumes stay second order);
2. during the ship's own Runge-Kutta step the water's volumes are interpolated linearly between
   t0 and t1 (so the flooding enters the ship's equations as a smoothly growing mass);
3. after the step the integrated state is committed and the air pockets are found again.

Trim: the ship has no pitch degree of freedom; its trim is taken quasi-statically. After every
step it is set to the trim at which the hydrostatic restoring moment balances the flood water's
longitudinal moment about the centre of flotation,

    trim = g rho sum_k V_k (x_k - x_F) / C55,   C55 = Delta g GM_L  (N m/rad, + bow down),

with x_k the ship-axes x of compartment k's water at the previous trim (a quasi-static box's
water runs towards the low end: the longitudinal free-surface effect; a swe2d deck's depth
field; one swe1d cross-section's mid-length) and C55 and x_F either fixed (the intact hull at
the loaded draft) or, for a hull from offsets, the hull's at the ship's present mean draft
(the loaded draft less the heave): C55 = rho g V(d) (KM_L(d) - KG), x_F = LCF(d), tabulated
over drafts (``trim_stiffness`` a function of the draft; KG the ship's own: the flood water's
height moves C55 by its share of KG / BM_L, a few per cent). So a ship that sinks into a
flared or fuller part of her hull trims as that part's waterplane says. Linear in the moment
(small trims). The trim enters every head (the
openings' heights, the quasi-static planes, the shallow-water surfaces at the openings) and a
swe2d compartment's forcing as a steady pitch; the roll, sway and heave equations see the
water's loads as before. Pitch dynamics (the ship's pitch period is short next to flooding
times) and the trim's effect on the hull's own buoyancy (a prism trimmed about its mid-length
keeps its displacement to first order) are left out.
"""
import math

import numpy as np

from ship.dynamics import HEAVE, ROLL, SWAY

from sloshing import TankMotion

from coupling.dynamics.fluids import (point_energy, rigid_mass_matrix, rigid_static_loads,
                                      ship_to_earth)
from .compartments import is_shallow_water
from .graph import FloodingStopped, Pose


class FloodWater:
    """The flooding graph's water on a ship whose G is the graph's reference point, ``vcg``
    m above the keel, floating at ``draft`` m (the calm equilibrium from which heave counts);
    rho kg/m3 (the graph's). ``trim_stiffness`` (N m/rad, Delta g GM_L; None: the ship stays
    at even keel) and ``flotation_x`` (m, ship-axes x of the centre of flotation) set the
    quasi-static trim (module docstring); or ``trim_stiffness`` a function of the mean draft
    (m) returning both (C55, x_F), and ``flotation_x`` unused."""

    def __init__(self, graph, vcg, draft, trim_stiffness=None, flotation_x=0.0):
        self.graph = graph
        if trim_stiffness is not None and not callable(trim_stiffness) and not (
                math.isfinite(trim_stiffness) and trim_stiffness > 0.0):
            raise ValueError(f"trim_stiffness = {trim_stiffness!r} N m/rad: must be > 0")
        self.trim_stiffness = trim_stiffness
        self.flotation_x = float(flotation_x)
        self.trim = 0.0
        self.draft = float(draft)
        self.offset = vcg - draft        # earth height of G above calm water at zero heave
        self.rho, self.g = graph.rho, graph.g
        self._t0, self._dt = 0.0, 0.0
        self._start = graph.volume.copy()
        self._end = graph.volume.copy()
        self._pending = None
        self.status = ""
        self.swe = list(graph.swe)
        self._swe_start = np.zeros(3)        # shallow-water loads (+ rigid mass x acceleration) at t0
        self._swe_end = np.zeros(3)          # ... at t0 + dt, predicted

    def pose(self, state):
        return Pose(sway=state[SWAY], height=state[HEAVE] + self.offset, roll=state[ROLL],
                    trim=self.trim)

    def _trim_hydrostatics(self, state):
        """(C55 N m/rad, x_F m) at the ship's present mean draft (or fixed)."""
        if callable(self.trim_stiffness):
            return self.trim_stiffness(self.draft - state[HEAVE])
        return self.trim_stiffness, self.flotation_x

    def equilibrium_trim(self, state):
        """The quasi-static trim (rad) of the committed water in the ship's ``state`` (module
        docstring)."""
        if self.trim_stiffness is None:
            return 0.0
        roll = state[ROLL]
        stiffness, flotation_x = self._trim_hydrostatics(state)
        moment = 0.0
        for k, (compartment, volume) in enumerate(zip(self.graph.compartments,
                                                      self.graph.volume)):
            if volume <= 0.0:
                continue
            if k in self.graph.touching:
                x = compartment.centroid_x_of(compartment.state())
            else:
                x = compartment.centroid_x(volume, roll, self.trim)
            moment += self.rho * self.g * volume * (x - flotation_x)
        return moment / stiffness

    def start(self, t, state, acceleration=None):
        self.graph.start(t, self.pose(state))
        # the trim of the water on board at the start (a fixed point: the water's centroid
        # moves with the trim), before the step's first heads are taken
        for _ in range(50):
            trim = self.equilibrium_trim(state)
            converged = abs(trim - self.trim) <= 1e-12 * max(abs(trim), 1e-9)
            self.trim = trim
            if converged:
                break
        self._t0 = t
        self._start = self._end = self.graph.volume.copy()
        self._swe_start = self._swe_end = self._swe_load(
            self.graph.swe_states, self.graph.volume, state,
            np.zeros(3) if acceleration is None else acceleration)

    # ---- the shallow-water compartments: dynamic water, exchanged once a step -------------------
    def _swe_rigid_mass(self, volumes, roll):
        """Mass matrix of the shallow-water compartments' water as blocks at their resting centroids
        (``coupling.dynamics.fluids.FluidModel.rigid_mass`` with the current mass)."""
        total = np.zeros((3, 3))
        for k in self.swe:
            c = self.graph.compartments[k]
            if volumes[k] <= 0.0:
                continue
            mass = self.rho * volumes[k]
            depth = c.depth_upright(volumes[k])
            offset = ship_to_earth(roll, c.water.tank.center_y, c.floor + 0.5 * depth)
            total += rigid_mass_matrix(mass, *offset, mass * (c.breadth ** 2 + depth ** 2) / 12)
        return total

    def _swe_load(self, states, volumes, state, acceleration):
        """Full loads of the shallow water in ``states`` at the motion plus its rigid mass times
        the accelerations it was given (the part the ship solves implicitly), as
        ``coupling.dynamics.coupled.CoupledShip`` treats a dynamic tank."""
        if not self.swe:
            return np.zeros(3)
        acceleration = np.asarray(acceleration, dtype=float)
        motion = TankMotion(roll=state[ROLL], roll_rate=state[3 + ROLL],
                            roll_acc=acceleration[ROLL], sway_acc=acceleration[SWAY],
                            heave_acc=acceleration[HEAVE])
        total = self._swe_rigid_mass(volumes, state[ROLL]) @ acceleration
        for k in self.swe:
            total = total + self.graph.compartments[k].loads_of(states[k], motion)
        return total

    # ---- the step ------------------------------------------------------------------------------
    def advance(self, t0, dt, state, acceleration):
        """Integrate the graph over [t0, t0 + dt] along the Taylor-predicted pose; False (and
        ``status``) if the flooding cannot go on."""
        position, velocity = state[:3], state[3:]
        acceleration = np.asarray(acceleration, dtype=float)

        def pose_at(t):
            tau = t - t0
            s = position + tau * velocity + 0.5 * tau * tau * acceleration
            return Pose(sway=s[SWAY], height=s[HEAVE] + self.offset, roll=s[ROLL],
                        trim=self.trim)

        def motion_at(t):
            tau = t - t0
            return TankMotion(roll=position[ROLL] + tau * velocity[ROLL]
                              + 0.5 * tau * tau * acceleration[ROLL],
                              roll_rate=velocity[ROLL] + tau * acceleration[ROLL],
                              roll_acc=acceleration[ROLL], sway_acc=acceleration[SWAY],
                              heave_acc=acceleration[HEAVE])

        try:
            volume, passed = self.graph.integrate(t0, dt, pose_at,
                                                  motion_at if self.swe else None)
        except FloodingStopped as error:
            self.status = f"failed: the flooding stopped in the step from t = {t0:.3f} s: {error}"
            return False
        self._t0, self._dt = t0, dt
        self._start, self._end = self.graph.volume.copy(), volume
        self._pending = (volume, passed)
        if self.swe:
            # the shallow water's loads at t1 on the predicted motion
            tau = dt
            predicted = np.concatenate([position + tau * velocity
                                        + 0.5 * tau * tau * acceleration,
                                        velocity + tau * acceleration])
            self._swe_end = self._swe_load(self.graph.pending_states, volume, predicted,
                                           acceleration)
        return True

    def commit(self, t, state, acceleration=None):
        """Take the step's integrated state (the ship's step succeeded); False (and
        ``status``) if the flooding cannot go on. ``acceleration``: the ship's at t (for the
        shallow water's loads that start the next step)."""
        volume, passed = self._pending
        self._pending = None
        try:
            self.graph.commit(t, volume, passed, self.pose(state))
        except FloodingStopped as error:
            self.status = f"failed: the flooding stopped at t = {t:.3f} s: {error}"
            return False
        self.trim = self.equilibrium_trim(state)
        self._start = self._end = self.graph.volume.copy()
        self._t0, self._dt = t, 0.0
        if self.swe:
            self._swe_start = self._swe_end = self._swe_load(
                self.graph.swe_states, self.graph.volume, state,
                np.zeros(3) if acceleration is None else acceleration)
        return True

    def _swe_interpolated(self, t):
        if self._dt <= 0.0:
            return self._swe_start
        w = min(max((t - self._t0) / self._dt, 0.0), 1.0)
        return (1.0 - w) * self._swe_start + w * self._swe_end

    def volumes_at(self, t):
        if self._dt <= 0.0:
            return self._start
        w = min(max((t - self._t0) / self._dt, 0.0), 1.0)
        return (1.0 - w) * self._start + w * self._end

    # ---- loads ---------------------------------------------------------------------------------
    def _blocks(self, volumes, roll):
        """(mass kg, earth offset (Y, Z) from G m, centroidal roll inertia kg m2) per
        compartment with water."""
        out = []
        for compartment, volume in zip(self.graph.compartments, volumes):
            if volume <= 0.0 or is_shallow_water(compartment):
                continue
            mass = self.rho * volume
            depth = compartment.depth_upright(volume)
            inertia = mass * (compartment.breadth ** 2 + depth ** 2) / 12.0
            out.append((mass, compartment.centroid(volume, roll, self.trim), inertia))
        return out

    def static_loads(self, t, state):
        """Weight and centripetal reaction of the flood water (earth axes, N, N, N m about G)."""
        total = np.zeros(3)
        for mass, offset, _ in self._blocks(self.volumes_at(t), state[ROLL]):
            total += rigid_static_loads(mass, *offset, state[3 + ROLL], self.g)
        if self.swe:
            total += self._swe_interpolated(t)
        return total

    def instantaneous_mass(self, t, roll):
        total = self._swe_rigid_mass(self.volumes_at(t), roll) if self.swe else np.zeros((3, 3))
        for mass, offset, inertia in self._blocks(self.volumes_at(t), roll):
            total += rigid_mass_matrix(mass, *offset, inertia)
        return total

    def loads(self, t, state, acceleration):
        return (self.static_loads(t, state)
                - self.instantaneous_mass(t, state[ROLL]) @ np.asarray(acceleration))

    def volume(self):
        return float(np.sum(self.graph.volume))

    def energy(self, state):
        """Kinetic and potential energy (J, earth frame, potential zero at Z = 0) of the flood
        water as blocks moving with the ship."""
        total = 0.0
        roll = state[ROLL]
        c, s = math.cos(roll), math.sin(roll)
        for mass, (offset_y, offset_z), inertia in self._blocks(self.graph.volume, roll):
            y, z = offset_y * c + offset_z * s, -offset_y * s + offset_z * c
            total += point_energy(mass, y, z, 0.0, state, self.g) + 0.5 * inertia * state[5] ** 2
        for k in self.swe:
            total += self.graph.compartments[k].water.energy(state)
        return total
