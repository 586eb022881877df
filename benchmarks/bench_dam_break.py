"""Dam break: our 1-D solver (Glimm1D, both schemes) against Clawpack's PyClaw, same 1-D problem.

What it measures: the wall time of a 1-D dam break in a closed 2 m channel (depth 1 m for x < 1 m,
0.1 m beyond, water at rest, reflecting walls at both ends, g = 9.81 m/s2, run to t = 1.5 s, so
the bore and the rarefaction have reflected off both walls) by
  - Glimm1D at its default Courant number (exact Riemann solver, volume correction on, as for
    walls by default), one `run` call, with each scheme: "glimm" (random choice) and
    "conservative" (MUSCL-Hancock finite volumes, MC limiter: second order, as PyClaw's row);
  - PyClaw's classic wave-propagation solver with its Fortran kernels: Roe solver with entropy fix
    (riemann.shallow_roe_with_efix_1D), MC limiter, cfl_desired 0.9, cfl_max 1.0, one output
    frame at 1.5 s and no files written; `Controller.run` timed including the solver's setup, on
    a controller built afresh for each repeat.
Table 1 is the 2000-cell case, table 2 the scaling over 500-8000 cells (the 2000-cell rows are the
same measurement). Columns: time steps taken, best wall time, ns per cell*step, Mcell*steps/s,
speed relative to PyClaw (PyClaw's wall time / this row's), volume change of the result relative
to the initial volume, and the L1 difference of the depths of the two solvers at t = 1.5 s
(sum |h_Glimm - h_PyClaw| dx, m^2; a check that both solved the same problem).

Timing: PyClaw single-threaded (OMP_NUM_THREADS = 1; its classic 1-D solver is serial anyway);
Glimm1D twice, with its defaults (one thread) and with parallel=True (each step over all of numba's
threads, bit-identical results; best on an idle machine), time.perf_counter, best of 3 repeats (1
with --quick) after one untimed warm-up run of each solver, so numba compilation is never timed.

Cost: about 2-3 minutes in full (the work grows as cells^2: 8000 cells dominate), under 10 s with
--quick (500-2000 cells, one repeat). Run by hand from the repository root:

    .venv/bin/python benchmarks/bench_dam_break.py            # full
    .venv/bin/python benchmarks/bench_dam_break.py --quick    # reduced sizes, one repeat

PyClaw is optional: without it the script says how to install it and times Glimm1D alone.
"""
import os

# PyClaw single-threaded; must be set before the Fortran/OpenMP runtimes load. Glimm1D's
# parallel=True row uses numba's own threads (NUMBA_NUM_THREADS).
os.environ["OMP_NUM_THREADS"] = "1"

import argparse
import contextlib
import hashlib
import importlib.metadata
import logging
import math
import platform
import sys
import tempfile
import time
from dataclasses import dataclass

import numba
import numpy as np

import sloshing
from _report import cpu_model, print_table
from sloshing import Glimm1D

# ---- the problem ------------------------------------------------------------------------------
LENGTH = 2.0            # m, channel length, walls at x = 0 and x = LENGTH
DAM_X = 1.0             # m, position of the dam
DEPTH_UPSTREAM = 1.0    # m, for x < DAM_X
DEPTH_DOWNSTREAM = 0.1  # m, for x > DAM_X
GRAVITY = 9.81          # m/s2
T_END = 1.5             # s

# ---- the runs ---------------------------------------------------------------------------------
MAIN_CELLS = 2000
SCALING_CELLS = (500, 1000, 2000, 4000, 8000)
QUICK_SCALING_CELLS = (500, 1000, 2000)
REPEATS = 3
QUICK_REPEATS = 1
WARM_UP_CELLS = 100

# ---- PyClaw settings --------------------------------------------------------------------------
PYCLAW_CFL_DESIRED = 0.9
PYCLAW_CFL_MAX = 1.0
# PyClaw's default step limit (10,000) is below the ~27,000 steps of the 8000-cell run.
PYCLAW_MAX_STEPS = 10_000_000

