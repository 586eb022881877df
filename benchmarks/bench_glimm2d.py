"""Speed of the 2-D shallow-water solver Glimm2D: the cost per cell against the grid (both
schemes; optionally beside another tree's, and against PyClaw on the radial dam break), scaling
with the grid serial and on numba's threads, where a step goes, and the real-time factor of the
de Kat compartment at the grid the coupled model uses (and of the CLI's coupled decay run,
``sloshroll decay dekat-4m --fluid swe2d``).

Run by hand (never from the test suite), from the repository root:

    python benchmarks/bench_glimm2d.py            # full run, about 12 minutes
    python benchmarks/bench_glimm2d.py --quick    # reduced spans and repeats, about 5 minutes
    python benchmarks/bench_glimm2d.py --only-cost --compare-ref DIR   # tables 0a, 0b; DIR
                                                  # holds another tree's sloshing/ package

All timings are wall-clock (time.perf_counter), best of several repeats after a warm-up call
(numba compilation and first touch of the arrays are never timed). Rows marked parallel run
Glimm2D(parallel=True) on the stated number of numba threads; everything else is on one thread.
The load average is printed with each table: on a shared machine compare rows of one run only.
Column meanings are in benchmarks/README.md.
"""
import argparse
import dataclasses
import importlib.util
import logging
import math
import os
import sys
import time

import numba
import numpy as np
from numba import njit

from _report import best_time, print_machine, print_table, threads
from sloshing import Glimm2D, HarmonicRoll, TankMotion
from sloshing import _kernels as k
from sloshing import _kernels2d as kd

# The solver's warnings (volume correction, fill ratio) are not what a benchmark measures.
logging.getLogger("sloshing").setLevel(logging.ERROR)
logging.getLogger("coupling").setLevel(logging.ERROR)

GRAVITY = 9.81
ALL_THREADS = numba.config.NUMBA_NUM_THREADS

# The de Kat (1996) compartment (validation README, source data): 82.5 m long, 31.76 m wide,
# floor 4.8 m below G; filled 4 m and rolled 3 deg at 10.1 s (near the first cross mode,
# 2b / sqrt(g h) = 10.14 s), the amplitude ramped up over 20 s.
TANK_LENGTH = 82.5
TANK_WIDTH = 31.76
FLOOR_Z = -4.8
FILL = 4.0
ROLL_AMPLITUDE = math.radians(3.0)
ROLL_PERIOD = 10.1
RAMP_TIME = 20.0
SPINUP_TIME = 60.0          # developed sloshing state (tables 1 and 2) at this time
SPINUP_GRID = (64, 32)

GRIDS = [(64, 32), (128, 64), (256, 128), (512, 256)]
# Fallback when coupling has no swe2d grid defaults (FluidCase.cells_x / cells_y).
COUPLING_GRID_FALLBACK = (16, 128)
THETA = 0.3                 # the sampling number of the replayed sweeps (table 2)


def de_kat_motion():
    return HarmonicRoll(ROLL_AMPLITUDE, ROLL_PERIOD, ramp_time=RAMP_TIME)


def de_kat_solver(nx, ny, parallel=False, **options):
    """The de Kat compartment on an nx x ny grid (walls all round)."""
    return Glimm2D(nx, ny, TANK_LENGTH, TANK_WIDTH, g=GRAVITY, floor_z=FLOOR_Z,
                   parallel=parallel, **options)


# --------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------
def load():
    """The 1-minute load average, for the table notes."""
    try:
        return f"{os.getloadavg()[0]:.2f}"
    except OSError:
        return "?"


def coupling_grid():
    """(cells_x, cells_y, where from): the swe2d grid of coupling's FluidCase defaults."""
    try:
        from coupling.case import FluidCase
        defaults = {f.name: f.default for f in dataclasses.fields(FluidCase)}
        return int(defaults["cells_x"]), int(defaults["cells_y"]), \
            "coupling.case.FluidCase defaults"
    except (ImportError, KeyError, TypeError, ValueError):
        return (*COUPLING_GRID_FALLBACK, "coupling has no swe2d grid defaults: assumed")


