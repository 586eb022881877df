"""Volume bookkeeping of the random-choice kernel: no bias over the sampling number, and the
volume correction that follows the water through open boundaries.

Reference for the first test: the scheme's own derivation (sloshing/_kernels.py, note above
advance_glimm1d). Averaged over the sampling number theta uniform on [0, 1), a step's volume change
is minus dt times the sum of the face-flux differences, which telescopes to zero in a closed tank,
exactly. One sample moves volume by up to a bore height times a cell, so the test compares the
average with the spread of the samples.
"""
import math

import numpy as np
import pytest

from sloshing import Glimm1D, HarmonicRoll, TankMotion
from sloshing.riemann import star_state

from conftest import DEKAT_BREADTH, DEKAT_FLOOR_Z, GRAVITY, swe_first_mode_period
from solver_checks import (assert_conserved, assert_distribution, assert_on_target,
                           assert_open_boundary_over_starts, rounding_bound)

# Uniform thetas from the sequence itself: in base k1 with k2 = 1, van_der_corput(n) = n / k1
# for 0 <= n < k1, so sequence starts 0 .. k1 - 1 give the grid n / k1 (k1 prime).
THETA_GRID = 20011


def developed_state(fill, periods):
    """The de Kat compartment rolled 3 deg at its first-mode period: bores (and the motion)."""
    period = swe_first_mode_period(DEKAT_BREADTH, fill)
    roll = HarmonicRoll(math.radians(3.0), period, ramp_time=2 * period)
    solver = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z)
    h, u = solver.hydrostatic_state(fill_depth=fill)
    t_end = periods * period + 0.3 * period
    h, u = solver.run(h, u, t_end, roll)
    return h, u, roll(t_end), 0.5 * solver.time_step


@pytest.mark.parametrize("fill, periods", [(1.0, 6), (4.0, 6), (1.0, 11)])
def test_volume_change_of_a_step_averages_to_zero_over_theta(fill, periods):
    h, u, motion, dt = developed_state(fill, periods)
    assert np.max(np.abs(u)) > 0.5              # sloshing, not at rest
    changes = []
    for start in range(THETA_GRID):
        solver = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z,
                         volume_correction=False, k1=THETA_GRID, k2=1, sequence_start=start)
        h1, _ = solver.run(h, u, dt, motion)
        assert solver.steps == 1
        changes.append(solver.volume(h1) - solver.volume(h))
    changes = np.array(changes)
    spread = np.ptp(changes)
    assert spread > 1e-6 * DEKAT_BREADTH * fill   # single samples do move volume
    # The grid average is a quadrature of a piecewise-smooth function of theta with a few jumps
    # (the waves), exact to O(spread / N); measured 0.2-0.6 spread / N, falling like 1/N from
    # N = 2003 to 20011. The first kernel's bias stayed at 7-8 spread / N at 1 m whatever N.
    assert abs(changes.mean()) <= 2.0 * spread / THETA_GRID, (changes.mean(), spread)


def open_side_dam_break(**options):
    """A dam break in a channel open at its downstream end (y_max): 1 m deep upstream, 0.1 m
    downstream, 2 m long, 400 cells, 0.5 s (before the rarefaction, reflected at the wall, comes
    back to the star region): the solver, the start volume and the final depths."""
    solver = Glimm1D(400, 2.0, g=GRAVITY, boundary={"y_min": "wall", "y_max": "open"}, **options)
    h0 = np.where(solver.cell_y < 0.0, 1.0, 0.1)
    h, _ = solver.run(h0, np.zeros(400), OPEN_SIDE_T_END)
    return solver, solver.volume(h0), h


OPEN_SIDE_T_END = 0.5
H_STAR, U_STAR = star_state(1.0, 0.0, 0.1, 0.0, GRAVITY)
SHOCK_SPEED = H_STAR * U_STAR / (H_STAR - 0.1)
# Reference: once the Stoker shock has passed the open end the outflow is the star state's
# discharge h* u* (exact solver); before, nothing leaves.
OPEN_SIDE_OUTFLOW = -H_STAR * U_STAR * (OPEN_SIDE_T_END - 1.0 / SHOCK_SPEED)
# The outflow's error when the shock reaches the open end one cell early or late.
OUTFLOW_PER_CELL = H_STAR * U_STAR * (2.0 / 400) / SHOCK_SPEED
# The volume a bore misplaced by one cell moves: its height (h* - 0.1 m) times a cell.
BORE_CELL = (H_STAR - 0.1) * (2.0 / 400)


