"""The 2-D solver Glimm2D: dam breaks against the exact 1-D solution (along x, y and the
diagonal), a circular dam break's symmetry, the first sloshing modes of a rectangular tank,
equilibria under steady heel and trim over a cambered floor with solid cells, volume bookkeeping,
Manning friction, loads against Glimm1D, the rigid-body forcing, threads, and bad input."""
import math

import numpy as np
import pytest

from sloshing import DeckMotion, ForcingTerms, Glimm1D, Glimm2D, HarmonicRoll, TankMotion
from sloshing import _kernels as kernels
from sloshing import _kernels2d as kernels2d
from sloshing.riemann import sample, star_state

from conftest import GRAVITY, assert_bit_identical, cambered_deck, on_each_thread_count
from solver_checks import (assert_conserved, assert_distribution, assert_on_target,
                           assert_open_boundary_over_starts, require_threads)

# Dam break (test_dam_break.py): 1 m against 0.1 m, 2 m of channel, 0.2 s.
DAM_T = 0.2
DAM_LENGTH = 2.0


def grid(solver):
    """Cell-centre coordinates (x, y) as (nx, ny) arrays."""
    return np.meshgrid(solver.cell_x, solver.cell_y, indexing="ij")


def exact_dam_break(xi):
    return sample(1.0, 0.0, 0.1, 0.0, xi, GRAVITY)


def total_variation():
    h, u = exact_dam_break(np.linspace(-10.0, 10.0, 20001))
    return np.sum(np.abs(np.diff(h))), np.sum(np.abs(np.diff(u)))


# ---- dam breaks ------------------------------------------------------------------------------
# Reference: the exact self-similar solution (sloshing.riemann.sample). Random choice copies exact
# states, so its L1 error is where it puts the waves, a few cells (test_dam_break.py); with the
# dimensional splitting a wave along a grid axis sees only trivial problems across it, so the
# 1-D bound, 3 dx times the total variation, must hold on every row. Where a wave lands is a
# random-choice statistic: judged over 20 sequence starts, median and every start. Open sides;
# the waves stay < 0.9 m from the dam.
STARTS = range(1, 21)


@pytest.mark.parametrize("axis", ["x", "y"])
@pytest.mark.parametrize("n", [100, 400])
def test_dam_break_along_an_axis_is_the_1d_solution_on_every_row(axis, n):
    """Every start: nothing moves across, every row is the same row, the Courant number holds.
    L1 errors over 20 starts, in dx TV, median [range], measured: depth 0.83 [0.39, 1.66],
    0.91 [0.55, 1.79] along x at 100 and 400 cells, 0.90 [0.38, 2.37], 1.18 [0.55, 2.72] along
    y; velocity 0.77 [0.30, 1.49], 0.59 [0.40, 1.31], 0.80 [0.29, 2.23], 0.94 [0.40, 2.30].
    Allowed: every start within the 1-D bound 3, the median within 1.5 (the 1-D median
    measured 0.3-1.1). Catches a sweep that mixes rows or samples the wrong face, a wrong
    wave speed, and a sequence pair that repeats in both sweeps."""
    across = 4
    variation_h, variation_u = total_variation()
    errors_h, errors_u = [], []
    for start in STARTS:
        if axis == "x":
            solver = Glimm2D(n, across, DAM_LENGTH, across * DAM_LENGTH / n, g=GRAVITY,
                             boundary="open", sequence_start=start)
        else:
            solver = Glimm2D(across, n, across * DAM_LENGTH / n, DAM_LENGTH, g=GRAVITY,
                             boundary="open", sequence_start=start)
        x, y = grid(solver)
        along = x if axis == "x" else y
        h, u, v = solver.run(np.where(along < 0.0, 1.0, 0.1), np.zeros_like(x),
                             np.zeros_like(x), DAM_T)
        normal, tangential = (u, v) if axis == "x" else (v, u)
        if axis == "y":
            h, normal = h.T, normal.T           # rows along the dam-break direction
        cells = solver.cell_x if axis == "x" else solver.cell_y
        exact_h, exact_u = exact_dam_break(cells / DAM_T)
        assert solver.max_courant <= solver.cfl + 1e-12
        assert np.max(np.abs(tangential)) == 0.0          # nothing moves across
        assert np.ptp(h, axis=1).max() == 0.0             # every row the same
        errors_h.append(np.sum(np.abs(h[:, 0] - exact_h)) / variation_h)
        errors_u.append(np.sum(np.abs(normal[:, 0] - exact_u)) / variation_u)
    assert_distribution(errors_h, 1.5, 3.0, "depth L1 / (dx TV)")
    assert_distribution(errors_u, 1.5, 3.0, "velocity L1 / (dx TV)")


