"""Speed of the ship-motion integrator: cost of a fixed RK4 step of the 3-DOF and 1-DOF equations
and the real-time factor of a 600 s de Kat-sized run, calm and in a regular or JONSWAP sea.

Run by hand (never from the test suite):

    python benchmarks/bench_ship.py            # about 20 s
    python benchmarks/bench_ship.py --quick    # about 5 s

Wall-clock (time.perf_counter), single thread, best of several repeats after a warm-up run, so
numba compilation is never timed. Column meanings are in benchmarks/README.md.
"""
import argparse
import math
import platform
import time

import numpy as np

from ship import (FroudeKrylovExcitation, PrismaticHull, RollModel, Sea, ShipModel,
                  ShipState, WaveForcing, builtin_hull, simulate_roll, simulate_ship)
from ship.strip import strip_theory_ship

MASS = 202_600e3
VCG = 10.0


def best_of(repeats, run):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return min(times), result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs, fewer repeats")
    args = parser.parse_args()
    duration = 120.0 if args.quick else 600.0
    repeats = 2 if args.quick else 3
    time_step = 0.05

    hull = PrismaticHull.box(length=261.8, breadth=47.2, depth=26.07)
    model = ShipModel(hull, MASS, VCG, MASS * 17.0 ** 2,
                      added_mass=np.diag([1e8, 2e8, 5e9]), damping=np.diag([2e6, 3e7, 4e9]),
                      roll_quadratic_damping=1e11)
    booklet = ShipModel(hull, MASS, VCG, MASS * 17.0 ** 2, restoring=model.gz_curve,
                        added_mass=model.added_mass, damping=model.damping)
    excitation = FroudeKrylovExcitation(hull, model.draft, VCG)
    regular = WaveForcing(Sea.regular(2.0, 10.0), excitation)
    irregular = WaveForcing(Sea.jonswap(3.0, peak_period=10.0, seed=1, components=200),
                            excitation)
    roll_model = RollModel(MASS * 17.0 ** 2 + 5e9, 4e9, 1e11, MASS, model.gz_curve)
    start = ShipState(roll=math.radians(10.0))
    # The built-in de Kat ship of the cases: the 41-station equivalent hull (buoyancy from every
    # station's clipped section), strip-theory coefficients at 10 s or radiation memory (BEM
    # table solved here once, outside the timing; the convolution is what is timed).
    tanker = builtin_hull("dekat-tanker")
    single = strip_theory_ship(tanker, MASS, VCG, 10.0, 10.0, 0.0122).model
    memory = strip_theory_ship(tanker, MASS, VCG, 10.0, 10.0, 0.0122, radiation="memory").model

    cases = [
        ("3-DOF, exact hull, calm", lambda: simulate_ship(model, time_step, duration, start)),
        ("3-DOF, booklet GZ, calm", lambda: simulate_ship(booklet, time_step, duration, start)),
        ("3-DOF, exact hull, regular", lambda: simulate_ship(model, time_step, duration,
                                                             waves=regular)),
        ("3-DOF, exact hull, JONSWAP 200", lambda: simulate_ship(model, time_step, duration,
                                                                 waves=irregular)),
        ("1-DOF roll, booklet GZ, calm", lambda: simulate_roll(roll_model, math.radians(10.0),
                                                               0.0, time_step, duration)),
        ("3-DOF, 41 stations, single-period", lambda: simulate_ship(single, time_step, duration,
                                                                    start)),
        ("3-DOF, 41 stations, memory", lambda: simulate_ship(memory, time_step, duration,
                                                             start)),
    ]
    print(f"# ship integrator benchmark: {platform.processor() or platform.machine()}, "
          f"python {platform.python_version()}, numpy {np.__version__}")
    print(f"# fixed RK4, dt = {time_step} s, {duration:g} s simulated, best of {repeats}")
    print(f"{'case':34s} {'steps':>7s} {'us/step':>9s} {'steps/s':>9s} {'sim s/wall s':>13s}")
    for name, run in cases:
        run()                                   # warm-up: numba compile, caches
        wall, history = best_of(repeats, run)
        steps = history.time.size - 1
        print(f"{name:34s} {steps:7d} {1e6 * wall / steps:9.1f} {steps / wall:9.0f} "
              f"{duration / wall:13.0f}")


if __name__ == "__main__":
    main()
