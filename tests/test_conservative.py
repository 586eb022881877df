"""The conservative scheme (``scheme="conservative"``: MUSCL-Hancock finite volumes on the exact
face solver, sloshing/_kernels_fv.py) on the cases the random choice handles badly, volume
correction off throughout (``volume_correction=False``), so every figure here is the scheme's own.

1. Volume: the water is updated by differences of one flux per face, so the volume is the start
   volume plus what came in (open sides, ``boundary_inflow``; sources, ``opening_volume``) plus
   what the dry-depth clipping added (``clipped_volume``, negative when it took), to rounding:
   rel 1e-12 (a few hundred steps of sums of O(100) terms at 1e-16 each stay below 1e-13).
   The clipping itself is bounded too: the reconstruction's edges hold the cell's own water, so
   under the Courant limit an update never leaves a negative depth (the positivity of the
   hydrostatic reconstruction, Audusse et al. 2004) and the clipping only takes the water of
   cells left below the 1e-9 m dry depth: it adds at most rounding (1e-12 of the volume) and
   takes at most CLIP_TAKEN_RTOL of it.
2. The inclined periodic film: no walls, no fronts, uniform state, so the exact solution is the
   uniform state accelerated by the along-floor gravity.
3. Rest: steady heel, trim and accelerations over wedges, planes, cambered floors and solid
   cells are discrete equilibria; the state changes by rounding only.
4. Dam breaks against the exact solutions (Stoker, Ritter), as in test_dam_break.py.
5. Sloshing periods and amplitude decay of the first mode against linear long-wave theory.
"""
import math

import numpy as np
import pytest

from sloshing import DeckMotion, Glimm1D, Glimm2D, TankMotion
from sloshing import _kernels as kernels
from sloshing import _kernels_fv as kfv
from sloshing.riemann import sample, star_state

from conftest import DEKAT_BREADTH, DEKAT_FLOOR_Z, GRAVITY, cambered_deck, swe_first_mode_period
from solver_checks import require_threads

CONSERVATIVE = dict(g=GRAVITY, scheme="conservative", volume_correction=False)
DECK_BREADTH = 22.7        # m, the Ro-Ro vehicle deck's section (the deck grid: 24 cells across)
DECK_FLOOR_Z = -1.0        # m below G, as the Ro-Ro deck tests
HEEL_6 = math.radians(6.0)
VOLUME_RTOL = 1e-12
# Water taken by setting depths below the 1e-9 m dry depth to zero: at most a few such cells
# a step, each holding < 1e-9 m over its cell, over hundreds of steps: measured up to 1.1e-7 of
# the volume (the fed deck), 1.3e-8 in the channels.
CLIP_TAKEN_RTOL = 1e-6
# At rest a step changes the state by rounding only: ~1e-16 relative per operation over
# 150-1200 steps, times wave speeds of ~2-6 m/s: measured 1e-15 - 7e-14 m/s. Required 1e-12 m/s
#; the depth may move by rounding of the depth itself (~1e-14 m over these runs),
# 1e-12 m allowed.
REST_VELOCITY = 1e-12      # m/s
REST_DEPTH = 1e-12         # m


def test_kernel_cache_digest_is_up_to_date():
    # sloshing/_kernels_fv.py caches its kernels only while the two kernel files it inlines
    # match its DEPENDENCY_DIGEST (see "Cache" there); a stale digest is correct but recompiles
    # in every process.
    assert kfv.dependency_digest() == kfv.DEPENDENCY_DIGEST, (
        f"set DEPENDENCY_DIGEST = {kfv.dependency_digest()!r} in sloshing/_kernels_fv.py")


def assert_volume_balance(solver, h0, h):
    """volume - clipped = start + inflow (open sides and sources), rel VOLUME_RTOL of the larger
    of the start volume and the inflow."""
    start = solver.volume(h0)
    inflow = solver.boundary_inflow + solver.opening_volume
    scale = max(start, abs(inflow))
    balance = solver.volume(h) - solver.clipped_volume - start - inflow
    assert abs(balance) <= VOLUME_RTOL * scale, (balance / scale, solver.clipped_volume / scale)
    assert -CLIP_TAKEN_RTOL * scale <= solver.clipped_volume <= VOLUME_RTOL * scale, \
        solver.clipped_volume / scale
    assert solver.volume_added == 0.0