@pytest.mark.parametrize("n", [50, 100])
def test_diagonal_dam_break_follows_the_1d_solution_across_the_dam(n):
    """A 45-degree dam x + y = 0 on a square grid (4 m x 4 m, open sides). Reference: the 1-D
    solution in xi = (x + y) / sqrt(2) with the normal velocity u_n = (u + v) / sqrt(2) and no
    tangential one. Compared on the inner square |x|, |y| < 0.8 m, which the sides'
    zero-gradient ghosts (not exact for an oblique wave) cannot reach in 0.2 s (speeds < 5.4 m/s
    from 2 m away). Measure: the L1 error over that square per metre of dam in it (2.26 m), the
    1-D L1 error of a profile across the dam, in dx TV (dx the grid step, sqrt(2) times the
    staircase's step along xi). The staircase dam is sampled by both sweeps, so a wave is
    placed within about a cell in each direction. Over 20 sequence starts, median [range], at
    50 and 100 cells: depth 0.60 [0.38, 0.82], 0.83 [0.62, 1.46]; normal velocity
    0.61 [0.35, 0.89], 0.89 [0.57, 1.60]; the splitting's tangential velocity (it lives at the
    staircase fronts only) 0.58 [0.36, 0.74], 0.64 [0.52, 0.97]. Allowed, as along the axes:
    every start 3, the median 1.5. Catches a sweep order that is not alternated (the
    staircase's error then builds up on one side) and a tangential velocity not carried."""
    length = 4.0
    variation_h, variation_u = total_variation()
    errors = {"h": [], "u": [], "t": []}
    for start in STARTS:
        solver = Glimm2D(n, n, length, length, g=GRAVITY, boundary="open", sequence_start=start)
        x, y = grid(solver)
        xi = (x + y) / math.sqrt(2.0)
        h, u, v = solver.run(np.where(xi < 0.0, 1.0, 0.1), np.zeros_like(x), np.zeros_like(x),
                             DAM_T)
        assert solver.max_courant <= solver.cfl + 1e-12
        exact_h, exact_u = exact_dam_break(xi / DAM_T)
        inner = (np.abs(x) < 0.8) & (np.abs(y) < 0.8)
        per_dx_tv = solver.dx * solver.dy / (math.sqrt(2.0) * 1.6) / solver.dx
        normal = (u + v) / math.sqrt(2.0)
        tangential = (v - u) / math.sqrt(2.0)
        errors["h"].append(np.sum(np.abs(h - exact_h)[inner]) * per_dx_tv / variation_h)
        errors["u"].append(np.sum(np.abs(normal - exact_u)[inner]) * per_dx_tv / variation_u)
        errors["t"].append(np.sum(np.abs(tangential)[inner]) * per_dx_tv / variation_u)
    for name, values in errors.items():
        assert_distribution(values, 1.5, 3.0, f"{name} L1 / (dx TV)")


def test_circular_dam_break_stays_close_to_radially_symmetric():
    """1 m inside r < 0.5 m, 0.1 m outside, walls at +-1 m, 0.12 s (before the shock reaches the
    walls), 64 x 64 cells. No exact solution; the measure of symmetry: the spread over cells at
    the same radius (bins one cell wide), the rms of the within-bin standard deviation of the
    depth relative to the initial jump 0.9 m (random choice puts a front within about a cell,
    and a cell-wide bin straddles it), and the rms azimuthal velocity relative to the rms
    radial one. Over 20 sequence starts, median [range]: spread 4.5 % [4.0, 5.7], azimuthal
    13.2 % [11.9, 14.3] (at 128 cells, one start: 4.1 % and 12 %: they fall with the cell).
    Allowed: every start 6 % and 20 % (as before, for one start), the median 5 % and 15 %.
    Catches an x-sweep and a y-sweep that are not the same sweep (the front would go out
    faster along one axis) and a sweep order that favours one axis."""
    n = 64
    spreads, azimuthals = [], []
    for start in STARTS:
        solver = Glimm2D(n, n, 2.0, 2.0, g=GRAVITY, sequence_start=start)
        x, y = grid(solver)
        r = np.hypot(x, y)
        h, u, v = solver.run(np.where(r < 0.5, 1.0, 0.1), np.zeros_like(x), np.zeros_like(x),
                             0.12)
        bins = np.floor(r / solver.dx).astype(int)
        spread = [np.std(h[bins == b]) for b in range(int(0.9 / solver.dx))
                  if np.count_nonzero(bins == b) >= 4]
        spreads.append(np.sqrt(np.mean(np.square(spread))) / 0.9)
        radial = (u * x + v * y) / r
        azimuthal = (v * x - u * y) / r
        azimuthals.append(np.sqrt(np.mean(azimuthal ** 2)) / np.sqrt(np.mean(radial ** 2)))
        # the shock has gone out to about the same radius along the axes and the diagonals
        assert np.sqrt(np.mean(radial ** 2)) > 0.5
    for name, values, median_bound, bound in (("depth spread", spreads, 0.05, 0.06),
                                              ("azimuthal / radial", azimuthals, 0.15, 0.20)):
        assert_distribution(values, median_bound, bound, name)


# ---- sloshing modes --------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("m, n", [(1, 0), (0, 1), (1, 1)])
def test_first_modes_of_a_rectangular_tank_ring_at_the_long_wave_period(m, n):
    """Reference: linear long waves in a closed rectangular tank, T = 2 / (sqrt(g h)
    sqrt((m/Lx)^2 + (n/Ly)^2)) (plain shallow water, no dispersion). Initial condition: the
    standing wave cos(m pi X / Lx) cos(n pi Y / Ly) of amplitude 1e-3 h (linear), at rest.
    Probe: the projection of the surface on the mode shape; period from the mean spacing of
    its up- and down-crossings over four periods. As in 1-D the error is O(dx / L) (wall
    reflection resolved to a cell). Over 8 sequence starts at 128 x 64 cells, median [range]:
    -0.40 % [-0.45, -0.38], -0.78 % [-0.80, -0.71], -0.44 % [-0.49, -0.42] (1-D at 64 cells
    across: 0.9 %). Allowed: 1 %, the median and every start. Slow: 8 runs of ~2300 steps of
    8192 cells per mode (10-20 s a mode). Catches a wrong wave speed along either axis and a
    wall that reflects late."""
    errors = [mode_period_error(m, n, start) for start in range(1, 9)]
    assert_distribution(errors, 0.01, 0.01, "period error")


