"""Cell sources (openings) in the 2-D solver Glimm2D (``run(sources=CellSources)``): the volume
bookkeeping, rate x time while unlimited, outflow limited by the water there, the 1-D solver's
solution on a deck uniform along x, the momentum the entering water brings and the velocity the
leaving water keeps, threads, and bad input."""
import math

import numpy as np
import pytest

from sloshing import Glimm1D, Glimm2D, HarmonicRoll, TankMotion
from sloshing import _kernels2d as kernels2d
from sloshing.sources import CellSources

from conftest import GRAVITY, assert_bit_identical, on_each_thread_count
from solver_checks import assert_conserved, assert_distribution, assert_on_target, require_threads


def flat(solver, i, j):
    """The flat source index of cell (i, j)."""
    return i * solver.ny + j


def sloshing_deck(nx=32, ny=16, **options):
    """A 16 m x 8 m deck (32 x 16 cells) with a trough floor (0.5 m higher at the sides than on
    the centre line), filled to 0.4 m above its lowest line, so the outer cells start dry, and
    rolled (4 deg, 5 s, ramped over 2 s: the shorelines move); with two inlets - a 2 x 2 block
    (weights 1:2:3:4) entering at (0.5, -0.3) m/s, a single floor inlet entering at rest - and a
    drain under three cells (of the centre line on the 32 x 16 grid)."""
    length_y = 8.0
    y = (np.arange(ny) + 0.5) * length_y / ny - 0.5 * length_y
    trough = np.tile(0.5 * (2.0 * y / length_y) ** 2, (nx, 1))
    solver = Glimm2D(nx, ny, 16.0, length_y, g=GRAVITY, floor_z=-3.0, floor_elevation=trough,
                     **options)
    h, u, v = solver.hydrostatic_state(fill_depth=0.4)
    sources = CellSources.of([
        ([flat(solver, 5, 3), flat(solver, 5, 4), flat(solver, 6, 3), flat(solver, 6, 4)],
         [1.0, 2.0, 3.0, 4.0], 0.2, (0.5, -0.3)),
        ([flat(solver, 20, 12)], [1.0], 0.1, (0.0, 0.0)),
        ([flat(solver, 14, 8), flat(solver, 15, 8), flat(solver, 16, 8)], [1.0, 1.0, 1.0],
         -0.15, (0.0, 0.0)),
    ])
    return solver, h, u, v, sources, HarmonicRoll(math.radians(4.0), 5.0, ramp_time=2.0)


# ---- volume ----------------------------------------------------------------------------------
# Starts of the random-choice statistics: deck water, 20.
STARTS = range(1, 21)


def two_runs_with_openings(check, **options):
    """The sloshing deck with its openings over 6 s, then on to 8 s, ``check(solver, start
    volume, depths)`` after each run: the solver and the start volume."""
    solver, h, u, v, sources, roll = sloshing_deck(**options)
    assert np.count_nonzero(h == 0.0) > 10                  # with shorelines
    volume0 = solver.volume(h)
    h, u, v = solver.run(h, u, v, 6.0, roll, sources=sources)
    assert np.max(np.abs(v)) > 0.1                          # sloshing, not at rest
    assert not np.any(u[h == 0.0]) and not np.any(v[h == 0.0])
    check(solver, volume0, h)
    first = solver.source_passed
    # Bookkeeping of the counters: opening_volume is the sum of the groups' passed volumes,
    # summed in another order (rel 1e-12); it carries on from run to run while source_passed
    # is the last run's.
    assert solver.opening_volume == pytest.approx(first.sum(), rel=1e-12)
    h, u, v = solver.run(h, u, v, 8.0, roll, t_start=6.0, sources=sources)
    assert solver.opening_volume == pytest.approx(first.sum() + solver.source_passed.sum(),
                                                  rel=1e-12)
    check(solver, volume0, h)
    return solver, volume0


def test_volume_is_the_start_volume_plus_what_the_openings_passed():
    """Reference: the source contract (sloshing/sources.py) and exact conservation, with
    scheme="conservative" and the correction off: after each run the volume is the start
    volume plus what the openings passed (plus what the dry-depth clipping moved) to rounding
    (solver_checks). Measured: 8.6e-15 and 9.3e-15 of the 30.58 m^3, 0.03 of the bound; the
    clipping took 4.8e-11 m^3 (at most 1e-6 of the water allowed, as test_conservative).
    Catches a group whose cells gain or lose other than what it counts, and a count that
    restarts with every run."""
    solver, volume0 = two_runs_with_openings(assert_conserved, scheme="conservative",
                                             volume_correction=False)
    assert -1e-6 * volume0 <= solver.clipped_volume <= 0.0


