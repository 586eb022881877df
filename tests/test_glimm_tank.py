"""The 1-D Glimm solver in a closed tank: bores at walls, free sloshing periods, equilibria under
steady forcing (well-balancing) and the response to each forcing term on its own."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from sloshing import ForcingTerms, Glimm1D, SloshingError, TankMotion
from sloshing import _kernels as kernels

from conftest import DEKAT_BREADTH, DEKAT_FLOOR_Z, GRAVITY, swe_first_mode_period

HEEL = math.radians(5.0)

# At rest the state is unchanged but for rounding: ~1e-16 relative per operation, accumulated over
# the ~1e4 steps of these runs and multiplied by wave speeds of a few m/s, stays below 1e-11.
ROUNDING_VELOCITY = 1e-11   # m/s
ROUNDING_DEPTH = 1e-11      # m


def first_mode(solver, depth, amplitude):
    """Cosine first-mode surface disturbance of zero volume over the wet cells."""
    shape = np.cos(math.pi * (solver.cell_y - solver.center_y + 0.5 * solver.length)
                   / solver.length)
    wet = depth > 0.0
    shape = np.where(wet, shape - shape[wet].mean(), 0.0)
    return depth + amplitude * shape


# ---- bores and sloshing ----------------------------------------------------------------------
def test_bore_reflecting_from_a_wall_has_rankine_hugoniot_height_and_speed():
    # A stream h1 = 1 m, u1 = 1 m/s runs into the wall at y = +5 m. Reference: Rankine-Hugoniot,
    # bore speed relative to the water ahead S_rel = sqrt(g h2 (h1 + h2) / (2 h1)), mass
    # (u1 - S_rel)(h2 - h1) = -h1 u1 with the water behind at rest.
    h1, u1 = 1.0, 1.0

    def mass_balance(h2):
        return (u1 - math.sqrt(GRAVITY * h2 * (h1 + h2) / (2 * h1))) * (h2 - h1) + h1 * u1

    h2 = brentq(mass_balance, h1 + 1e-9, 10.0, xtol=1e-15)
    speed = u1 - math.sqrt(GRAVITY * h2 * (h1 + h2) / (2 * h1))
    # Without the volume correction: it would spread the sampling's volume fluctuation (a bore
    # moving by one cell changes the volume by (h2 - h1) dy) over the tank as a level change.
    solver = Glimm1D(200, 10.0, g=GRAVITY, volume_correction=False)
    t_end = 1.0   # before the rarefaction from the other wall (4.1 m/s) meets the bore
    h, u = solver.run(np.full(200, h1), np.full(200, u1), t_end)
    y = solver.cell_y
    exact_front = 5.0 + speed * t_end
    dy = solver.cell_width
    behind = y > exact_front + 3 * dy
    # Behind the bore the cells hold the exact reflected state (sampled, not averaged), so the
    # depth agrees to the root finder's precision: rel 1e-12; the velocity is 0 to rounding.
    assert h[behind] == pytest.approx(np.full(behind.sum(), h2), rel=1e-12, abs=0)
    assert np.max(np.abs(u[behind])) < 1e-12
    rarefaction_head = -5.0 + (u1 + math.sqrt(GRAVITY * h1)) * t_end   # from the far wall
    ahead = (y > rarefaction_head + 3 * dy) & (y < exact_front - 3 * dy)
    assert ahead.sum() > 40
    assert np.all(h[ahead] == h1) and np.all(u[ahead] == u1)
    # The front sits within a few cells of its exact place (sequence discrepancy, see
    # test_dam_break); 3 cells allowed, 59 cells travelled.
    front = y[np.flatnonzero(h > 0.5 * (h1 + h2))[0]] - 0.5 * dy
    assert abs(front - exact_front) <= 3 * dy


@pytest.mark.parametrize("fill_ratio", [0.03, 0.13])
def test_free_first_mode_period_is_the_shallow_water_value(fill_ratio):
    # Reference: linear long waves, T = 2 b / sqrt(g h) (plain SWE has no dispersion). The wall
    # reflection is resolved only to a cell, so the error is O(dy / b): measured 2.0 %, 0.9 %,
    # 0.36 % at 32, 64, 128 cells. Allowed: dy / b, and a smaller error on the finer grid.
    breadth = DEKAT_BREADTH
    depth = fill_ratio * breadth
    period = swe_first_mode_period(breadth, depth)
    errors = []
    for n_cells in (64, 128):
        solver = Glimm1D(n_cells, breadth, g=GRAVITY)
        h0 = first_mode(solver, np.full(n_cells, depth), 0.01 * depth)
        times = np.linspace(0.0, 8.0 * period, 1601)
        history = solver.solve(h0, np.zeros(n_cells), times)
        signal = history.roll_moment - history.roll_moment.mean()
        up = np.flatnonzero((signal[:-1] < 0.0) & (signal[1:] >= 0.0))
        crossings = times[up] - signal[up] * (times[up + 1] - times[up]) \
            / (signal[up + 1] - signal[up])
        measured = np.mean(np.diff(crossings))
        error = abs(measured / period - 1.0)
        assert error <= 1.0 / n_cells, (n_cells, measured, period)
        errors.append(error)
    assert errors[1] < errors[0]


# ---- equilibria (well-balancing) -------------------------------------------------------------
def assert_stays_at_rest(solver, h_eq, motion, t_end):
    h, u = solver.run(h_eq, np.zeros_like(h_eq), t_end, motion)
    assert solver.steps > 1000
    assert np.max(np.abs(u)) < ROUNDING_VELOCITY
    assert np.max(np.abs(h - h_eq)) < ROUNDING_DEPTH
    assert np.array_equal(h > 0.0, h_eq > 0.0)   # the shoreline has not moved by a cell


def test_static_heel_fully_wet_plane_stays_at_rest():
    solver = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z)
    motion = TankMotion(roll=HEEL)
    h_eq, _ = solver.hydrostatic_state(fill_depth=4.0, motion=motion)
    # Reference: a plane, h = h0 - y tan(phi) (rounding only, so rel 1e-12).
    assert h_eq == pytest.approx(4.0 - solver.cell_y * math.tan(HEEL), rel=1e-12, abs=1e-12)
    assert_stays_at_rest(solver, h_eq, motion, 100.0)


def test_static_heel_partly_dry_wedge_stays_at_rest():
    solver = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z)
    motion = TankMotion(roll=HEEL)
    h_eq, u_eq = solver.hydrostatic_state(fill_depth=1.0, motion=motion)
    # Reference: the wedge of area b * h0 with slope tan(phi): width sqrt(2 b h0 / tan(phi)) =
    # 26.95 m, depth at the low wall 2.357 m. The discrete shoreline is resolved to a
    # cell (width within dy); the wall depth then moves by O(dy^2 tan(phi) / width) ~ 2e-4 m.
    width = math.sqrt(2.0 * DEKAT_BREADTH * 1.0 / math.tan(HEEL))
    assert width == pytest.approx(26.95, abs=0.005)
    assert np.count_nonzero(h_eq) * solver.cell_width == pytest.approx(width,
                                                                         abs=solver.cell_width)
    low_wall, high_wall = solver.wall_depths(h_eq, u_eq, motion)
    assert low_wall == pytest.approx(2.357, abs=2e-4 + 5e-4)   # + rounding of the quoted 2.357
    assert high_wall == 0.0
    assert_stays_at_rest(solver, h_eq, motion, 200.0)


def test_steady_sway_acceleration_tilts_the_surface_and_stays_at_rest():
    # Reference: under a steady sway acceleration a of G the surface slope is -a/g.
    solver = Glimm1D(100, 10.0, g=GRAVITY, floor_z=-2.0)
    motion = TankMotion(sway_acc=0.5)
    h_eq, _ = solver.hydrostatic_state(fill_depth=1.0, motion=motion)
    assert h_eq == pytest.approx(1.0 - 0.5 / GRAVITY * solver.cell_y, rel=1e-12, abs=1e-12)
    assert_stays_at_rest(solver, h_eq, motion, 50.0)


def test_steady_roll_rate_paraboloid_stays_at_rest():
    # Reference: a tank spinning at a steady rate (roll held at 0 to isolate the centripetal term)
    # has the surface of a rotating bucket, h = c + rate^2 y^2 / (2 g) to first order in
    # rate^2 z / g (the normal part of the term, rate^2 z = 0.09*1.5 m/s2 ~ 1.4 % of g, changes
    # the curvature by that fraction, hence rel 2e-2 on the depth variation).
    rate = 0.3
    solver = Glimm1D(100, 10.0, g=GRAVITY, floor_z=-2.0)
    motion = TankMotion(roll_rate=rate)
    h_eq, _ = solver.hydrostatic_state(fill_depth=1.0, motion=motion)
    rise = h_eq - h_eq.min()
    expected = rate ** 2 * solver.cell_y ** 2 / (2 * GRAVITY)
    assert rise == pytest.approx(expected - expected.min(), rel=2e-2, abs=2e-4)
    assert_stays_at_rest(solver, h_eq, motion, 50.0)


def test_column_balance_with_gravity_varying_across_the_tank():
    # docs/conventions.md: at rest with f_y = 0 the column balance makes G h^2 uniform. Isolate
    # the normal Euler term: G = g + roll_acc * y (roll_acc held; tangential term off).
    terms = ForcingTerms(roll_acceleration=False, centripetal=False)
    solver = Glimm1D(100, DEKAT_BREADTH, g=GRAVITY, terms=terms)
    motion = TankMotion(roll_acc=0.05)
    h_eq, _ = solver.hydrostatic_state(fill_depth=2.0, motion=motion)
    column = (GRAVITY + 0.05 * solver.cell_y) * h_eq ** 2
    assert column == pytest.approx(np.full(100, column.mean()), rel=1e-12, abs=0)
    assert_stays_at_rest(solver, h_eq, motion, 50.0)


@pytest.mark.parametrize("fill", [4.0, 1.0], ids=["wet", "wedge"])
def test_disturbed_heeled_tank_oscillates_about_its_equilibrium(fill):
    # The time-mean surface over five sloshing periods must be the equilibrium for the same
    # volume, not a drifted one. Allowed: 5 % of the disturbance amplitude, the size of the
    # nonlinear mean set-up a/h of a disturbance a = 0.05 h (measured 0.3 % and 0.2 % rms).
    motion = TankMotion(roll=HEEL)
    solver = Glimm1D(64, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z)
    h_eq, u = solver.hydrostatic_state(fill_depth=fill, motion=motion)
    amplitude = 0.05 * fill
    h0 = np.maximum(first_mode(solver, h_eq, amplitude), 0.0)
    period = swe_first_mode_period(DEKAT_BREADTH, fill)
    times = np.linspace(0.0, 10.0 * period, 2001)
    history = solver.solve(h0, u, times, motion)
    mean = history.depth[1000:].mean(axis=0)
    reference, _ = solver.hydrostatic_state(volume=solver.volume(h0), motion=motion)
    wet = reference > 0.0
    rms = np.sqrt(np.mean((mean[wet] - reference[wet]) ** 2))
    assert rms <= 0.05 * amplitude
    assert np.max(np.abs(history.velocity[-1])) > 1e-3   # it is still sloshing


# ---- each forcing term on its own ------------------------------------------------------------
@pytest.mark.parametrize("floor_z", [0.0, -10.0], ids=["axis-at-floor", "axis-above"])
def test_roll_acceleration_drives_the_interior_at_roll_acc_times_height(floor_z):
    # Euler term along the deck, f_y = roll_acc * z at mid-depth z = floor_z + h/2: about an axis
    # through the floor only the water's own height acts; about an axis 10 m above, that lever.
    # Reference: Newton's law for the interior, which the walls' signal (speed sqrt(g h)) has not
    # reached, v = f_y t. Random choice adds velocity in quanta dy |f_y| / (2 sqrt(g h)) on a
    # fraction of the steps; the sequence's discrepancy keeps the count within ~1-2 quanta of the
    # mean, so 2 quanta are allowed.
    depth, roll_acc = 2.0, 0.01
    terms = ForcingTerms(normal_roll_acceleration=False)   # isolate the along-deck term
    solver = Glimm1D(200, DEKAT_BREADTH, g=GRAVITY, floor_z=floor_z, terms=terms)
    celerity = math.sqrt(GRAVITY * depth)
    t_end = 0.3 * (0.5 * DEKAT_BREADTH) / celerity
    h, u = solver.run(np.full(200, depth), np.zeros(200), t_end, TankMotion(roll_acc=roll_acc))
    along = roll_acc * (floor_z + 0.5 * depth)
    interior = np.abs(solver.cell_y) < 0.5 * DEKAT_BREADTH - 2.0 * celerity * t_end
    quantum = solver.cell_width * abs(along) / (2.0 * celerity)
    assert interior.sum() > 50
    assert np.ptp(u[interior]) == 0.0         # every interior cell saw the same problems
    assert u[interior][0] == pytest.approx(along * t_end, abs=2.0 * quantum, rel=0)
    assert np.sign(u[interior][0]) == np.sign(along)


@pytest.mark.parametrize("stream_velocity", [0.0, 1.0, 2.0, 2.5, 4.0])
def test_uniform_stream_accelerates_at_the_applied_rate(stream_velocity):
    # A uniform stream h = 1 m under a steady sway acceleration of G, a = 0.5 m/s2 (f_y = -a),
    # in a 100 m channel with open ends. Reference: Newton for the interior that the ends' signal
    # (speed |v| + sqrt(g h)) has not reached: v = v0 - a t, at any Froude number (0 to 1.3 here;
    # a frame transform alone would apply the forcing times 1 - Fr^2, found in review). Tolerance:
    # 2 random-choice velocity quanta dy a / (2 sqrt(g h)), as in the roll-acceleration test.
    depth, sway_acc, t_end = 1.0, 0.5, 2.0
    solver = Glimm1D(400, 100.0, g=GRAVITY, boundary="open")
    h, u = solver.run(np.full(400, depth), np.full(400, stream_velocity), t_end,
                      TankMotion(sway_acc=sway_acc))
    reach = (abs(stream_velocity) + math.sqrt(GRAVITY * depth)) * t_end + 8 * solver.cell_width
    interior = np.abs(solver.cell_y) < 50.0 - reach
    quantum = solver.cell_width * sway_acc / (2.0 * math.sqrt(GRAVITY * depth))
    assert interior.sum() > 100
    assert np.ptp(u[interior]) == 0.0
    assert u[interior][0] == pytest.approx(stream_velocity - sway_acc * t_end, abs=2 * quantum,
                                           rel=0)


def test_apparent_acceleration_matches_rigid_body_kinematics():
    # Reference: the apparent body force in a frame rotating at (rate, 0, 0) about G with angular
    # acceleration (acc, 0, 0) and G accelerating (Ydd, Zdd) in earth axes,
    #     g_ship - a_G - alpha x r - omega x (omega x r) - 2 omega x v,
    # from numpy cross products. Each switch removes exactly its own term. Pure algebra: rel 1e-12.
    rng = np.random.default_rng(7)
    for _ in range(20):
        roll, rate, acc, ydd, zdd = rng.normal(size=5) * [0.3, 0.2, 0.1, 1.0, 1.0]
        y, z, v = rng.normal(size=3) * [10.0, 5.0, 2.0]
        c, s = math.cos(roll), math.sin(roll)
        to_ship = np.array([[1, 0, 0], [0, c, s], [0, -s, c]])   # earth (X,Y,Z) -> ship axes
        gravity = to_ship @ np.array([0.0, 0.0, -GRAVITY])
        a_g = to_ship @ np.array([0.0, ydd, zdd])
        omega = np.array([rate, 0.0, 0.0])
        alpha = np.array([acc, 0.0, 0.0])
        r = np.array([0.0, y, z])
        vel = np.array([0.0, v, 0.0])
        parts = {
            "heel_gravity": gravity - np.array([0.0, 0.0, -GRAVITY]),
            "translation": -a_g,
            "roll_acceleration": np.array([0.0, -np.cross(alpha, r)[1], 0.0]),
            "normal_roll_acceleration": np.array([0.0, 0.0, -np.cross(alpha, r)[2]]),
            "centripetal": -np.cross(omega, np.cross(omega, r)),
            "coriolis": np.array([0.0, 0.0, -2.0 * np.cross(omega, vel)[2]]),
        }
        for off in [None, *parts]:
            switches = {name: name != off for name in parts}
            terms = ForcingTerms(**switches)
            total = np.array([0.0, 0.0, -GRAVITY]) + sum(p for name, p in parts.items()
                                                          if name != off)
            along, normal = kernels.apparent_acceleration(y, z, v, roll, rate, acc, ydd, zdd,
                                                          GRAVITY, terms.weights())
            assert along == pytest.approx(total[1], rel=1e-12, abs=1e-12)
            assert normal == pytest.approx(-total[2], rel=1e-12, abs=1e-12)


def test_heave_acceleration_beyond_gravity_stops_with_a_clear_error():
    solver = Glimm1D(16, 10.0, g=GRAVITY)
    with pytest.raises(SloshingError, match="normal to the deck became <= 0"):
        solver.run(np.ones(16), np.zeros(16), 1.0, TankMotion(heave_acc=-2.0 * GRAVITY))