def mode_period_error(m, n, sequence_start):
    """The relative error of the (m, n) mode's period, one sequence start."""
    depth, length_x, length_y = 0.1, 2.0, 1.0
    solver = Glimm2D(128, 64, length_x, length_y, g=GRAVITY, sequence_start=sequence_start)
    x, y = grid(solver)
    shape = np.cos(m * math.pi * (x / length_x + 0.5)) * np.cos(n * math.pi * (y / length_y + 0.5))
    period = 2.0 / (math.sqrt(GRAVITY * depth) * math.hypot(m / length_x, n / length_y))
    times = np.linspace(0.0, 4.0 * period, 401)
    h = depth + 1e-3 * depth * shape
    u = np.zeros_like(h)
    v = np.zeros_like(h)
    signal = [np.sum((h - depth) * shape)]
    for t0, t1 in zip(times[:-1], times[1:]):
        h, u, v = solver.run(h, u, v, t1, t_start=t0)
        signal.append(np.sum((h - depth) * shape))
    signal = np.array(signal) - np.mean(signal)
    spacings = []
    for rising in (True, False):
        if rising:
            at = np.flatnonzero((signal[:-1] < 0.0) & (signal[1:] >= 0.0))
        else:
            at = np.flatnonzero((signal[:-1] >= 0.0) & (signal[1:] < 0.0))
        crossings = times[at] - signal[at] * (times[at + 1] - times[at]) \
            / (signal[at + 1] - signal[at])
        spacings.extend(np.diff(crossings))
    assert len(spacings) >= 6
    return np.mean(spacings) / period - 1.0


# ---- equilibria (well balance) ---------------------------------------------------------------
# At rest a step changes the state by rounding only: ~1e-16 relative per operation over some
# hundred steps, times wave speeds of ~2 m/s: below 1e-12 (measured 3e-13 - 1.4e-12 m/s after
# 740-920 steps; these runs take about 300), 5e-12 allowed.
ROUNDING_VELOCITY = 5e-12   # m/s
ROUNDING_DEPTH = 1e-12      # m


@pytest.mark.parametrize("fill, motion", [
    (0.5, DeckMotion(roll=math.radians(5.0), pitch=math.radians(2.0))),
    (0.3, DeckMotion(roll=math.radians(5.0), pitch=math.radians(2.0))),
    (0.5, DeckMotion(pitch=math.radians(-3.0), surge_acc=0.2, sway_acc=0.3, heave_acc=0.5)),
    (0.5, TankMotion(roll=0.1)),
], ids=["heel-trim", "heel-trim-wedge", "trim-accelerations", "tank-motion-heel"])
def test_steady_heel_and_trim_over_cambered_floor_with_solids_stay_at_rest(fill, motion):
    solver = cambered_deck()
    h_eq, u_eq, v_eq = solver.hydrostatic_state(fill_depth=fill, motion=motion)
    dry = (h_eq == 0.0) & ~solver.solid
    assert np.count_nonzero(dry) > 40          # part of the floor is above the surface
    assert np.all(h_eq[solver.solid] == 0.0)
    h, u, v = solver.run(h_eq, u_eq, v_eq, 20.0, motion)
    assert solver.steps > 200
    assert np.max(np.abs(u)) < ROUNDING_VELOCITY
    assert np.max(np.abs(v)) < ROUNDING_VELOCITY
    assert np.max(np.abs(h - h_eq)) < ROUNDING_DEPTH
    assert np.array_equal(h > 0.0, h_eq > 0.0)   # no shoreline cell has moved


def test_hydrostatic_surface_is_the_tilted_plane():
    # Reference: under heel phi and trim theta the free surface is normal to g in ship axes:
    # h + b = level - x tan(theta) / cos(phi) ... in ship axes z_surface = c + x g_x / g_z +
    # y g_y / g_z with g_ship = (g sin(theta), -g sin(phi) cos(theta), -g cos(phi) cos(theta)):
    # dz/dx = tan(theta) / cos(phi), dz/dy = -tan(phi). Algebra: rel 1e-12 on the slopes.
    roll, pitch = math.radians(4.0), math.radians(1.5)
    solver = Glimm2D(30, 12, 15.0, 6.0, g=GRAVITY, floor_z=-2.0)
    h, _, _ = solver.hydrostatic_state(fill_depth=1.0, motion=DeckMotion(roll=roll, pitch=pitch))
    assert np.all(h > 0.0)
    slope_x = np.diff(h, axis=0) / solver.dx
    slope_y = np.diff(h, axis=1) / solver.dy
    assert slope_x == pytest.approx(np.full_like(slope_x, math.tan(pitch) / math.cos(roll)),
                                    rel=1e-10)
    assert slope_y == pytest.approx(np.full_like(slope_y, -math.tan(roll)), rel=1e-10)


# ---- volume bookkeeping ----------------------------------------------------------------------
def rolling_deck(**options):
    """A 24 m x 12 m deck filled 0.6 m, rolled and pitched: sloshing with shorelines."""
    solver = Glimm2D(48, 24, 24.0, 12.0, g=GRAVITY, floor_z=-3.0, **options)
    h, u, v = solver.hydrostatic_state(fill_depth=0.6)

    def motion(t):
        return DeckMotion(roll=0.05 * math.sin(2.0 * t), roll_rate=0.1 * math.cos(2.0 * t),
                          roll_acc=-0.2 * math.sin(2.0 * t), pitch=0.03 * math.sin(1.3 * t),
                          pitch_rate=0.039 * math.cos(1.3 * t),
                          pitch_acc=-0.0507 * math.sin(1.3 * t))
    return solver, h, u, v, motion


def test_rolling_deck_keeps_its_volume_with_the_conservative_scheme():
    """The rolled and pitched deck with shorelines, scheme="conservative" and the correction
    off. Reference: exact conservation with walls - the volume is the start volume (plus what
    the dry-depth clipping moved) to rounding (solver_checks: 2 eps x (sweeps + cells) of it).
    Measured: -2.2e-14 of the 172.8 m^3, 0.04 of the bound, no clipping. Catches a flux that
    differs between the two cells of a face, a wall that passes water and a transposition
    that drops a line."""
    solver, h, u, v, motion = rolling_deck(scheme="conservative", volume_correction=False)
    volume = solver.volume(h)
    h1, u1, v1 = solver.run(h, u, v, 8.0, motion)
    assert np.max(np.abs(u1)) > 0.1
    assert solver.boundary_inflow == 0.0
    assert_conserved(solver, volume, h1)