# ---- 1. volume: the cases Glimm loses -------------------------------------
@pytest.mark.parametrize("roll", [0.0, -HEEL_6], ids=["level", "heeled-6-down-the-stream"])
def test_stream_running_to_the_wall_keeps_its_volume(roll):
    # A 0.1 m stream at 2 m/s over the port half (y < 0) of the 22.7 m deck section, 24 cells,
    # running into the starboard wall for 5 s; heeled 6 deg with the starboard side down
    # (TankMotion(roll=-6 deg) accelerates the water towards +y), i.e. down the stream. Glimm
    # keeps 74 % [65-138] and 40.6 % [12-171] (median [range] over 20 starts).
    # Reference: exact conservation. Measured: balance 2e-16; clipping 0 (+3.8e-4 of the volume
    # before the reconstruction's edges were made to hold the cell's water)
    # heeled, 0 level.
    solver = Glimm1D(24, DECK_BREADTH, floor_z=DECK_FLOOR_Z, **CONSERVATIVE)
    h0 = np.where(solver.cell_y < 0.0, 0.1, 0.0)
    h, u = solver.run(h0, np.where(h0 > 0.0, 2.0, 0.0), 5.0, TankMotion(roll=roll))
    assert h[-1] > 0.1                           # the stream reached the wall and piled up
    assert_volume_balance(solver, h0, h)


def test_column_released_from_the_high_wall_keeps_its_volume():
    # A 0.5 m column over the quarter of the 22.7 m section next to the high wall (starboard,
    # y > 5.675 m; heel +6 deg drives the water towards port), 24 cells, 10 s: it runs down the
    # dry floor, hits the low wall and sloshes back. Glimm keeps 12.9 % [0.1-54].
    # Reference: exact conservation. Measured: balance 5e-16; clipping -5e-10 of the volume
    # (+6.7e-5 before the edges held the cell's water).
    solver = Glimm1D(24, DECK_BREADTH, floor_z=DECK_FLOOR_Z, **CONSERVATIVE)
    h0 = np.where(solver.cell_y > 0.25 * DECK_BREADTH, 0.5, 0.0)
    h, u = solver.run(h0, np.zeros(24), 10.0, TankMotion(roll=HEEL_6))
    assert h[0] > 0.0                            # the water reached the low wall
    assert_volume_balance(solver, h0, h)


def inclined_film(t_end=5.0, depth=0.1, speed=2.0):
    """The periodic 22.7 m section, 24 cells, heeled 6 deg, a uniform film (0.1 m, +2 m/s)."""
    solver = Glimm1D(24, DECK_BREADTH, floor_z=DECK_FLOOR_Z, boundary="periodic",
                     **CONSERVATIVE)
    h0 = np.full(24, depth)
    h, u = solver.run(h0, np.full(24, speed), t_end, TankMotion(roll=HEEL_6))
    return solver, h0, h, u


def test_periodic_inclined_film_keeps_its_volume():
    # No walls, no fronts: Glimm keeps 24.6 % [0.1-219] of this film.
    # Reference: exact conservation (a closed ring). Measured: balance 0, no clipping.
    solver, h0, h, _ = inclined_film()
    assert solver.boundary_inflow == 0.0
    assert_volume_balance(solver, h0, h)


def test_periodic_inclined_film_accelerates_at_g_sin_phi():
    # Reference: a uniform layer on a uniform slope with no walls stays uniform and accelerates
    # at the along-floor gravity. With TankMotion(roll=+phi) the along-floor force points to -y,
    # so u(t) = u0 - g sin(phi) t: 2 - 9.81 sin(6 deg) 5 = -3.12712 m/s. Required:
    # mean speed within 1 % of that, depth uniform to 1e-10 m; the uniform state has zero face
    # differences, so both hold to rounding (measured: rel 3.5e-16, depth spread 0).
    solver, h0, h, u = inclined_film()
    exact = 2.0 - GRAVITY * math.sin(HEEL_6) * 5.0
    assert np.mean(u) == pytest.approx(exact, rel=0.01)
    assert np.ptp(h) <= 1e-10
    assert np.mean(h) == pytest.approx(0.1, rel=1e-12)    # volume (previous test)


