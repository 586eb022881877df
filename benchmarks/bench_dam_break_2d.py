"""Radial dam break: our 2-D solver (Glimm2D, both schemes) against Clawpack's PyClaw, same problem.

What it measures: the wall time of a radial dam break in a closed 4 m x 4 m box (depth 1 m inside
a radius of 0.5 m about the centre, 0.5 m outside, water at rest, walls all round, g = 9.81
m/s2, run to t = 0.6 s, so the bore has reached the walls and reflected) by
  - Glimm2D at its default Courant number (exact Riemann solver, dimensionally split sweeps,
    volume correction on), one `run` call, serially and with parallel=True, with each scheme:
    "glimm" (random choice) and "conservative" (MUSCL-Hancock finite volumes, MC limiter);
  - PyClaw's classic wave-propagation solver with its Fortran kernels: Roe solver with entropy fix
    (riemann.shallow_roe_with_efix_2D), MC limiter, dimensional splitting (as Glimm2D splits),
    cfl_desired 0.9, cfl_max 1.0, one output frame and no files written; `Controller.run` timed
    including the solver's setup, on a controller built afresh for each repeat.
Columns: grid, time steps, best wall time, ns per cell*step, speed relative to PyClaw (PyClaw's
wall time / this row's), volume change of the result relative to the initial volume, and the
mean |h_Glimm - h_PyClaw| over the cells (m; a check that both solved the same problem).

Table 2, small decks: the cost per cell*step of the two schemes of Glimm2D (one thread) on the
grids of the coupled runs, where a sweep's lines are short or few: 32 x 24 (the Ro-Ro vehicle
deck), 2 x 128 and 8 x 128 (decks uniform or nearly so along the ship), 64 x 64. The problem: a
box of 0.5 m cells, walls, 1 m of water over the quarter x < 0, y < 0 of it (over the half y < 0
on grids 4 or fewer cells long) and 0.5 m elsewhere, at rest, run to 30 s (the bores reflect
many times). Columns: steps, best wall time, ns per cell*step, and conservative / random choice.

Timing: PyClaw single-threaded (OMP_NUM_THREADS = 1); time.perf_counter, best of 3 repeats (1
with --quick) after one untimed warm-up run of each solver, so numba compilation is never timed.

Cost: about two minutes in full (64^2 to 256^2; the work grows as cells^1.5; table 2 some 5 s),
under 15 s with --quick (64^2 and 128^2, one repeat; table 2 with one repeat). Run by hand from
the repository root:

    .venv/bin/python benchmarks/bench_dam_break_2d.py            # full
    .venv/bin/python benchmarks/bench_dam_break_2d.py --quick

PyClaw is optional (install as benchmarks/README.md says): without it the script says so and
times Glimm2D alone.
"""
import os

# PyClaw single-threaded; must be set before the Fortran/OpenMP runtimes load.
os.environ["OMP_NUM_THREADS"] = "1"

import argparse
import logging
import math
import time

import numba
import numpy as np

from _report import print_table, threads
from bench_dam_break import import_pyclaw, pyclaw_controller
from sloshing import Glimm2D
from sloshing.glimm1d import SCHEMES

GRAVITY = 9.81       # m/s2
SIDE = 4.0           # m, the box is SIDE x SIDE, centred on the origin
RADIUS = 0.5         # m
DEPTH_INSIDE = 1.0   # m
DEPTH_OUTSIDE = 0.5  # m
T_END = 0.6          # s
SMALL_DECKS = [(32, 24), (2, 128), (8, 128), (64, 64)]
SMALL_CELL = 0.5     # m
SMALL_T_END = 30.0   # s


def initial_depth(n):
    centres = (np.arange(n) + 0.5) * (SIDE / n) - 0.5 * SIDE
    radius = np.hypot(centres[:, None], centres[None, :])
    return np.where(radius <= RADIUS, DEPTH_INSIDE, DEPTH_OUTSIDE)


def best_run(make_solver, h0, t_end, repeats):
    """(steps, best wall s, final depth) of the Glimm2D runs of ``h0`` at rest to ``t_end``,
    each on a solver built afresh by ``make_solver()``; the first run is the untimed warm-up."""
    zeros = np.zeros_like(h0)
    best = math.inf
    for attempt in range(repeats + 1):
        solver = make_solver()
        start = time.perf_counter()
        h, _, _ = solver.run(h0, zeros, zeros, t_end)
        wall = time.perf_counter() - start
        if attempt:
            best = min(best, wall)
    return solver.steps, best, h


def time_glimm(n, repeats, parallel, scheme="glimm"):
    """(steps, best wall s, final depth) of Glimm2D with ``scheme`` on n x n cells."""
    return best_run(lambda: Glimm2D(n, n, SIDE, SIDE, g=GRAVITY, parallel=parallel,
                                    scheme=scheme), initial_depth(n), T_END, repeats)


def small_deck_depth(nx, ny):
    """Table 2's initial depth (module note)."""
    x = (np.arange(nx) + 0.5 - 0.5 * nx) * SMALL_CELL
    y = (np.arange(ny) + 0.5 - 0.5 * ny) * SMALL_CELL
    deep = (y[None, :] < 0.0) & ((x[:, None] < 0.0) | (nx <= 4))
    return np.where(deep, DEPTH_INSIDE, DEPTH_OUTSIDE)


def time_small_deck(nx, ny, scheme, repeats):
    """(steps, best wall s) of Glimm2D with ``scheme`` on table 2's problem, one thread."""
    steps, best, _ = best_run(lambda: Glimm2D(nx, ny, nx * SMALL_CELL, ny * SMALL_CELL,
                                              g=GRAVITY, scheme=scheme),
                              small_deck_depth(nx, ny), SMALL_T_END, repeats)
    return steps, best