def test_open_side_outflow_is_the_star_discharge_and_conserved_by_the_conservative_scheme():
    """The open-side dam break with scheme="conservative" and the correction off. Reference:
    exact conservation - the volume is the start volume plus the boundary flow, to rounding
    (solver_checks.rounding_bound); and the boundary flow is the exact outflow to within the
    arrival time of the shock, which the scheme smears over a few cells (3 cells' worth of
    outflow allowed, as for Glimm). Measured: balance 0.01 of the bound (5.7e-15 of the
    volume), outflow 0.12 cells' worth from the exact. Catches an open-end flux that is
    counted but not applied (or applied twice), and a wrong sign of the outflow."""
    solver, volume0, h = open_side_dam_break(scheme="conservative", volume_correction=False)
    assert_conserved(solver, volume0, h)
    assert solver.boundary_inflow < 0.0
    assert solver.boundary_inflow == pytest.approx(OPEN_SIDE_OUTFLOW, abs=3 * OUTFLOW_PER_CELL)


def test_open_side_glimm_outflow_and_hand_back_over_sequence_starts():
    """The open-side dam break with Glimm over 20 sequence starts, with the correction and
    without. Reference: the exact outflow (above) - random choice places the shock within a
    few cells, so the outflow is the exact one to within a few cells' worth of it, and a
    misplaced bore moves a few times its height times a cell of volume, which the correction
    hands back (on) or the volume keeps (off). Measured (median [range]) in cells' worth of
    outflow: -0.19 [-1.14, +0.66] on, -0.78 [-1.50, +0.69] off; handed back, in bore-cells
    (0.30 m x 5 mm): -1.66 [-2.98, +0.52]; the volume's change beyond the boundary flow
    without the correction: +1.48 [-0.70, +2.89]. Allowed: every start within 3 cells of
    outflow and 5 bore-cells of volume, the medians within 1 cell and 3 bore-cells (~1.5-2x
    the measured). Bookkeeping (on): the volume is start + boundary flow to rounding. Catches a
    shock that runs at the wrong speed, an outflow sampled off the face, and a sampler that
    loses or gains volume at an open end."""
    def dam_break(correction, start):
        solver, volume0, h = open_side_dam_break(volume_correction=correction,
                                                 sequence_start=start)
        return solver, volume0, h, OPEN_SIDE_OUTFLOW, OUTFLOW_PER_CELL, BORE_CELL

    assert_open_boundary_over_starts(dam_break, range(1, 21))


def through_flow(**options):
    """A uniform stream (1 m, 1 m/s) through a 20 m channel open at both ends (200 cells)
    carrying a 0.2 m hump, pushed by a sway acceleration of 0.1 m/s2, 3 s."""
    n = 200
    solver = Glimm1D(n, 20.0, g=GRAVITY, boundary="open", **options)
    y = solver.cell_y
    h0 = 1.0 + 0.2 * np.exp(-(y / 2.0) ** 2)
    h, _ = solver.run(h0, np.ones(n), 3.0, TankMotion(sway_acc=0.1))
    return solver, solver.volume(h) - solver.volume(h0) - solver.boundary_inflow


def test_through_flow_keeps_inflow_minus_outflow_with_the_conservative_scheme():
    """What comes in equals what goes out plus the change inside. Reference: exact conservation,
    with scheme="conservative" and the correction off: to rounding (solver_checks, of the 20.7
    m^3/m held). Measured: 1.7e-14 m^3/m, 0.003 of the bound. Catches an open-end flux that
    differs from the one the end cell is updated with."""
    solver, imbalance = through_flow(scheme="conservative", volume_correction=False)
    assert solver.volume_added == 0.0 and solver.clipped_volume == 0.0
    assert solver.boundary_inflow != 0.0            # the hump pushed some water out
    held = solver.volume(np.full(200, 1.0))
    assert abs(imbalance) <= rounding_bound(solver, 1.2 * held, solver.boundary_inflow)