def floor_channel(kind, along):
    """A 20 m x 2 m channel (40 x 4 cells, walls) along x (or along y, transposed), floor
    feature at the middle 0.1 m high: flat, step down, step up, a short raised block (2 m, 4
    cells), a smooth hump (0.1 exp(-(x / 1.5)^2)); a 0.1 m film at 2 m/s over the first 5 m
    (x < -5 m) runs over the feature into the far wall."""
    n, width, length = 40, 4, 20.0
    x = -0.5 * length + (np.arange(n) + 0.5) * length / n
    floor = {"flat": 0.0 * x, "step-down": np.where(x < 0.0, 0.1, 0.0),
             "step-up": np.where(x < 0.0, 0.0, 0.1), "block": np.where(np.abs(x) < 1.0, 0.1, 0.0),
             "hump": 0.1 * np.exp(-(x / 1.5) ** 2)}[kind]
    film = np.where(x < -5.0, 0.1, 0.0)
    if along == "x":
        solver = Glimm2D(n, width, length, 2.0, floor_z=DECK_FLOOR_Z,
                         floor_elevation=np.tile(floor[:, None], (1, width)), **CONSERVATIVE)
        h0 = np.tile(film[:, None], (1, width))
        u0, v0 = np.where(h0 > 0.0, 2.0, 0.0), np.zeros_like(h0)
    else:
        solver = Glimm2D(width, n, 2.0, length, floor_z=DECK_FLOOR_Z,
                         floor_elevation=np.tile(floor[None, :], (width, 1)), **CONSERVATIVE)
        h0 = np.tile(film[None, :], (width, 1))
        u0, v0 = np.zeros_like(h0), np.where(h0 > 0.0, 2.0, 0.0)
    return solver, h0, u0, v0, x


@pytest.mark.parametrize("along", ["x", "y"])
@pytest.mark.parametrize("kind", ["flat", "step-down", "step-up", "block", "hump"])
def test_film_over_a_floor_feature_keeps_its_volume(kind, along):
    # Glimm2D (x-channel, 3 s): step down -24 %, raised block -16 % (-13 % along y),
    # flat, step up, hump within 1.6 %. This channel with Glimm, 20 starts, volume kept median
    # [range]: flat 99.97 % [98.8-101.3], step down 91.2 % [88.3-93.5], step up 95.1 %
    # [90.5-106.9], block 97.8 % [90.7-104.5], hump 96.5 % [89.7-103.0].
    # Reference: exact conservation. Measured balance <= 1.1e-15; clipping (taken) <= 1.3e-8 of
    # the volume (before the edges held the cell's water: +1.57 % added at the step down,
    # +0.77 % at the block, where the edge depths of the cell above the kink summed to 24 times
    # its own).
    solver, h0, u0, v0, x = floor_channel(kind, along)
    h, u, v = solver.run(h0, u0, v0, 3.0)
    depth_along = h.mean(axis=1) if along == "x" else h.mean(axis=0)
    assert x[np.flatnonzero(depth_along > 1e-6)[-1]] > 2.0     # the film crossed the feature
    assert_volume_balance(solver, h0, h)


@pytest.mark.parametrize("downstream", [0.0, 0.05], ids=["dry", "wet-0.05m"])
def test_dam_break_over_a_low_box_keeps_its_volume(downstream):
    # A 1 m dam break (x < -1 m) in a closed 4 m x 2 m box (40 x 20 cells) over a 0.1 m box on
    # the floor (0.5 < x < 1.5 m, |y| < 0.5 m), dry or 0.05 m deep downstream (the box then
    # dry), 2 s: the bore overruns the box and reflects. Glimm2D needed 5.5 % of its water
    # handed back. Reference: exact conservation. Measured: balance 4e-16 (dry),
    # 2.6e-14 (wet); clipping -7.8e-10 (dry), -6.0e-11 (wet) of the volume (+1.1e-3, +6.2e-4
    # before the edges held the cell's water).
    nx, ny, length_x, length_y = 40, 20, 4.0, 2.0
    x, y = np.meshgrid(-0.5 * length_x + (np.arange(nx) + 0.5) * length_x / nx,
                       -0.5 * length_y + (np.arange(ny) + 0.5) * length_y / ny, indexing="ij")
    box = np.where((np.abs(x - 1.0) < 0.5) & (np.abs(y) < 0.5), 0.1, 0.0)
    solver = Glimm2D(nx, ny, length_x, length_y, floor_elevation=box, **CONSERVATIVE)
    h0 = np.where(x < -1.0, 1.0, np.maximum(downstream - box, 0.0))
    zeros = np.zeros_like(h0)
    h, u, v = solver.run(h0, zeros, zeros, 2.0)
    assert np.max(h[box > 0.0]) > 0.2            # the bore ran over the box
    assert_volume_balance(solver, h0, h)


