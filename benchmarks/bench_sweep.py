"""Speed of RAO sweeps: periods per minute with 1 and 2 workers, and the cost of one period
against the number of cells across the tank.

Run by hand (never from the test suite):

    python benchmarks/bench_sweep.py            # about 3 minutes
    python benchmarks/bench_sweep.py --quick    # about 1 minute

Wall-clock (time.perf_counter). The worker processes are spawned and import the package (numba
kernels from the on-disk cache) inside the timed sweep, as a user's sweep does.
"""
import argparse
import logging
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from coupling.case import load_case, with_overrides
from coupling.run.rao import SWEEP_VARIABLES, rao_point, rao_point_function
from coupling.run.sweep import run_sweep


def sweep_rate(case, periods, workers, folder):
    output = Path(folder) / f"{case.name}-{case.fluid.model}-{workers}.h5"
    start = time.perf_counter()
    run_sweep(rao_point_function(case, 2.0), periods, output, variables=SWEEP_VARIABLES,
              case=case.to_toml(), fluid_model=case.fluid.model, workers=workers)
    wall = time.perf_counter() - start
    return len(periods) / wall * 60.0, wall


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    logging.disable(logging.WARNING)
    periods = [9.0, 10.0, 11.0, 12.0] if args.quick else list(np.arange(8.0, 12.01, 0.5))
    print(f"# sweep benchmark: {platform.machine()}, {os.cpu_count()} cores, "
          f"{len(periods)} periods, H = 2 m, dt = 0.05 s")
    print(f"{'case':14s} {'model':12s} {'workers':>7s} {'periods/min':>11s} {'wall s':>7s}")
    with tempfile.TemporaryDirectory() as folder:
        for name, model in (("dekat-intact", "frozen"), ("dekat-4m", "swe1d")):
            case = with_overrides(load_case(name), fluid__model=model)
            for workers in (1, 2):
                rate, wall = sweep_rate(case, periods, workers, folder)
                print(f"{name:14s} {model:12s} {workers:7d} {rate:11.1f} {wall:7.1f}")
    print()
    print("# one period (10 s, 4 m fill, swe1d) against cells across the tank, 1 worker")
    print(f"{'cells':>6s} {'wall s':>7s} {'periods run':>11s} {'s per wave period':>17s}")
    base = load_case("dekat-4m")
    for cells in ((32, 64, 128) if args.quick else (32, 64, 128, 256, 512)):
        case = with_overrides(base, fluid__cells=cells)
        start = time.perf_counter()
        row = rao_point(case.to_toml(), 10.0, 2.0)
        wall = time.perf_counter() - start
        print(f"{cells:6d} {wall:7.2f} {row['periods_run']:11.0f} "
              f"{wall / row['periods_run']:17.3f}")


if __name__ == "__main__":
    main()