INSTALL_HINT = ("apt-get install -y gfortran && .venv/bin/pip install -e '.[bench]' "
                "(or .venv/bin/pip install clawpack); see benchmarks/README.md")

ALL_THREADS = numba.config.NUMBA_NUM_THREADS
GLIMM = "Glimm1D (defaults, 1 thread)"
GLIMM_THREADS = f"Glimm1D parallel=True ({ALL_THREADS} threads)"
CONSERVATIVE = "Glimm1D scheme=conservative (1 thread)"
PYCLAW = "PyClaw"


@dataclass(frozen=True)
class Result:
    """One solver on one grid: the best wall time of its repeats and the state it ended in."""
    solver: str
    cells: int
    steps: int
    seconds: float
    depth: np.ndarray
    volume_added: float = 0.0   # m^3/m handed back by Glimm1D's volume correction

    @property
    def cell_steps(self):
        return self.cells * self.steps


# ---- initial state ----------------------------------------------------------------------------
def cell_centres(n_cells):
    return (np.arange(n_cells) + 0.5) * (LENGTH / n_cells)


def initial_state(n_cells):
    """Depths and velocities of the dam break (no cell centre lies on the dam for even n)."""
    depth = np.where(cell_centres(n_cells) < DAM_X, DEPTH_UPSTREAM, DEPTH_DOWNSTREAM)
    return depth, np.zeros(n_cells)


def volume(depth):
    """m^3 per m of channel width."""
    return float(np.sum(depth)) * (LENGTH / depth.size)


# ---- Glimm1D ----------------------------------------------------------------------------------
def new_glimm(n_cells, parallel=False, scheme="glimm"):
    """Glimm1D as the benchmark runs it: default Courant number (deliberately not passed); the
    default is one thread, ``parallel`` spreads each step over numba's threads (random choice
    only: the conservative 1-D kernel is serial)."""
    if parallel:
        return Glimm1D(n_cells=n_cells, length=LENGTH, g=GRAVITY, boundary="wall", parallel=True)
    return Glimm1D(n_cells=n_cells, length=LENGTH, g=GRAVITY, boundary="wall", scheme=scheme)


def time_glimm(n_cells, repeats, parallel, scheme="glimm"):
    h0, u0 = initial_state(n_cells)
    best = math.inf
    for _ in range(repeats):
        solver = new_glimm(n_cells, parallel, scheme)
        start = time.perf_counter()
        depth, _ = solver.run(h0, u0, T_END)
        best = min(best, time.perf_counter() - start)
    name = GLIMM_THREADS if parallel else (CONSERVATIVE if scheme == "conservative" else GLIMM)
    return Result(name, n_cells, solver.steps, best, depth, solver.volume_added)


# ---- PyClaw -----------------------------------------------------------------------------------
def import_pyclaw():
    """(pyclaw, riemann) from Clawpack, or None when it is not installed.

    Importing pyclaw opens a log file 'pyclaw.log' in the working directory and logs every output
    frame to stdout: import it from a scratch directory, put a null handler in the place of its
    file handler (Controller finds its console handler by position) and keep its loggers to
    warnings, so a run prints only the tables and leaves no file behind."""
    with tempfile.TemporaryDirectory() as scratch, contextlib.chdir(scratch):
        try:
            from clawpack import pyclaw, riemann
        except ImportError:
            return None
        loggers = [logging.getLogger()] + [logger for logger in
                                           logging.root.manager.loggerDict.values()
                                           if isinstance(logger, logging.Logger)]
        null = logging.NullHandler()
        for logger in loggers:
            for i, handler in enumerate(logger.handlers):
                if isinstance(handler, logging.FileHandler):
                    handler.close()
                    logger.handlers[i] = null
    logging.getLogger("pyclaw").setLevel(logging.WARNING)
    return pyclaw, riemann


