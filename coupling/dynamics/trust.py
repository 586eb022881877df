"""Whether a run's result can be trusted: the numerical safeguards that carried weight.

Safeguards that can make a run look valid when it is not:

* the volume correction (``sloshing``: after every step the water's volume is restored by a
  uniform level change). What it may hand back depends on the water body's scheme:

  - "glimm" (random choice): it hands back what the sampling and the dry-bed clipping moved.
    ``VOLUME_CORRECTION_LIMIT`` = 5 % of the water volume (net, over the whole run, over the
    Glimm bodies together) is the threshold above which the sampling, not the physics, decides
    the water's motion: the de Kat decays need 0.3 % (4 m) to 4.0 % (1 m, bores on a thin
    layer, 300 s), runs far beyond the shallow-water regime 20 % (1 m RAO point at 10 s) to
    over 1000 % (a 5 cm layer);
  - "conservative" (finite volumes): the scheme conserves volume to rounding, so the correction
    may only hand back what the clipping of depths below the dry depth took: |volume_added +
    clipped_volume| of each such body stays within ``CONSERVATIVE_VOLUME_LIMIT`` = 1e-10 of the
    largest volume it held, or the run is flagged as a regression of the scheme (not of the
    physics: nothing in a valid run makes the correction act beyond the clipping);
* the tank top (lid): it is not modelled, so water deeper than the tank is high (in the
  resolving models, swe1d and swe2d) is physically impossible and the loads are wrong from that
  instant on;
* the centre-of-mass correction (``coupling.dynamics.coupled``): a slow force on the ship's sway
  that holds the centre of mass of ship and dynamic water where the exchanged loads leave it
  (the depth-averaged pressure and Glimm's sampling do not move it exactly as the water does).
  Its weight is its largest force against the largest sway load the dynamic water exchanged
  beyond its rigid block's; above ``CENTRE_CORRECTION_LIMIT`` = 5 % the correction, not the
  water's pressure, shapes the ship's sway (the de Kat decays and a 4 m run in waves take
  0.3-1.5 %);
* steady-state detection: a flooding run's asymptotic height of water on deck is the mean over
  the stationary part of its record (``coupling.survival.outcomes``); when the water has not
  settled there, that number is not the asymptote.

A run that crossed any is still kept, but its status reads "done (unreliable: ...)" (or
"capsized at t = ... (unreliable: ...)") in the summary and the archive (attributes ``status``, ``volume_correction`` as a fraction,
``volume_beyond_clipping``, ``centre_correction``, ``water_bodies`` and ``lid_contact``), RAO rows carry the same
status and are drawn hollow in plots. Every summary names each water body with its model and
scheme and gives its figure (``WaterBody``).
"""
import math
from dataclasses import dataclass, field

import numpy as np

VOLUME_CORRECTION_LIMIT = 0.05
# Rounding of the conservative scheme's volume sums over a long run stays orders below this
# fraction of the water; an excess above it is a bug, not sampling.
CONSERVATIVE_VOLUME_LIMIT = 1e-10
# Largest centre-of-mass correction force against the largest dynamic sway load. The de Kat
# tanks (swe1d, swe2d, decays and waves) measure 0.3-1.5 %; as with the volume correction, a
# safeguard at 5 % of what it corrects is deciding the motion rather than tidying it.
CENTRE_CORRECTION_LIMIT = 0.05
# The models whose water a shallow-water solver carries (and so has a scheme).
SHALLOW_WATER_MODELS = ("swe1d", "swe2d")


@dataclass(frozen=True)
class WaterBody:
    """One body of water of a run as the trust check sees it: ``name`` ("tank 0",
    "compartment vehicle deck"), its ``model`` and, for swe1d and swe2d, ``scheme`` ("glimm" or
    "conservative"; "" for the other models); what its volume correction handed back
    (``handed_back``, m3, net) and what its dry-depth clipping added (``clipped``, m3, net),
    and the largest volume it held (``volume``, m3)."""
    name: str
    model: str
    scheme: str = ""
    handed_back: float = 0.0
    clipped: float = 0.0
    volume: float = 0.0

    @property
    def label(self):
        """"tank 0: swe1d, glimm"; "compartment hold: quasi-static" (no scheme)."""
        return f"{self.name}: {self.model}" + (f", {self.scheme}" if self.scheme else "")

    @property
    def beyond_clipping(self):
        """|handed back + clipped| / the largest volume: what the correction did beyond undoing
        the clipping (0 for a body that never held water and was never corrected)."""
        excess = abs(self.handed_back + self.clipped)
        if self.volume > 0.0:
            return excess / self.volume
        return 0.0 if excess == 0.0 else math.inf

    def figure(self):
        """The body's summary line: its label and the figure its scheme is held to."""
        if self.scheme == "glimm":
            share = 100.0 * self.handed_back / self.volume if self.volume > 0.0 else 0.0
            return f"{self.label}: volume correction {share:+.2f} % of its water"
        if self.scheme == "conservative":
            # The clipping itself is reported, not judged: it takes the water of depths left
            # below the dry depth (a film thinning out on a dry floor), which is physics at the
            # scale of that depth, and the correction returns it to the wet cells.
            clipped = 100.0 * self.clipped / self.volume if self.volume > 0.0 else 0.0
            return (f"{self.label}: volume correction beyond the dry-depth clipping "
                    f"{self.beyond_clipping:.2g} of its largest volume (limit "
                    f"{CONSERVATIVE_VOLUME_LIMIT:g}); the clipping moved {clipped:+.2g} %")
        return self.label