def developed_state():
    """A sloshing state of the 4 m compartment: the SPINUP_GRID run from rest upright to
    SPINUP_TIME under the forced roll, so the timed runs see bores and waves, not a lake."""
    solver = de_kat_solver(*SPINUP_GRID)
    h, u, v = solver.hydrostatic_state(fill_depth=FILL, motion=TankMotion())
    return solver.run(h, u, v, SPINUP_TIME, motion=de_kat_motion())


def on_grid(state, nx, ny):
    """Nearest-cell transfer of a state (h, u, v) to nx x ny (keeps the bores sharp), rescaled to
    the volume of the coarse state."""
    h, u, v = state
    i = ((np.arange(nx) + 0.5) * h.shape[0] / nx).astype(int)
    j = ((np.arange(ny) + 0.5) * h.shape[1] / ny).astype(int)
    pick = np.ix_(i, j)
    h_new = h[pick] * (h.mean() / h[pick].mean())
    return h_new, u[pick].copy(), v[pick].copy()


def timed_run(nx, ny, state, t_start, span, parallel=False, count=1, **options):
    """One Glimm2D.run over [t_start, t_start + span]: (wall s, steps, final state)."""
    solver = de_kat_solver(nx, ny, parallel=parallel, **options)
    with threads(count):
        t0 = time.perf_counter()
        result = solver.run(*state, t_start + span, motion=de_kat_motion(), t_start=t_start)
        wall = time.perf_counter() - t0
    return wall, solver.steps, result


def span_for(nx, ny, state, target, parallel=False, count=1):
    """A simulated span that takes about ``target`` s of wall time (after a warm-up)."""
    span = 0.05
    timed_run(nx, ny, state, SPINUP_TIME, span, parallel, count)      # compile / warm up
    for _ in range(6):
        wall, _, _ = timed_run(nx, ny, state, SPINUP_TIME, span, parallel, count)
        if 0.5 * target <= wall <= 2.0 * target:
            break
        span *= min(16.0, target / max(wall, 1e-6))
    return span


# --------------------------------------------------------------------------------------------
# 0. Cost per cell against the grid (cache), against an older tree and against PyClaw
# --------------------------------------------------------------------------------------------
def import_reference(directory):
    """The ``sloshing`` package of another tree (``directory``/sloshing, e.g. a checkout of the
    main branch), imported as ``sloshing_ref`` beside this tree's, so both are timed in one
    run. Its kernels compile into ``directory``'s own caches."""
    init = os.path.join(directory, "sloshing", "__init__.py")
    if not os.path.exists(init):
        raise SystemExit(f"--compare-ref {directory}: no sloshing/__init__.py there")
    spec = importlib.util.spec_from_file_location(
        "sloshing_ref", init, submodule_search_locations=[os.path.dirname(init)])
    module = importlib.util.module_from_spec(spec)
    sys.modules["sloshing_ref"] = module
    spec.loader.exec_module(module)
    logging.getLogger("sloshing_ref").setLevel(logging.ERROR)
    return module


def cost_runs(makers, state, t_start, t_end, motion_of, repeats):
    """Best ns per cell*step of each solver maker in ``makers`` (label -> (module, make)), the
    runs taken in turn, repeat by repeat (so that the load of a shared machine falls on all of
    them alike), after one untimed warm-up each: label -> (ns, steps)."""
    best = {label: math.inf for label in makers}
    steps = {}
    for attempt in range(repeats + 1):
        for label, (module, make) in makers.items():
            solver = make()
            t0 = time.perf_counter()
            solver.run(*state, t_end, motion=motion_of(module), t_start=t_start)
            wall = time.perf_counter() - t0
            cells = solver.nx * solver.ny
            if attempt:
                best[label] = min(best[label], wall / (cells * solver.steps) * 1e9)
            steps[label] = solver.steps
    return {label: (best[label], steps[label]) for label in makers}


