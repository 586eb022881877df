"""Speed of the coupled time loop: the built-in de Kat decays with the compiled ship step
against the Python path (the reference), side by side in one run.

Run by hand (never from the test suite):

    python benchmarks/bench_coupled.py            # about 2 min (300 s decays, best of 3)
    python benchmarks/bench_coupled.py --quick    # about 30 s (60 s decays, best of 2)

Each row builds the case's ship and water once (outside the timing: BEM table, memory kernel,
hull tables), then times ``simulate_coupled`` alone (the marginal cost a longer run or another
realisation pays) on fresh copies, best of the repeats (the two paths' interleaved), wall time
(time.perf_counter) on one thread after a warm-up run, so numba compilation is never timed.
Columns: `path` compiled (the ship's RK4 in ``ship._kernels.ship_rk4_step``) or python
(``compiled=False``); `steps` coupled steps of 0.05 s; `us/step` wall microseconds per coupled
step (two ship RK4 steps, one water advance, three load evaluations, one record); `sim s/wall
s` the marginal real-time factor; `x python` the python row's time over the row's; `same bits`
whether the histories (state, loads, volume, energies) are identical to the python path's.
"""
import argparse
import math
import os
import time

import numpy as np

import ship._kernels
import sloshing._kernels
from _report import print_machine, print_table
from coupling.case.parse import load_case, with_overrides
from coupling.dynamics.coupled import CoupledShip, simulate_coupled
from coupling.run.build import fluids_for, moored, prepare
from ship import ShipState

CASES = [("dekat-intact", None), ("dekat-4m", "swe1d"), ("dekat-4m", "swe2d"),
         ("dekat-16m", "oscillator"), ("dekat-4m", "multimodal")]


def _history(case, prepared, model, compiled, duration):
    coupled = CoupledShip(model, fluids_for(prepared), case.decay.time_step_s,
                          ShipState(roll=math.radians(case.decay.roll0_deg)), None,
                          compiled=compiled)
    start = time.perf_counter()
    history = simulate_coupled(coupled, duration)
    return time.perf_counter() - start, history


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="60 s decays, best of 2")
    args = parser.parse_args()
    duration = 60.0 if args.quick else 300.0
    repeats = 2 if args.quick else 3
    print_machine("# coupled decay benchmark", "one thread", [ship._kernels, sloshing._kernels])
    print(f"load    : {os.getloadavg()[0]:.2f} (1-min average at the start)")
    rows = []
    for name, fluid in CASES:
        case = load_case(name)
        if fluid is not None:
            case = with_overrides(case, fluid__model=fluid)
        prepared = prepare(case)
        model = moored(case, prepared.strip.model, in_waves=False)
        _history(case, prepared, model, True, 1.0)          # warm-up: compilation, caches
        _history(case, prepared, model, False, 1.0)
        # the two paths' repeats interleaved, so a change in the machine's load hits both
        runs = {False: [], True: []}
        for _ in range(repeats):
            for compiled in (False, True):
                runs[compiled].append(_history(case, prepared, model, compiled, duration))
        results = {compiled: (min(t for t, _ in r), r[0][1]) for compiled, r in runs.items()}
        python_time = results[False][0]
        reference = results[False][1]
        for compiled in (False, True):
            wall, history = results[compiled]
            steps = history.time.size - 1
            same = all(np.array_equal(getattr(history, f), getattr(reference, f))
                       for f in ("state", "fluid_loads", "fluid_volume", "energies"))
            water = "none" if not prepared.tanks else fluid or case.fluid.model
            rows.append((name, water, "compiled" if compiled else "python", steps,
                         f"{wall / steps * 1e6:.0f}", f"{duration / wall:.0f}",
                         f"{python_time / wall:.2f}", "yes" if same else "NO"))
    print_table(f"Coupled decays, {duration:g} s simulated, best of {repeats} "
                "(simulate_coupled only; the build is outside the timing)",
                ["case", "water", "path", "steps", "us/step", "sim s/wall s", "x python",
                 "same bits"], rows)


if __name__ == "__main__":
    main()
