"""Glimm1D's contract: volume bookkeeping, determinism, argument checks, the public interface."""
import math

import numpy as np
import pytest

from sloshing import Glimm1D, HarmonicRoll, TankMotion

from conftest import (DEKAT_BREADTH, DEKAT_FLOOR_Z, GRAVITY, assert_bit_identical,
                      on_each_thread_count, swe_first_mode_period)
from solver_checks import require_threads, rounding_bound


def resonant_run(fill=1.0, periods=10, n_cells=64, **options):
    """The de Kat compartment rolled 3 deg at its shallow-water first-mode period: bores."""
    solver = Glimm1D(n_cells, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, **options)
    h, u = solver.hydrostatic_state(fill_depth=fill)
    period = swe_first_mode_period(DEKAT_BREADTH, fill)
    times = np.linspace(0.0, periods * period, periods * 20 + 1)
    history = solver.solve(h, u, times, HarmonicRoll(math.radians(3.0), period,
                                                       ramp_time=2 * period))
    return solver, history


def test_volume_correction_bookkeeping_through_resonant_bores():
    """Bookkeeping of the volume correction (not the scheme's conservation, which the next two
    tests judge): with it on, every snapshot holds the start volume (31.76 m^3/m) to rounding
    (solver_checks.rounding_bound, ~5000 steps) and what it gave back is counted; with it off
    (same start) it gives nothing back and the volume does move, by more than rounding, so the
    first half is not vacuous. Catches a correction whose target drifts (a wrong start volume,
    a step it skips) or that is not switched off."""
    solver, history = resonant_run()
    assert np.max(np.abs(history.velocity)) > 1.0            # bores really ran
    bound = rounding_bound(solver, DEKAT_BREADTH)
    assert np.max(np.abs(history.volume - DEKAT_BREADTH)) <= bound
    assert solver.volume_added != 0.0
    raw_solver, raw = resonant_run(volume_correction=False)
    assert raw_solver.volume_added == 0.0
    assert np.max(np.abs(raw.volume - DEKAT_BREADTH)) > 1e3 * bound


def test_conservative_scheme_keeps_the_volume_through_resonant_bores_without_the_correction():
    """The same resonant bores with scheme="conservative" and the correction off. Reference:
    exact conservation in a closed tank - every snapshot holds the start volume to rounding
    (solver_checks: 2 eps x (sweeps + cells) of it, 2.4e-12 relative over ~5400 steps).
    Measured: 1.0e-15 relative; no cell dries (depths >= 0.13 m), so nothing is clipped. Catches a flux that differs between the two cells
    of a face, a wall face that passes water, or an update that is not in flux form."""
    solver, history = resonant_run(scheme="conservative", volume_correction=False)
    assert np.max(np.abs(history.velocity)) > 1.0            # bores ran here too
    assert solver.volume_added == 0.0 and solver.boundary_inflow == 0.0
    assert solver.clipped_volume == 0.0 and history.depth.min() > 0.05     # no cell dries
    drift = history.volume - DEKAT_BREADTH
    assert np.max(np.abs(drift)) <= rounding_bound(solver, DEKAT_BREADTH)


# Starts of the random-choice statistics below: a 1-D tank, 12 (at least 8; 20 for decks).
STARTS = range(1, 13)


def handed_back_and_drift(n_cells):
    """Over STARTS: |volume_added| / V of the resonant run with the correction, and the largest
    |V(t) / V - 1| of the same run without it."""
    handed_back, drift = [], []
    for start in STARTS:
        solver, _ = resonant_run(n_cells=n_cells, sequence_start=start)
        handed_back.append(abs(solver.volume_added) / DEKAT_BREADTH)
        _, raw = resonant_run(n_cells=n_cells, sequence_start=start, volume_correction=False)
        drift.append(np.max(np.abs(raw.volume / DEKAT_BREADTH - 1.0)))
    return np.array(handed_back), np.array(drift)