def bench_cache_scaling(quick, developed, reference):
    """Table 0a: serial ns per cell*step of both schemes on the grids of table 1, and its ratio
    to the smallest grid (the sweeps' records in cache or not); with a reference tree, its rows
    beside, timed in turn in the same run."""
    repeats = 2 if quick else 4
    modules = {"": sys.modules["sloshing"]}
    if reference is not None:
        modules[" (ref)"] = reference
    rows = []
    first = {}
    load_before = load()
    for nx, ny in GRIDS:
        state = on_grid(developed, nx, ny)
        span = (0.5 if quick else 1.5) * 2.0e5 / (nx * ny)      # about the same cell*steps
        makers = {}
        for scheme in ("glimm", "conservative"):
            for tag, module in modules.items():
                makers[scheme + tag] = (module, lambda m=module, s=scheme: m.Glimm2D(
                    nx, ny, TANK_LENGTH, TANK_WIDTH, g=GRAVITY, floor_z=FLOOR_Z, scheme=s))
        costs = cost_runs(makers, state, SPINUP_TIME, SPINUP_TIME + span,
                          lambda m: m.HarmonicRoll(ROLL_AMPLITUDE, ROLL_PERIOD,
                                                   ramp_time=RAMP_TIME), repeats)
        for label, (ns, steps) in costs.items():
            first.setdefault(label, ns)
            this = label.replace(" (ref)", "")
            versus = (f"{costs[label][0] / costs[this][0]:.2f}" if label != this else "-")
            rows.append([f"{nx} x {ny}", label, f"{steps:,}", f"{ns:.1f}",
                         f"{ns / first[label]:.2f}", versus])
    print_table(
        f"0a. Cost per cell against the grid: de Kat {FILL:g} m, developed state, serial "
        f"(best of {repeats})",
        ["grid", "scheme", "steps", "ns/cell*step", f"x {GRIDS[0][0]} x {GRIDS[0][1]}",
         "ref / this"],
        rows,
        [f"x {GRIDS[0][0]} x {GRIDS[0][1]} = the row's ns/cell*step over its scheme's on the "
         "smallest grid (1 = the larger grids' sweeps as cheap per cell);",
         "(ref) rows: the tree given by --compare-ref, timed in turn with this tree's in this "
         "run; ref / this = its ns over this tree's (above 1: this tree is faster).",
         f"Load average {load_before} before, {load()} after ({os.cpu_count()} cores)."])


def bench_pyclaw(quick, reference):
    """Table 0b: the radial dam break of bench_dam_break_2d.py on n x n grids, serial, both
    schemes (and the reference tree's), against PyClaw."""
    import bench_dam_break_2d as dam
    from bench_dam_break import import_pyclaw
    claw = import_pyclaw()
    sizes = (64, 128) if quick else (64, 128, 256)
    repeats = 1 if quick else 3
    modules = {"": sys.modules["sloshing"]}
    if reference is not None:
        modules[" (ref)"] = reference
    rows = []
    first = {}
    load_before = load()
    for n in sizes:
        h0 = dam.initial_depth(n)
        zeros = np.zeros_like(h0)
        makers = {}
        for scheme in ("glimm", "conservative"):
            for tag, module in modules.items():
                makers[scheme + tag] = (module, lambda m=module, s=scheme: m.Glimm2D(
                    n, n, dam.SIDE, dam.SIDE, g=dam.GRAVITY, scheme=s))
        costs = cost_runs(makers, (h0, zeros, zeros), 0.0, dam.T_END, lambda m: None, repeats)
        pyclaw_ns = None
        if claw is not None:
            steps, wall, _ = dam.time_pyclaw(*claw, n, repeats)
            pyclaw_ns = wall / (steps * n * n) * 1e9
            pyclaw_wall = wall
            rows.append([f"{n} x {n}", "PyClaw", f"{steps:,}", f"{wall:.3f}",
                         f"{pyclaw_ns:.1f}", "-", "1.00"])
        for label, (ns, steps) in costs.items():
            first.setdefault(label, ns)
            wall = ns * 1e-9 * steps * n * n
            versus = f"{pyclaw_wall / wall:.2f}" if pyclaw_ns is not None else "-"
            rows.append([f"{n} x {n}", label, f"{steps:,}", f"{wall:.3f}", f"{ns:.1f}",
                         f"{ns / first[label]:.2f}", versus])
    print_table(
        f"0b. Radial dam break (bench_dam_break_2d.py) against PyClaw, serial (best of "
        f"{repeats})",
        ["grid", "solver", "steps", "wall s", "ns/cell*step", f"x {sizes[0]}^2", "x PyClaw"],
        rows,
        ["x PyClaw = PyClaw's wall time / the row's (above 1: faster); PyClaw's classic "
         "solver, Fortran, one thread, as in bench_dam_break_2d.py."
         + ("" if claw is not None else " PyClaw is not installed: no PyClaw rows."),
         f"Load average {load_before} before, {load()} after."])