def test_rolling_deck_glimm_hands_back_sampling_noise_only():
    """The same deck with Glimm and the correction on, over 20 sequence starts (deck water).
    Bookkeeping, every start: the volume is the start volume to rounding (the target with
    walls). What the correction hands back is the sampling's volume error: a cell's worth of
    the 0.1 m waves along the 24 m deck is 0.7 % of the 172.8 m^3. Measured, of the volume:
    median -0.23 %, range [-1.29, +1.32]. Allowed: the median within 1 % (the bound the
    correction-off median is held to, test_glimm_statistics), every start within 3 % (about
    twice the measured; the trust limit of a run is 5 %). Catches a sampler that loses or gains
    water at the shorelines or the walls every step."""
    handed_back = []
    for start in STARTS:
        solver, h, u, v, motion = rolling_deck(sequence_start=start)
        volume = solver.volume(h)
        h1, u1, v1 = solver.run(h, u, v, 8.0, motion)
        assert np.max(np.abs(u1)) > 0.1
        assert solver.boundary_inflow == 0.0
        assert_on_target(solver, volume, h1)
        handed_back.append(solver.volume_added / volume)
    assert_distribution(handed_back, 0.01, 0.03, "handed back / volume")


OPEN_END = {"x_min": "wall", "x_max": "open", "y_min": "wall", "y_max": "wall"}
H_STAR, U_STAR = star_state(1.0, 0.0, 0.1, 0.0, GRAVITY)
SHOCK_SPEED = H_STAR * U_STAR / (H_STAR - 0.1)


def open_end_dam_break(**options):
    """A dam break along x in a 2 m x 0.5 m channel (200 x 4 cells), open at x_max only, 0.5 s:
    the solver, start volume and final depths; the exact outflow (the star discharge h* u*
    times the width once the Stoker shock has reached the open end), the outflow's change when
    the shock arrives a cell early or late, and the volume of the 0.3 m bore over a cell."""
    solver = Glimm2D(200, 4, 2.0, 0.5, g=GRAVITY, boundary=OPEN_END, **options)
    x, _ = grid(solver)
    h0 = np.where(x < 0.0, 1.0, 0.1)
    h, _, _ = solver.run(h0, np.zeros_like(h0), np.zeros_like(h0), 0.5)
    width = solver.length_y
    exact = -H_STAR * U_STAR * (0.5 - 1.0 / SHOCK_SPEED) * width
    per_cell = H_STAR * U_STAR * solver.dx / SHOCK_SPEED * width
    bore_cell = (H_STAR - 0.1) * solver.dx * width
    return solver, solver.volume(h0), h, exact, per_cell, bore_cell


def test_open_end_outflow_is_the_star_discharge_and_conserved_by_the_conservative_scheme():
    """The open-end channel with scheme="conservative" and the correction off. Reference (as
    test_glimm_conservation for 1-D): the exact outflow, within 3 cells' worth of the shock's
    arrival, and exact conservation: the volume is start + boundary flow to rounding
    (solver_checks). Measured: outflow 0.12 cells' worth from the exact; balance 0.02 of the
    bound (1.9e-14 of the volume). Catches an open side's flux that is counted but not applied,
    or counted over the wrong width."""
    solver, volume0, h, exact, per_cell, _ = open_end_dam_break(scheme="conservative",
                                                               volume_correction=False)
    assert solver.boundary_inflow == pytest.approx(exact, abs=3 * per_cell)
    assert_conserved(solver, volume0, h)


def test_open_end_glimm_outflow_and_hand_back_over_sequence_starts():
    """The open-end channel with Glimm, with and without the correction, over 20 sequence
    starts. Reference: the exact outflow (random choice places the shock within a few cells)
    and the sampling's volume error, a few bore-cells (0.3 m x dx x the width). Measured,
    median [range]: outflow error in cells' worth -0.26 [-1.08, +0.64] on, -0.40 [-1.51, +0.68]
    off; handed back (on) -1.86 [-3.21, +0.20] bore-cells; kept beyond the boundary flow
    (off) +1.38 [-0.43, +2.67]. Allowed, as in 1-D: outflow every start 3 cells, median 1;
    volume every start 5 bore-cells, median 3. Bookkeeping (on): the volume is
    start + boundary flow to rounding. Catches a shock at the wrong speed, an outflow sampled
    off the face and a sampler that loses water at an open side."""
    assert_open_boundary_over_starts(
        lambda correction, start: open_end_dam_break(volume_correction=correction,
                                                     sequence_start=start), STARTS)


