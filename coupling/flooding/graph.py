"""The flooding graph: compartments are nodes, openings are edges, the sea is a node.

State: the water volume of every compartment (m3), the volume that has passed through every
opening since the start (m3, + from its first side to its second), and the air of every
compartment as its volume at atmospheric pressure (m3, "normal" volume; Boyle p V = p_atm n).

Heads are taken in the ship's moving frame on one datum, earth heights relative to the graph's
reference point O (G in a coupled run): a compartment's water level from its volume and the
heel (``BoxCompartment.level``), the sea's at an opening the calm water plus the incident wave
elevation at the opening's earth offset Y from O's calm position (from the roll; the sway
left out, as the ship's wave excitation leaves it out) minus the earth height of O (from
heave): ``Pose``. The incident wave is the undisturbed one (no
diffraction, radiation or ship-generated waves; hydrostatic pressure below the local wave
surface).

Integration: one classical Runge-Kutta step (or ``substeps`` of them) per coupling step, along
the ship's pose over the step. The volumes and the passed volumes are integrated with the same
stage flows and weights,

    passed_j += dt sum_s b_s Q_j,s,    volume_k += dt sum_s b_s sum_j S_kj Q_j,s,

(S_kj = +1 if opening j leads into compartment k, -1 if out of it), so every compartment's
volume change equals the sum of its openings' passed volumes to round-off, in calm water and
in waves. The flow law is continuous in the levels (the square root makes it non-Lipschitz at
equal heads, where a fixed step can chatter by about (Cd a sqrt(2 g) dt / A)^2, far below a
millimetre for the built-in cases).

Shallow-water compartments (``SweCompartment``, swe1d; ``DeckCompartment``, swe2d) cannot
take Runge-Kutta sub-stages: their water is a Glimm state advanced in time. The split: every
opening touching one is "held" (explicit). Over each sub-step of length h its flow is evaluated
once, from the state at the sub-step's start (the inside head at a shallow-water side is the
earth height of the water surface over the cells the opening feeds, plus the air's gauge
pressure; at the other side the sea, the quasi-static plane or the other shallow-water
surface), and handed to the solver as a cell source (``sloshing.sources``: the opening's
footprint cells, its flow, and the entering water's velocity, ``SweCompartment.jet``). What the
solver reports as passed per opening (outflow limiting included) is the opening's passed
volume, and the other side receives exactly that: in the sub-step's RK4 of the rest of the
graph the held openings carry the constant rate passed / h. Between two shallow-water spaces
both solvers run with the same flow; if the giver's solver found less water than asked for,
the taker returns the difference by a uniform lowering of its level (``withdraw``), so the two
agree (what could not be returned, never seen, is counted in ``shortfall``). So every
compartment's volume change is still the sum of its openings' passed volumes to round-off, and
every solver's own volume (its correction holds its start + what its sources passed) equals
the graph's to round-off. A shallow-water compartment with no openings is still advanced with
the ship.

The step protocol: ``integrate`` runs from the committed state - the volumes here, every
shallow-water state in its compartment's ``water``, its one owner - and changes neither; the
step's new shallow-water states wait in ``pending_states``. ``commit`` hands them to their
compartments; a step integrated again before its commit (a redo) starts from the same
committed state and replaces them. (The solvers' own counters - the sampling sequence, the
volume bookkeeping - and ``shortfall`` go on with every run, a redo's too.)

Stability limit of the held flows: an explicit step of the square-root law overshoots equal
heads, and chatters about them by about (Cd a sqrt(2 g) h / A)^2 (a the opening's area, A the
plan area of the swe1d compartment, in series with the other side's if that is a compartment).
``swe_substeps`` cuts the coupling step into sub-steps no longer than
h_max = sqrt(tol) A / (Cd a sqrt(2 g)), tol = SWE_CHATTER_TOLERANCE = 1e-5 m: the wall cell
answers a held flow faster than the whole plan area, so the chatter measured is larger than the
estimate (a 2 x 1 m opening into 30 m2 at a 0.2 s coupling step: 0.75 mm after settling, 15 mm
with tol = 1e-3 m).

An opening with an opening time (``Opening.opens_at``, damage during a run) passes nothing and
is no air path before it; a Runge-Kutta stage at or after the time sees it open.

Pressed-up compartments (quasi-static ones; docs/flooding.md, "Pressed-up compartments"): a
compartment at its capacity has no free surface. Its water is incompressible and its walls
rigid, so it is a hydraulic link: its volume stays fixed and the pressure inside is
hydrostatic from an unknown head H (an earth height, P(eta) = rho g (H - eta) at every point of
its openings), the one at which its openings' orifice-law flows sum to zero,

    F_k(H) = sum_j S_kj Q_j(H) = 0,   H >= top (the compartment's highest point).

F_k falls with H, so when F_k(top) > 0 (the heads outside would push water in with the water
inside at atmospheric pressure at the top) the root is unique and lies in [top, the highest
head outside]; it is found by ``brentq``, several pressed-up compartments joined to each other by
projected Gauss-Seidel sweeps. With one opening H is the head outside and nothing flows; with
two, the through-flow of the two orifices in series. The flows are then balanced exactly
(``_balance``: the rounding of the root moved onto the openings to other sides), so the
volume does not drift. When F_k(top) <= 0 the compartment is a free-surface one again, at the
level of its top and atmospheric pressure there, and drains by the orifice law. Which
compartments are candidates is decided at the start of each sub-step (full in ``is_full``);
one that fills within a sub-step overfills it, and what lies above its capacity is returned
through the openings that brought it in, in proportion (``_return_overflow``; a shallow-water
giver gets it back as a uniform rise of its level), so the fill ends on the step, first order
in the time of the event, and every volume stays the sum of its openings' passed volumes.
A shallow-water compartment cannot press up: one that fills stops the run.

Entrapped air is found after every step: an opening is an air path when it is open and its
highest point lies above the water on both its sides (an empty compartment has no water); compartments
joined by air paths form one air space, which vents when it contains an air pipe or an air
path to the sea (the atmosphere). Every other air space is a pocket: its air keeps its normal
volume N, and during the next step its gauge pressure is p = p_atm (N / V_air - 1), V_air the
air volume of its compartments at the stage's water volumes; when spaces merge their air
mixes at one pressure, when a pocket vents it drops to atmospheric pressure.
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ship.constants import GRAVITY, RHO_SEA
from .compartments import is_shallow_water
from .openings import wetted_area

SEA = -1
ATMOSPHERIC_PRESSURE = 101325.0      # Pa
# A compartment holding this fraction of its capacity or more is full (pressed up when the
# heads outside push water in): the rounding of the exactly balanced flows of a pressed-up
# compartment stays far below it over any run.
FULL_TOLERANCE = 1e-12
# Sweeps of the projected Gauss-Seidel over pressed-up compartments joined to each other, and
# the change of head (m) at which they stop.
PRESSED_SWEEPS = 50
PRESSED_HEAD_TOLERANCE = 1e-12
# Chatter (m) of the explicit held flows about equal heads that ``swe_substeps`` allows.
SWE_CHATTER_TOLERANCE = 1e-5


class _Levels(dict):
    """The quasi-static levels of a graph's compartments at ``volume``, each solved when first
    asked for (a stage needs only those its evaluated openings touch)."""

    def __init__(self, compartments, volume, roll, trim):
        super().__init__()
        self._args = (compartments, volume, roll, trim)

    def __missing__(self, k):
        compartments, volume, roll, trim = self._args
        value = self[k] = compartments[k].level(volume[k], roll, trim)
        return value


class FloodingStopped(Exception):
    """The flooding cannot go on as modelled (an air pocket compressed to nothing, a
    shallow-water compartment filled to its ceiling)."""


@dataclass(frozen=True)
class Pose:
    """Where the ship is: sway of O (earth Y, m), earth height of O above the calm water (m),
    roll (rad), trim (rad, + bow down; quasi-static, ``FloodWater``)."""
    sway: float = 0.0
    height: float = 0.0
    roll: float = 0.0
    trim: float = 0.0


class FloodingGraph:
    """Compartments (``BoxCompartment``) and openings (``Opening``, side a may be SEA); ``sea``
    a ``ship.Sea`` (waves) or None (calm); rho kg/m3, g m/s2, p_atm Pa."""

    def __init__(self, compartments, openings, sea=None, rho=RHO_SEA, g=GRAVITY,
                 p_atm=ATMOSPHERIC_PRESSURE, substeps=1):
        self.compartments = list(compartments)
        self.openings = list(openings)
        self.sea = sea
        self.rho, self.g, self.p_atm = rho, g, p_atm
        self.substeps = int(substeps)
        n_c, n_o = len(self.compartments), len(self.openings)
        self.incidence = np.zeros((n_c, n_o))
        for j, opening in enumerate(self.openings):
            if opening.side_a != SEA:
                self.incidence[opening.side_a, j] -= 1.0
            self.incidence[opening.side_b, j] += 1.0
        self.capacity = np.array([c.capacity for c in self.compartments])
        self.volume = np.array([c.initial_volume for c in self.compartments], dtype=float)
        self.passed = np.zeros(n_o)
        self.air = self.capacity - self.volume          # normal volumes, all at p_atm
        self.pockets = []                               # lists of compartment indices
        self.pocket_air = []                            # their normal air volumes
        self.time = 0.0
        self.mean_flow = None        # flows averaged over the last step (m3/s), as integrated
        # Shallow-water compartments and the openings that touch them (held over a sub-step).
        self.swe = [k for k, c in enumerate(self.compartments) if is_shallow_water(c)]
        self.held = np.zeros(n_o, dtype=bool)
        self.touching = {k: [] for k in self.swe}      # compartment -> its openings
        for j, opening in enumerate(self.openings):
            for k in (opening.side_a, opening.side_b):
                if k in self.touching:
                    self.held[j] = True
                    self.touching[k].append(j)
        self.pending_states = None       # a step's new shallow-water states, until ``commit``
        self.chatter_tolerance = SWE_CHATTER_TOLERANCE
        # m3 an opening between two shallow-water spaces could not balance, or a dry
        # shallow-water giver could not take back from a compartment that filled
        self.shortfall = 0.0
        # The compartments full of water at the committed state (pressed up: no free surface),
        # and every change of that as (time s, compartment, full).
        self.full = np.zeros(n_c, dtype=bool)
        self.press_events = []

    @property
    def swe_states(self):
        """The committed state of every shallow-water compartment (index -> state), read from
        the compartments."""
        return {k: self.compartments[k].state() for k in self.swe}

    # ---- heads ---------------------------------------------------------------------------------
    def levels(self, volume, roll, trim=0.0):
        return np.array([c.level(v, roll, trim) for c, v in zip(self.compartments, volume)])

    def sea_level(self, opening, t, pose):
        """Sea level at the opening: earth height relative to O (m). The incident wave is taken
        at the opening's offset from O about O's calm position (the pose's roll, not its sway):
        the same earth position as the ship's wave excitation, which linear theory refers to the
        ship's mean position (docs/flooding.md). Taking the sway here as well would shift the
        wave phase at the openings by k Y while the loads keep Y = 0."""
        elevation = 0.0
        if self.sea is not None:
            elevation = float(self.sea.elevation(opening.earth_y(pose.roll), t))
        return elevation - pose.height

    def pressures(self, volume):
        """Gauge air pressure (Pa) of every compartment at the water ``volume``s: Boyle in the
        pockets, 0 elsewhere."""
        pressure = np.zeros(len(self.compartments))
        for members, normal in zip(self.pockets, self.pocket_air):
            air = float(np.sum(self.capacity[members] - volume[members]))
            if air <= 0.0:
                raise FloodingStopped("an air pocket was compressed to nothing")
            pressure[members] = self.p_atm * (normal / air - 1.0)
        return pressure

    def side_level(self, j, k, levels, roll, states=None, trim=0.0):
        """Water level of compartment k at opening j: the surface over the cells the opening
        feeds for a shallow-water compartment (``states``: its states, the committed ones by
        default), else the plane's ``levels[k]``."""
        if k in self.touching:
            compartment = self.compartments[k]
            state = compartment.state() if states is None else states[k]
            return compartment.opening_level(self.openings[j], state, roll, trim)
        return levels[k]

    def is_full(self, volume):
        """Which compartments are full of water at ``volume`` (to ``FULL_TOLERANCE`` of their
        capacity; never a shallow-water one, which cannot press up)."""
        full = np.asarray(volume) >= self.capacity * (1.0 - FULL_TOLERANCE)
        full[self.swe] = False
        return full

    def flows(self, t, volume, pose, states=None, only=None, given=None, full=None):
        """Flow through every opening (m3/s, + from its first side to its second); ``only`` a
        boolean mask of the openings to evaluate (0 elsewhere). ``given``: the rates (m3/s) of
        the held openings when they are not evaluated here (the RK4 stages of a sub-step),
        which a pressed-up compartment's balance counts as they are; ``full``: the
        compartments that may be pressed up (default ``is_full(volume)``)."""
        levels = _Levels(self.compartments, volume, pose.roll, pose.trim)
        pressure = self.pressures(volume)
        heads, linked = self.pressed_heads(t, volume, pose, states, given, full, levels,
                                           pressure)
        out = np.zeros(len(self.openings))
        for j, opening in enumerate(self.openings):
            if (only is not None and not only[j]) or not opening.is_open(t):
                continue
            out[j] = linked[j] if j in linked else self._flow(j, t, pose, states, levels,
                                                               pressure, heads)
        return out

    def _side(self, j, k, t, pose, states, levels, pressure, heads):
        """(water level m, gauge pressure Pa) of side k at opening j: a pressed-up
        compartment's head with no air pressure, the sea's level, or the water's level and
        its air's pressure."""
        if k == SEA:
            return self.sea_level(self.openings[j], t, pose), 0.0
        if k in heads:
            return heads[k], 0.0
        return self.side_level(j, k, levels, pose.roll, states, pose.trim), pressure[k]

    def _flow(self, j, t, pose, states, levels, pressure, heads):
        """The orifice-law flow through opening j (m3/s, + from its first side to its second)
        between its two sides (``_side``)."""
        opening = self.openings[j]
        level_a, p_a = self._side(j, opening.side_a, t, pose, states, levels, pressure, heads)
        level_b, p_b = self._side(j, opening.side_b, t, pose, states, levels, pressure, heads)
        return opening.flow(pose.roll, level_a, p_a, level_b, p_b, self.rho, self.g,
                            trim=pose.trim)

    def _other_side(self, j, k):
        opening = self.openings[j]
        return opening.side_a if opening.side_b == k else opening.side_b

    def top(self, k, roll, trim=0.0):
        """Earth height (relative to O, m) of compartment k's highest point."""
        compartment = self.compartments[k]
        return compartment.level(compartment.capacity, roll, trim)

    def pressed_heads(self, t, volume, pose, states=None, given=None, full=None, levels=None,
                      pressure=None):
        """(heads, flows) of the pressed-up compartments at ``volume``: compartment -> head H
        (earth height relative to O, m: the water's pressure is rho g (H - eta) at height
        eta), and opening -> its flow (m3/s) for every open opening of one that is evaluated
        (not ``given``, as in ``flows``), balanced so that each pressed-up compartment's
        flows sum to zero. A candidate (``full``, default ``is_full(volume)``) is pressed up
        when its openings' heads would push water into it at atmospheric pressure at its top
        (module docstring)."""
        if full is None:
            full = self.is_full(volume)
        candidates = [int(k) for k in np.flatnonzero(full) if int(k) not in self.touching]
        if not candidates:
            return {}, {}
        if levels is None:
            levels = _Levels(self.compartments, volume, pose.roll, pose.trim)
        if pressure is None:
            pressure = self.pressures(volume)
        fixed, evaluated = {}, {}
        for k in candidates:
            fixed[k], evaluated[k] = 0.0, []
            for j in np.flatnonzero(self.incidence[k]):
                if not self.openings[j].is_open(t):
                    continue
                if given is not None and self.held[j]:
                    fixed[k] += self.incidence[k, j] * given[j]
                else:
                    evaluated[k].append(int(j))
        joined = any(self._other_side(j, k) in fixed for k in candidates for j in evaluated[k])
        context = (t, pose, states, levels, pressure)
        heads = {}
        for _ in range(PRESSED_SWEEPS):
            changed = False
            for k in candidates:
                old = heads.pop(k, None)
                new = self._pressed_head(k, fixed[k], evaluated[k], heads, context)
                if new is not None:
                    heads[k] = new
                changed = changed or (old is None) != (new is None) or (
                    new is not None and abs(new - old) > PRESSED_HEAD_TOLERANCE)
            if not (joined and changed):
                break
        flows = {}
        for k in heads:
            for j in evaluated[k]:
                if j not in flows:
                    flows[j] = self._flow(j, t, pose, states, levels, pressure, heads)
        for k in heads:
            self._balance(k, fixed[k], evaluated[k], heads, flows)
        return heads, flows

    def _pressed_head(self, k, fixed, evaluated, heads, context):
        """The head of candidate k with the others' ``heads`` as they stand (``heads`` is left
        as it was), or None when it is not pressed up (F_k(top) <= 0)."""
        t, pose, states, levels, pressure = context
        top = self.top(k, pose.roll, pose.trim)

        def inflow(head):
            heads[k] = head
            return fixed + sum(self.incidence[k, j] * self._flow(j, t, pose, states, levels,
                                                                 pressure, heads)
                               for j in evaluated)

        try:
            if not inflow(top) > 0.0:
                return None
            # At the highest head outside no point of any opening pushes water in.
            upper = top
            for j in evaluated:
                level, p = self._side(j, self._other_side(j, k), t, pose, states, levels,
                                      pressure, heads)
                upper = max(upper, p / (self.rho * self.g)
                            + max(level, self.openings[j].top(pose.roll, pose.trim)))
            if inflow(upper) > 0.0:
                # Only a held (given) flow pushes water in, which no opening here can pass
                # on: the sub-step's overflow goes back (``_return_overflow``).
                return upper
            return brentq(inflow, top, upper, xtol=1e-14, rtol=4.0 * np.finfo(float).eps,
                          maxiter=200)
        finally:
            heads.pop(k, None)

    def _balance(self, k, fixed, evaluated, heads, flows):
        """Move the rounding of pressed-up compartment k's root onto its openings to sides
        that are not pressed up: its inflows (or outflows) scaled so that its flows sum to zero
        (a lone opening's flow is then exactly zero)."""
        into = {j: self.incidence[k, j] * flows[j] for j in evaluated}
        residual = fixed + sum(into.values())
        free = [j for j in evaluated if self._other_side(j, k) not in heads]
        for sign in (1.0, -1.0):
            # residual > 0: take from the inflows first, then add to the outflows
            sided = [j for j in free if sign * into[j] > 0.0]
            total = sum(sign * into[j] for j in sided)
            if residual * sign <= 0.0 or total <= 0.0:
                continue
            take = min(sign * residual, total)
            for j in sided:
                flows[j] *= (total - take) / total
            residual -= sign * take
        if residual != 0.0:
            for sign in (1.0, -1.0):
                sided = [j for j in free if -sign * into[j] > 0.0]
                total = sum(-sign * into[j] for j in sided)
                if residual * sign <= 0.0 or total <= 0.0:
                    continue
                for j in sided:
                    flows[j] *= (total + sign * residual) / total
                residual = 0.0

    def upstream_level(self, j, t, volume, pose, states, flow):
        """The upstream side's level at opening j for a flow of sign ``flow``."""
        opening = self.openings[j]
        side = opening.side_a if flow > 0.0 else opening.side_b
        if side == SEA:
            return self.sea_level(opening, t, pose)
        return self.side_level(j, side, self.levels(volume, pose.roll, pose.trim), pose.roll,
                               states, pose.trim)

    # ---- the shallow-water compartments ---------------------------------------------------------
    def swe_substeps(self, dt):
        """Sub-steps of a coupling step dt for the held (explicit) flows: none longer than
        h_max = sqrt(tol) A / (Cd a sqrt(2 g)) for any held opening (area a) of a
        shallow-water compartment of plan area A, the step at which the explicit square-root law chatters
        about equal heads by ``chatter_tolerance`` (m)."""
        if not np.any(self.held):
            return 1
        h_max = math.inf
        for k, touching in self.touching.items():
            for j in touching:
                h_max = min(h_max, self._held_step(j, k))
        return max(1, int(math.ceil(dt / h_max * (1.0 - 1e-12))))

    def _held_step(self, j, k):
        """h_max of opening j at the shallow-water compartment k (``swe_substeps``)."""
        opening = self.openings[j]
        area = self.compartments[k].surface_area
        other = opening.side_b if opening.side_a == k else opening.side_a
        if other != SEA:                           # two finite areas in series
            area = 1.0 / (1.0 / area + 1.0 / self.compartments[other].surface_area)
        return (math.sqrt(self.chatter_tolerance) * area
                / (opening.largest_cd * opening.shape.area * math.sqrt(2.0 * self.g)))

    def _jet_speed(self, j, t, volume, pose, states, flow):
        """Mean ideal jet speed |Q| / (Cd x wetted area) of the flow ``flow`` through opening j,
        the wetted area below the upstream level; Cd the one-side coefficient when the
        downstream water is below the opening's lowest point, else the both-sides one (a
        downstream level inside the opening's height counts as wet)."""
        opening = self.openings[j]
        eta0, gradient = opening.height(pose.roll, pose.trim)
        wet = wetted_area(opening.shape, eta0, gradient,
                          self.upstream_level(j, t, volume, pose, states, flow))
        cd = opening.cd
        if opening.situational:
            downstream = self.upstream_level(j, t, volume, pose, states, -flow)
            cd = opening.flow_cd(flow > 0.0, downstream > opening.bottom(pose.roll, pose.trim))
        return abs(flow) / (cd * wet) if wet > 0.0 else 0.0

    def _run_swe(self, t, h, motion, volume, pose, states, full=None):
        """The held flows from the state at t, run through the shallow-water compartments over
        [t, t + h]: returns (new states, the volume passed through every held opening over h,
        m3, + from its first side to its second). ``full``: the pressed-up candidates."""
        flow = self.flows(t, volume, pose, states, only=self.held, full=full)
        new_states = dict(states)
        delivered = {}                     # (opening, compartment) -> m3 into the compartment
        for k in self.swe:
            c = self.compartments[k]
            groups = []
            for j in self.touching[k]:
                into = self.incidence[k, j] * flow[j]                # m3/s into k
                velocity = (0.0, 0.0)
                if into > 0.0:
                    velocity = c.entry_velocity(
                        self.openings[j], self._jet_speed(j, t, volume, pose, states, flow[j]))
                groups.append((self.openings[j], into, velocity))
            new_states[k], passed = c.run(states[k], t, t + h, motion, groups, pose.trim)
            for j, value in zip(self.touching[k], passed):
                delivered[j, k] = value
        passed = np.zeros(len(self.openings))
        for j in np.flatnonzero(self.held):
            opening = self.openings[j]
            a, b = opening.side_a, opening.side_b
            if (j, a) not in delivered:             # the sea or a quasi-static space on a
                passed[j] = delivered[j, b]         # takes what b's solver passed
            elif (j, b) not in delivered:
                passed[j] = -delivered[j, a]
            else:
                # Two shallow-water spaces: the giver's solver may have found less water than
                # the flow asked for (outflow limiting), the taker got all of it; the taker
                # gives the difference back by a uniform lowering of its level.
                giver, taker = (a, b) if delivered[j, b] > 0.0 else (b, a)
                given, got = -delivered[j, giver], delivered[j, taker]
                if got - given > 1e-12 * got:       # limited (not the two sums' rounding)
                    new_states[taker], removed = self.compartments[taker].withdraw(
                        new_states[taker], got - given)
                    self.shortfall += (got - given) - removed
                    got -= removed
                passed[j] = got if taker == b else -got
        return new_states, passed

    # ---- stepping ------------------------------------------------------------------------------
    def integrate(self, t0, dt, pose_at, motion=None):
        """Volumes and passed volumes after ``dt`` from t0 along ``pose_at(t) -> Pose``
        (classical RK4, ``substeps`` steps, or more for swe1d compartments: ``swe_substeps``),
        without changing the state: returns (volume, passed). The swe1d compartments are run
        along ``motion`` (None: at rest, a TankMotion or a callable t -> TankMotion); their new
        states wait in ``pending_states`` for ``commit``."""
        volume, passed = self.volume.copy(), self.passed.copy()
        held = self.held
        free = ~held if np.any(held) else None
        n = max(self.substeps, self.swe_substeps(dt))
        h = dt / n
        states = self.swe_states
        rate = np.zeros(len(self.openings))
        for k in range(n):
            t = t0 + k * h
            # the compartments that may be pressed up over this sub-step
            full = self.is_full(volume)
            if self.swe:
                states, source = self._run_swe(t, h, motion, volume, pose_at(t), states, full)
                rate = source / h
            given = rate if free is not None else None

            def stage(tau, v):
                # the held openings carry their sub-step's rate: only the others are evaluated
                q = self.flows(tau, v, pose_at(tau), states, only=free, given=given, full=full)
                q[held] = rate[held]
                return q

            q1 = stage(t, volume)
            q2 = stage(t + 0.5 * h, volume + 0.5 * h * (self.incidence @ q1))
            q3 = stage(t + 0.5 * h, volume + 0.5 * h * (self.incidence @ q2))
            q4 = stage(t + h, volume + h * (self.incidence @ q3))
            increment = (h / 6.0) * (q1 + 2.0 * q2 + 2.0 * q3 + q4)
            if np.any(held):
                increment[held] = source[held]
            volume, increment, states = self._return_overflow(volume, increment, states)
            passed = passed + increment
        self.pending_states = dict(states)
        return volume, passed

    def _return_overflow(self, start, increment, states):
        """(volumes, increments, shallow-water states) after a sub-step that started at
        ``start`` and passed ``increment`` (m3 per opening): the water a quasi-static
        compartment took beyond its capacity (it filled within the sub-step) is returned
        through the openings that brought water in over it, in proportion to what each
        brought, to the sides it came from (a shallow-water side by a uniform rise of its
        level; what a dry one cannot take back is counted in ``shortfall`` and stays)."""
        increment = increment.copy()
        states = dict(states)
        volume = start + self.incidence @ increment
        # a compartment given water back may overfill in turn: at most one pass each
        for _ in range(len(self.compartments) + 1):
            over = [k for k in range(len(self.compartments))
                    if k not in self.touching and volume[k] > self.capacity[k]]
            if not over:
                break
            for k in over:
                into = self.incidence[k] * increment
                inflow = np.where(into > 0.0, into, 0.0)
                total = float(np.sum(inflow))
                if total <= 0.0:
                    continue
                share = inflow * min((volume[k] - self.capacity[k]) / total, 1.0)
                for j in np.flatnonzero(share):
                    back = float(share[j])
                    other = self._other_side(j, k)
                    if other in self.touching:
                        states[other], removed = self.compartments[other].withdraw(
                            states[other], -back)
                        self.shortfall += back + removed
                        back = -removed
                    increment[j] -= self.incidence[k, j] * back
            volume = start + self.incidence @ increment
        return volume, increment, states

    def commit(self, t, volume, passed, pose):
        """Take the integrated state at time t, note the compartments that pressed up or have
        a free surface again (``press_events``) and find the air pockets for the next step."""
        for k in self.swe:
            if volume[k] >= self.capacity[k] * (1.0 - 1e-9):
                raise FloodingStopped(
                    f"shallow-water compartment {self.compartments[k].name!r} filled to its "
                    "ceiling: a shallow-water compartment cannot press up (a space that "
                    "presses up must be quasi-static)")
        full = self.is_full(volume)
        for k in np.flatnonzero(full != self.full):
            self.press_events.append((float(t), int(k), bool(full[k])))
        self.full = full
        # Air at the new volumes, in the pockets of the step just taken (a full compartment
        # holds none).
        pressure = self.pressures(volume)
        self.air = np.maximum(self.capacity - volume, 0.0) * (1.0 + pressure / self.p_atm)
        if t > self.time:
            self.mean_flow = (passed - self.passed) / (t - self.time)
        self.volume, self.passed, self.time = volume, passed, t
        if self.pending_states is not None:
            for k, state in self.pending_states.items():
                self.compartments[k].set_state(state)
            self.pending_states = None
        self.update_air(t, pose)

    def air_paths(self, t, pose):
        """Openings whose highest point lies above the water on both sides."""
        levels = self.levels(self.volume, pose.roll, pose.trim)
        empty = self.volume <= 0.0
        paths = []
        for j, opening in enumerate(self.openings):
            b = opening.side_b
            level_b = -math.inf if empty[b] else self.side_level(j, b, levels, pose.roll,
                                                                  trim=pose.trim)
            if opening.side_a == SEA:
                level_a = self.sea_level(opening, t, pose)
            else:
                a = opening.side_a
                level_a = -math.inf if empty[a] else self.side_level(j, a, levels, pose.roll,
                                                                      trim=pose.trim)
            paths.append(opening.is_open(t)
                         and opening.top(pose.roll, pose.trim) > max(level_a, level_b))
        return paths

    def update_air(self, t, pose):
        """Group the compartments into air spaces and set the pockets (see the module
        docstring)."""
        n = len(self.compartments)
        atmosphere = n
        parent = list(range(n + 1))

        def root(i):
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        def join(i, j):
            parent[root(i)] = root(j)

        for k, compartment in enumerate(self.compartments):
            if compartment.air_pipe:
                join(k, atmosphere)
        for opening, path in zip(self.openings, self.air_paths(t, pose)):
            if path:
                join(atmosphere if opening.side_a == SEA else opening.side_a, opening.side_b)
        groups = {}
        for k in range(n):
            groups.setdefault(root(k), []).append(k)
        self.pockets, self.pocket_air = [], []
        for key, members in groups.items():
            members = np.array(members)
            if key == root(atmosphere):
                self.air[members] = np.maximum(self.capacity[members] - self.volume[members],
                                               0.0)
                continue
            # A full compartment holds no air: it is no pocket (pressed up, its water's
            # pressure is set by its openings' heads). One that drains with no air path and no
            # pipe gets as air at atmospheric pressure the room its first step's outflow left,
            # a pocket from then on (the model has no vacuum).
            members = members[~self.full[members]]
            if members.size:
                self.pockets.append(members)
                self.pocket_air.append(float(np.sum(self.air[members])))

    def start(self, t, pose):
        self.time = t
        self.full = self.is_full(self.volume)
        self.press_events = []
        for k in self.swe:
            self.compartments[k].start_water(pose.roll)
        self.mean_flow = None
        self.update_air(t, pose)

    def air_pressure(self):
        """Gauge air pressure (Pa) of every compartment now."""
        return self.pressures(self.volume)

    def trapped(self):
        out = np.zeros(len(self.compartments), dtype=bool)
        for members in self.pockets:
            out[members] = True
        return out

    def top_pressure(self, t, pose):
        """Gauge pressure (Pa) of the water at the highest point of every pressed-up
        compartment now, rho g (H - top), set by its openings' heads; 0 for the others."""
        heads, _ = self.pressed_heads(t, self.volume, pose)
        out = np.zeros(len(self.compartments))
        for k, head in heads.items():
            out[k] = self.rho * self.g * (head - self.top(k, pose.roll, pose.trim))
        return out

    def press_summary(self):
        """When each compartment pressed up and had a free surface again, one phrase per
        compartment ("" when none did): "compartment 'db' pressed up at t = 27.600 s, full to
        the end"."""
        parts = []
        for k, compartment in enumerate(self.compartments):
            events = [(t, full) for t, index, full in self.press_events if index == k]
            if not events:
                continue
            phrases = [f"pressed up at t = {t:.3f} s" if full else
                       f"free surface again at t = {t:.3f} s" for t, full in events]
            if self.full[k]:
                phrases.append("full to the end")
            parts.append(f"compartment {compartment.name!r} " + ", ".join(phrases))
        return "; ".join(parts)