# --------------------------------------------------------------------------------------------
# 1. Scaling with the grid, serial and parallel
# --------------------------------------------------------------------------------------------
def bench_scaling(quick, developed):
    target = 0.2 if quick else 0.6          # wall seconds per timed run
    repeats = 2 if quick else 5
    modes = [("serial", False, 1), ("parallel", True, 1)]
    if ALL_THREADS > 1:
        modes.append(("parallel", True, ALL_THREADS))
    rows = []
    identical = []
    load_before = load()
    for nx, ny in GRIDS:
        state = on_grid(developed, nx, ny)
        cells = nx * ny
        span = span_for(nx, ny, state, target)
        serial_ns = None
        reference = None
        for label, parallel, count in modes:
            timed_run(nx, ny, state, SPINUP_TIME, min(span, 0.05), parallel, count)  # warm-up
            best = math.inf
            for _ in range(repeats):       # identical work each time (deterministic)
                wall, steps, result = timed_run(nx, ny, state, SPINUP_TIME, span, parallel,
                                                count)
                best = min(best, wall)
            if reference is None:
                reference = result
            else:
                identical.append(all(np.array_equal(a, b) for a, b in zip(result, reference)))
            ns = best / (cells * steps) * 1e9
            if serial_ns is None:
                serial_ns = ns
            efficiency = serial_ns / (count * ns)
            rows.append([f"{nx} x {ny}", f"{cells:,}", label, count, f"{span:.3g}",
                         f"{steps:,}", f"{cells * steps:,}", f"{best:.3f}",
                         f"{cells * steps / best / 1e6:.2f}", f"{ns:.1f}",
                         f"{serial_ns / ns:.2f}", f"{100 * efficiency:.0f} %"])
    layer = numba.threading_layer()
    print_table(
        f"1. Glimm2D scaling: de Kat compartment {TANK_LENGTH:g} x {TANK_WIDTH:g} m, {FILL:g} m "
        f"fill, roll 3 deg at {ROLL_PERIOD:g} s (best of {repeats})",
        ["grid", "cells", "mode", "threads", "sim s", "steps", "cell*steps", "wall s",
         "Mcell*steps/s", "ns/cell*step", "x serial", "efficiency"],
        rows,
        [f"Each run starts at t = {SPINUP_TIME:.0f} s from a developed sloshing state (a "
         f"{SPINUP_GRID[0]} x {SPINUP_GRID[1]} run from rest, nearest-cell transfer) and goes "
         f"on for ~{target:g} s of wall time;",
         "timed = the whole Glimm2D.run call; a cell*step is one cell through both sweeps. "
         "serial = parallel=False; parallel = parallel=True",
         f"on 'threads' numba threads (threading layer {layer}); x serial = serial "
         "ns/cell*step over the row's; efficiency = that / threads.",
         "Parallel results bit-identical to serial: "
         + ("yes" if all(identical) else "NO") + f". Load average {load_before} before, "
         f"{load()} after ({os.cpu_count()} cores)."])


# --------------------------------------------------------------------------------------------
# 2. Where a step goes
# --------------------------------------------------------------------------------------------
# Small compiled loops around the kernels (they only call sloshing._kernels2d / _kernels), so
# that the small grids are timed without the interpreter between calls.
@njit
def _repeat_faces(reps, depth, normal, tangential, level, elevation, solid, rows, spacing,
                  boundary_lo, boundary_hi, scratch):
    fastest = 0.0
    for _ in range(reps):
        fastest, _ = kd._sweep_faces2d(False, depth, normal, tangential, level, elevation, solid,
                                       rows, spacing, boundary_lo, boundary_hi, scratch)
    return fastest


