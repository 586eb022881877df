"""Checks shared by the solver tests: the rounding bound of a volume balance, the statistics of a
random-choice figure over sequence starts, and whether a thread test really runs on threads.

Rounding bound. With the volume correction off, the conservative scheme changes the water only
by differences of one flux per face (a face's flux is one number, shared by the cells on both
sides), so the depths' sum telescopes to what crossed the open sides plus what the openings and
the dry-depth clipping moved, exactly but for rounding. Each sweep rounds every cell's new depth
(to eps/2 of it) and its flux difference (under the Courant limit at most about the cell's
water, to eps/2 of that): at most ~1.5 eps of the volume per sweep if every rounding went the same
way; the volume itself, a sum of N depths in cell order, is rounded to within N eps / 2 of it, at
the start and at the end. Allowed: 2 eps x (sweeps + cells) of the largest volume involved (the
water held, what went through the sides, what the openings passed). The same bound holds for the
volume correction's own bookkeeping (its target is met every step by a level change, rounded
the same way). Measured: 1e-3 to 0.1 of this bound in 1-D (rounding errors of both signs), up to
0.3 of it on a deck.
"""
import os

import numba
import numpy as np
import pytest

EPS = float(np.finfo(float).eps)


def sweeps(solver):
    """Sweeps a solver has run: one per step in 1-D, two (x, y) per step on a deck."""
    return solver.steps * (2 if hasattr(solver, "nx") else 1)


def cells(solver):
    return solver.nx * solver.ny if hasattr(solver, "nx") else solver.n_cells


def rounding_bound(solver, *volumes):
    """The rounding allowed in a volume balance of ``solver``'s run (module docstring), m^3 (per
    metre in 1-D): 2 eps x (sweeps + cells) x the largest of |volumes|."""
    return 2.0 * EPS * (sweeps(solver) + cells(solver)) * max(abs(v) for v in volumes)


def volume_balance(solver, volume0, h):
    """volume - (start + open sides + openings + clipping): zero for a conserving scheme."""
    return (solver.volume(h) - volume0 - solver.boundary_inflow - solver.opening_volume
            - solver.clipped_volume)


def target_balance(solver, volume0, h):
    """volume - the volume correction's target (start + open sides + openings): zero to
    rounding with the correction on (its bookkeeping: it also hands back what the clipping
    moved)."""
    return solver.volume(h) - volume0 - solver.boundary_inflow - solver.opening_volume


def assert_on_target(solver, volume0, h):
    """The volume correction's bookkeeping: the volume is its target to rounding."""
    assert solver.volume_correction
    balance = target_balance(solver, volume0, h)
    bound = rounding_bound(solver, volume0, solver.volume(h), solver.boundary_inflow,
                           solver.opening_volume)
    assert abs(balance) <= bound, (balance, bound)


def assert_conserved(solver, volume0, h):
    """The volume balance of a run without the volume correction, to rounding (module
    docstring), against the largest of the start and end volumes and the flows in and out."""
    assert not solver.volume_correction and solver.volume_added == 0.0
    balance = volume_balance(solver, volume0, h)
    bound = rounding_bound(solver, volume0, solver.volume(h), solver.boundary_inflow,
                           solver.opening_volume)
    assert abs(balance) <= bound, (balance, bound)
    return balance / bound


def assert_distribution(values, median_bound, range_bound, what=""):
    """A random-choice figure judged over sequence starts: |median| <= median_bound and every
    start within +-range_bound; the message shows median and range."""
    values = np.asarray(values, dtype=float)
    median, low, high = np.median(values), values.min(), values.max()
    message = f"{what}: median {median:.4g}, range [{low:.4g}, {high:.4g}]"
    assert abs(median) <= median_bound, message
    assert max(-low, high) <= range_bound, message


def assert_open_boundary_over_starts(dam_break, starts):
    """An open-boundary dam break with Glimm over sequence ``starts``, with the correction and
    without: ``dam_break(correction, start) -> (solver, volume0, h, exact outflow, outflow per
    cell, bore-cell volume)``. Every start within 3 cells' worth of the exact outflow and 5
    bore-cells of volume (handed back with the correction, kept beyond the boundary flow
    without it), the medians within 1 cell and 3 bore-cells; with the correction the volume is
    on its target to rounding (bookkeeping)."""
    outflow, handed_back, kept = {True: [], False: []}, [], []
    for start in starts:
        for correction in (True, False):
            solver, volume0, h, exact, per_cell, bore_cell = dam_break(correction, start)
            outflow[correction].append((solver.boundary_inflow - exact) / per_cell)
            if correction:
                assert_on_target(solver, volume0, h)                    # bookkeeping
                handed_back.append(solver.volume_added / bore_cell)
            else:
                assert solver.volume_added == 0.0
                kept.append(volume_balance(solver, volume0, h) / bore_cell)
    for correction in (True, False):
        assert_distribution(outflow[correction], 1.0, 3.0, f"outflow error, cells ({correction})")
    assert_distribution(handed_back, 3.0, 5.0, "handed back, bore-cells")
    assert_distribution(kept, 3.0, 5.0, "kept without the correction, bore-cells")


def _cores():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:          # not on Linux
        return os.cpu_count() or 1


def require_threads(chunks):
    """Before a thread test: skipped on a machine with one core; otherwise numba must run more
    than one thread, each of the kernel's parallel loops must have more than one chunk (a loop
    of one chunk runs on one thread whatever the count), and numba's threading layer must
    really hand the chunks of a parallel loop to more than one thread. ``chunks``: the number of
    chunks of each of the kernel's parallel loops, at least 2. Returns the threads."""
    if _cores() < 2:
        pytest.skip("one core: a parallel run cannot use more than one thread here")
    threads = numba.get_num_threads()
    assert threads > 1, (f"numba runs {threads} thread on {_cores()} cores (NUMBA_NUM_THREADS):"
                         " the parallel run would be the one-thread run again")
    assert min(chunks) >= 2, chunks
    used = np.unique(_thread_ids(8 * threads))
    assert used.size > 1, used
    return threads


@numba.njit(parallel=True, cache=True)
def _thread_ids(n):
    """The numba thread that ran each iteration of a parallel loop of n iterations."""
    ids = np.empty(n, dtype=np.int64)
    for i in numba.prange(n):
        ids[i] = numba.get_thread_id()
    return ids
