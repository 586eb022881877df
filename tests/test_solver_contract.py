"""Glimm1D's contract: volume bookkeeping, determinism, argument checks, the public interface."""
import math

import numpy as np
import pytest

from sloshing import Glimm1D, HarmonicRoll, TankMotion

from conftest import (DEKAT_BREADTH, DEKAT_FLOOR_Z, GRAVITY, assert_bit_identical,
                      on_each_thread_count, swe_first_mode_period)


def resonant_run(fill=1.0, periods=10, **options):
    """The de Kat compartment rolled 3 deg at its shallow-water first-mode period: bores."""
    solver = Glimm1D(64, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, **options)
    h, u = solver.hydrostatic_state(fill_depth=fill)
    period = swe_first_mode_period(DEKAT_BREADTH, fill)
    times = np.linspace(0.0, periods * period, periods * 20 + 1)
    history = solver.solve(h, u, times, HarmonicRoll(math.radians(3.0), period,
                                                       ramp_time=2 * period))
    return solver, history


def test_volume_correction_keeps_the_volume_through_resonant_bores():
    # The correction gives back what the sampling loses or gains, every step: the volume stays
    # to rounding (rel 1e-12 of 31.76 m^3/m after ~7000 steps), and what it gave back is counted.
    solver, history = resonant_run()
    assert np.max(np.abs(history.velocity)) > 1.0            # bores really ran
    assert history.volume == pytest.approx(np.full_like(history.volume, DEKAT_BREADTH),
                                           rel=1e-12)
    assert solver.volume_added != 0.0
    raw_solver, raw = resonant_run(volume_correction=False)
    assert raw_solver.volume_added == 0.0     # switched off, it does nothing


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
    solver, _ = resonant_run(cfl=0.3)
    assert 0.25 < solver.max_courant <= 0.3 + 1e-12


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
    # A tank of 1100 cells (three chunks of the parallel passes) rolled into bores: serially, on
    # one numba thread and on all of them the same bits, volume correction included.
    def run(parallel):
        solver = Glimm1D(1100, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, parallel=parallel)
        h, u = solver.hydrostatic_state(fill_depth=1.0)
        period = swe_first_mode_period(DEKAT_BREADTH, 1.0)
        h, u = solver.run(h, u, 1.5 * period, HarmonicRoll(math.radians(3.0), period))
        return h, u, solver.volume_added

    results = on_each_thread_count(run)
    assert np.max(np.abs(results[0][1])) > 0.5
    assert_bit_identical(results)