@njit
def _repeat_first_update(reps, use_left, xi, dt_over_d, dry_depth, depth, normal, tangential,
                         solid, scratch, out_depth, out_normal, out_tangential):
    for _ in range(reps):
        kd._sweep_update2d(False, use_left, xi, dt_over_d, dry_depth, depth, normal, tangential,
                           solid, scratch, True, out_depth, out_normal, out_tangential)


@njit
def _repeat_second_update(reps, update, use_left, xi, dt_over_d, dry_depth, depth, normal,
                          tangential, solid, scratch, work_depth, work_normal, work_tangential):
    """The in-place update on a copy of the state (``update`` False: the copy alone)."""
    for _ in range(reps):
        work_depth[:] = depth
        work_normal[:] = normal
        work_tangential[:] = tangential
        if update:
            kd._sweep_update2d(False, use_left, xi, dt_over_d, dry_depth, work_depth,
                               work_normal, work_tangential, solid, scratch, False, work_depth,
                               work_normal, work_tangential)


@njit
def _repeat_volume(reps, correct, depth, normal, work_depth, work_normal, cell_area, target,
                   total_depth, n_wet):
    """correct_volume on a copy of the state (``correct`` False: the copy alone), given the
    depth sum and wet cells as the step gives them."""
    for _ in range(reps):
        work_depth[:] = depth
        work_normal[:] = normal
        if correct:
            k.correct_volume(work_depth, work_normal, cell_area, target, total_depth, n_wet)


def sweep_layout(solver, h, u, v, direction):
    """The state and fields of one sweep's layout (kernels note: x-lines (ny, nx) for the
    x-sweeps, y-lines (nx, ny) for the y-sweeps): depth, normal, tangential velocity, floor
    level, floor elevation, solid, along, across, spacing."""
    fields = (h, u, v, solver.floor_level, solver.floor_elevation, solver._solid_codes)
    if direction == kd.SWEEP2D_X:
        h1, un, ut, level, elevation, solid = (np.ascontiguousarray(a.T) for a in fields)
        return h1, un, ut, level, elevation, solid, solver.cell_x, solver.cell_y, solver.dx
    h1, ut, un, level, elevation, solid = (np.ascontiguousarray(a) for a in fields)
    return h1, un, ut, level, elevation, solid, solver.cell_y, solver.cell_x, solver.dy


