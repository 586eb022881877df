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


def test_correction_follows_the_water_through_an_open_side():
    # A dam break in a channel open at its downstream end (y_max): 1 m deep upstream, 0.1 m
    # downstream, 2 m long. Reference: once the Stoker shock has passed the open end, the outflow
    # is the star state's discharge h* u* (exact solver); before, nothing leaves. The volume
    # correction (on) must keep the volume at its start value plus the boundary flow, to
    # rounding; the boundary flow itself is the exact outflow to within the arrival time of the
    # shock, which random choice places within a few cells (here 3 cells, 0.015 m, of 0.55 m).
    solver = Glimm1D(400, 2.0, g=GRAVITY, boundary={"y_min": "wall", "y_max": "open"})
    y = solver.cell_y
    h0 = np.where(y < 0.0, 1.0, 0.1)
    volume0 = solver.volume(h0)
    h_star, u_star = star_state(1.0, 0.0, 0.1, 0.0, GRAVITY)
    shock_speed = h_star * u_star / (h_star - 0.1)
    arrival = 1.0 / shock_speed
    t_end = 0.5      # before the rarefaction, reflected at the wall, comes back to the star region
    h, u = solver.run(h0, np.zeros(400), t_end)
    assert solver.volume(h) == pytest.approx(volume0 + solver.boundary_inflow, rel=1e-13)
    expected = -h_star * u_star * (t_end - arrival)
    tolerance = h_star * u_star * 3 * solver.cell_width / shock_speed
    assert solver.boundary_inflow == pytest.approx(expected, abs=tolerance)
    assert solver.boundary_inflow < 0.0


def through_flow(**options):
    """A uniform stream (1 m, 1 m/s) through a 20 m channel open at both ends (200 cells)
    carrying a 0.2 m hump, pushed by a sway acceleration of 0.1 m/s2, 3 s."""
    n = 200
    solver = Glimm1D(n, 20.0, g=GRAVITY, boundary="open", **options)
    y = solver.cell_y
    h0 = 1.0 + 0.2 * np.exp(-(y / 2.0) ** 2)
    h, _ = solver.run(h0, np.ones(n), 3.0, TankMotion(sway_acc=0.1))
    return solver, solver.volume(h) - solver.volume(h0) - solver.boundary_inflow


def test_correction_keeps_a_through_flow_at_its_inflow_minus_outflow():
    # What comes in equals what goes out plus the change inside: with the correction the
    # volume equals start + boundary flow to rounding (rel 1e-13).
    solver, imbalance = through_flow()
    assert abs(imbalance) <= 1e-13 * solver.volume(np.full(200, 1.0))
    assert solver.volume_added != 0.0


def test_through_flow_without_the_correction_moves_volume_by_sampling_noise_only():
    # The same stream without the correction: what the sampling moves is a Glimm statistic, so
    # it is judged over 20 sequence starts (issue 22), median and range, never one sequence.
    # Bound (unchanged): a few cells' worth of the hump's height, 5 x 0.2 m x dy. Measured over
    # starts 1-20, imbalance / bound: median |.| 0.059, range [-0.175, +0.122].
    imbalances = []
    for start in range(1, 21):
        solver, imbalance = through_flow(volume_correction=False, sequence_start=start)
        assert solver.volume_added == 0.0
        imbalances.append(imbalance)
    imbalances = np.array(imbalances)
    bound = 5 * 0.2 * solver.cell_width
    assert abs(np.median(imbalances)) < bound
    assert np.min(imbalances) > -bound and np.max(imbalances) < bound, (
        np.min(imbalances) / bound, np.max(imbalances) / bound)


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