def pyclaw_controller(pyclaw, solver, domain, state, t_end):
    """A PyClaw controller for ``solver`` on ``state``: the comparison's Courant numbers, one
    output frame at ``t_end`` kept in memory, no files."""
    solver.cfl_desired = PYCLAW_CFL_DESIRED
    solver.cfl_max = PYCLAW_CFL_MAX
    solver.max_steps = PYCLAW_MAX_STEPS
    claw = pyclaw.Controller()
    claw.solution = pyclaw.Solution(state, domain)
    claw.solver = solver
    claw.tfinal = t_end
    claw.num_output_times = 1
    claw.output_format = None
    claw.keep_copy = True
    return claw


def new_pyclaw_controller(pyclaw, riemann, n_cells):
    eq = riemann.shallow_roe_with_efix_1D_constants
    # Classic solver; kernel_language stays at its default, "Fortran".
    solver = pyclaw.ClawSolver1D(riemann.shallow_roe_with_efix_1D)
    solver.limiters = pyclaw.limiters.tvd.MC
    solver.bc_lower[0] = pyclaw.BC.wall
    solver.bc_upper[0] = pyclaw.BC.wall
    domain = pyclaw.Domain(pyclaw.Dimension(0.0, LENGTH, n_cells, name="x"))
    state = pyclaw.State(domain, eq.num_eqn)
    state.problem_data["grav"] = GRAVITY
    depth, velocity = initial_state(n_cells)
    state.q[eq.depth, :] = depth
    state.q[eq.momentum, :] = depth * velocity
    return pyclaw_controller(pyclaw, solver, domain, state, T_END)


def time_pyclaw(pyclaw, riemann, n_cells, repeats):
    best = math.inf
    for _ in range(repeats):
        claw = new_pyclaw_controller(pyclaw, riemann, n_cells)
        start = time.perf_counter()
        claw.run()
        best = min(best, time.perf_counter() - start)
    final = claw.frames[-1]
    if not math.isclose(final.t, T_END):
        raise RuntimeError(f"PyClaw stopped at t = {final.t} s, not {T_END} s")
    depth_index = riemann.shallow_roe_with_efix_1D_constants.depth
    return Result(PYCLAW, n_cells, claw.solver.status["numsteps"], best,
                  final.q[depth_index].copy())


# ---- measurement and tables -------------------------------------------------------------------
def measure(sizes, repeats, claw_modules):
    """{cells: {solver name: Result}} for every size, both solvers when PyClaw is there."""
    results = {}
    for n in sizes:
        results[n] = {GLIMM: time_glimm(n, repeats, False),
                      GLIMM_THREADS: time_glimm(n, repeats, True),
                      CONSERVATIVE: time_glimm(n, repeats, False, "conservative")}
        if claw_modules:
            results[n][PYCLAW] = time_pyclaw(*claw_modules, n, repeats)
    return results


HEADER = ("solver", "cells", "steps", "wall s", "ns/cell*step", "Mcell*steps/s", "x PyClaw",
          "dV/V0", "L1 dh m2")


def table_rows(results):
    rows = []
    for n, by_solver in results.items():
        reference = by_solver.get(PYCLAW)
        initial_volume = volume(initial_state(n)[0])
        for r in by_solver.values():
            speed = f"{reference.seconds / r.seconds:.2f}" if reference else "-"
            volume_change = (volume(r.depth) - initial_volume) / initial_volume
            if reference and r is not reference:
                l1 = f"{np.sum(np.abs(r.depth - reference.depth)) * (LENGTH / n):.2e}"
            else:
                l1 = "-"
            rows.append((r.solver, n, r.steps, f"{r.seconds:.3f}",
                         f"{1e9 * r.seconds / r.cell_steps:.1f}",
                         f"{r.cell_steps / r.seconds / 1e6:.2f}", speed,
                         f"{volume_change:+.1e}", l1))
    return rows