def new_pyclaw_controller(pyclaw, riemann, n):
    eq = riemann.shallow_roe_with_efix_2D_constants
    solver = pyclaw.ClawSolver2D(riemann.shallow_roe_with_efix_2D)
    solver.limiters = pyclaw.limiters.tvd.MC
    solver.dimensional_split = 1
    for side in range(2):
        solver.bc_lower[side] = pyclaw.BC.wall
        solver.bc_upper[side] = pyclaw.BC.wall
    x = pyclaw.Dimension(-0.5 * SIDE, 0.5 * SIDE, n, name="x")
    y = pyclaw.Dimension(-0.5 * SIDE, 0.5 * SIDE, n, name="y")
    domain = pyclaw.Domain([x, y])
    state = pyclaw.State(domain, eq.num_eqn)
    state.problem_data["grav"] = GRAVITY
    state.q[eq.depth] = initial_depth(n)
    state.q[eq.x_momentum] = 0.0
    state.q[eq.y_momentum] = 0.0
    return pyclaw_controller(pyclaw, solver, domain, state, T_END)


def time_pyclaw(pyclaw, riemann, n, repeats):
    """(steps, best wall s, final depth) of PyClaw on n x n cells."""
    best = math.inf
    for attempt in range(repeats + 1):
        claw = new_pyclaw_controller(pyclaw, riemann, n)
        start = time.perf_counter()
        claw.run()
        wall = time.perf_counter() - start
        if attempt:
            best = min(best, wall)
    final = claw.frames[-1]
    if not math.isclose(final.t, T_END):
        raise RuntimeError(f"PyClaw stopped at t = {final.t} s, not {T_END} s")
    depth = final.q[riemann.shallow_roe_with_efix_2D_constants.depth].copy()
    return claw.solver.status["numsteps"], best, depth


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="64^2 and 128^2, one repeat")
    args = parser.parse_args(argv)
    logging.getLogger("sloshing").setLevel(logging.ERROR)   # volume warnings are not timed
    sizes = (64, 128) if args.quick else (64, 128, 256)
    repeats = 1 if args.quick else 3
    claw = import_pyclaw()
    started = time.perf_counter()
    print("sloshroll radial dam-break benchmark: Glimm2D vs PyClaw"
          + (" (--quick)" if args.quick else ""))
    print(f"problem  : {SIDE:g} m x {SIDE:g} m box, walls, depth {DEPTH_INSIDE:g} m within "
          f"{RADIUS:g} m of the centre, {DEPTH_OUTSIDE:g} m outside, at rest, g = {GRAVITY}, "
          f"t = 0 -> {T_END} s")
    if claw is None:
        print("PyClaw  : not installed (pip install -e '.[bench]' with a Fortran compiler, see "
              "benchmarks/README.md); Glimm2D alone")
    rows = []
    for n in sizes:
        initial = float(np.sum(initial_depth(n)))
        reference = None
        results = []
        if claw is not None:
            steps, wall, depth = time_pyclaw(*claw, n, repeats)
            reference = (wall, depth)
            results.append(("PyClaw (classic, split, MC)", steps, wall, depth))
        for scheme in SCHEMES:
            steps, wall, depth = time_glimm(n, repeats, parallel=False, scheme=scheme)
            results.append((f"Glimm2D {scheme}, 1 thread", steps, wall, depth))
            with threads(numba.config.NUMBA_NUM_THREADS):
                steps, wall, depth = time_glimm(n, repeats, parallel=True, scheme=scheme)
            results.append((f"Glimm2D {scheme}, parallel=True "
                            f"({numba.config.NUMBA_NUM_THREADS} threads)", steps, wall, depth))
        for label, steps, wall, depth in results:
            ratio = f"{reference[0] / wall:.2f}" if reference else "-"
            difference = (f"{np.mean(np.abs(depth - reference[1])):.2e}"
                          if reference and not label.startswith("PyClaw") else "-")
            rows.append([label, f"{n} x {n}", steps, f"{wall:.3f}",
                         f"{wall / (steps * n * n) * 1e9:.1f}", ratio,
                         f"{np.sum(depth) / initial - 1.0:+.1e}", difference])
    print_table(f"Radial dam break, best of {repeats}",
                ["solver", "grid", "steps", "wall s", "ns/cell*step", "x PyClaw", "dV/V0",
                 "mean |dh| m"], rows,
                ["x PyClaw = PyClaw wall time / this row's (above 1: faster than PyClaw); a "
                 "Glimm2D step is two sweeps, as is a split PyClaw step.",
                 "dV/V0 = volume change at the end; mean |dh| = mean over the cells of "
                 "|h_Glimm2D - h_PyClaw| at the end (the bores' positions, a cell or two)."])
    small_repeats = 1 if args.quick else 5
    small_rows = []
    for nx, ny in SMALL_DECKS:
        cost = {}
        for scheme in SCHEMES:
            steps, wall = time_small_deck(nx, ny, scheme, small_repeats)
            cost[scheme] = wall / (steps * nx * ny) * 1e9
            small_rows.append([f"Glimm2D {scheme}, 1 thread", f"{nx} x {ny}", steps,
                               f"{wall:.3f}", f"{cost[scheme]:.1f}", ""])
        small_rows[-1][-1] = f"{cost['conservative'] / cost['glimm']:.2f}"
    print_table(f"Small decks, best of {small_repeats}",
                ["solver", "grid", "steps", "wall s", "ns/cell*step", "conservative/glimm"],
                small_rows,
                ["conservative/glimm = the conservative scheme's ns per cell*step over the "
                 "random choice's on the same grid."])
    print(f"\ntotal benchmark time {time.perf_counter() - started:.1f} s")


if __name__ == "__main__":
    main()