# ---- friction --------------------------------------------------------------------------------
@pytest.mark.parametrize("correction", [True, False], ids=["corrected", "uncorrected"])
def test_manning_decay_of_a_uniform_stream_is_the_exact_one(correction):
    # A uniform stream (h = 0.5 m, (u, v) = (2, 1) m/s) over a flat bed, all sides open, so it
    # stays uniform. Reference: du/dt = -g n^2 |U| u / h^(4/3), whose solution keeps the
    # direction and has 1/|U| = 1/|U0| + g n^2 t / h^(4/3). The implicit step makes 1/|U| grow
    # by exactly dt g n^2 / h^(4/3) per step, so the discrete solution is the exact one to
    # rounding: rel 1e-12. The depth stays exactly the same without the volume correction too
    # (the open sides' fluxes cancel and the sweeps see only trivial problems).
    manning, depth, t_end = 0.03, 0.5, 5.0
    solver = Glimm2D(8, 6, 8.0, 6.0, g=GRAVITY, boundary="open", manning=manning,
                     volume_correction=correction)
    shape = (8, 6)
    h, u, v = solver.run(np.full(shape, depth), np.full(shape, 2.0), np.full(shape, 1.0), t_end)
    speed = 1.0 / (1.0 / math.hypot(2.0, 1.0) + GRAVITY * manning ** 2 * t_end
                   / depth ** (4.0 / 3.0))
    assert solver.steps > 20
    assert np.all(h == depth)
    assert np.hypot(u, v) == pytest.approx(np.full(shape, speed), rel=1e-12)
    assert v / u == pytest.approx(np.full(shape, 0.5), rel=1e-12)


# ---- loads -----------------------------------------------------------------------------------
def test_loads_of_an_x_uniform_state_are_length_times_the_1d_loads():
    # Reference: Glimm1D.loads of the same cross-section (floor pressure and side walls with the
    # same hydrostatic extrapolation); the 2-D sums add length_x / dx equal copies: rel 1e-12.
    # The end walls' forces cancel (force_x to rounding).
    motion = TankMotion(roll=0.1, roll_rate=0.05, roll_acc=0.02, sway_acc=0.3, heave_acc=-0.4)
    tank = Glimm1D(50, 10.0, g=GRAVITY, floor_z=-2.0, center_y=0.7)
    h1, _ = tank.hydrostatic_state(fill_depth=1.0, motion=TankMotion(roll=0.1))
    v1 = np.random.default_rng(1).normal(size=50) * 0.3
    force_y, force_z, roll_moment = tank.loads(h1, v1, motion)
    length_x = 3.5
    deck = Glimm2D(7, 50, length_x, 10.0, g=GRAVITY, floor_z=-2.0, center_y=0.7, center_x=1.3)
    h = np.tile(h1, (7, 1))
    loads = deck.loads(h, np.zeros_like(h), np.tile(v1, (7, 1)), motion)
    assert loads.force_y == pytest.approx(length_x * force_y, rel=1e-12)
    assert loads.force_z == pytest.approx(length_x * force_z, rel=1e-12)
    assert loads.roll_moment == pytest.approx(length_x * roll_moment, rel=1e-12)
    assert abs(loads.force_x) < 1e-12 * abs(loads.force_z)
    # the same through a DeckMotion of that roll
    assert deck.loads(h, np.zeros_like(h), np.tile(v1, (7, 1)),
                      DeckMotion.from_tank_motion(motion)) == loads


def test_trimmed_deck_at_rest_pushes_forward_with_its_apparent_weight():
    # At rest the water's load on the ship is its apparent weight rho V g_ship: with trim theta
    # (bow down, positive) force_x = rho V g sin(theta), force_z = -rho V g cos(theta); the end
    # walls' hydrostatic forces of the linear surface give exactly that (rel 1e-12), and the
    # water is deeper forward.
    pitch = math.radians(2.0)
    solver = Glimm2D(40, 10, 20.0, 5.0, g=GRAVITY, floor_z=-2.0)
    motion = DeckMotion(pitch=pitch)
    h, u, v = solver.hydrostatic_state(fill_depth=0.5, motion=motion)
    assert h[-1, 0] > h[0, 0]
    loads = solver.loads(h, u, v, motion)
    weight = solver.density * solver.volume(h) * GRAVITY
    assert loads.force_x == pytest.approx(weight * math.sin(pitch), rel=1e-12)
    assert loads.force_z == pytest.approx(-weight * math.cos(pitch), rel=1e-12)
    assert loads.force_y == 0.0


# ---- forcing ---------------------------------------------------------------------------------
def test_forcing_without_pitch_is_the_1d_forcing_bit_for_bit():
    rng = np.random.default_rng(3)
    for _ in range(50):
        roll, rate, acc, sway, heave = rng.normal(size=5) * [0.3, 0.2, 0.1, 1.0, 1.0]
        terms = ForcingTerms(**{name: bool(rng.integers(2)) for name in (
            "heel_gravity", "translation", "roll_acceleration", "normal_roll_acceleration",
            "centripetal", "coriolis")})
        weights = terms.weights()
        a0, ay, az, n0, ny, nz, nv = kernels.forcing_coefficients(roll, rate, acc, sway, heave,
                                                                  GRAVITY, weights)
        c = np.zeros((3, 6))
        kernels2d.deck_forcing_coefficients2d(roll, rate, acc, 0.0, 0.0, 0.0, 0.0, sway, heave,
                                              GRAVITY, weights, c)
        assert (c[1, 0], c[1, 2], c[1, 3], c[2, 0], c[2, 2], c[2, 3], c[2, 5]) \
            == (a0, ay, az, n0, ny, nz, nv)
        assert np.all(c[0] == 0.0) and c[1, 1] == 0.0 and c[2, 1] == 0.0
        assert c[1, 4] == 0.0 and c[2, 4] == 0.0