# ---- 3. rest ---------------------------------------------------------------------------------
@pytest.mark.parametrize("n_cells, breadth, floor_z, fill, heel", [
    (128, DEKAT_BREADTH, DEKAT_FLOOR_Z, 1.0, math.radians(5.0)),
    (24, DECK_BREADTH, DECK_FLOOR_Z, 0.3, HEEL_6),
    (128, DEKAT_BREADTH, DEKAT_FLOOR_Z, 4.0, math.radians(5.0)),
], ids=["dekat-wedge-1m-5deg", "deck-wedge-0.3m-6deg", "dekat-plane-4m-5deg"])
def test_heeled_section_stays_at_rest(n_cells, breadth, floor_z, fill, heel):
    # Reference: the discrete equilibrium (hydrostatic_state) is steady; 20 s (150-1230 steps).
    # Wedges: 19 and 12 dry cells. Measured max|u|: 6.9e-14, 1.0e-15, 1.4e-14 m/s (the wedges
    # 4.9e-14 and 1.5e-15 since each cell's ground has one slope).
    solver = Glimm1D(n_cells, breadth, floor_z=floor_z, **CONSERVATIVE)
    motion = TankMotion(roll=heel)
    h_eq, u_eq = solver.hydrostatic_state(fill_depth=fill, motion=motion)
    assert (np.count_nonzero(h_eq == 0.0) > 10) == (fill < 4.0)
    h, u = solver.run(h_eq, u_eq, 20.0, motion)
    assert solver.steps > 100
    assert np.max(np.abs(u)) <= REST_VELOCITY
    assert np.max(np.abs(h - h_eq)) <= REST_DEPTH
    assert np.array_equal(h > 0.0, h_eq > 0.0)


@pytest.mark.parametrize("deck, fill, motion, min_dry", [
    ("cambered", 0.5, DeckMotion(roll=math.radians(5.0), pitch=math.radians(2.0)), 40),
    ("cambered", 0.3, DeckMotion(roll=math.radians(5.0), pitch=math.radians(2.0)), 200),
    ("cambered", 0.5, DeckMotion(pitch=math.radians(-3.0), surge_acc=0.2, sway_acc=0.3,
                                 heave_acc=0.5), 200),
    ("cambered", 0.5, TankMotion(roll=0.1), 40),
    ("trimmed", 0.5, DeckMotion(pitch=math.radians(2.0)), 0),
    ("trimmed", 0.1, DeckMotion(pitch=math.radians(2.0)), 100),
    ("roro", 0.3, TankMotion(roll=HEEL_6), 300),
], ids=["cambered-solids-heel-trim", "cambered-solids-heel-trim-wedge",
        "cambered-solids-trim-accelerations", "cambered-solids-tank-heel", "trimmed-plane",
        "trimmed-wedge", "roro-deck-heeled-wedge"])
def test_deck_stays_at_rest(deck, fill, motion, min_dry):
    # Reference: the discrete equilibrium (hydrostatic_state) is steady; 20 s (150-310 steps).
    # Decks: test_glimm2d's cambered deck with solids; a flat 20 m x 5 m deck (40 x 10) trimmed
    # 2 deg by the bow; the Ro-Ro vehicle deck (75 m x 22.7 m, 32 x 24) heeled 6 deg.
    # Measured max(|u|, |v|): 4.6e-14, 4.3e-14, 1.4e-14, 4.5e-14, 1.9e-15, 1.6e-15, 2.7e-15 m/s
    # (the cambered wedge 3.9e-14, the Ro-Ro deck wedge 9.6e-16 since each cell's ground has one
    # slope).
    if deck == "cambered":
        solver = cambered_deck(**CONSERVATIVE)
    elif deck == "trimmed":
        solver = Glimm2D(40, 10, 20.0, 5.0, floor_z=-2.0, **CONSERVATIVE)
    else:
        solver = Glimm2D(32, 24, 75.0, DECK_BREADTH, floor_z=DECK_FLOOR_Z, **CONSERVATIVE)
    h_eq, u_eq, v_eq = solver.hydrostatic_state(fill_depth=fill, motion=motion)
    fluid = ~solver.solid if solver.solid is not None else np.ones_like(h_eq, dtype=bool)
    assert np.count_nonzero((h_eq == 0.0) & fluid) >= min_dry
    h, u, v = solver.run(h_eq, u_eq, v_eq, 20.0, motion)
    assert solver.steps > 100
    assert np.max(np.abs(u)) <= REST_VELOCITY
    assert np.max(np.abs(v)) <= REST_VELOCITY
    assert np.max(np.abs(h - h_eq)) <= REST_DEPTH
    assert np.array_equal(h > 0.0, h_eq > 0.0)