def glimm_sloshing_deck_handed_back():
    """What the correction hands back over the sloshing deck's 8 s with its openings, / the
    start volume, per sequence start; the bookkeeping checked on the way (the volume is start +
    passed to rounding)."""
    handed_back = []
    for start in STARTS:
        solver, volume0 = two_runs_with_openings(assert_on_target, sequence_start=start)
        handed_back.append(solver.volume_added / volume0)
    return handed_back


def test_glimm_sloshing_deck_with_openings_hands_back_within_its_measured_spread():
    """The deck with Glimm and the correction on, over 20 sequence starts. Bookkeeping: every
    start ends on start + passed to rounding. What the correction hands back (of the 30.58
    m^3), measured: median -6.0 %, range [-13.9, +6.0] - the sampling of the moving shorelines
    over the trough's dry sides gains water (next test). Allowed: about twice the measured,
    median 12 %, every start 28 %. Catches the correction's share growing further (a sampler
    that loses water at a wet-dry face every step)."""
    assert_distribution(glimm_sloshing_deck_handed_back(), 0.12, 0.28, "handed back / volume")


@pytest.mark.xfail(strict=True, reason="known Glimm defect: thin layers at moving shorelines "
                   "move water in the random-choice update; over sequence starts 1-20 the "
                   "correction hands back -6.0 % [-13.9, +6.0] of this deck's water (median "
                   "[range]), the median above the 5 % a run is trusted with")
def test_glimm_sloshing_deck_with_openings_hands_back_within_the_trust_limit():
    """Reference: exact conservation; a run is trusted while the correction hands back at most
    5 % of its water (coupling.dynamics.trust): median and every one of 20 starts."""
    assert_distribution(glimm_sloshing_deck_handed_back(), 0.05, 0.05, "handed back / volume")


def test_unlimited_groups_pass_rate_times_duration():
    """Reference: a group whose cells keep water passes rate x dt every step, so rate x duration
    over the run: rel 1e-12 (a sum of ~60 steps). The drain's cells on the centre line stay
    wet (0.4 m there, refilled), so it is not limited either - whether they do is an outcome of
    the sampling, so every one of 20 sequence starts must hold it. An empty run passes
    nothing. Catches a source applied on some steps only, or to a share of its cells."""
    for start in STARTS:
        solver, h, u, v, sources, roll = sloshing_deck(sequence_start=start)
        h, u, v = solver.run(h, u, v, 6.0, roll, sources=sources)
        assert solver.source_passed == pytest.approx(sources.rates * 6.0, rel=1e-12), start
        solver.run(h, u, v, 6.0, roll, t_start=6.0, sources=sources)
        assert np.array_equal(solver.source_passed, np.zeros(3))


@pytest.mark.parametrize("scheme", ["glimm", "conservative"])
def test_outflow_takes_no_more_than_the_water_there(scheme):
    """One step from a layer at rest, correction off (the sweeps leave it as it is): a drain
    asking 100 m^3 in one step from three cells holding 0.15 m^3 each takes exactly what they
    hold (rel 1e-12) and leaves them empty to rounding (< 1e-15 m: h + (-h A) / A may leave an
    ulp of h), every other cell exactly as it was, and the volume the start volume less what
    was taken, to rounding (solver_checks; measured 2e-16 of it, 0.001 of the bound). Catches
    a drain that takes more than a cell holds, or from the wrong cells."""
    solver = Glimm2D(32, 16, 16.0, 8.0, g=GRAVITY, floor_z=-3.0, scheme=scheme,
                     volume_correction=False)
    h0 = np.full((32, 16), 0.6)
    drain = [flat(solver, 10, 5), flat(solver, 10, 6), flat(solver, 11, 5)]
    sources = CellSources.of([(drain, [1.0, 1.0, 1.0], -1e4, (0.0, 0.0))])
    h, u, v = solver.run(h0, np.zeros_like(h0), np.zeros_like(h0), 0.01, sources=sources)
    assert solver.steps == 1
    held = 3 * 0.6 * solver.cell_area
    assert solver.source_passed[0] == pytest.approx(-held, rel=1e-12)
    assert np.all(h >= 0.0) and np.all(h.reshape(-1)[drain] < 1e-15)
    assert np.all(np.delete(h.reshape(-1), drain) == 0.6)
    assert_conserved(solver, solver.volume(h0), h)