def water_bodies(fluids, graph=None, flood_volumes=None):
    """The ``WaterBody`` of every tank (``fluids``, one fluid model each, in the case's order:
    "tank 0", "tank 1", ...) and of every compartment of the flooding ``graph`` ("compartment
    NAME"). A compartment's water comes and goes, so its volume is taken as the largest it
    held (``flood_volumes``: compartment index -> m3, e.g. over the record, else its current
    one), not the last: a deck that drains at the end would otherwise divide by almost nothing.
    """
    bodies = []
    for index, fluid in enumerate(fluids):
        bodies.append(_body(f"tank {index}", fluid.name, fluid, fluid.tank.volume))
    if graph is not None:
        for k, compartment in enumerate(graph.compartments):
            model = getattr(compartment, "model", "quasi-static")
            last = float(graph.volume[k])
            volume = max(last, (flood_volumes or {}).get(k, last))
            bodies.append(_body(f"compartment {compartment.name}", model,
                                getattr(compartment, "water", None), volume))
    return tuple(bodies)


def _body(name, model, water, volume):
    if model not in SHALLOW_WATER_MODELS or water is None:
        return WaterBody(name, model, volume=float(volume))
    return WaterBody(name, model, water.scheme, float(water.volume_handed_back()),
                     float(water.volume_clipped()), float(volume))


def volume_correction_fraction(bodies):
    """|net volume handed back by the volume corrections| / water volume, over the Glimm bodies
    of ``bodies`` (the rule of ``VOLUME_CORRECTION_LIMIT``; 0 without any)."""
    glimm = [b for b in bodies if b.scheme == "glimm"]
    volume = sum(b.volume for b in glimm)
    return abs(sum(b.handed_back for b in glimm)) / volume if volume > 0.0 else 0.0


def volume_beyond_clipping(bodies):
    """The largest ``WaterBody.beyond_clipping`` of the conservative bodies (0 without any)."""
    return max((b.beyond_clipping for b in bodies if b.scheme == "conservative"), default=0.0)


def centre_correction_of(coupled):
    """``Trust.centre_correction`` of a ``CoupledShip`` run: its ``centre_correction_share``,
    None when it carries no dynamic water (nothing to correct)."""
    return coupled.centre_correction_share if coupled.dynamic else None


@dataclass
class LidWatch:
    """Water reaching the tank top in the resolving models, checked at the instants given:
    the first one (time, where), how many checks saw it and the deepest water against the tank
    height."""
    first_time: float = None
    where: str = ""
    checks: int = 0
    worst: tuple = field(default=(0.0, 0.0))           # (depth m, tank height m)

    def check(self, t, fluids):
        for index, fluid in enumerate(fluids):
            depth = getattr(fluid, "depth", None)
            if depth is None or not hasattr(fluid, "solver"):
                continue
            height = fluid.tank.height
            deepest = float(np.max(depth))
            if deepest < height:
                continue
            self.checks += 1
            if deepest - height > self.worst[0] - self.worst[1]:
                self.worst = (deepest, height)
            if self.first_time is None:
                self.first_time = float(t)
                cell = np.unravel_index(int(np.argmax(depth)), depth.shape)
                solver = fluid.solver
                if depth.ndim == 1:
                    self.where = f"tank {index}, y = {solver.cell_y[cell[0]]:.2f} m"
                else:
                    self.where = (f"tank {index}, x = {solver.cell_x[cell[0]]:.2f} m, "
                                  f"y = {solver.cell_y[cell[1]]:.2f} m")

    def describe(self):
        if self.first_time is None:
            return ""
        return (f"water reached the tank top (not modelled) first at t = {self.first_time:.2f} s "
                f"({self.where}), at {self.checks} record(s); deepest {self.worst[0]:.2f} m in a "
                f"{self.worst[1]:.2f} m tank")