def breakdown_grid(nx, ny, state, quick):
    """Table 2 rows for one grid: each phase of a sweep timed alone on the developed state, in ns
    per cell and sweep, and the whole step in situ."""
    repeats = 3 if quick else 7
    solver = de_kat_solver(nx, ny)
    h, u, v = state
    cells = nx * ny
    reps = max(1, round((2e5 if quick else 1e6) / cells))
    roll = de_kat_motion().table(np.array([SPINUP_TIME]))[0]
    motion = TankMotion(roll=roll[1], roll_rate=roll[2], roll_acc=roll[3])
    rows_c = np.zeros((2, kd.N_SWEEP2D_COEFFICIENTS))
    kd.sweep_coefficients2d(solver.forcing_coefficients(motion), rows_c)
    layouts = [sweep_layout(solver, h, u, v, d) for d in (kd.SWEEP2D_X, kd.SWEEP2D_Y)]
    shared = kd._shared_scratch2d(nx, ny, 1, kd.TILE_CHUNKS_2D)
    scratch = [kd._sweep_scratch2d(lay[5], lay[6], lay[7], shared, kd.TILE_CHUNKS_2D)
               for lay in layouts]
    walls = (k.BOUNDARY_WALL, k.BOUNDARY_WALL)
    per = {}
    speeds = []
    fallback = []
    for d, lay in enumerate(layouts):
        depth, un, ut, level, elevation, solid, _, _, spacing = lay

        def faces():
            return _repeat_faces(reps, depth, un, ut, level, elevation, solid, rows_c[d],
                                 spacing, *walls, scratch[d])
        speeds.append(faces())
        per[f"faces {'xy'[d]}"] = best_time(faces, repeats)
        fallback.append(np.count_nonzero(scratch[d][7][k.FACE_FALLBACK, :cells])
                        + np.count_nonzero(scratch[d][8][k.FACE_FALLBACK, :depth.shape[0]]))
    dt = solver.cfl * min(solver.dx / speeds[0], solver.dy / speeds[1])
    for d, lay in enumerate(layouts):
        depth, un, ut, _, _, solid, _, _, spacing = lay
        xi = THETA * spacing / dt
        out = [np.empty(depth.shape[::-1]) for _ in range(3)]
        work = [np.empty_like(depth) for _ in range(3)]

        def first():
            _repeat_first_update(reps, True, xi, dt / spacing, solver.dry_depth, depth, un, ut,
                                 solid, scratch[d], *out)

        def second(update):
            _repeat_second_update(reps, update, True, xi, dt / spacing, solver.dry_depth,
                                  depth, un, ut, solid, scratch[d], *work)
        for fn in (first, lambda: second(True), lambda: second(False)):
            fn()                                            # compile / warm up
        per[f"first {'xy'[d]}"] = best_time(first, repeats)
        per[f"second {'xy'[d]}"] = best_time(lambda: second(True), repeats) \
            - best_time(lambda: second(False), repeats)
    depth = np.ascontiguousarray(h).reshape(cells)
    normal = np.ascontiguousarray(v).reshape(cells)
    work_h, work_u = np.empty(cells), np.empty(cells)
    target = 1.000001 * solver.volume(h)
    sums = (float(depth.sum()), int(np.count_nonzero(depth > 0.0)))

    def volume(correct):
        _repeat_volume(reps, correct, depth, normal, work_h, work_u, solver.cell_area, target,
                       *sums)
    for correct in (True, False):
        volume(correct)                                     # compile / warm up
    per["volume"] = best_time(lambda: volume(True), repeats) \
        - best_time(lambda: volume(False), repeats)
    ns = {key: wall / (reps * cells) * 1e9 for key, wall in per.items()}

    # The whole step in situ: Glimm2D.run over ~0.5 s of wall (both sweeps, forcing, dt, the
    # Courant check of the second sweep, volume correction, the wrapper).
    span = span_for(nx, ny, state, 0.15 if quick else 0.5)
    whole = min(timed_run(nx, ny, state, SPINUP_TIME, span)[0] for _ in range(repeats))
    steps = timed_run(nx, ny, state, SPINUP_TIME, span)[1]
    step_ns = whole / (cells * steps) * 1e9
    # A step: one face pass and one update per direction (the first sweep's update transposed,
    # the second's in place; the directions alternate), one volume correction.
    faces_ns = ns["faces x"] + ns["faces y"]
    update_ns = 0.5 * (ns["first x"] + ns["second y"] + ns["first y"] + ns["second x"])
    rest_ns = step_ns - faces_ns - update_ns - ns["volume"]
    grid = f"{nx} x {ny}"
    faces_total = (nx + 1) * ny + nx * (ny + 1)
    rows = [
        [grid, "face pass, x-sweep (_sweep_faces2d)", f"{ns['faces x']:.1f}", "-"],
        [grid, "face pass, y-sweep", f"{ns['faces y']:.1f}", "-"],
        [grid, "update, first sweep x (copy, transposed)", f"{ns['first x']:.1f}", "-"],
        [grid, "update, first sweep y (copy, transposed)", f"{ns['first y']:.1f}", "-"],
        [grid, "update, second sweep x (in place)", f"{ns['second x']:.1f}", "-"],
        [grid, "update, second sweep y (in place)", f"{ns['second y']:.1f}", "-"],
        [grid, "correct_volume (once per step)", f"{ns['volume']:.1f}", "-"],
        [grid, "step: face passes (x + y)", "-", f"{faces_ns:.1f}"],
        [grid, "step: updates (one first, one second sweep)", "-", f"{update_ns:.1f}"],
        [grid, "step: correct_volume", "-", f"{ns['volume']:.1f}"],
        [grid, "step: rest (forcing, dt, loop, wrapper)", "-", f"{rest_ns:.1f}"],
        [grid, "whole step in situ (Glimm2D.run, serial)", "-", f"{step_ns:.1f}"],
    ]
    note = (f"{grid}: {100 * sum(fallback) / faces_total:.2f} % of the faces of the replayed "
            "sweeps left by _star_faces to the one-at-a-time solver.")
    return rows, note