def test_through_flow_correction_bookkeeping_and_hand_back_over_sequence_starts():
    """The through-flow with Glimm and the correction on, over 20 sequence starts. Bookkeeping:
    the volume is start + boundary flow to rounding, every start. What the correction hands
    back is the sampling's volume error: a few cells of the hump's height (0.2 m x dy), as
    without it (next test). Measured in those units: median +0.11, range [-0.65, +0.88].
    Allowed: every start within 5, the median within 1. Catches a sampler that gains or loses
    water at the open ends (the correction would hand it back every step)."""
    handed_back = []
    for start in range(1, 21):
        solver, imbalance = through_flow(sequence_start=start)
        assert abs(imbalance) <= rounding_bound(solver, solver.volume(np.full(200, 1.2)))
        handed_back.append(solver.volume_added / (0.2 * solver.cell_width))
    assert_distribution(handed_back, 1.0, 5.0, "handed back, hump-cells")


def test_through_flow_without_the_correction_moves_volume_by_sampling_noise_only():
    # The same stream without the correction: what the sampling moves is a Glimm statistic, so
    # it is judged over 20 sequence starts, median and range, never one sequence. Bound: a few
    # cells' worth of the hump's height, 0.2 m x dy: every start within 5, the median within 1.
    # Measured in those units: median -0.11, range [-0.88, +0.61].
    imbalances = []
    for start in range(1, 21):
        solver, imbalance = through_flow(volume_correction=False, sequence_start=start)
        assert solver.volume_added == 0.0
        imbalances.append(imbalance / (0.2 * solver.cell_width))
    assert_distribution(imbalances, 1.0, 5.0, "kept without the correction, hump-cells")


def test_2d_step_volume_change_averages_to_zero_over_both_thetas():
    """The same expectation for Glimm2D: each sweep, averaged over its own theta, is the
    conservative finite-volume sweep, so a step's volume change averaged over (theta_x, theta_y)
    uniform on the unit square vanishes. Reference: the derivation (sloshing/glimm2d.py,
    scheme). The thetas come from the sequences themselves: with (k1, k2) = (P, 1) and
    (k1_y, k2_y) = (Q, 1), starts 0 .. P-1 give theta_x = n / P and theta_y = the base-Q radical
    inverse of n (a Hammersley point set, P = 10007, Q = 7). State: a hump of water released
    off-centre in a closed 2 m x 1 m box, after 1.2 s (bores crossing both ways, reflected)."""
    from sloshing import Glimm2D
    nx, ny, length_x, length_y = 40, 20, 2.0, 1.0
    solver = Glimm2D(nx, ny, length_x, length_y, g=GRAVITY)
    x = (np.arange(nx) + 0.5) * length_x / nx - 0.5 * length_x
    y = (np.arange(ny) + 0.5) * length_y / ny - 0.5 * length_y
    radius = np.hypot(x[:, None] - 0.4, y[None, :] - 0.15)
    h0 = np.where(radius < 0.3, 0.3, 0.1)
    zeros = np.zeros((nx, ny))
    h, u, v = solver.run(h0, zeros, zeros, 1.2)
    assert np.max(np.hypot(u, v)) > 0.3         # flowing both ways, not at rest
    dt = 0.5 * solver.time_step
    points = 10007
    changes = []
    for start in range(points):
        one_step = Glimm2D(nx, ny, length_x, length_y, g=GRAVITY, volume_correction=False,
                           k1=points, k2=1, k1_y=7, k2_y=1, sequence_start=start)
        h1, _, _ = one_step.run(h, u, v, dt)
        assert one_step.steps == 1 and one_step.step_retries == 0
        changes.append(one_step.volume(h1) - one_step.volume(h))
    changes = np.array(changes)
    spread = np.ptp(changes)
    assert spread > 1e-6 * one_step.volume(h)     # single samples do move volume
    # A 2-D quadrature of a piecewise-smooth function of (theta_x, theta_y) with jumps along the
    # waves: measured |mean| = 0.8-1.05 spread / N for N = 211, 1009, 2003, i.e. falling like
    # 1/N, as an unbiased step's must; a bias would stay put as N grows (the first 1-D kernel's
    # was 7-8 spread / 20011, i.e. 3.7e-4 spread, above this bound).
    bound = 3.0 * spread / points
    assert abs(changes.mean()) <= bound, (changes.mean(), spread, bound)


