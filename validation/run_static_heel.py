"""A tank held at a steady heel or sway acceleration stays at rest on its hydrostatic surface.

Reference: hydrostatics — at a constant heel the surface is a plane (4 m fill) or, when part of
the floor runs dry, a wedge (1 m fill at 5 deg: wetted width 26.95 m, depth 2.357 m at the low
wall in the 31.76 m de Kat compartment); under a steady sway acceleration a the surface slope is
-a/g. Started there the water must stay at rest for as long as it runs: this reports the largest
spurious velocity and depth change over a long run (the test suite runs 100-200 s of it).
Cost: about 30 s on one core.
Run: python validation/run_static_heel.py [--duration 4000] [--cells 128]
"""
import argparse
import math
import time

import numpy as np

from sloshing import Glimm1D, TankMotion

BREADTH = 31.76
FLOOR_Z = -4.80
G = 9.81


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=4000.0, help="s")
    parser.add_argument("--cells", type=int, default=128)
    args = parser.parse_args()
    cases = [("heel 5 deg, 4 m (plane)", 4.0, TankMotion(roll=math.radians(5.0))),
             ("heel 5 deg, 1 m (wedge)", 1.0, TankMotion(roll=math.radians(5.0))),
             ("heel 10 deg, 0.5 m (wedge)", 0.5, TankMotion(roll=math.radians(10.0))),
             ("sway acc 0.5 m/s2, 1 m", 1.0, TankMotion(sway_acc=0.5)),
             ("heel 5 deg + sway acc 0.5 m/s2, 1 m", 1.0,
              TankMotion(roll=math.radians(5.0), sway_acc=0.5))]
    print(f"{'case':38s} {'wet width m':>11s} {'steps':>8s} {'max |u| m/s':>12s} "
          f"{'max |dh| m':>11s} {'wall s':>7s}")
    for label, fill, motion in cases:
        solver = Glimm1D(args.cells, BREADTH, g=G, floor_z=FLOOR_Z)
        h_eq, u_eq = solver.hydrostatic_state(fill_depth=fill, motion=motion)
        started = time.perf_counter()
        h, u = solver.run(h_eq, u_eq, args.duration, motion)
        wall = time.perf_counter() - started
        print(f"{label:38s} {np.count_nonzero(h_eq) * solver.cell_width:11.2f} "
              f"{solver.steps:8d} {np.max(np.abs(u)):12.2e} {np.max(np.abs(h - h_eq)):11.2e} "
              f"{wall:7.1f}")


if __name__ == "__main__":
    main()