def bench_breakdown(quick, developed, grids):
    if not hasattr(kd, "_shared_scratch2d"):
        print("\n2. Where a step goes: needs the tiled sweeps of _kernels2d "
              "(_shared_scratch2d); not available in this version.")
        return
    load_before = load()
    rows = []
    notes = []
    for nx, ny in grids:
        grid_rows, note = breakdown_grid(nx, ny, on_grid(developed, nx, ny), quick)
        rows += grid_rows
        notes.append(note)
    repeats = 3 if quick else 7
    print_table(
        f"2. Where a step goes: de Kat {FILL:g} m, developed state, serial (best of {repeats})",
        ["grid", "phase", "ns/cell/sweep", "ns/cell*step"],
        rows,
        ["Phases timed alone on the developed state at t = 60 s (walls, no friction, theta = "
         f"{THETA:g}, dt at Courant {0.5:g}), each repeated in a compiled loop;",
         "the second sweep's update and correct_volume run on a copy of the state, whose cost "
         "is timed alone and subtracted.",
         "A step = the two face passes + one transposed and one in-place update (their mean over "
         "the two orders) + correct_volume;",
         "rest = the in-situ step minus those (motion and forcing coefficients, dt and the "
         "second sweep's Courant check, the Python wrapper);",
         "isolated phases may overlap less well than in the real loop, so rest can be "
         "negative."] + notes + [f"Load average {load_before} before, {load()} after."])


# --------------------------------------------------------------------------------------------
# 3. Real-time factor
# --------------------------------------------------------------------------------------------
def bench_realtime(quick):
    repeats = 2 if quick else 5
    duration = 120.0 if quick else 600.0
    nx, ny, source = coupling_grid()
    motion = de_kat_motion()
    probe = de_kat_solver(nx, ny)
    h0, u0, v0 = probe.hydrostatic_state(fill_depth=FILL, motion=TankMotion())
    rows = []
    load_before = load()
    modes = [("serial", False, 1)] + ([("parallel", True, ALL_THREADS)] if ALL_THREADS > 1
                                       else [])
    for label, parallel, count in modes:
        with threads(count):
            de_kat_solver(nx, ny, parallel=parallel).run(h0, u0, v0, 1.0, motion=motion)
            best = math.inf
            for _ in range(repeats):
                solver = de_kat_solver(nx, ny, parallel=parallel)
                t0 = time.perf_counter()
                solver.run(h0, u0, v0, duration, motion=motion)
                best = min(best, time.perf_counter() - t0)
        steps = solver.steps
        rows.append([f"{nx} x {ny}", label, count, "one call", f"{duration:.0f}", f"{steps:,}",
                     f"{duration / steps * 1e3:.2f}", f"{best:.3f}", f"{duration / best:,.0f}",
                     f"{best / (nx * ny * steps) * 1e9:.1f}"])
    # The same span in calls of the coupled model's time step (DecayCase.time_step_s).
    call_dt = 0.05
    n_calls = int(round(duration / call_dt))
    wall = math.inf
    for _ in range(repeats):
        solver = de_kat_solver(nx, ny)
        state = (h0, u0, v0)
        t0 = time.perf_counter()
        for c in range(n_calls):
            state = solver.run(*state, (c + 1) * call_dt, motion=motion, t_start=c * call_dt)
        wall = min(wall, time.perf_counter() - t0)
    rows.append([f"{nx} x {ny}", "serial", 1, f"calls of {call_dt:g} s", f"{duration:.0f}",
                 f"{solver.steps:,}", f"{duration / solver.steps * 1e3:.2f}", f"{wall:.3f}",
                 f"{duration / wall:,.0f}", f"{wall / (nx * ny * solver.steps) * 1e9:.1f}"])
    print_table(
        f"3a. Water alone: de Kat compartment {FILL:g} m, Glimm2D on the coupled model's grid, "
        f"{duration:.0f} s from rest (best of {repeats})",
        ["grid", "mode", "threads", "advanced in", "sim s", "steps", "mean dt ms", "wall s",
         "real-time x", "ns/cell*step"],
        rows,
        [f"Grid {nx} x {ny} ({source}); roll 3 deg at {ROLL_PERIOD:g} s, ramp "
         f"{RAMP_TIME:g} s, from rest upright; real-time x = simulated s / wall s.",
         f"calls of {call_dt:g} s = Glimm2D.run once per coupled time step, as the coupled "
         "decay advances the water. "
         f"Load average {load_before} before, {load()} after."])
    bench_cli(quick)