def side_wall_opening(**options):
    """The de Kat compartment (1 m fill, 128 cells) rolled 3 deg at 12 s while water comes in
    through an opening in the starboard wall (0.05 m^2/s per metre, entering at 1 m/s, 20 s),
    then drained through the port wall faster than the water can follow (50 m^2/s per metre
    asked, 40 s): the two solvers and the start, middle and final depths."""
    filled = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, **options)
    h0, u = filled.hydrostatic_state(fill_depth=1.0)
    roll = HarmonicRoll(math.radians(3.0), 12.0, ramp_time=12.0)
    h1, u = filled.run(h0, u, 20.0, roll, opening_flow={"y_min": (0.05, 1.0)})
    drained = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, **options)
    h2, _ = drained.run(h1, u, 60.0, roll, t_start=20.0, opening_flow={"y_max": -50.0})
    return filled, drained, h0, h1, h2


def test_opening_flow_through_a_side_wall_keeps_the_volume_with_the_conservative_scheme():
    """The side-wall opening with scheme="conservative" and the correction off. Reference: the
    source contract (sloshing/sources.py) - what passed is the discharge times the time (rel
    1e-12: a sum of ~700 equal steps) - and exact conservation: the volume is the start volume
    plus what passed, to rounding (solver_checks), filling and draining. The drain never takes
    more than the wall cell holds, so depths stay >= 0 and it takes less than the tank holds.
    Measured: balances 0.002 and 0.0006 of the bound (7e-16, 5e-16 of the volume); the drain
    took 85 % of the water. Catches an opening that passes more or less water than it counts,
    and a drain that takes water a cell does not hold."""
    filled, drained, h0, h1, h2 = side_wall_opening(scheme="conservative",
                                                    volume_correction=False)
    assert filled.opening_volume == pytest.approx(0.05 * 20.0, rel=1e-12)
    assert_conserved(filled, filled.volume(h0), h1)
    assert np.all(h2 >= 0.0)
    assert 0.5 * filled.volume(h1) < -drained.opening_volume < filled.volume(h1)
    assert_conserved(drained, filled.volume(h1), h2)


def test_opening_flow_through_a_side_wall_glimm_hands_back_sampling_noise_only():
    """The side-wall opening with Glimm and the correction, over 20 sequence starts. Bookkeeping,
    every start: the opening passes the discharge times the time (rel 1e-12), the drain never
    more than the water there (depths >= 0), and the volume is start + passed to rounding. What
    the correction hands back is the sampling's volume error of the rolled tank, as a fraction
    of the water held (32.8 m^3/m after filling). Measured, median [range]: filling -0.47 %
    [-1.50, +0.40], draining -1.16 % [-1.92, +0.11]. Allowed (about twice the measured, well
    inside the 5 % trust limit of a run): filling median 1 %, every start 3 %; draining
    median 2.5 %, every start 4 %. Catches a sampler that loses water next to a wall cell an
    opening feeds or drains."""
    filling, draining = [], []
    for start in range(1, 21):
        filled, drained, h0, h1, h2 = side_wall_opening(sequence_start=start)
        held = filled.volume(h1)
        assert filled.opening_volume == pytest.approx(0.05 * 20.0, rel=1e-12)
        assert_on_target(filled, filled.volume(h0), h1)
        assert np.all(h2 >= 0.0) and -drained.opening_volume < held
        assert_on_target(drained, held, h2)
        filling.append(filled.volume_added / held)
        draining.append(drained.volume_added / held)
    assert_distribution(filling, 0.01, 0.03, "handed back filling / volume")
    assert_distribution(draining, 0.025, 0.04, "handed back draining / volume")


def test_opening_source_carries_mass_and_momentum():
    """The wall cell's update by an opening: mass h' dy = h dy + q dt, momentum
    h' u' dy = h u dy + q dt v for inflow; outflow keeps the cell's velocity (its water leaves
    with it); exact to rounding (rel 1e-15)."""
    from sloshing import _kernels as k
    h, u, dy, dt = 0.8, -0.3, 0.25, 0.01
    depth, velocity, passed = k._opening_source(h, u, 2.0, 1.5, dt, dy)
    assert passed == pytest.approx(2.0 * dt, rel=1e-15)
    assert depth * dy == pytest.approx(h * dy + 2.0 * dt, rel=1e-15)
    assert depth * velocity * dy == pytest.approx(h * u * dy + 2.0 * dt * 1.5, rel=1e-15)
    depth, velocity, passed = k._opening_source(h, u, -2.0, 1.5, dt, dy)
    assert velocity == u and depth * dy == pytest.approx(h * dy - 2.0 * dt, rel=1e-15)
    depth, velocity, passed = k._opening_source(h, u, -1e3, 1.5, dt, dy)
    assert depth == 0.0 and velocity == 0.0 and passed == pytest.approx(-h * dy, rel=1e-15)