def test_glimm_volume_handed_back_through_resonant_bores_falls_with_the_grid():
    """What the correction hands back in the resonant tank (3 deg at the first-mode period, 1 m
    fill, 10 periods), and how far the volume wanders without it, over 12 sequence starts.
    Reference: the scheme - a step's volume change averages to zero over the sampling number
    (test_glimm_conservation), and random choice places each bore within a few cells, so the
    volume a sample moves is a bore height times a cell: it falls like the cell width. Measured
    (fraction of the 31.76 m^3/m held, median [range]): handed back 12.3 % [0.2-24.9] at 64
    cells, 2.1 % [0.2-3.5] at 256; the largest drift without the correction 13.1 % [5.5-19.7]
    and 3.5 % [2.0-5.5]: 4x finer cells, 5.9x and 3.8x smaller medians, 7.2x and 3.6x smaller
    largest values (over starts 1-20: 10.3 % [0.2-24.9] and 2.8 % [0.2-6.3] handed back).
    Allowed: at least 2x smaller, median and largest value, both ways; at 256 cells the
    median handed back within the trust limit for a run (5 %, coupling.dynamics.trust) and
    every start within 10 %. At 64 cells the median is over twice the trust limit: a run on
    this coarse grid is flagged unreliable. Catches a volume leak
    that does not refine away (one that acts every step grows with the steps, 4x here) and a
    correction that stops counting what it hands back."""
    coarse_back, coarse_drift = handed_back_and_drift(64)
    fine_back, fine_drift = handed_back_and_drift(256)
    for coarse, fine in ((coarse_back, fine_back), (coarse_drift, fine_drift)):
        assert np.median(fine) <= 0.5 * np.median(coarse), (np.median(fine), np.median(coarse))
        assert np.max(fine) <= 0.5 * np.max(coarse), (np.max(fine), np.max(coarse))
    assert np.median(fine_back) <= 0.05 and np.max(fine_back) <= 0.10, (
        np.median(fine_back), np.max(fine_back))


def test_same_input_and_sequence_start_are_bit_identical():
    _, first = resonant_run()
    _, second = resonant_run()
    assert np.array_equal(first.depth, second.depth)
    assert np.array_equal(first.velocity, second.velocity)
    assert np.array_equal(first.roll_moment, second.roll_moment)
    _, other = resonant_run(sequence_start=7)
    assert not np.array_equal(first.depth, other.depth)


def test_sequence_index_carries_on_between_runs():
    solver = Glimm1D(32, 10.0, g=GRAVITY, sequence_start=3)
    h, u = solver.run(np.ones(32), np.zeros(32), 1.0)
    assert solver.sequence_index == 3 + solver.steps


def test_courant_number_never_exceeds_the_setting():
    """The steps are sized on the exact wave speeds of every face problem: the largest Courant
    number of a run never exceeds the setting (to rounding) and comes close to it (the steps
    left to an output time share it equally, so some are shorter), in every one of 8 sequence
    starts of the resonant run (measured 0.29998-0.30000 for cfl = 0.3). Catches a step sized on
    an estimate of the speeds below the exact one, or a step never sized up again."""
    for start in range(1, 9):
        solver, _ = resonant_run(cfl=0.3, sequence_start=start)
        assert 0.25 < solver.max_courant <= 0.3 + 1e-12, (start, solver.max_courant)


@pytest.mark.parametrize("kwargs, message", [
    (dict(n_cells=1), "n_cells"),
    (dict(n_cells=10.5), "n_cells"),
    (dict(length=-1.0), "length"),
    (dict(length=float("nan")), "length"),
    (dict(g=0.0), "g ="),
    (dict(cfl=0.6), "cfl"),
    (dict(cfl=0.0), "cfl"),
    (dict(boundary="periodic"), "boundary"),
    (dict(floor_z=float("inf")), "floor_z"),
    (dict(sequence_start=-1), "sequence_start"),
    (dict(density=-1000.0), "density"),
    (dict(dry_depth=-1.0), "dry_depth"),
    (dict(boundary={"y_min": "wall"}), "boundary"),
    (dict(boundary={"y_min": "wall", "y_max": "sea"}), "y_max"),
    (dict(manning=-0.01), "manning"),
    (dict(laminar_viscosity=float("nan")), "laminar_viscosity"),
    (dict(k1=5, k2=5), "k1, k2"),
])
def test_bad_solver_arguments_are_named(kwargs, message):
    arguments = dict(n_cells=10, length=5.0)
    arguments.update(kwargs)
    with pytest.raises(ValueError, match=message):
        Glimm1D(**arguments)


def test_bad_states_are_named():
    solver = Glimm1D(4, 1.0)
    with pytest.raises(ValueError, match=r"h0\[2\] = -0.5"):
        solver.run([1.0, 1.0, -0.5, 1.0], np.zeros(4), 1.0)
    with pytest.raises(ValueError, match=r"h0\[0\] = nan"):
        solver.run([np.nan, 1.0, 1.0, 1.0], np.zeros(4), 1.0)
    with pytest.raises(ValueError, match=r"u0\[3\]"):
        solver.run(np.ones(4), [0.0, 0.0, 0.0, np.inf], 1.0)
    with pytest.raises(ValueError, match="shape"):
        solver.run(np.ones(5), np.zeros(5), 1.0)
    with pytest.raises(ValueError, match="t_end"):
        solver.run(np.ones(4), np.zeros(4), -1.0)
    with pytest.raises(ValueError, match="TankMotion.roll"):
        TankMotion(roll=float("nan"))
    with pytest.raises(ValueError, match="fill_depth"):
        solver.hydrostatic_state(fill_depth=-1.0)