# ---- 4. dam breaks ---------------------------------------------------------------------------
DAM_LENGTH = 2.0     # m; the waves travel < 0.9 m in DAM_T, never reaching the open ends
DAM_T = 0.2          # s


def dam_break(depth_right, n_cells):
    solver = Glimm1D(n_cells, DAM_LENGTH, boundary="open", **CONSERVATIVE)
    y = solver.cell_y
    h, u = solver.run(np.where(y < 0.0, 1.0, depth_right), np.zeros(n_cells), DAM_T)
    exact_h, _ = sample(1.0, 0.0, depth_right, 0.0, y / DAM_T, GRAVITY)
    return solver, y, h, exact_h


def shock_cells(h, low, high):
    """Cells of the foremost (rightmost) drop whose depth lies strictly between 10 % and 90 % of
    the jump from ``low`` to ``high``: the cells the captured shock spreads over."""
    lo, hi = low + 0.1 * (high - low), low + 0.9 * (high - low)
    plateau_end = np.flatnonzero(h >= hi)[-1]
    ahead = h[plateau_end + 1:]
    return int(np.count_nonzero((ahead > lo) & (ahead < hi)))


def shock_distance_cells(y, h, low, high, dy):
    """Distance between the 10 % and 90 % levels of the foremost drop, each placed by linear
    interpolation between cell centres, in cells (reported, not required: a step with one cell
    at mid-height already measures 1.6 cells, with two 2.4, and between those it swings with
    the shock's position in its cell)."""
    def crossing(level):
        i = np.flatnonzero((h[:-1] >= level) & (h[1:] < level))[-1]
        return y[i] + (h[i] - level) / (h[i] - h[i + 1]) * dy
    lo, hi = low + 0.1 * (high - low), low + 0.9 * (high - low)
    return (crossing(lo) - crossing(hi)) / dy


@pytest.mark.parametrize("n_cells", [200, 400, 800, 1600])
@pytest.mark.parametrize("depth_right", [0.1, 0.0], ids=["stoker", "ritter"])
def test_dam_break_l1_error_and_shock_width(depth_right, n_cells):
    # Reference: the exact self-similar solution (Stoker 1957 wet, Ritter 1892 dry; the
    # project's exact sampler, test_dam_break.py). Required: L1 error of the depth
    # <= 0.5 dy TV (TV the exact depth's total variation; a second-order scheme smears each
    # discontinuity over ~1-2 cells, so the L1 error is a fraction of a cell times each jump);
    # Stoker shock <= 2 cells from 10 % to 90 % of the jump: at most two cells hold a depth
    # strictly inside that band (``shock_cells``). Measured L1/(dy TV): Stoker 0.262, 0.274,
    # 0.318, 0.253; Ritter 0.119, 0.116, 0.114, 0.113. Cells in the band: 2, 1, 1, 2 (the interpolated
    # 10-90 % distance, ``shock_distance_cells``: 1.818, 1.737, 1.750, 2.012).
    solver, y, h, exact_h = dam_break(depth_right, n_cells)
    dy = solver.cell_width
    exact_fine, _ = sample(1.0, 0.0, depth_right, 0.0, np.linspace(-10, 10, 20001), GRAVITY)
    variation = np.sum(np.abs(np.diff(exact_fine)))
    assert solver.max_courant <= solver.cfl + 1e-12
    error = np.sum(np.abs(h - exact_h)) * dy
    assert error <= 0.5 * dy * variation, (n_cells, error / (dy * variation))
    if depth_right > 0.0:
        h_star, _ = star_state(1.0, 0.0, depth_right, 0.0, GRAVITY)
        cells = shock_cells(h, depth_right, h_star)
        assert cells <= 2, (n_cells, cells,
                                 shock_distance_cells(y, h, depth_right, h_star, dy))