def rolled_drain(**options):
    """The sloshing deck rolled for 6 s with a drain under three cells asking 20 times the
    deck's water: the solver, the start volume and the final depths."""
    solver, h, u, v, _, roll = sloshing_deck(**options)
    drain = [flat(solver, 10, 5), flat(solver, 10, 6), flat(solver, 11, 5)]
    sources = CellSources.of([(drain, [1.0, 1.0, 1.0], -100.0, (0.0, 0.0))])
    volume0 = solver.volume(h)
    h, u, v = solver.run(h, u, v, 6.0, roll, sources=sources)
    assert 0.0 < -solver.source_passed[0] < volume0        # limited by the water there
    assert np.all(h >= 0.0)
    return solver, volume0, h


def test_a_rolled_drain_takes_what_it_finds_and_keeps_the_volume_with_the_conservative_scheme():
    """Over a rolled run the drain takes less than the deck holds, depths stay >= 0 and,
    scheme="conservative" without the correction, the volume is the start volume plus what the
    drain took (and the clipping moved) to rounding (solver_checks). Measured: 9.1e-15 of the
    volume (0.03 of the bound); the drain took 18.9 % of the water, the clipping 2.1e-9 m^3."""
    solver, volume0, h = rolled_drain(scheme="conservative", volume_correction=False)
    assert_conserved(solver, volume0, h)
    assert -1e-6 * volume0 <= solver.clipped_volume <= 0.0


def test_a_rolled_drain_glimm_hands_back_within_its_measured_spread():
    """The same with Glimm and the correction over 20 sequence starts: the drain limited and
    depths >= 0 in every start; bookkeeping: the volume ends on start + passed to rounding. What
    the correction hands back (of the start volume), measured: median -3.8 %, range
    [-8.2, +11.9]; allowed about twice that, median 8 %, every start 24 %. The drain took
    18.9 % [18.2, 19.4]."""
    handed_back = []
    for start in STARTS:
        solver, volume0, h = rolled_drain(sequence_start=start)
        assert_on_target(solver, volume0, h)
        handed_back.append(solver.volume_added / volume0)
    assert_distribution(handed_back, 0.08, 0.24, "handed back / volume")


@pytest.mark.parametrize("sequence_start", [0, 7], ids=["x-then-y", "y-then-x"])
def test_cells_a_lowering_empties_after_a_source_are_at_rest(sequence_start):
    # One step of a dam break (its sample gains volume at these starts) with a source acting, so
    # the volume correction lowers the level without the sweep's sums (sources make them out of
    # date) and empties a moving film of 1e-6 m: those cells must lose both velocity components
    # (correct_volume zeroes the one of the flat array it is given, the solver the other), in
    # either layout. Reference: the volume-correction contract (dry cells hold no velocity);
    # its bookkeeping: the volume ends on start + passed to rounding.
    solver = Glimm2D(24, 12, 12.0, 6.0, g=GRAVITY, sequence_start=sequence_start)
    i, j = np.meshgrid(np.arange(24), np.arange(12), indexing="ij")
    film = (i >= 17) & (i <= 22) & (j >= 2) & (j <= 9)
    h0 = np.where(film, 1e-6, np.where(i < 6, 1.0, 0.2))
    u0, v0 = np.where(film, 0.05, 0.0), np.where(film, -0.04, 0.0)
    sources = CellSources.of([([flat(solver, 2, 5)], [1.0], 1e-3, (0.0, 0.0))])
    h, u, v = solver.run(h0, u0, v0, 0.02, sources=sources)
    assert solver.steps == 1 and solver.volume_added < 0.0
    assert np.count_nonzero(film & (h == 0.0)) > 20
    assert not np.any(u[h == 0.0]) and not np.any(v[h == 0.0])
    assert_on_target(solver, solver.volume(h0), h)