def test_opening_flow_needs_a_wall():
    solver = Glimm1D(16, 1.0, boundary={"y_min": "open", "y_max": "wall"})
    with pytest.raises(ValueError, match="y_min"):
        solver.run(np.ones(16), np.zeros(16), 0.1, opening_flow={"y_min": 0.1})
    with pytest.raises(ValueError, match="opening_flow"):
        solver.run(np.ones(16), np.zeros(16), 0.1, opening_flow={"port": 0.1})
    with pytest.raises(ValueError, match="must be finite"):
        solver.run(np.ones(16), np.zeros(16), 0.1, opening_flow={"y_max": math.nan})


@pytest.mark.parametrize("scheme", ["glimm", "conservative"])
def test_a_dry_tank_fills_through_an_opening_without_error(scheme):
    """A tank that starts dry and fills through a side opening in one call of 5 s. Bookkeeping
    of the volume warning: its reference is the water there after the call (it used to divide
    by the dry start's zero volume), with the correction on. With nothing moving there is no
    wave to size a step on, so the call is one step and the source held over it enters at its
    end: the volume is the discharge times the time, to rounding, with the correction and
    without it (then it is the source's own arithmetic)."""
    for correction in (True, False):
        solver = Glimm1D(32, 4.0, g=GRAVITY, scheme=scheme, volume_correction=correction)
        h, u = solver.run(np.zeros(32), np.zeros(32), 5.0, opening_flow={"y_min": 0.2})
        assert solver.steps == 1
        assert abs(solver.volume(h) - solver.clipped_volume * (not correction) - 0.2 * 5.0) \
            <= rounding_bound(solver, 1.0)


def dry_tank_filled_in_short_calls(**options):
    """The dry 4 m tank (32 cells) filled through its starboard wall at 0.2 m^2/s per metre for
    5 s in calls of 0.05 s (as a coupled run drives a flooded compartment): the water
    spreads over the dry floor as a thin layer."""
    solver = Glimm1D(32, 4.0, g=GRAVITY, **options)
    h, u = np.zeros(32), np.zeros(32)
    for k in range(100):
        h, u = solver.run(h, u, 0.05 * (k + 1), t_start=0.05 * k, opening_flow={"y_min": 0.2})
    assert solver.opening_volume == pytest.approx(1.0, rel=1e-12)
    return solver, h


def test_a_dry_tank_filled_in_short_calls_keeps_its_volume_with_the_conservative_scheme():
    """Reference: exact conservation - the volume is what came in plus what the dry-depth
    clipping moved, to rounding (solver_checks), and the clipping only takes the water of cells
    left below the 1e-9 m dry depth (at most 1e-6 of the inflow, as for the fed deck below).
    Measured: balance -1.1e-15 m^3/m (0.008 of the bound), clipping -2.6e-9 of the inflow."""
    solver, h = dry_tank_filled_in_short_calls(scheme="conservative", volume_correction=False)
    assert solver.steps > 100 and np.count_nonzero(h > 0.01) == 32        # spread over it all
    assert_conserved(solver, 0.0, h)
    assert -1e-6 <= solver.clipped_volume <= 0.0


@pytest.mark.xfail(strict=True, reason="known Glimm defect: a thin layer fed onto a dry floor "
                   "loses water in the random-choice update (as on the fed deck below); over "
                   "sequence starts 1-20 the correction hands back 32.3 % [27.7-40.5] of the "
                   "inflow (median [range])")
def test_a_dry_tank_filled_in_short_calls_keeps_its_volume_without_the_correction():
    """Reference: exact conservation - the correction may hand back at most the 5 % of the
    inflow a run is trusted with (coupling.dynamics.trust), median and every one of 20 sequence
    starts (a thin layer)."""
    handed_back = []
    for start in range(1, 21):
        solver, _ = dry_tank_filled_in_short_calls(sequence_start=start)
        handed_back.append(solver.volume_added / solver.opening_volume)
    assert_distribution(handed_back, 0.05, 0.05, "handed back / inflow")