def bench_cli(quick):
    """The coupled decay the CLI runs (``sloshroll decay dekat-4m --fluid MODEL``), through the
    Python API the CLI uses (coupling.run.scenario.run_decay, no archive)."""
    try:
        from coupling.case import load_case, with_overrides
        from coupling.dynamics.models import FLUID_MODELS
        from coupling.run.scenario import run_decay
        case = load_case("dekat-4m")
    except Exception as error:                                  # noqa: BLE001 - report it
        print(f"\n3b. sloshroll decay dekat-4m --fluid swe2d: not available ({error}).")
        return
    if "swe2d" not in FLUID_MODELS:
        print("\n3b. sloshroll decay dekat-4m --fluid swe2d: coupling has no swe2d model yet.")
        return
    repeats = 1 if quick else 3
    rows = []
    load_before = load()
    for model in ("swe2d", "swe1d"):
        run_case = with_overrides(case, fluid__model=model)
        if quick:
            run_case = with_overrides(run_case, decay__duration_s=60.0)
        run_decay(with_overrides(run_case, decay__duration_s=2.0))           # warm-up
        wall = math.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            result = run_decay(run_case)
            wall = min(wall, time.perf_counter() - t0)
        simulated = float(result.history.time[-1])
        grid = (f"{run_case.fluid.cells_x} x {run_case.fluid.cells_y}" if model == "swe2d"
                else f"{run_case.fluid.cells}")
        period = f"{result.decay.period:.3f}" if result.decay is not None else "-"
        rows.append([model, grid, f"{simulated:.0f}", f"{run_case.decay.time_step_s:g}",
                     f"{wall:.2f}", f"{simulated / wall:,.0f}", period])
    print_table(
        f"3b. sloshroll decay dekat-4m --fluid MODEL: the coupled roll decay (best of {repeats})",
        ["fluid", "cells", "sim s", "ship dt s", "wall s", "real-time x", "roll period s"],
        rows,
        ["Timed through coupling.run.scenario.run_decay (what the CLI calls), no archive written, "
         "after a 2 s warm-up run; the ship",
         "integrator, the water and the coupling per ship step. "
         f"Load average {load_before} before, {load()} after."])


# --------------------------------------------------------------------------------------------
def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="shorter spans and fewer repeats (about a minute)")
    parser.add_argument("--compare-ref", metavar="DIR",
                        help="also time DIR/sloshing (another tree, e.g. the main branch) in "
                        "tables 0a and 0b, in turn with this tree's")
    parser.add_argument("--only-cost", action="store_true",
                        help="tables 0a and 0b only")
    args = parser.parse_args(argv)
    reference = import_reference(args.compare_ref) if args.compare_ref else None
    start = time.perf_counter()
    numba.set_num_threads(1)
    print_machine("sloshroll Glimm2D benchmark" + (" (--quick)" if args.quick else ""),
                  "single-threaded except the parallel rows of tables 1 and 3a",
                  (k, kd, sys.modules[Glimm2D.__module__]))
    print(f"load    : {load()} (1-minute load average at the start)")
    sys.stdout.flush()
    developed = developed_state()
    bench_cache_scaling(args.quick, developed, reference)
    bench_pyclaw(args.quick, reference)
    if args.only_cost:
        print(f"\ntotal benchmark time {time.perf_counter() - start:.1f} s")
        return
    bench_scaling(args.quick, developed)
    nx, ny, _ = coupling_grid()
    bench_breakdown(args.quick, developed,
                    [(nx, ny)] + ([(64, 32), (256, 128)] if args.quick else GRIDS))
    bench_realtime(args.quick)
    print(f"\ntotal benchmark time {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
