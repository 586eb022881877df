"""Volume drift of the random-choice method in resonant sloshing, with and without correction.

Reference: the water volume is constant (closed tank). Random choice conserves it only on
average; this run measures how far it wanders over hundreds of first-mode periods of violent,
bore-carrying sloshing: the de Kat (1996) compartment (31.76 m wide, floor 4.8 m below G), 128
cells, rolled 3 deg at its shallow-water first-mode period from a smooth start, fills 1 m and 4 m.
Without the correction the volume drifts; with it (the default) it stays to rounding, and the
volume the correction handed back is reported.
Cost: about 40 s on one core (4 runs of 200 periods).
Run: python validation/run_volume_drift.py [--periods 200] [--cells 128]
"""
import argparse
import math
import time

import numpy as np

from sloshing import Glimm1D, HarmonicRoll

BREADTH = 31.76   # m
FLOOR_Z = -4.80   # m
G = 9.81


def drift(fill, periods, n_cells, correction):
    period = 2.0 * BREADTH / math.sqrt(G * fill)
    solver = Glimm1D(n_cells, BREADTH, g=G, floor_z=FLOOR_Z, volume_correction=correction)
    h, u = solver.hydrostatic_state(fill_depth=fill)
    times = np.linspace(0.0, periods * period, periods + 1)
    started = time.perf_counter()
    history = solver.solve(h, u, times, HarmonicRoll(math.radians(3.0), period,
                                                       ramp_time=2.0 * period))
    wall = time.perf_counter() - started
    relative = history.volume / history.volume[0] - 1.0
    return period, relative, solver, wall, np.max(np.abs(history.velocity))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=int, default=200)
    parser.add_argument("--cells", type=int, default=128)
    args = parser.parse_args()
    every = max(1, args.periods // 10)
    print(f"volume change (% of the initial volume) every {every} periods; 3 deg roll at the "
          f"first-mode period, {args.cells} cells")
    for fill in (1.0, 4.0):
        for correction in (False, True):
            period, relative, solver, wall, vmax = drift(fill, args.periods, args.cells,
                                                         correction)
            label = "corrected" if correction else "raw"
            row = " ".join(f"{100 * x:+7.3f}" for x in relative[::every])
            print(f"fill {fill:.0f} m (T1 {period:5.2f} s) {label:9s}: {row}")
            print(f"    max |dV|/V {100 * np.max(np.abs(relative)):.3g} %, correction handed "
                  f"back {100 * solver.volume_added / (fill * BREADTH):+.3g} % in total, "
                  f"{solver.steps} steps, max |u| {vmax:.2f} m/s, {wall:.1f} s wall")


if __name__ == "__main__":
    main()