def floor_sources(**options):
    """A floor inlet spread over 6 cells (0.04 m^2/s per metre, entering at rest) and a drain
    under 3 cells that asks for more than they can hold (30 m^2/s per metre), in the de Kat
    compartment (0.5 m fill, 128 cells) rolled 3 deg at 12 s for 10 s: the solver and the start
    and final depths."""
    from sloshing.sources import CellSources, footprint_weights
    solver = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, **options)
    h0, u = solver.hydrostatic_state(fill_depth=0.5)
    edges = solver.center_y - 0.5 * solver.length + solver.cell_width * np.arange(129)
    inlet_cells, inlet_weights = footprint_weights(-3.0, 3.0, edges)
    assert inlet_weights.sum() == pytest.approx(6.0, rel=1e-12)
    sources = CellSources.of([(inlet_cells, inlet_weights, 0.04, (0.0, 0.0)),
                              ([100, 101, 102], [1.0, 1.0, 1.0], -30.0, (0.0, 0.0))])
    roll = HarmonicRoll(math.radians(3.0), 12.0, ramp_time=12.0)
    h, _ = solver.run(h0, u, 10.0, roll, sources=sources)
    return solver, h0, h


def assert_floor_sources_counted(solver, volume0, h):
    """The source contract (sloshing/sources.py): the inlet passes rate x time exactly (rel
    1e-12: the sum of equal steps; its cells stay wet), the drain no more than the water it
    finds, every group's passed volume is reported and their sum is ``opening_volume``."""
    inlet, drain = solver.source_passed
    assert inlet == pytest.approx(0.04 * 10.0, rel=1e-12)
    assert drain < 0.0 and -drain < volume0 + inlet       # limited: it asked for 300 m^2/m
    assert solver.opening_volume == pytest.approx(inlet + drain, rel=1e-12)
    assert np.all(h >= 0.0)


def test_cell_sources_through_the_floor_keep_the_volume_with_the_conservative_scheme():
    """Openings anywhere (``CellSources``) with scheme="conservative" and the correction off:
    the source contract (assert_floor_sources_counted), and exact conservation - the volume is
    the start volume plus what the groups passed, to rounding (solver_checks). Measured:
    balance 3.6e-15 m^3/m (0.001 of the bound); the drain took 6.10 of the 15.88 m^3/m.
    Catches a group whose passed volume is not what its cells gained or lost."""
    solver, h0, h = floor_sources(scheme="conservative", volume_correction=False)
    assert_floor_sources_counted(solver, solver.volume(h0), h)
    assert_conserved(solver, solver.volume(h0), h)


def test_cell_sources_through_the_floor_glimm_hand_back_sampling_noise_only():
    """The floor openings with Glimm and the correction, over 20 sequence starts. Bookkeeping,
    every start: the source contract (assert_floor_sources_counted) and the volume is start +
    passed to rounding. What the correction hands back, as a fraction of the start volume
    (15.88 m^3/m): measured median -0.50 %, range [-1.49, +0.69]; allowed (about twice the
    measured, inside the 5 % trust limit): median 1 %, every start 3 %. Catches a sampler
    that loses the water a floor inlet brings in (the fed-film defect below, at 35 % of
    the inflow, would be 1 % of the volume here in every start)."""
    handed_back = []
    for start in range(1, 21):
        solver, h0, h = floor_sources(sequence_start=start)
        volume0 = solver.volume(h0)
        assert_floor_sources_counted(solver, volume0, h)
        assert_on_target(solver, volume0, h)
        handed_back.append(solver.volume_added / volume0)
    assert_distribution(handed_back, 0.01, 0.03, "handed back / start volume")


def test_cell_sources_are_checked():
    from sloshing.sources import CellSources
    solver = Glimm1D(16, 1.0)
    with pytest.raises(ValueError, match="source cell 16"):
        solver.run(np.ones(16), np.zeros(16), 0.1, sources=CellSources.of([([16], [1.0], 0.1,
                                                                              (0.0, 0.0))]))
    with pytest.raises(TypeError, match="CellSources"):
        solver.run(np.ones(16), np.zeros(16), 0.1, sources={"y_min": 0.1})
    with pytest.raises(ValueError, match="weights"):
        CellSources.of([([1, 2], [0.0, 0.0], 0.1, (0.0, 0.0))])
    with pytest.raises(ValueError, match="finite"):
        CellSources.of([([1], [1.0], math.nan, (0.0, 0.0))])