# ---- 5. sloshing -----------------------------------------------------------------------------
def first_mode_history(n_cells, breadth, depth, floor_z, periods=7, per_period=200):
    """A first-mode cosine disturbance of 1 % of the depth (linear), free, ``periods`` periods
    of T1 = 2 b / sqrt(g h); returns the times, the roll moment about its mean and T1."""
    period = swe_first_mode_period(breadth, depth)
    solver = Glimm1D(n_cells, breadth, floor_z=floor_z, **CONSERVATIVE)
    shape = np.cos(math.pi * (solver.cell_y - solver.center_y + 0.5 * breadth) / breadth)
    h0 = depth + 0.01 * depth * (shape - shape.mean())
    times = np.linspace(0.0, periods * period, periods * per_period + 1)
    history = solver.solve(h0, np.zeros(n_cells), times)
    assert np.all(history.volume == pytest.approx(solver.volume(h0), rel=VOLUME_RTOL))
    return times, history.roll_moment - history.roll_moment.mean(), period


def measured_period(times, signal):
    up = np.flatnonzero((signal[:-1] < 0.0) & (signal[1:] >= 0.0))
    crossings = times[up] - signal[up] * (times[up + 1] - times[up]) \
        / (signal[up + 1] - signal[up])
    return np.mean(np.diff(crossings))


def amplitude_ratio_after(times, signal, period, periods=6):
    """Half the peak-to-peak roll moment over period ``periods`` + 1 (after ``periods``
    periods), over that of the first period."""
    def amplitude(k):
        window = (times >= k * period - 1e-9) & (times <= (k + 1) * period + 1e-9)
        return 0.5 * np.ptp(signal[window])
    return amplitude(periods) / amplitude(0)


def test_4m_tank_first_mode_period_and_amplitude():
    # The de Kat compartment (31.76 m) filled 4 m, 128 cells. Reference: linear long waves,
    # T1 = 2 b / sqrt(g h) = 10.14 s (swe_first_mode_period, as test_glimm_tank). Required
    #: period within 0.5 % (the long-wave value is the continuum's; the scheme's
    # phase error at 128 cells per half wavelength is far below that), amplitude of the roll
    # moment after 6 periods >= 0.98 of the first (numerical damping of a second-order limited
    # scheme). Measured: period error < 1e-5, amplitude ratio 0.989 (wall elevation 0.9999).
    times, signal, period = first_mode_history(128, DEKAT_BREADTH, 4.0, DEKAT_FLOOR_Z)
    assert measured_period(times, signal) == pytest.approx(period, rel=0.005)
    assert amplitude_ratio_after(times, signal, period) >= 0.98


@pytest.mark.parametrize("n_cells, minimum", [(24, 0.8), (48, 0.97)])
def test_deck_layer_first_mode_amplitude(n_cells, minimum):
    # A 0.3 m layer on the 22.7 m deck section (T1 = 26.5 s), 24 and 48 cells. Required
    #: amplitude of the roll moment after 6 periods >= 0.8 (24 cells) and >= 0.97
    # (48 cells) of the first: the damping of a limited scheme falls with the cells per
    # wavelength. Measured: 0.980 and 0.985 (wall elevation 0.995, 0.9995); period errors
    # -0.06 %, -0.01 %.
    times, signal, period = first_mode_history(n_cells, DECK_BREADTH, 0.3, DECK_FLOOR_Z)
    assert measured_period(times, signal) == pytest.approx(period, rel=0.005)
    assert amplitude_ratio_after(times, signal, period) >= minimum