# ---- against the 1-D solver ------------------------------------------------------------------
def test_a_deck_uniform_along_x_follows_glimm1d_with_the_same_openings():
    # A deck uniform along x (4 rows, walls) under a held heel, with an inlet (entering across
    # at 0.7 m/s) and a drain each along a full x-column, against Glimm1D of the cross-section
    # (the set-up of test_glimm2d's loads test) with the 1-D groups at rate / length_x
    # (m^2/s per metre: a 2-D group over a full column spreads Q over length_x). Reference:
    # Glimm1D. The x-sweeps see trivial problems only and change nothing; the y-sweeps are the
    # 1-D sweep on every row with (k1_y, k2_y) = the 1-D (k1, k2) and the same forcing (bit for
    # bit without pitch). The 2-D step is sized with a 5 % margin for its second sweep, so both
    # are advanced in intervals shorter than either's step: one step of the same dt each. With
    # length_x = 4 m the rates, cell sizes and volumes scale by powers of 2. Measured: rows
    # equal, u = 0 exactly; h within 1.5e-14 relative, v within 8e-14 of max |v| after 300
    # steps of strong sloshing (1.3e-15 / 8e-15 without the volume correction: ulps in the
    # sweep's forcing and update, and the correction's sums run over four rows in 2-D);
    # allowed rel 1e-12.
    nx, ny, length_x, length_y = 4, 32, 4.0, 10.0
    heel = TankMotion(roll=0.05)
    deck = Glimm2D(nx, ny, length_x, length_y, g=GRAVITY, floor_z=-2.0, center_y=0.7, k1=7,
                   k2=3, k1_y=5, k2_y=3)
    tank = Glimm1D(ny, length_y, g=GRAVITY, floor_z=-2.0, center_y=0.7, k1=5, k2=3)
    inlet, drain = 5, 27
    deck_sources = CellSources.of([
        ([flat(deck, i, inlet) for i in range(nx)], [1.0] * nx, 0.08, (0.0, 0.7)),
        ([flat(deck, i, drain) for i in range(nx)], [1.0] * nx, -0.05, (0.0, 0.0))])
    tank_sources = CellSources.of([([inlet], [1.0], 0.08 / length_x, (0.0, 0.7)),
                                   ([drain], [1.0], -0.05 / length_x, (0.0, 0.0))])
    h1, v1 = np.full(ny, 0.5), np.zeros(ny)
    h2, u2, v2 = np.full((nx, ny), 0.5), np.zeros((nx, ny)), np.zeros((nx, ny))
    interval = 0.02
    for n in range(300):
        t = n * interval
        h1, v1 = tank.run(h1, v1, t + interval, heel, t_start=t, sources=tank_sources)
        h2, u2, v2 = deck.run(h2, u2, v2, t + interval, heel, t_start=t, sources=deck_sources)
    assert deck.steps == tank.steps == 300 and deck.step_retries == 0
    assert np.max(np.abs(v1)) > 0.5                         # strong sloshing
    assert np.ptp(h2, axis=0).max() == 0.0 and np.max(np.abs(u2)) == 0.0
    assert h2[0] == pytest.approx(h1, rel=1e-12)
    assert np.max(np.abs(v2[0] - v1)) <= 1e-12 * np.max(np.abs(v1))
    assert deck.opening_volume == pytest.approx(length_x * tank.opening_volume, rel=1e-12)


# ---- momentum --------------------------------------------------------------------------------
@pytest.mark.parametrize("sequence_start", [0, 1], ids=["x-then-y", "y-then-x"])
def test_inflow_brings_the_momentum_of_its_entry_velocity(sequence_start):
    # One step from flat water at rest in the fixed frame (the sweeps leave it as it is; a step
    # ends in the y-lines layout after X Y, in the x-lines one after Y X): the only change is
    # the source. Reference: the source contract - each fed cell gains h' u' A = q w dt u_e, so
    # the momentum sum(h u) A is what passed times the entry velocity, in each direction, to
    # rounding (rel 1e-12), and only the fed cells move.
    solver = Glimm2D(12, 10, 6.0, 4.0, g=GRAVITY, sequence_start=sequence_start)
    h0 = np.full((12, 10), 0.4)
    fed = [flat(solver, 3, 7), flat(solver, 4, 7), flat(solver, 8, 2)]
    entry = (1.5, -0.8)
    sources = CellSources.of([(fed, [1.0, 2.0, 1.0], 0.3, entry)])
    h, u, v = solver.run(h0, np.zeros_like(h0), np.zeros_like(h0), 0.01, sources=sources)
    assert solver.steps == 1
    passed = solver.source_passed[0]
    assert passed == pytest.approx(0.3 * 0.01, rel=1e-12)
    assert np.sum(h * u) * solver.cell_area == pytest.approx(passed * entry[0], rel=1e-12)
    assert np.sum(h * v) * solver.cell_area == pytest.approx(passed * entry[1], rel=1e-12)
    assert sorted(np.flatnonzero(u)) == sorted(fed) == sorted(np.flatnonzero(v))


