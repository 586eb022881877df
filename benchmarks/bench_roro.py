"""Speed of the damaged Ro-Ro: the real-time factor of one coupled roro-s2 run (the 2-D deck at
its default 32 x 24 grid on each shallow-water scheme - glimm and conservative, the deck's
default -, the quasi-static hold, the ship with radiation memory in a JONSWAP sea), its deck
kernel against Clawpack's PyClaw on a grid of the same size, and the throughput
of the survival sweep with 1 and 2 workers.

Run by hand (never from the test suite), on a quiet machine:

    python benchmarks/bench_roro.py            # about 3 minutes
    python benchmarks/bench_roro.py --quick    # about 1.5 minutes

Wall-clock (time.perf_counter), one numba thread. The run's BEM tables (radiation memory and
excitation) are built before the clock starts (they are kept on disk between runs); worker
processes of the sweep are spawned inside the timed sweep, as a user's sweep does.
"""
import argparse
import logging
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from _report import print_machine, print_table
from bench_dam_break import import_pyclaw
from bench_dam_break_2d import time_glimm, time_pyclaw

import coupling.flooding.graph
import sloshing.glimm2d
from sloshing.glimm1d import SCHEMES
from coupling.case import load_case, with_overrides
from coupling.run.build import excitation_periods, prepare, sea_of
from coupling.run.scenario import run_scenario
from coupling.run.survival import case_at_kg, run_survival

# At the seed's KG (9.86 m) the flooded ship has no upright stability and capsizes within a
# minute of the damage; the timing runs use KG 8.5 m as well (its roll period re-estimated,
# case_at_kg) with a sea realisation (seed 4) in which it survives with water on its deck, so
# the flooded phase is timed over minutes.
KGS = (9.86, 8.5)
SEEDS = {9.86: 1, 8.5: 4}


def timed_run(case):
    """(simulated s, wall s, wall s of the intact part before the damage, status) of one run."""
    prepared = prepare(case)
    prepared.strip.excitation(excitation_periods(sea_of(case)))     # BEM tables: untimed
    marks = {}
    start = time.perf_counter()

    def progress(fraction):
        if "damage" not in marks and fraction * case.run.duration_s >= 20.0:
            marks["damage"] = time.perf_counter() - start

    result = run_scenario(case, progress=progress)
    wall = time.perf_counter() - start
    return float(result.history.time[-1]), wall, marks.get("damage", wall), result.status


def with_water_scheme(case, scheme):
    """The case with every shallow-water compartment (the deck, swe2d) on ``scheme``."""
    return replace(case, compartments=tuple(
        replace(c, scheme=scheme) if c.model in ("swe1d", "swe2d") else c
        for c in case.compartments))


def deck_kernel(repeats):
    """Glimm2D (both schemes) and PyClaw on the circular dam break of bench_dam_break_2d at
    28 x 28 cells (784, the deck's 32 x 24 = 768): (name, steps, wall s, cells x steps per s)."""
    n = 28
    rows = []
    for scheme in SCHEMES:
        steps, wall, _ = time_glimm(n, repeats, parallel=False, scheme=scheme)
        rows.append((f"Glimm2D {scheme} (sloshroll)", steps, wall, n * n * steps / wall))
    claw = import_pyclaw()
    if claw is not None:
        steps, wall, _ = time_pyclaw(*claw, n, repeats)
        rows.append(("PyClaw (Clawpack, Fortran)", steps, wall, n * n * steps / wall))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    logging.disable(logging.WARNING)
    print_machine("# damaged Ro-Ro benchmark (roro-s2)", "1 thread per process",
                  [sloshing.glimm2d, coupling.flooding.graph])
    duration = 240.0 if args.quick else 600.0
    base = load_case("roro-s2")
    rows = []
    # untimed warm-up: numba's cached kernels loaded, first calls made
    timed_run(with_overrides(base, run__duration_s=25.0))
    for scheme in SCHEMES:
        for kg in KGS:
            case = with_overrides(base if kg == base.ship.vcg_m else case_at_kg(base, kg),
                                  run__duration_s=duration, waves__seed=SEEDS[kg])
            simulated, wall, intact, status = timed_run(with_water_scheme(case, scheme))
            flooded = simulated - 20.0
            rows.append((scheme, f"{kg:.2f}", f"{simulated:.1f}", f"{wall:.1f}",
                         f"{simulated / wall:.1f}", f"{20.0 / intact:.1f}",
                         f"{flooded / max(wall - intact, 1e-9):.1f}", status[:38]))
    print_table(f"one coupled run, dt {base.run.time_step_s:g} s, deck 32 x 24 cells, "
                "JONSWAP Hs 2.45 m Tz 6.0 s, seeds " + ", ".join(f"{SEEDS[k]} (KG {k:g} m)"
                                                                for k in KGS),
                ("deck scheme", "KG m", "simulated s", "wall s", "real-time x", "intact x",
                 "flooded x", "status"), rows,
                "real-time x = simulated / wall; intact: the 20 s before the damage; flooded: "
                "after it (deck and hold water, held opening flows in sub-steps)")
    kernel = deck_kernel(3 if args.quick else 5)
    print_table("the deck's 2-D kernel alone, circular dam break on 28 x 28 cells "
                "(bench_dam_break_2d), to t = 0.6 s",
                ("solver", "steps", "wall s", "cells x steps / s"),
                [(name, steps, f"{wall:.4f}", f"{rate:.3g}") for name, steps, wall, rate in
                 kernel],
                None if len(kernel) > 1 else "PyClaw not installed: pip install clawpack")
    realisations = 4
    sweep_duration = 120.0 if args.quick else 300.0
    case = case_at_kg(base, KGS[1])
    sweep_rows = []
    with tempfile.TemporaryDirectory() as folder:
        for workers in (1, 2):
            start = time.perf_counter()
            rows = run_survival(case, [2.45], realisations, sweep_duration,
                                Path(folder) / f"sweep-{workers}.h5", workers=workers,
                                # a measure of speed, not a survival verdict
                                minimum_exposure=0.0)
            wall = time.perf_counter() - start
            simulated = sum(r["capsize_time_s"] if r["capsized"] else sweep_duration
                            for r in rows)
            sweep_rows.append((workers, realisations, f"{sweep_duration:g}", f"{wall:.1f}",
                               f"{realisations / wall * 3600:.0f}",
                               f"{realisations * sweep_duration / wall:.1f}",
                               f"{simulated / wall:.1f}"))
    print_table(f"survival sweep, KG {KGS[1]:g} m, Hs 2.45 m, {realisations} seeds",
                ("workers", "runs", "s each", "wall s", "runs / h", "1-h runs / h",
                 "simulated / wall"), sweep_rows,
                "1-h runs / h: the rate scaled to one-hour realisations, runs x s each / wall (a "
                "capsized run stops early: then it is an upper bound)")


if __name__ == "__main__":
    main()