@dataclass(frozen=True)
class Trust:
    volume_correction: float       # fraction of the Glimm bodies' water volume, net, over the run
    lid_contact: str = ""          # "" or LidWatch.describe()
    # "" or why a result that needs a steady state did not reach one (a flooding run's
    # asymptotic water on deck, coupling.survival.outcomes)
    steady_state: str = ""
    bodies: tuple = ()             # WaterBody of every tank and compartment of the run
    # CoupledShip.centre_correction_share: the centre-of-mass correction's largest force over
    # the dynamic water's largest sway load (None: a run without dynamic water in a free ship)
    centre_correction: float = None

    @classmethod
    def of(cls, bodies, lid_contact="", steady_state="", centre_correction=None):
        """The trust of a run whose water bodies are ``bodies`` (``water_bodies``)."""
        return cls(volume_correction_fraction(bodies), lid_contact, steady_state, tuple(bodies),
                   centre_correction)

    @property
    def volume_beyond_clipping(self):
        return volume_beyond_clipping(self.bodies)

    def reasons(self):
        out = []
        if self.volume_correction > VOLUME_CORRECTION_LIMIT:
            out.append(f"the volume correction handed back {100 * self.volume_correction:.1f} % "
                       f"of the water volume (limit {100 * VOLUME_CORRECTION_LIMIT:g} %)")
        for body in self.bodies:
            if body.scheme == "conservative" and \
                    not body.beyond_clipping <= CONSERVATIVE_VOLUME_LIMIT:
                out.append(f"regression of the conservative scheme in {body.name}: its volume "
                           f"correction acted beyond the dry-depth clipping "
                           f"({body.handed_back + body.clipped:+.3g} m3, "
                           f"{body.beyond_clipping:.2g} of its largest volume, limit "
                           f"{CONSERVATIVE_VOLUME_LIMIT:g}), which a volume-conserving scheme "
                           "never needs")
        if self.centre_correction is not None and \
                not self.centre_correction <= CENTRE_CORRECTION_LIMIT:
            out.append(f"the centre-of-mass correction reached "
                       f"{100 * self.centre_correction:.1f} % of the water's largest sway load "
                       f"(limit {100 * CENTRE_CORRECTION_LIMIT:g} %)")
        if self.lid_contact:
            out.append(self.lid_contact)
        if self.steady_state:
            out.append(self.steady_state)
        return out

    def status(self, run_status):
        """The run's status, with "(unreliable: ...)" when a safeguard carried weight: a run
        that ended ("done") or stopped at a capsize ("capsized at ...") keeps the flag, so a
        capsize that leaned on a safeguard says so; a failed or interrupted run's own status
        stands."""
        reasons = self.reasons()
        if not reasons or not run_status.startswith(("done", "capsized")):
            return run_status
        return f"{run_status} (unreliable: {'; '.join(reasons)})"

    def describe_bodies(self):
        """The water bodies with their models and schemes: "tank 0: swe1d, glimm; ..."."""
        return "; ".join(body.label for body in self.bodies)

    def summary_lines(self):
        lines = []
        if self.bodies:
            lines.append("  water bodies:")
            lines += [f"    {body.figure()}" for body in self.bodies]
        # Without bodies (the slosh command's one tank, RAO rows) the fraction is all there is.
        if not self.bodies or any(body.scheme == "glimm" for body in self.bodies):
            lines.append(f"  volume correction: {100 * self.volume_correction:.2f} % of the "
                         f"water volume handed back (limit {100 * VOLUME_CORRECTION_LIMIT:g} %)")
        if self.centre_correction is not None:
            lines.append(f"  centre-of-mass correction: {100 * self.centre_correction:.2f} % of "
                         f"the water's largest sway load (limit "
                         f"{100 * CENTRE_CORRECTION_LIMIT:g} %)")
        lines += [f"  UNRELIABLE: {reason}" for reason in self.reasons()]
        return lines

    def attributes(self, run_status):
        return {"status": self.status(run_status),
                "volume_correction": float(self.volume_correction),
                "volume_beyond_clipping": float(self.volume_beyond_clipping),
                "centre_correction": (float("nan") if self.centre_correction is None
                                      else float(self.centre_correction)),
                "water_bodies": self.describe_bodies() or "none",
                "lid_contact": self.lid_contact or "none",
                "steady_state": self.steady_state or "reached, or not needed"}