# ---- 6. as the random-choice scheme: friction, threads ---------------------------------------
def test_periodic_film_with_manning_friction_runs_at_its_terminal_speed():
    # The periodic 6 deg film of section 2 with Manning's n = 0.02 s/m^(1/3): the uniform state
    # accelerates at f = g sin(phi) until the bed friction k u^2, k = G n^2 / h^(4/3)
    # (G = g cos(phi)), balances it. References: (1) the split step's own fixed point: the flux
    # step adds f dt exactly (section 2), the implicit friction step divides by 1 + dt k |u'|
    # at the speed u' it is given, so u (u + f dt) = f / k; rel 1e-9 (the approach is
    # exponential with a time constant of ~1.7 s, run for 60 s; with g sin(phi) for G the
    # speed would be 0.27 % off). (2) The continuum's normal flow u = h^(2/3) sqrt(tan phi) / n
    # = 3.49 m/s, which the split step approaches as dt -> 0: within f dt / (2 u) + 10 %
    # (measured 1.5 %, the first-order splitting error).
    n_cells, depth, manning = 24, 0.1, 0.02
    solver = Glimm1D(n_cells, DECK_BREADTH, boundary="periodic", manning=manning,
                     **CONSERVATIVE)
    h, u = solver.run(np.full(n_cells, depth), np.zeros(n_cells), 60.0,
                      TankMotion(roll=-HEEL_6))
    assert np.ptp(h) <= 1e-12 and np.ptp(u) <= 1e-12
    along = GRAVITY * math.sin(HEEL_6)
    k = GRAVITY * math.cos(HEEL_6) * manning ** 2 / depth ** (4.0 / 3.0)
    gain = along * solver.time_step
    fixed_point = 0.5 * (-gain + math.sqrt(gain ** 2 + 4.0 * along / k))
    assert np.mean(u) == pytest.approx(fixed_point, rel=1e-9)
    terminal = depth ** (2.0 / 3.0) * math.sqrt(math.tan(HEEL_6)) / manning
    assert np.mean(u) == pytest.approx(terminal, rel=1.1 * gain / (2.0 * terminal))