def test_motion_callable_must_return_tank_motion():
    solver = Glimm1D(8, 1.0)
    with pytest.raises(TypeError, match="TankMotion"):
        solver.run(np.ones(8), np.zeros(8), 0.1, motion=lambda t: 0.1)


def test_prescribed_callable_is_tabulated_like_the_vectorised_motion():
    # A plain callable t -> TankMotion is evaluated on the same time grid as HarmonicRoll's own
    # vectorised table, so both runs see the same numbers and must agree bit for bit; a wrapper
    # that dropped a column or shifted the times would not.
    motion = HarmonicRoll(math.radians(2.0), 20.0)
    results = []
    for form in (motion, lambda t: motion(t)):
        solver = Glimm1D(32, 10.0, g=GRAVITY, floor_z=-2.0)
        h, u = solver.hydrostatic_state(fill_depth=1.0)
        history = solver.solve(h, u, np.linspace(0.0, 5.0, 6), form)
        results.append(history.roll_moment)
    assert np.max(np.abs(results[0])) > 0.0
    assert np.array_equal(results[0], results[1])


def test_harmonic_roll_rate_and_acceleration_are_its_derivatives():
    # Reference: central differences of the tabulated roll (step 1e-4 s, error ~(omega dt)^2 / 6
    # ~ 1e-9 relative), through the smooth start too: rel 1e-6.
    motion = HarmonicRoll(0.1, 8.0, phase=0.3, ramp_time=10.0)
    t = np.linspace(0.5, 20.0, 60)
    dt = 1e-4
    table = motion.table(t)
    before, after = motion.table(t - dt), motion.table(t + dt)
    rate = (after[:, 1] - before[:, 1]) / (2 * dt)
    acc = (after[:, 1] - 2 * table[:, 1] + before[:, 1]) / dt ** 2
    assert table[:, 2] == pytest.approx(rate, rel=1e-6, abs=1e-9)
    assert table[:, 3] == pytest.approx(acc, rel=1e-5, abs=1e-6)


def test_public_interface_of_design_section_4():
    from sloshing import Glimm1D as _G, TankMotion as _T, van_der_corput  # noqa: F401
    from sloshing.riemann import sample, star_state  # noqa: F401
    motion = TankMotion(roll=0.0, roll_rate=0.0, roll_acc=0.0, sway_acc=0.0, heave_acc=0.0)
    solver = Glimm1D(n_cells=20, length=2.0, g=9.81, cfl=0.45, boundary="wall", floor_z=0.0,
                     center_y=0.0, sequence_start=1)
    h, u = solver.run(np.full(20, 0.1), np.zeros(20), 0.5, motion=None, t_start=0.0)
    assert h.shape == (20,) and u.shape == (20,)
    force_y, force_z, roll_moment = solver.loads(h, u, motion)
    assert all(math.isfinite(x) for x in (force_y, force_z, roll_moment))


def test_threads_and_serial_give_bit_identical_results():
    """A tank of 1100 cells (three chunks of the parallel passes) rolled into bores: serially, on
    one numba thread and on all of them the same bits, volume correction included. Reference:
    the serial run. The parallel run must really use more than one thread (solver_checks:
    skipped on one core), else it compares one thread with itself. Catches a chunk boundary
    that drops or repeats a face, and sums formed in thread order."""
    from sloshing import _kernels
    n_cells = 1100
    require_threads([(n_cells + _kernels.PARALLEL_CHUNK - 1) // _kernels.PARALLEL_CHUNK])

    def run(parallel):
        solver = Glimm1D(n_cells, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z,
                         parallel=parallel)
        h, u = solver.hydrostatic_state(fill_depth=1.0)
        period = swe_first_mode_period(DEKAT_BREADTH, 1.0)
        h, u = solver.run(h, u, 1.5 * period, HarmonicRoll(math.radians(3.0), period))
        return h, u, solver.volume_added

    results = on_each_thread_count(run)
    assert np.max(np.abs(results[0][1])) > 0.5
    assert_bit_identical(results)