def table_notes(results):
    glimm = results[MAIN_CELLS][GLIMM]
    initial_volume = volume(initial_state(MAIN_CELLS)[0])
    return (
        "x PyClaw = PyClaw wall time / this row's (above 1: faster than PyClaw).",
        f"dV/V0 = volume change at t = {T_END} s over the initial {initial_volume:.2f} m^3/m; "
        f"L1 dh = sum |h_Glimm - h_PyClaw| dx at t = {T_END} s, m^2.",
        f"Glimm1D (random choice) keeps its volume by its volume correction, which handed back "
        f"{100.0 * glimm.volume_added / initial_volume:+.3f} % of it over the {MAIN_CELLS}-cell "
        "run; the conservative scheme's correction only returns what the dry-depth clipping "
        f"took ({100.0 * results[MAIN_CELLS][CONSERVATIVE].volume_added / initial_volume:+.1e} "
        "%).",
    )


# ---- header -----------------------------------------------------------------------------------
def source_digest():
    """Short hashes of the solver sources, so a table can be matched to the code it timed."""
    folder = os.path.dirname(sloshing.__file__)
    parts = []
    for name in ("_kernels.py", "glimm1d.py"):
        with open(os.path.join(folder, name), "rb") as f:
            parts.append(f"{name} {hashlib.sha1(f.read()).hexdigest()[:10]}")
    return ", ".join(parts)


def print_header(quick, claw_modules):
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    clawpack_version = importlib.metadata.version("clawpack") if claw_modules else "not installed"
    print("sloshroll dam-break benchmark: Glimm1D vs PyClaw" + (" (--quick)" if quick else ""))
    print(f"machine  : {platform.platform()}, cpu {cpu_model()!r}")
    print(f"nproc    : {os.cpu_count()} (usable {usable}); PyClaw single-threaded, Glimm1D on 1 "
          f"and on {ALL_THREADS} numba threads")
    print(f"python   : {platform.python_version()}  numba {numba.__version__}  "
          f"numpy {np.__version__}  clawpack {clawpack_version}")
    print(f"Glimm1D  : default cfl {new_glimm(WARM_UP_CELLS).cfl}; {source_digest()}")
    if claw_modules:
        print(f"PyClaw   : classic, Fortran kernels, shallow_roe_with_efix_1D, MC limiter, "
              f"cfl_desired {PYCLAW_CFL_DESIRED}, cfl_max {PYCLAW_CFL_MAX}")
    else:
        print(f"PyClaw is not installed (clawpack import failed); to install it: {INSTALL_HINT}. "
              "Timing Glimm1D alone.")
    print(f"problem  : {LENGTH} m channel, walls both ends, depth {DEPTH_UPSTREAM} m for "
          f"x < {DAM_X} m and {DEPTH_DOWNSTREAM} m beyond, at rest, g = {GRAVITY}, "
          f"t = 0 -> {T_END} s")
    sys.stdout.flush()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="500-2000 cells and one repeat (under 10 s)")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    # The solver's warnings (volume correction) are not what the benchmark measures.
    logging.getLogger("sloshing").setLevel(logging.ERROR)
    claw_modules = import_pyclaw()
    print_header(args.quick, claw_modules)

    sizes = QUICK_SCALING_CELLS if args.quick else SCALING_CELLS
    repeats = QUICK_REPEATS if args.quick else REPEATS
    measure([WARM_UP_CELLS], 1, claw_modules)     # numba compilation, first touch: untimed

    results = measure([MAIN_CELLS], repeats, claw_modules)
    print_table(f"1. Dam break, {MAIN_CELLS} cells, t = {T_END} s, best of {repeats}", HEADER,
                table_rows(results), list(table_notes(results)))
    results.update(measure([n for n in sizes if n != MAIN_CELLS], repeats, claw_modules))
    scaling = {n: results[n] for n in sorted(results)}
    print_table(f"2. Scaling, best of {repeats} ({MAIN_CELLS}-cell rows: the run of table 1)",
                HEADER, table_rows(scaling))
    print(f"\nnumba threading layer {numba.threading_layer()}; total benchmark time "
          f"{time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