def test_a_uniform_jet_over_a_deck_without_end_walls_adds_its_momentum_every_step():
    # Water entering along x over the whole deck (every cell, equal weights) at 2 m/s, ends
    # open, sides walls: the layer stays uniform (every face problem trivial, the open ends'
    # fluxes cancel), so no force acts along x and the x-momentum is what passed times 2 m/s
    # after every step. Reference: momentum balance; rel 1e-12 (sums over ~30 steps).
    boundary = {"x_min": "open", "x_max": "open", "y_min": "wall", "y_max": "wall"}
    solver = Glimm2D(16, 8, 8.0, 4.0, g=GRAVITY, boundary=boundary)
    h0 = np.full((16, 8), 0.3)
    cells = np.arange(16 * 8)
    sources = CellSources.of([(cells, np.ones(cells.size), 0.5, (2.0, 0.0))])
    h, u, v = solver.run(h0, np.zeros_like(h0), np.zeros_like(h0), 4.0, sources=sources)
    assert solver.steps > 20
    assert np.ptp(h) == 0.0 and np.ptp(u) == 0.0 and np.max(np.abs(v)) == 0.0
    assert solver.source_passed[0] == pytest.approx(0.5 * 4.0, rel=1e-12)
    assert np.sum(h * u) * solver.cell_area == pytest.approx(solver.source_passed[0] * 2.0,
                                                             rel=1e-12)


@pytest.mark.parametrize("sequence_start", [0, 1], ids=["x-then-y", "y-then-x"])
def test_outflow_leaves_at_the_cells_velocity(sequence_start):
    # One step of a uniform stream (h = 0.5 m, (u, v) = (1.2, -0.7) m/s, all sides open: it
    # stays uniform under the sweeps) with a drain under two cells. Reference: the source
    # contract - the leaving water takes its cell's velocity with it, so every velocity stays
    # exactly what it was, in either layout, and the drained cells lose rate x dt x weight / A
    # of depth (rel 1e-12: the loss, 1 % of the depth, is read as a difference of depths).
    solver = Glimm2D(10, 8, 5.0, 4.0, g=GRAVITY, boundary="open", sequence_start=sequence_start)
    shape = (10, 8)
    h0, u0, v0 = np.full(shape, 0.5), np.full(shape, 1.2), np.full(shape, -0.7)
    drained = [flat(solver, 2, 6), flat(solver, 7, 1)]
    sources = CellSources.of([(drained, [3.0, 1.0], -0.2, (5.0, 5.0))])
    h, u, v = solver.run(h0, u0, v0, 0.01, sources=sources)
    assert solver.steps == 1
    assert np.array_equal(u, u0) and np.array_equal(v, v0)
    loss = 0.5 - h.reshape(-1)[drained]
    assert loss == pytest.approx(0.2 * 0.01 * np.array([0.75, 0.25]) / solver.cell_area,
                                 rel=1e-12)


# ---- threads ---------------------------------------------------------------------------------
def test_threads_and_serial_give_bit_identical_results_with_sources():
    """As test_glimm2d's thread test, with openings: serially, on one numba thread and on all of
    them, the same bits in the state and in what every group passed. Reference: the serial
    run. The deck on 48 x 24 cells, so that each sweep has two chunks of lines (on 32 x 16 it
    has one, and the parallel run is one thread whatever the count); the parallel runs must
    really use more than one thread (solver_checks; skipped on one core). Catches sources
    applied per chunk (twice, or not at all, at a chunk boundary)."""
    nx, ny = 48, 24
    require_threads([kernels2d._chunking2d(ny, nx)[1], kernels2d._chunking2d(nx, ny)[1]])

    def run(parallel):
        solver, h, u, v, sources, roll = sloshing_deck(nx, ny, parallel=parallel)
        h, u, v = solver.run(h, u, v, 4.0, roll, sources=sources)
        return h, u, v, solver.source_passed, solver.opening_volume, solver.volume_added

    results = on_each_thread_count(run)
    assert np.max(np.abs(results[0][2])) > 0.05
    assert_bit_identical(results)


# ---- bad input -------------------------------------------------------------------------------
def test_bad_sources_are_named():
    solid = np.zeros((4, 3), dtype=bool)
    solid[2, 1] = True
    solver = Glimm2D(4, 3, 2.0, 1.0, g=GRAVITY, solid=solid)
    h0 = np.where(solid, 0.0, 0.2)
    zeros = np.zeros((4, 3))
    with pytest.raises(TypeError, match="CellSources"):
        solver.run(h0, zeros, zeros, 0.1, sources=[([0], [1.0], 0.1, (0.0, 0.0))])
    with pytest.raises(ValueError, match="source cell 12: must lie in 0..11"):
        solver.run(h0, zeros, zeros, 0.1, sources=CellSources.of([([12], [1.0], 0.1,
                                                                   (0.0, 0.0))]))
    with pytest.raises(ValueError, match=r"\(i, j\) = \(2, 1\) is a solid cell"):
        solver.run(h0, zeros, zeros, 0.1, sources=CellSources.of([([0, 7], [1.0, 1.0], 0.1,
                                                                   (0.0, 0.0))]))
    assert solver.steps == 0