def test_forcing_is_the_rigid_body_apparent_acceleration_with_pitch():
    # Reference: the earth-frame acceleration of a point fixed in the ship, by central
    # differences of its position p(t) = G(t) + R(t) r (R = R_y(pitch) R_x(roll), step 1e-4 s,
    # error ~1e-8 relative), then f = R^T (g_earth - p''); the Coriolis term against
    # -2 omega x v with omega from differenced attitudes. Allowed: rel 1e-6 of g.
    def attitude(t):
        roll = 0.2 * math.sin(1.1 * t) + 0.05 * t
        pitch = 0.1 * math.cos(0.7 * t) - 0.03 * t * t
        cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
        rot_x = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
        rot_y = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
        return roll, pitch, rot_y @ rot_x

    def centre(t):
        return np.array([0.3 * t * t, -0.2 * math.sin(2 * t), 0.1 * math.cos(t)])

    step = 1e-4
    r = np.array([3.0, -2.0, 1.5])
    velocity = np.array([0.7, -0.4, 0.0])
    for t in (0.3, 1.7):
        roll, pitch, rotation = attitude(t)
        rolls = [attitude(t + k * step)[0] for k in (-1, 0, 1)]
        pitches = [attitude(t + k * step)[1] for k in (-1, 0, 1)]
        d1 = lambda f: (f[2] - f[0]) / (2 * step)              # noqa: E731
        d2 = lambda f: (f[2] - 2 * f[1] + f[0]) / step ** 2     # noqa: E731
        centres = [centre(t + k * step) for k in (-1, 0, 1)]
        accel_g = (centres[2] - 2 * centres[1] + centres[0]) / step ** 2
        motion = DeckMotion(roll=roll, roll_rate=d1(rolls), roll_acc=d2(rolls), pitch=pitch,
                            pitch_rate=d1(pitches), pitch_acc=d2(pitches), surge_acc=accel_g[0],
                            sway_acc=accel_g[1], heave_acc=accel_g[2])
        points = [centre(t + k * step) + attitude(t + k * step)[2] @ r for k in (-1, 0, 1)]
        point_acc = (points[2] - 2 * points[1] + points[0]) / step ** 2
        expected = rotation.T @ (np.array([0.0, 0.0, -GRAVITY]) - point_acc)
        # body angular velocity from the attitude: skew(omega) = R^T dR/dt
        d_rotation = (attitude(t + step)[2] - attitude(t - step)[2]) / (2 * step)
        skew = rotation.T @ d_rotation
        omega = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
        coriolis = -2.0 * np.cross(omega, velocity)
        solver = Glimm2D(2, 2, 1.0, 1.0, g=GRAVITY)
        for terms, total in ((ForcingTerms(), expected),
                             (ForcingTerms(coriolis=True), expected + coriolis)):
            solver.terms = terms
            solver._weights = terms.weights()
            c = solver.forcing_coefficients(motion)
            basis = np.array([1.0, r[0], r[1], r[2], velocity[0], velocity[1]])
            fx, fy, normal = c @ basis
            assert [fx, fy, -normal] == pytest.approx(list(total), rel=1e-6, abs=1e-6 * GRAVITY)


# ---- determinism and threads -----------------------------------------------------------------
def test_threads_and_serial_give_bit_identical_results():
    """Serially, on one numba thread and on all of them: the same bits (state and volume
    correction), in a rolled and pitched deck with shorelines. Reference: the serial run. The
    parallel runs must really use more than one thread (solver_checks: each sweep has two
    chunks of lines here; skipped on one core). Catches chunk boundaries that split or repeat a
    line and sums formed in thread order."""
    solver = rolling_deck()[0]
    require_threads([kernels2d._chunking2d(solver.ny, solver.nx)[1],
                     kernels2d._chunking2d(solver.nx, solver.ny)[1]])

    def run(parallel):
        solver, h, u, v, motion = rolling_deck(parallel=parallel)
        h, u, v = solver.run(h, u, v, 6.0, motion)
        return h, u, v, solver.volume_added, solver.sequence_index

    results = on_each_thread_count(run)
    assert np.max(np.abs(results[0][1])) > 0.05
    assert_bit_identical(results)




def tiled_deck_run(parallel, tile_chunks, monkeypatch, scheme="glimm"):
    """A 157 x 70 deck (neither a multiple of a chunk's lines: the y-sweeps have 11 chunks of 15
    lines, the last of 7, the x-sweeps 9 chunks of 8 lines, the last of 6) with a floor step,
    solid cells, an open side, a source and a sink and friction, heeled and rolled, for 2 s
    with ``TILE_CHUNKS_2D`` = ``tile_chunks``: (h, u, v, steps, diagnostics, source_passed)."""
    from sloshing.sources import CellSources
    monkeypatch.setattr(kernels2d, "TILE_CHUNKS_2D", tile_chunks)
    nx, ny = 157, 70
    elevation = np.zeros((nx, ny))
    elevation[60:80, :] = 0.1
    solid = np.zeros((nx, ny), dtype=bool)
    solid[20:26, 30:40] = True
    solid[-2:, -3:] = True
    solver = Glimm2D(nx, ny, 40.0, 16.0, g=GRAVITY, floor_z=-3.0, floor_elevation=elevation,
                     solid=solid, manning=0.02, parallel=parallel, scheme=scheme,
                     boundary={"x_min": "wall", "x_max": "open", "y_min": "wall",
                               "y_max": "wall"})
    h, u, v = solver.hydrostatic_state(fill_depth=0.3, motion=TankMotion(roll=0.1))
    sources = CellSources.of([([5 * ny + 5, 5 * ny + 6], [1.0, 2.0], 0.2, (0.5, -0.3)),
                              ([100 * ny + 50], [1.0], -0.05, (0.0, 0.0))])
    h, u, v = solver.run(h, u, v, 2.0, HarmonicRoll(0.1, 4.0), sources=sources)
    return h, u, v, solver.steps, solver._diagnostics.copy(), solver.source_passed.copy()


