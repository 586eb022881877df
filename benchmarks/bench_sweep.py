"""Speed of sweeps: RAO periods per minute with 1 and 2 workers, the cost of one period against
the number of cells across the tank, and a survival sweep's speed-up on 2 workers.

Run by hand (never from the test suite):

    python benchmarks/bench_sweep.py                      # about 8 minutes
    python benchmarks/bench_sweep.py --quick              # about 3 minutes
    python benchmarks/bench_sweep.py --survival-only --baseline REV

Wall-clock (time.perf_counter). The worker processes are spawned and import the package (numba
kernels from the on-disk cache) inside the timed sweep, as a user's sweep does. The survival
sweeps run each in a fresh process of their own (the package imported before the clock starts,
as the command line has it), so that one worker builds its ship inside the timed sweep as two
do; ``--baseline REV`` times the same sweeps of the package at the git revision REV too
(extracted once into a folder of the system's temporary directory, its numba kernels compiled
there by an untimed run), side by side in the same run.
"""
import argparse
import json
import logging
import os
import platform
import subprocess
import sys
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


# One survival sweep in a fresh process: prints its wall time (s, the run_survival call) and
# the archive's timing attributes as JSON.
SURVIVAL_SWEEP = """
import json, logging, sys, time
from coupling.case import load_case
from coupling.results.archive import read_archive
from coupling.run.survival import run_survival
logging.disable(logging.WARNING)
name, height, seeds, duration, workers, output = sys.argv[1:7]
case = load_case(name)
start = time.perf_counter()
rows = run_survival(case, [float(height)], int(seeds), float(duration), output,
                    workers=int(workers), minimum_exposure=0.0)
wall = time.perf_counter() - start
attributes = read_archive(output)["attributes"]
kept = {k: float(attributes[k]) for k in ("point_time_sum_s", "point_cpu_time_sum_s",
                                        "parallel_efficiency") if k in attributes}
print(json.dumps({"wall": wall, "statuses": [r["status"] for r in rows], **kept}))
"""

REPOSITORY = Path(__file__).resolve().parents[1]


def baseline_tree(revision):
    """A copy of the package at the git ``revision`` (kept in the temporary directory between
    runs, so that its numba kernels compile once)."""
    commit = subprocess.run(["git", "rev-parse", "--short", revision], cwd=REPOSITORY,
                            check=True, capture_output=True, text=True).stdout.strip()
    folder = Path(tempfile.gettempdir()) / f"sloshroll-bench-{commit}"
    if not (folder / "coupling").is_dir():
        folder.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "archive", commit, "sloshing", "ship", "coupling"],
                                 cwd=REPOSITORY, check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True)
    return folder, commit


def survival_sweep(tree, name, height, seeds, duration, workers, folder):
    """One survival sweep of the package in ``tree`` in a fresh process: its result (JSON)."""
    output = Path(folder) / f"survival-{time.monotonic_ns()}.h5"
    environment = dict(os.environ, PYTHONPATH=str(tree))
    done = subprocess.run([sys.executable, "-c", SURVIVAL_SWEEP, name, str(height), str(seeds),
                           str(duration), str(workers), str(output)], cwd=tree,
                          env=environment, check=True, capture_output=True, text=True)
    output.unlink(missing_ok=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def survival_table(args):
    """A survival sweep of 4 realisations (Hs 1.5 m, 4 seeds) of the built-in Ro-Ro on 1 and 2
    workers, best of ``args.repeats``, per tree (the baseline's first)."""
    name, height, seeds = "roro-s2", 1.5, 4
    duration = args.survival_duration
    trees = [(REPOSITORY, "this tree")]
    if args.baseline:
        folder, commit = baseline_tree(args.baseline)
        trees.insert(0, (folder, f"at {commit}"))
    load = os.getloadavg()
    print(f"# survival sweep: {name}, Hs {height:g} m x {seeds} seeds, {duration:g} s each, "
          f"best of {args.repeats}; each sweep in a fresh process")
    best = {}
    with tempfile.TemporaryDirectory() as folder:
        for tree, _ in trees:            # untimed: kernels compiled or loaded, BEM tables kept
            survival_sweep(tree, name, height, 1, 21.0, 1, folder)
        for _ in range(args.repeats):
            for tree, label in trees:
                for workers in (1, 2):
                    result = survival_sweep(tree, name, height, seeds, duration, workers, folder)
                    key = (label, workers)
                    if key not in best or result["wall"] < best[key]["wall"]:
                        best[key] = result
    after = os.getloadavg()
    print(f"# load average (1, 5, 15 min) before {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}, "
          f"after {after[0]:.2f} {after[1]:.2f} {after[2]:.2f} on {os.cpu_count()} cores")
    print(f"{'code':16s} {'workers':>7s} {'wall s':>7s} {'x 1 worker':>10s} {'point s':>8s} "
          f"{'cpu/point':>9s} {'efficiency':>10s}")
    for _, label in trees:
        for workers in (1, 2):
            result = best[(label, workers)]
            ratio = best[(label, 1)]["wall"] / result["wall"]
            points = result.get("point_time_sum_s")
            efficiency = result.get("parallel_efficiency")
            cpu = result.get("point_cpu_time_sum_s")
            share = "-" if cpu is None or not points else f"{100.0 * cpu / points:.0f} %"
            print(f"{label:16s} {workers:7d} {result['wall']:7.1f} {ratio:10.2f} "
                  f"{'-' if points is None else f'{points:.1f}':>8s} {share:>9s} "
                  f"{'-' if efficiency is None else f'{efficiency:.2f}':>10s}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--survival-only", action="store_true",
                        help="only the survival sweep's table")
    parser.add_argument("--baseline", metavar="REV",
                        help="also time the survival sweeps of the package at git revision REV")
    parser.add_argument("--survival-duration", type=float, default=None, metavar="S",
                        help="s per realisation (default 120, 60 with --quick)")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    if args.survival_duration is None:
        args.survival_duration = 60.0 if args.quick else 120.0
    logging.disable(logging.WARNING)
    if args.survival_only:
        survival_table(args)
        return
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
    print()
    survival_table(args)


if __name__ == "__main__":
    main()