def fed_deck_film(roll_deg, **options):
    """A wall source of 2 m3/s onto the dry 75 x 22.7 m Ro-Ro vehicle deck (32 x 24 cells),
    level or heeled with the source on the high side, 40 s in 0.05 s calls (as a coupled run
    drives a deck): the solver and the final depths."""
    from sloshing import Glimm2D
    from sloshing.sources import CellSources
    nx, ny = 32, 24
    solver = Glimm2D(nx, ny, 75.0, 22.7, g=GRAVITY, floor_z=-1.0, **options)
    h = np.zeros((nx, ny))
    u, v = np.zeros_like(h), np.zeros_like(h)
    cells = np.array([15 * ny, 16 * ny, 17 * ny])
    sources = CellSources.of([(cells, np.full(3, 1.0 / 3.0), 2.0, (0.0, 0.0))])
    motion = TankMotion(roll=math.radians(roll_deg))
    for k in range(800):
        h, u, v = solver.run(h, u, v, 0.05 * (k + 1), motion=motion, t_start=0.05 * k,
                             sources=sources)
    assert solver.opening_volume == pytest.approx(80.0, rel=1e-9)
    return solver, h


@pytest.mark.xfail(strict=True, reason="known Glimm defect: a film fed by a source onto a dry "
                   "deck loses water in the random-choice update. Over sequence starts 1-20 "
                   "the correction hands back (median [range]) 34.7 % [29.5-45.6] of the "
                   "inflow level, 142 % [122-154] at 6 deg heel (a 1-m dam break onto a dry "
                   "floor without sources, 1-D, 96 cells, 0.5 to 6 %); the volume correction "
                   "restores the total, so the film's own motion is not the physics. Flooding "
                   "runs that lean on it are flagged unreliable; the conservative scheme "
                   "(next test) keeps the volume.")
@pytest.mark.parametrize("roll_deg", [0.0, -6.0])
def test_a_film_fed_onto_a_dry_deck_keeps_its_volume_without_the_correction(roll_deg):
    """Reference: exact conservation - what a source feeds into a deck stays on it. Glimm2D
    with its volume correction on: the correction may hand back at most 5 % of the inflow (the
    trust limit, coupling.dynamics.trust). A Glimm statistic, so judged over 20 sequence
    starts: the median and every start of the range must hold it."""
    handed_back = []
    for start in range(1, 21):
        solver, _ = fed_deck_film(roll_deg, sequence_start=start)
        handed_back.append(solver.volume_added / solver.opening_volume)
    handed_back = np.array(handed_back)
    assert abs(np.median(handed_back)) <= 0.05
    assert np.max(np.abs(handed_back)) <= 0.05, (np.min(handed_back), np.max(handed_back))


@pytest.mark.parametrize("roll_deg", [0.0, -6.0])
def test_a_film_fed_onto_a_dry_deck_keeps_its_volume_with_the_conservative_scheme(roll_deg):
    """The conservative twin of the xfail above: the same fed deck with
    scheme="conservative" and the correction off. Reference: exact conservation - the volume
    is the inflow plus what the dry-depth clipping added, to rounding (rel 1e-12 of the inflow:
    800 calls of sums of 768 cells at 1e-16 stay below 1e-13). Measured: rel 2e-16 and 5e-16.
    The clipping only takes water left below the 1e-9 m dry depth, never adds (positivity of
    the reconstruction): measured -6.1e-6 m3 level, -8.7e-6 m3 heeled, of 80 m3 (before the
    reconstruction's edges held each cell's water, +0.146 m3 heeled); allowed: none added
    beyond rounding, at most 1e-6 of the inflow taken."""
    solver, h = fed_deck_film(roll_deg, scheme="conservative", volume_correction=False)
    assert solver.volume_added == 0.0
    assert solver.boundary_inflow == 0.0
    balance = solver.volume(h) - solver.clipped_volume - solver.opening_volume
    assert abs(balance) <= 1e-12 * solver.opening_volume, balance / solver.opening_volume
    assert -1e-6 * solver.opening_volume <= solver.clipped_volume \
        <= 1e-12 * solver.opening_volume, solver.clipped_volume
    assert np.all(h >= 0.0)
