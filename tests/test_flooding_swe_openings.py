"""Openings anywhere on shallow-water compartments: a floor hatch and an end-bulkhead door of
swe1d compartments, doors between two shallow-water compartments, and swe2d compartments.

References: volume conservation of the conservative scheme - with every solver's volume
correction off, its own volume (sum of depth x cell size, times the length for one
cross-section) must equal the graph's plus what its dry-depth clipping added, to round-off; with
the correction on, ``coupling.dynamics.trust``'s limit on what it may hand back beyond the
clipping; calm water with air pipes: every compartment floods to the outside level
(hydrostatics: the head across every opening vanishes). The graph's bookkeeping (every
compartment's volume change is the sum of its openings' passed volumes) holds by construction
(docs/flooding.md): it checks the topology and the hand-over between two solvers, not the flows.
"""
import math

import numpy as np
import pytest

from coupling.results.archive import read_archive
from coupling.case import parse_case
from coupling.dynamics.trust import CONSERVATIVE_VOLUME_LIMIT
from coupling.flooding import FloodWater
from coupling.run.build import flooding_of
from coupling.run.scenario import run_scenario

RIG = """
name = "two-space-rig"
[ship]
length_m = 20.0
breadth_m = 6.0
depth_m = 4.0
[flooding]
ship_motion = "fixed"
sea_level_above_keel_m = 1.5
[[compartments]]
name = "aft"
x_min_m = -5.0
x_max_m = 0.0
y_min_m = -3.0
y_max_m = 0.0
floor_above_keel_m = 0.0
ceiling_above_keel_m = 3.0
air_pipe = true
model = "{aft}"
cells = 32
cells_x = 6
[[compartments]]
name = "fore"
x_min_m = 0.0
x_max_m = 5.0
y_min_m = -3.0
y_max_m = 3.0
floor_above_keel_m = 0.0
ceiling_above_keel_m = 3.0
air_pipe = true
model = "{fore}"
cells = 32
cells_x = 6
# a hole in the bottom shell under the aft space
[[openings]]
name = "hole"
first = "sea"
second = "aft"
plane = "horizontal"
center_x_m = -2.5
center_y_m = -1.5
center_z_above_keel_m = 0.0
width_m = 1.0
height_m = 0.5
# a door in the bulkhead between them
[[openings]]
name = "door"
first = "aft"
second = "fore"
plane = "transverse"
center_x_m = 0.0
center_y_m = -1.0
center_z_above_keel_m = 1.0
width_m = 0.8
height_m = 1.0
[run]
duration_s = {duration}
time_step_s = 0.2
record_every = 5
"""


def rig(aft, fore, duration=100.0):
    return parse_case(RIG.format(aft=aft, fore=fore, duration=duration))


def rolled_graph_run(case, duration, dt=0.1, amplitude_deg=4.0, period=6.0, correction=True):
    """The case's flooding on the fixed rig's reference (the keel), driven through FloodWater
    along a prescribed harmonic roll (O fixed, the sea calm at the case's level), the
    shallow-water solvers' volume correction on or off: returns the graph after the run, with
    the volumes and passed volumes recorded every step, and the largest |solver volume - graph
    volume - clipped volume| of any shallow-water compartment after any step."""
    flood = FloodWater(flooding_of(case, 0.0), 0.0, case.flooding.sea_level_above_keel_m)
    for k in flood.graph.swe:
        flood.graph.compartments[k].solver.volume_correction = correction
    omega = 2.0 * math.pi / period
    amplitude = math.radians(amplitude_deg)

    def state(t):
        return np.array([0.0, 0.0, amplitude * math.sin(omega * t), 0.0, 0.0,
                         amplitude * omega * math.cos(omega * t)])

    def acceleration(t):
        return np.array([0.0, 0.0, -amplitude * omega ** 2 * math.sin(omega * t)])

    flood.start(0.0, state(0.0), acceleration(0.0))
    graph = flood.graph
    volumes, passed = [graph.volume.copy()], [graph.passed.copy()]
    drift = 0.0
    for k in range(int(round(duration / dt))):
        t = k * dt
        assert flood.advance(t, dt, state(t), acceleration(t)), flood.status
        assert flood.commit(t + dt, state(t + dt), acceleration(t + dt)), flood.status
        volumes.append(graph.volume.copy())
        passed.append(graph.passed.copy())
        for j in graph.swe:
            water = graph.compartments[j].water
            drift = max(drift, abs(water.volume() - graph.volume[j] - water.volume_clipped()))
    return graph, np.array(volumes), np.array(passed), drift


@pytest.mark.parametrize("aft, fore", [("swe1d", "swe1d"), ("swe1d", "quasi-static"),
                                       ("quasi-static", "swe1d"), ("swe2d", "swe1d"),
                                       ("swe2d", "swe2d")])