def test_opening_flow_through_a_side_wall_is_counted_to_rounding():
    """Water let in through an opening in the starboard wall (0.05 m^2/s per metre, for 20 s)
    while the tank rolls: the volume is the start volume plus what passed, to rounding (rel
    1e-13; the correction keeps it there), and what passed is the discharge times the time.
    Then drained through the port wall faster than the water can follow: the outflow never takes
    more than the wall cell holds, so depths stay >= 0 and the volume still balances."""
    solver = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z)
    h, u = solver.hydrostatic_state(fill_depth=1.0)
    volume0 = solver.volume(h)
    roll = HarmonicRoll(math.radians(3.0), 12.0, ramp_time=12.0)
    h, u = solver.run(h, u, 20.0, roll, opening_flow={"y_min": (0.05, 1.0)})
    assert solver.opening_volume == pytest.approx(0.05 * 20.0, rel=1e-12)
    assert solver.volume(h) == pytest.approx(volume0 + solver.opening_volume, rel=1e-13)
    drained = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z)
    h2, u2 = drained.run(h, u, 60.0, roll, t_start=20.0, opening_flow={"y_max": -50.0})
    assert np.all(h2 >= 0.0)
    assert -drained.opening_volume < solver.volume(h)       # limited by the water there
    assert drained.volume(h2) == pytest.approx(solver.volume(h) + drained.opening_volume,
                                               rel=1e-12, abs=1e-12)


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


def test_a_dry_tank_fills_through_an_opening_without_error():
    """A tank that starts dry and fills through a side opening: the volume warning's reference
    is the water there after the call (it used to divide by the dry start's zero volume)."""
    solver = Glimm1D(32, 4.0, g=GRAVITY)
    h, u = solver.run(np.zeros(32), np.zeros(32), 5.0, opening_flow={"y_min": 0.2})
    assert solver.volume(h) == pytest.approx(0.2 * 5.0, rel=1e-12)


def test_cell_sources_through_the_floor_are_counted_per_group():
    """Openings anywhere (``CellSources``): a floor inlet spread over 6 cells (0.04 m^2/s per
    metre, entering at rest) and a drain under 3 cells that takes more than they can hold,
    while the tank rolls. Reference: the source contract (sloshing/sources.py) - the inlet passes
    rate x time exactly (rel 1e-12: the sum of equal steps), the drain no more than the water
    it finds, every group's passed volume is reported, their sum is ``opening_volume`` and the
    volume is the start volume plus it to rounding (rel 1e-12, the correction's target)."""
    from sloshing.sources import CellSources, footprint_weights
    solver = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z)
    h, u = solver.hydrostatic_state(fill_depth=0.5)
    volume0 = solver.volume(h)
    edges = solver.center_y - 0.5 * solver.length + solver.cell_width * np.arange(129)
    inlet_cells, inlet_weights = footprint_weights(-3.0, 3.0, edges)
    assert inlet_weights.sum() == pytest.approx(6.0, rel=1e-12)
    sources = CellSources.of([(inlet_cells, inlet_weights, 0.04, (0.0, 0.0)),
                              ([100, 101, 102], [1.0, 1.0, 1.0], -30.0, (0.0, 0.0))])
    roll = HarmonicRoll(math.radians(3.0), 12.0, ramp_time=12.0)
    h, u = solver.run(h, u, 10.0, roll, sources=sources)
    inlet, drain = solver.source_passed
    assert inlet == pytest.approx(0.04 * 10.0, rel=1e-12)
    assert drain < 0.0 and -drain < volume0 + inlet       # limited: it asked for 300 m^2/m
    assert solver.opening_volume == pytest.approx(inlet + drain, rel=1e-12)
    assert np.all(h >= 0.0)
    assert solver.volume(h) == pytest.approx(volume0 + solver.opening_volume, rel=1e-12)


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
    trust limit, coupling.dynamics.trust). A Glimm statistic, so judged over 20 sequence starts
    (issue 22): the median and every start of the range must hold it."""
    handed_back = []
    for start in range(1, 21):
        solver, _ = fed_deck_film(roll_deg, sequence_start=start)
        handed_back.append(solver.volume_added / solver.opening_volume)
    handed_back = np.array(handed_back)
    assert abs(np.median(handed_back)) <= 0.05
    assert np.max(np.abs(handed_back)) <= 0.05, (np.min(handed_back), np.max(handed_back))


@pytest.mark.parametrize("roll_deg", [0.0, -6.0])
def test_a_film_fed_onto_a_dry_deck_keeps_its_volume_with_the_conservative_scheme(roll_deg):
    """The conservative twin of the xfail above (issue 22): the same fed deck with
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