@pytest.mark.parametrize("parallel", [False, True])
def test_tiles_give_the_result_of_one_tile(parallel, monkeypatch):
    """The second sweep of a step does its faces and cells tile by tile in tile records; the
    result is the same bits whatever the tile (the chunks, which fix every sum, stay the same).
    Reference: the same run with one tile for the whole grid (the records of the whole sweep);
    tiles of 1 and 3 chunks, neither dividing the chunks of either sweep, must give it exactly
    (atol 0, state, diagnostics and the sources' volumes): a tile record read at the wrong
    offset or a tile's last line dropped would not."""
    assert [kernels2d._chunking2d(70, 157)[1], kernels2d._chunking2d(157, 70)[1]] == [9, 11]
    runs = [tiled_deck_run(parallel, tiles, monkeypatch) for tiles in (1000, 1, 3)]
    assert runs[0][3] > 30 and np.max(np.abs(runs[0][1])) > 0.05
    assert_bit_identical(runs)

def test_sequence_start_reproduces_a_run_and_the_index_carries_on():
    runs = []
    for start in (4, 4, 5):
        solver = Glimm2D(24, 16, 6.0, 4.0, g=GRAVITY, sequence_start=start)
        x, y = grid(solver)
        h0 = np.where(np.hypot(x - 1.0, y) < 1.0, 0.5, 0.2)
        h, u, v = solver.run(h0, np.zeros_like(h0), np.zeros_like(h0), 1.0,
                             HarmonicRoll(0.05, 3.0))
        assert solver.sequence_index == start + solver.steps
        runs.append(h)
    assert np.array_equal(runs[0], runs[1])
    assert not np.array_equal(runs[0], runs[2])


# ---- bad input -------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, message", [
    (dict(nx=1), "nx"),
    (dict(ny=2.5), "ny"),
    (dict(length_x=-1.0), "length_x"),
    (dict(length_y=float("nan")), "length_y"),
    (dict(cfl=0.7), "cfl"),
    (dict(boundary="periodic"), "boundary"),
    (dict(boundary={"x_min": "wall", "x_max": "wall", "y_min": "wall"}), "boundary"),
    (dict(boundary={"x_min": "wall", "x_max": "wall", "y_min": "wall", "y_max": "wall",
                    "z": "wall"}), "boundary"),
    (dict(boundary={"x_min": "wall", "x_max": "sea", "y_min": "wall", "y_max": "wall"}),
     "x_max"),
    (dict(floor_elevation=np.zeros((3, 4))), "floor_elevation"),
    (dict(floor_elevation=np.full((4, 3), np.nan)), r"floor_elevation\[0, 0\]"),
    (dict(solid=np.zeros((3, 3), dtype=bool)), "solid"),
    (dict(solid=np.zeros((4, 3))), "solid"),
    (dict(manning=-0.01), "manning"),
    (dict(k1=5, k2=5), "k1, k2"),
    (dict(k1_y=10), "k1, k1_y"),
    (dict(center_x=float("inf")), "center_x"),
    (dict(sequence_start=-1), "sequence_start"),
    (dict(density=0.0), "density"),
])
def test_bad_solver_arguments_are_named(kwargs, message):
    arguments = dict(nx=4, ny=3, length_x=2.0, length_y=1.0)
    arguments.update(kwargs)
    with pytest.raises(ValueError, match=message):
        Glimm2D(**arguments)


def test_bad_states_are_named():
    solid = np.zeros((4, 3), dtype=bool)
    solid[1, 2] = True
    solver = Glimm2D(4, 3, 2.0, 1.0, solid=solid)
    ones, zeros = np.ones((4, 3)), np.zeros((4, 3))
    dry_solid = np.where(solid, 0.0, 1.0)
    bad = dry_solid.copy()
    bad[2, 1] = -0.5
    with pytest.raises(ValueError, match=r"h0\[2, 1\] = -0.5"):
        solver.run(bad, zeros, zeros, 1.0)
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"h0\[2, 1\] = nan"):
        solver.run(bad, zeros, zeros, 1.0)
    with pytest.raises(ValueError, match=r"h0\[1, 2\] = 1.0 in a solid cell"):
        solver.run(ones, zeros, zeros, 1.0)
    with pytest.raises(ValueError, match=r"v0\[0, 0\] = inf"):
        solver.run(dry_solid, zeros, np.full((4, 3), np.inf), 1.0)
    with pytest.raises(ValueError, match=r"u0 has shape \(3, 4\)"):
        solver.run(dry_solid, np.zeros((3, 4)), zeros, 1.0)
    with pytest.raises(ValueError, match="t_end"):
        solver.run(dry_solid, zeros, zeros, -1.0)
    with pytest.raises(ValueError, match="DeckMotion.pitch"):
        DeckMotion(pitch=float("nan"))
    with pytest.raises(TypeError, match="DeckMotion"):
        solver.run(dry_solid, zeros, zeros, 0.1, motion=lambda t: 0.1)
    with pytest.raises(ValueError, match="fill_depth"):
        solver.hydrostatic_state(fill_depth=-1.0)


def solid_block_dam_break(**options):
    """A dam break (1 m over x < -1 m, 0.1 m elsewhere) hitting a solid block in a walled
    4 m x 2 m deck of 40 x 20 cells, 1 s: the solver, the block, the start and final depths and
    velocities."""
    solid = np.zeros((40, 20), dtype=bool)
    solid[25:30, 5:15] = True
    solver = Glimm2D(40, 20, 4.0, 2.0, g=GRAVITY, solid=solid, **options)
    x, _ = grid(solver)
    h0 = np.where((x < -1.0) & ~solid, 1.0, np.where(solid, 0.0, 0.1))
    h, u, v = solver.run(h0, np.zeros_like(h0), np.zeros_like(h0), 1.0)
    return solver, solid, h0, h, u, v


def assert_block_stays_dry(solid, h, u, v):
    """No water ever enters the block; the bore piled up in front of it."""
    assert np.all(h[solid] == 0.0) and np.all(u[solid] == 0.0) and np.all(v[solid] == 0.0)
    return np.max(h[20:25, 5:15])