def test_floor_hatch_and_door_keep_the_volume_with_the_correction_off_in_a_rolling_ship(
        aft, fore):
    """Sea -> floor hatch -> aft -> door in the end bulkhead -> fore, the rig rolling 4 deg at
    6 s for 40 s, every shallow-water solver's volume correction off (it hands back exactly
    0). Reference: the conservative scheme keeps the volume by its fluxes and its cell sources
    add what they report as passed, so after every step each solver's own water equals the
    graph's volume (start + its openings' passed volumes) plus what its dry-depth clipping
    added, atol 1e-11 m3 (round-off of O(10) m3 sums over 3,200-5,300 solver steps; measured
    at most 1.3e-13 m3, the clipping -4e-9 to -1.5e-7 m3). Between two shallow-water spaces
    it checks that the taker's solver holds what the giver's gave (the withdraw of a shortfall
    included); a solver step that changes the volume other than by what its sources report -
    face fluxes that do not telescope (swe2d's two sweeps), a leaking wall, a source adding
    other than it reports - breaks it, which the correction on restores every step and hides.

    Bookkeeping (by construction, the module docstring): every compartment's volume change
    equals its openings' passed volumes (atol 1e-11 m3: round-off of O(10) m3 sums), and
    nothing went short."""
    graph, volumes, passed, drift = rolled_graph_run(rig(aft, fore), 40.0, correction=False)
    assert passed[-1, 0] > 5.0 and passed[-1, 1] > 1.0          # water came in and went on
    for k in graph.swe:
        water = graph.compartments[k].water
        assert water.solver.volume_correction is False and water.volume_handed_back() == 0.0
    assert drift <= 1e-11
    np.testing.assert_allclose(volumes - volumes[0], passed @ graph.incidence.T, rtol=0,
                               atol=1e-11)
    assert abs(graph.shortfall) < 1e-12


def test_two_swe1d_spaces_flood_to_the_sea_level_through_a_floor_hatch(tmp_path):
    """Calm water, air pipes: both spaces end at the outside level (hydrostatics), within 3 mm
    after 100 s (measured 0.3 mm; the explicit held flows chatter about equal heads), holding
    the volumes of the boxes below it (aft 5 x 3 x 1.5 = 22.5 m3, fore 5 x 6 x 1.5 = 45 m3,
    rtol 1e-3 for the same 1.5 mm). Trust, as built (the correction on): each conservative
    solver's correction handed back nothing beyond its clipping, within
    ``CONSERVATIVE_VOLUME_LIMIT`` = 1e-10 of its largest volume, and the status flags nothing.
    Bookkeeping (by construction): aft = hatch - door, fore = door."""
    out = tmp_path / "rig.h5"
    result = run_scenario(rig("swe1d", "swe1d"), out)
    assert result.history.status == "done" and result.trust.reasons() == []
    bodies = [b for b in result.trust.bodies if b.scheme == "conservative"]
    assert len(bodies) == 2
    assert all(b.beyond_clipping <= CONSERVATIVE_VOLUME_LIMIT for b in bodies), bodies
    v = read_archive(out)["variables"]
    level = v["compartment_level"]["values"]
    assert np.max(np.abs(level[-1])) < 3e-3
    np.testing.assert_allclose(v["compartment_volume"]["values"][-1], [22.5, 45.0], rtol=1e-3)
    volume, opening = v["compartment_volume"]["values"], v["opening_volume"]["values"]
    np.testing.assert_allclose(volume[:, 0] - volume[0, 0], opening[:, 0] - opening[:, 1],
                               rtol=0, atol=1e-11)
    np.testing.assert_allclose(volume[:, 1] - volume[0, 1], opening[:, 1], rtol=0, atol=1e-11)


def test_a_floor_opening_feeds_the_cells_under_it():
    """The footprint of openings on a swe1d compartment (the rig's aft space, 32 cells over
    3 m): the floor hatch (1 m along x, 0.5 m across, y from -1.75 to -1.25 m) feeds the cells under it in proportion to their
    overlap, the end-bulkhead door (y from -1.4 to -0.6 m) the cells across its width, a side
    opening its wall cell; weights sum to 1 (to rounding)."""
    graph = flooding_of(rig("swe1d", "swe1d"), 0.0)
    aft = graph.compartments[0]
    hole, door = graph.openings
    cells, weights = aft.footprint(hole)
    width = 3.0 / 32
    edges = -3.0 + width * np.arange(33)
    assert edges[cells[0]] <= -1.75 < edges[cells[0] + 1]
    assert edges[cells[-1]] < -1.25 <= edges[cells[-1] + 1]
    assert weights.sum() == pytest.approx(1.0, rel=1e-15)
    # interior cells get a full cell's share of the hatch's 0.5 m
    np.testing.assert_allclose(weights[1:-1], width / 0.5, rtol=1e-12)
    cells, weights = aft.footprint(door)
    assert aft.wall_of(door) == "x_max"
    assert edges[cells[0]] <= -1.4 and edges[cells[-1] + 1] >= -0.6
    assert aft.entry_velocity(door, 2.0) == (0.0, 0.0)        # along the ship: not carried


def test_withdraw_lowers_the_level_uniformly():
    """What a giver could not give is taken back from the taker by a uniform lowering of the
    level over its wet cells: exactly the volume asked for (rel 1e-13), the same drop in every
    wet cell (atol 1e-15 m)."""
    graph = flooding_of(rig("swe1d", "swe1d"), 0.0)
    fore = graph.compartments[1]
    depth = np.linspace(0.2, 0.4, 32)
    depth[:3] = 0.0
    state = (depth, np.full(32, 0.1))
    new, removed = fore.withdraw(state, 0.5)
    assert removed == pytest.approx(0.5, rel=1e-13)
    drop = depth[3:] - new[0][3:]
    np.testing.assert_allclose(drop, drop[0], rtol=0, atol=1e-15)
    assert drop[0] * 29 * (6.0 / 32) * 5.0 == pytest.approx(0.5, rel=1e-13)
    assert np.all(new[0][:3] == 0.0)
