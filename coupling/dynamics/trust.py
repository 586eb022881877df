"""Whether a run's result can be trusted: the numerical safeguards that carried weight.

Two safeguards can make a run look valid when it is not:

* the volume correction (``sloshing``: after every step the water's volume is restored by a
  uniform level change): it hands back what the random-choice sampling and the dry-bed clipping
  moved. ``VOLUME_CORRECTION_LIMIT`` = 5 % of the water volume (net, over the whole run) is the
  threshold above which the sampling, not the physics, decides the water's motion: the de Kat
  decays need 0.3 % (4 m) to 4.0 % (1 m, bores on a thin layer, 300 s), runs far beyond the
  shallow-water regime 20 % (1 m RAO point at 10 s) to over 1000 % (a 5 cm layer);
* the tank top (lid): it is not modelled, so water deeper than the tank is high (in the
  resolving models, swe1d and swe2d) is physically impossible and the loads are wrong from that
  instant on;
* steady-state detection: a flooding run's asymptotic height of water on deck is the mean over
  the stationary part of its record (``coupling.survival.outcomes``); when the water has not
  settled there, that number is not the asymptote.

A run that crossed either is still kept, but its status reads "done (unreliable: ...)" in the
summary and the archive (attributes ``status``, ``volume_correction`` as a fraction and
``lid_contact``), RAO rows carry the same status and are drawn hollow in plots.
"""
from dataclasses import dataclass, field

import numpy as np

VOLUME_CORRECTION_LIMIT = 0.05


def volume_correction_fraction(fluids, flood=None, flood_volumes=None):
    """|net volume handed back by the volume corrections| / water volume, over the tanks
    (and the shallow-water flood compartments of ``flood``, a FloodWater). A flood
    compartment's water comes and goes, so its volume is taken as the largest it held
    (``flood_volumes``: compartment index -> m3, e.g. over the record), not the last: a deck
    that drains at the end would otherwise divide by almost nothing."""
    handed_back, volume = 0.0, 0.0
    for fluid in fluids:
        volume += fluid.tank.volume
        if hasattr(fluid, "volume_handed_back"):
            handed_back += fluid.volume_handed_back()
    if flood is not None:
        for k in flood.graph.swe:
            water = flood.graph.compartments[k].water
            handed_back += water.volume_handed_back()
            last = float(flood.graph.volume[k])
            volume += max(last, (flood_volumes or {}).get(k, last))
    return abs(handed_back) / volume if volume > 0.0 else 0.0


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
    volume_correction: float       # fraction of the water volume, net, over the run
    lid_contact: str = ""          # "" or LidWatch.describe()
    # "" or why a result that needs a steady state did not reach one (a flooding run's
    # asymptotic water on deck, coupling.survival.outcomes)
    steady_state: str = ""

    def reasons(self):
        out = []
        if self.volume_correction > VOLUME_CORRECTION_LIMIT:
            out.append(f"the volume correction handed back {100 * self.volume_correction:.1f} % "
                       f"of the water volume (limit {100 * VOLUME_CORRECTION_LIMIT:g} %)")
        if self.lid_contact:
            out.append(self.lid_contact)
        if self.steady_state:
            out.append(self.steady_state)
        return out

    def status(self, run_status):
        """The run's status, with "(unreliable: ...)" when a safeguard carried weight."""
        reasons = self.reasons()
        if not reasons or run_status != "done":
            return run_status
        return f"done (unreliable: {'; '.join(reasons)})"

    def summary_lines(self):
        lines = [f"  volume correction: {100 * self.volume_correction:.2f} % of the water volume "
                 f"handed back (limit {100 * VOLUME_CORRECTION_LIMIT:g} %)"]
        lines += [f"  UNRELIABLE: {reason}" for reason in self.reasons()]
        return lines

    def attributes(self, run_status):
        return {"status": self.status(run_status),
                "volume_correction": float(self.volume_correction),
                "lid_contact": self.lid_contact or "none",
                "steady_state": self.steady_state or "reached, or not needed"}