def test_solid_cells_stay_dry_and_walled_with_the_conservative_scheme():
    """Reference: exact conservation - none leaves the walled deck, so the volume is the start
    volume to rounding (solver_checks), scheme="conservative", correction off; the block's
    cells stay dry. Measured: balance 1.0e-14 of the 2.55 m^3 (0.02 of the bound); the bore in
    front of the block 0.72 m (piled up from 0.1 m). Catches a solid cell's face that passes
    water."""
    solver, solid, h0, h, u, v = solid_block_dam_break(scheme="conservative",
                                                       volume_correction=False)
    assert assert_block_stays_dry(solid, h, u, v) > 0.3
    assert_conserved(solver, solver.volume(h0), h)


def test_solid_cells_stay_dry_and_walled_with_glimm_over_sequence_starts():
    """Glimm with the correction over 20 sequence starts: the block dry in every start; the
    bore in front of it, median [range] 0.79 m [0.72, 0.92] (above 0.3 m in every start);
    bookkeeping: the volume is the start volume to rounding. What the correction hands back,
    in cells' worth of the 0.3 m bore across the 2 m deck (0.06 m^3, 2.4 % of the volume):
    median -1.2, range [-3.5, +1.1]. Allowed: the median 2.5, every start 7 (about twice the
    measured). Catches a sampler that loses water against a solid cell's face."""
    piled, handed_back = [], []
    for start in STARTS:
        solver, solid, h0, h, u, v = solid_block_dam_break(sequence_start=start)
        piled.append(assert_block_stays_dry(solid, h, u, v))
        assert_on_target(solver, solver.volume(h0), h)
        handed_back.append(solver.volume_added / (0.3 * solver.dx * solver.length_y))
    assert min(piled) > 0.3, piled
    assert_distribution(handed_back, 2.5, 7.0, "handed back, bore-cells")


def test_a_ring_of_solid_cells_is_a_wall_bit_for_bit():
    # The same deck with walls, and framed by a ring of solid cells one cell wide (same cell
    # size and positions): a face beside a solid cell is posed as a wall face, so the fluid
    # cells must get the same bits (without the volume correction, whose sum over the cells
    # runs over the ring's zeros too). The ring puts solid cells first and last on every line,
    # where the sweeps pose each line's end faces and update its last cell one at a time.
    nx, ny, dx, dy = 24, 12, 1.0, 1.0
    walled = Glimm2D(nx, ny, nx * dx, ny * dy, g=GRAVITY, floor_z=-3.0,
                     volume_correction=False)
    solid = np.ones((nx + 2, ny + 2), dtype=bool)
    solid[1:-1, 1:-1] = False
    framed = Glimm2D(nx + 2, ny + 2, (nx + 2) * dx, (ny + 2) * dy, g=GRAVITY, floor_z=-3.0,
                     solid=solid, boundary="open", volume_correction=False)
    x, y = grid(walled)
    h0 = 0.6 + 0.2 * np.exp(-((x - 3.0) ** 2 + (y + 1.0) ** 2))
    u0 = 0.1 * np.cos(y)
    v0 = -0.2 * np.sin(x / 4.0)
    motion = HarmonicRoll(0.05, 4.0)
    h, u, v = walled.run(h0, u0, v0, 3.0, motion)
    pad = [np.pad(a, 1) for a in (h0, u0, v0)]
    hf, uf, vf = framed.run(*pad, 3.0, motion)
    assert np.max(np.abs(v)) > 0.05
    assert framed.steps == walled.steps
    assert np.array_equal(hf[1:-1, 1:-1], h) and np.array_equal(uf[1:-1, 1:-1], u)
    assert np.array_equal(vf[1:-1, 1:-1], v)
    assert np.all(hf[solid] == 0.0) and framed.boundary_inflow == 0.0


def test_deep_fill_along_a_walled_direction_is_warned_once(caplog):
    # As Glimm1D: mean depth / length above SHALLOW_FILL_RATIO_LIMIT (0.15) along a direction
    # walled at both ends. 1 m over 10 m x 4 m: 0.25 across (y), 0.1 along (x).
    solver = Glimm2D(10, 4, 10.0, 4.0, g=GRAVITY)
    h0 = np.ones((10, 4))
    zeros = np.zeros_like(h0)
    with caplog.at_level("WARNING", logger="sloshing"):
        solver.run(h0, zeros, zeros, 0.1)
        solver.run(h0, zeros, zeros, 0.1)
    messages = [r.getMessage() for r in caplog.records if "fill ratio" in r.getMessage()]
    assert len(messages) == 1 and "h/L_y = 0.250" in messages[0] and "L_x" not in messages[0]
    caplog.clear()
    open_y = Glimm2D(10, 4, 10.0, 4.0, g=GRAVITY, boundary={"x_min": "wall", "x_max": "wall",
                                                            "y_min": "open", "y_max": "wall"})
    with caplog.at_level("WARNING", logger="sloshing"):
        open_y.run(h0, zeros, zeros, 0.1)
    assert not [r for r in caplog.records if "fill ratio" in r.getMessage()]


def test_2d_kernels_declare_the_1d_kernels_they_inline():
    """The 2-D kernels inline 1-D kernels, and numba's cache would keep stale copies of them
    after an edit of _kernels.py; they are cached only while _kernels.py has the digest they
    declare (see the note at the top of _kernels2d.py). Update KERNELS_1D_DIGEST when this
    fails."""
    from sloshing import _kernels2d
    current = _kernels2d.kernels_1d_digest()
    assert current == _kernels2d.KERNELS_1D_DIGEST, (
        f"sloshing/_kernels.py changed: set KERNELS_1D_DIGEST = {current!r} in "
        "sloshing/_kernels2d.py (until then the 2-D kernels are not cached)")
    assert _kernels2d.CACHE_2D