def test_deck_threads_give_bit_identical_results():
    # parallel=True runs each sweep's batches of lines in chunks over numba's threads; the
    # batches do not depend on the threads, every line is computed as alone (the test below)
    # and the sums are taken in line order, so the result is the serial one to the bit
    # (reference: the serial run itself). A 48 m x 24 m deck of 0.5 m cells filled 0.6 m,
    # rolled and pitched (shorelines move), 4 s; both sweeps have 3 batches.
    nx, ny = 96, 48
    batches = [-(-ny // kfv._lines_per_batch(ny, nx)), -(-nx // kfv._lines_per_batch(nx, ny))]
    assert min(batches) >= 3
    # one chunk per thread, no more chunks than batches: with more than one thread, each sweep
    # runs on at least two (otherwise the parallel run is the serial one again)
    require_threads(batches)
    results = []
    for parallel in (False, True):
        solver = Glimm2D(nx, ny, 48.0, 24.0, floor_z=-3.0, parallel=parallel, **CONSERVATIVE)
        h, u, v = solver.hydrostatic_state(fill_depth=0.6)

        def motion(t):
            return DeckMotion(roll=0.05 * math.sin(2.0 * t), roll_rate=0.1 * math.cos(2.0 * t),
                              roll_acc=-0.2 * math.sin(2.0 * t),
                              pitch=0.03 * math.sin(1.3 * t),
                              pitch_rate=0.039 * math.cos(1.3 * t),
                              pitch_acc=-0.0507 * math.sin(1.3 * t))
        results.append(solver.run(h, u, v, 4.0, motion) + (solver.steps,))
    (h0, u0, v0, steps0), (h1, u1, v1, steps1) = results
    assert steps0 == steps1 > 30
    assert np.max(np.abs(u0)) > 0.05
    assert np.array_equal(h0, h1) and np.array_equal(u0, u1) and np.array_equal(v0, v1)



@pytest.mark.parametrize("parallel", [False, True])
def test_deck_batches_give_the_result_of_one_batch(parallel, monkeypatch):
    """A sweep does each batch of lines, faces and update, in batch records that stay in the
    cache; every line is computed as alone and the sums are per line, so the result is the same
    bits whatever the batch. Reference: the same run with one batch for all the lines of a
    sweep; batches of 300 cells (4 lines of 70 cells, 1 of 157; 4 does not divide 157 lines)
    and of 2048 (the default) must give it exactly (atol 0): a batch record read
    at the wrong offset, or the last batch's lines dropped, would not. The deck: the 2-D
    random-choice tile test's (floor step, solid cells, an open side, sources, friction)."""
    from test_glimm2d import tiled_deck_run
    runs = []
    for batch in (200 * 158, 300, 2048):
        monkeypatch.setattr(kfv, "BATCH_CELLS", batch)
        runs.append(tiled_deck_run(parallel, 1, monkeypatch, scheme="conservative"))
    assert kfv._lines_per_batch(70, 157, 300) == 1 and kfv._lines_per_batch(157, 70, 300) == 4
    assert runs[0][3] > 30 and np.max(np.abs(runs[0][1])) > 0.05
    for result in runs[1:]:
        for item, reference in zip(result, runs[0]):
            assert np.array_equal(item, reference)

@pytest.mark.parametrize("boundary", [kernels.BOUNDARY_WALL, kernels.BOUNDARY_OPEN])
def test_lines_in_a_batch_are_solved_as_alone(boundary):
    # A deck sweep lays its lines end to end with one solid cell between two of them, so that
    # every pass runs once per batch (``line_faces``). Reference: each line through the same
    # kernels on its own; required bit-equal (the same arithmetic per cell), fluxes through the
    # open ends per line included. Three lines of 7 cells: a dam break, a moving layer with a
    # dry cell and a solid cell inside, a heeled layer over a floor step.
    n = 7
    rng = np.random.default_rng(3)
    depth = np.array([[1.0, 1.0, 1.0, 0.2, 0.2, 0.2, 0.2],
                      [0.3, 0.0, 0.4, 0.0, 0.5, 0.5, 0.1],
                      [0.6, 0.55, 0.5, 0.45, 0.4, 0.35, 0.3]])
    normal_velocity = rng.uniform(-0.5, 0.5, depth.shape) * (depth > 0)
    tangential_velocity = rng.uniform(-0.3, 0.3, depth.shape) * (depth > 0)
    floor = np.zeros(depth.shape)
    floor[2, 4:] = 0.1
    solid = np.zeros(depth.shape, dtype=np.uint8)
    solid[1, 3] = 1
    normal = np.full(depth.shape, GRAVITY) + np.linspace(-0.2, 0.2, n)
    along = np.zeros(depth.shape)
    along[2] = -GRAVITY * math.sin(HEEL_6)
    spacing, dt = 0.5, 0.02

    def solve(rows, line_cells, h, un, ut, nrm, alg, flr, sol):
        size = h.shape[0]
        cells = np.zeros((kfv.N_FV_CELL_FIELDS, size))
        faces = np.zeros((kfv.N_FV_FACE_FIELDS, size + 1))
        speed = kfv.line_faces(h, un, ut, nrm, alg, flr, sol, spacing, dt, boundary, boundary,
                               True, True, line_cells, cells, faces)
        out = np.zeros((3, rows * line_cells))
        sums = np.zeros((rows, kfv.N_LINE_SUMS))
        kfv.line_update(h, un, ut, sol, dt / spacing, 1e-9, True, line_cells, cells, faces,
                        out[0], out[1], out[2], 0, line_cells, 1, sums, 0)
        return speed, out.reshape(3, rows, line_cells), sums

    def batched(field, gap):
        return np.concatenate([np.append(row, gap) for row in field])[:-1]

    speed, out, sums = solve(3, n, batched(depth, 0.0), batched(normal_velocity, 0.0),
                             batched(tangential_velocity, 0.0), batched(normal, 1.0),
                             batched(along, 0.0), batched(floor, 0.0),
                             batched(solid, 1).astype(np.uint8))
    speeds = []
    for line in range(3):
        alone_speed, alone, alone_sums = solve(
            1, n, depth[line].copy(), normal_velocity[line].copy(),
            tangential_velocity[line].copy(), normal[line].copy(), along[line].copy(),
            floor[line].copy(), solid[line].copy())
        speeds.append(alone_speed)
        assert np.array_equal(out[:, line], alone[:, 0]), line
        assert np.array_equal(sums[line], alone_sums[0]), line
    assert speed == max(speeds)
    assert np.max(np.abs(out[1])) > 0.1
    if boundary == kernels.BOUNDARY_OPEN:
        assert np.count_nonzero(sums[:, kfv.LINE_FLUX]) == 3
