"""Pressed-up compartments: a compartment full of water is a hydraulic link.

References (hand cases, each with its closed form):

* filling through a horizontal bottom opening of area a from a sea of head L above it into a box
  of plan area A (level y, vented): A dy/dt = Cd a sqrt(2 g (L - y)), so
  sqrt(L - y) = sqrt(L) - k t / 2 with k = Cd a sqrt(2 g) / A (Torricelli, constant area);
  it fills at t_f = 2 (sqrt(L) - sqrt(L - top)) / k;
* a full room with one opening under a head above its ceiling: the head inside equals the head
  outside, no flow, the volume the box's (exact);
* the same room when the head outside drops below its ceiling: it drains by the same law from
  its top, Q = Cd a sqrt(2 g (top - L)) at the first instant;
* a full room between two heads: the orifices in series, Q = A_eff sqrt(2 g dh) with
  1 / A_eff^2 = sum 1 / (Cd_i a_i)^2 (each orifice takes dh_i = Q^2 / (2 g (Cd_i a_i)^2)).
"""
import math

import h5py
import numpy as np
import pytest

from coupling.app.cli import main
from coupling.flooding import SEA, BoxCompartment, FloodingGraph, Opening, Pose, Shape
from coupling.results.archive import read_archive

G, RHO = 9.81, 1025.0
CD1, CD2, CD3 = 0.68, 0.6, 0.75
HOLE = Shape("circular", diameter=0.4)               # 0.12566 m2
PLAN = 4.0                                           # m2, the 2 m x 2 m rooms
DT = 0.05                                            # s


def hole_area():
    return math.pi * 0.2 ** 2


def bottom_room(air_pipe=True):
    """A vented 2 x 2 x 1 m room (floor at O's height, ceiling 1 m above) with a 0.4 m circular
    hole in its floor to the sea."""
    room = BoxCompartment("room", -1, 1, -1, 1, 0.0, 1.0, air_pipe=air_pipe)
    hole = Opening("hole", SEA, 0, HOLE, "horizontal", (0.0, 0.0, 0.0), CD1)
    return FloodingGraph([room], [hole], rho=RHO, g=G)


def sea_at(level):
    """The pose that puts the calm sea ``level`` m above O (the ship held still)."""
    return lambda t: Pose(height=-level)


def advance(graph, t, steps, pose_at):
    """``steps`` coupling steps of DT from t; returns the committed (time, volume, passed,
    mean flow) after each."""
    rows = []
    for n in range(steps):
        t0 = t + n * DT
        volume, passed = graph.integrate(t0, DT, pose_at)
        graph.commit(t0 + DT, volume, passed, pose_at(t0 + DT))
        rows.append((t0 + DT, graph.volume.copy(), graph.passed.copy(), graph.mean_flow.copy()))
    return rows


def torricelli_level(t, level0, head_level, k):
    """Level of a constant-area room filling (head above) or draining (head below) through an
    opening below both, t after it stood at level0: sqrt|dh| falls linearly at k / 2."""
    root = math.sqrt(abs(head_level - level0)) - 0.5 * k * t
    sign = 1.0 if head_level > level0 else -1.0
    return head_level - sign * root * root


def test_a_room_under_a_sea_above_its_ceiling_fills_presses_up_and_holds_exactly():
    """(a) sea 3 m above the floor, ceiling 1 m: the room fills by Torricelli's law, presses
    up within the step that reaches t_f, then holds its 4 m3 with no flow at all."""
    graph = bottom_room()
    pose_at = sea_at(3.0)
    graph.start(0.0, pose_at(0.0))
    rows = advance(graph, 0.0, 400, pose_at)
    times = np.array([r[0] for r in rows])
    volume = np.array([r[1][0] for r in rows])
    passed = np.array([r[2][0] for r in rows])
    flow = np.array([r[3][0] for r in rows])
    k = CD1 * hole_area() * math.sqrt(2 * G) / PLAN
    t_fill = 2.0 * (math.sqrt(3.0) - math.sqrt(2.0)) / k                 # 5.7 s
    filling = times < t_fill
    expected = PLAN * np.array([torricelli_level(t, 0.0, 3.0, k) for t in times[filling]])
    # RK4 at 0.05 s on a smooth solution: measured 1.4e-13 relative; rtol 1e-10 leaves room
    # for the platform's rounding and none for a wrong law.
    np.testing.assert_allclose(volume[filling], expected, rtol=1e-10, atol=0)
    # It presses up at the end of the step in which it reaches its capacity.
    t_pressed, index, full = graph.press_events[0]
    assert (index, full) == (0, True) and len(graph.press_events) == 1
    assert t_pressed - DT < t_fill <= t_pressed
    after = times >= t_pressed
    # Full: the box's 2 x 2 x 1 m (by hand), to a few ulp; from then on not a bit changes.
    assert volume[after][0] == pytest.approx(4.0, rel=4e-16)
    assert np.all(volume[after] == volume[after][0])
    assert np.all(passed[after] == passed[after][0])
    assert np.all(flow[times > t_pressed] == 0.0)
    # The water the sea gave is the room's (the hand volume, not the graph's capacity).
    assert passed[-1] == pytest.approx(4.0, rel=4e-16)
    assert graph.full.tolist() == [True] and graph.trapped().tolist() == [False]
    # Its head inside is the sea's: gauge rho g (3 - 1) at the ceiling; the root's tolerance
    # (1e-14 m plus 4 eps relative) is far inside rtol 1e-12.
    assert graph.top_pressure(times[-1], pose_at(times[-1]))[0] == pytest.approx(
        RHO * G * 2.0, rel=1e-12)
    assert graph.press_summary() == (f"compartment 'room' pressed up at t = {t_pressed:.3f} s, "
                                     "full to the end")
    # Its load is that of the full box whatever the heel: its centroid the box's centre
    # (0, 0.5) m in ship axes, turned to earth axes (exact geometry, atol 1e-12 m).
    room = graph.compartments[0]
    for roll in (0.0, 0.3, -0.5):
        np.testing.assert_allclose(room.centroid(volume[-1], roll),
                                   (-0.5 * math.sin(roll), 0.5 * math.cos(roll)), rtol=0,
                                   atol=1e-12)


def test_a_pressed_up_room_drains_by_the_orifice_law_when_the_sea_drops_below_its_ceiling():
    """(b) pressed up under a 3 m sea, the sea then at 0.5 m (below the 1 m ceiling): the room
    drains from its top at Cd a sqrt(2 g (1 - 0.5)), has a free surface again, and its volume
    follows Torricelli's draining law from the full box."""
    graph = bottom_room()
    graph.start(0.0, sea_at(3.0)(0.0))
    advance(graph, 0.0, 200, sea_at(3.0))                       # 10 s: pressed up at 5.75 s
    assert graph.full.tolist() == [True]
    t_drop = 200 * DT
    low = sea_at(0.5)
    # the instant after the drop: the orifice law from the top, exactly (a horizontal opening:
    # area x flux density; rtol 1e-13 for the rounding of the square root)
    a = hole_area()
    expected_flow = -CD1 * a * math.sqrt(2 * G * 0.5)
    assert graph.flows(t_drop, graph.volume, low(t_drop))[0] == pytest.approx(expected_flow,
                                                                               rel=1e-13)
    rows = advance(graph, t_drop, 200, low)
    k = CD1 * a * math.sqrt(2 * G) / PLAN
    # the first step's mean flow against the closed form over that step; RK4's local error at
    # 0.05 s, measured 3.3e-12 relative: rtol 1e-9
    first = PLAN * (torricelli_level(DT, 1.0, 0.5, k) - 1.0) / DT
    assert rows[0][3][0] == pytest.approx(first, rel=1e-9)
    # and within 0.5 % of the instantaneous law (measured 0.17 %: the level falls 3.3 mm
    # of the 0.5 m head over the step)
    assert rows[0][3][0] == pytest.approx(expected_flow, rel=5e-3)
    # 10 s on: the volume is the full box less what the law drained (water conserved across
    # the release; rtol 1e-9, RK4's global error measured at 1.7e-11)
    times = np.array([r[0] for r in rows]) - t_drop
    volume = np.array([r[1][0] for r in rows])
    np.testing.assert_allclose(volume, PLAN * np.array([torricelli_level(t, 1.0, 0.5, k)
                                                        for t in times]), rtol=1e-9, atol=0)
    assert graph.full.tolist() == [False]
    assert [(i, full) for _, i, full in graph.press_events] == [(0, True), (0, False)]
    assert graph.press_events[1][0] == pytest.approx(t_drop + DT, abs=1e-12)
    assert "free surface again at t = 10.050 s" in graph.press_summary()


def series_flow(head_difference, *conductances):
    """Orifices in series (conductance Cd a each, m2): Q = A_eff sqrt(2 g dh),
    1 / A_eff^2 = sum 1 / (Cd a)^2."""
    effective = 1.0 / math.sqrt(sum(1.0 / c ** 2 for c in conductances))
    return effective * math.sqrt(2 * G * head_difference)


def through_graph():
    """The sea -> a 0.4 m hole in the floor of a 2 x 2 x 1 m room (the link) -> a 0.3 x 0.2 m
    hatch in its ceiling -> a vented 2 x 2 m store above it (floor 1 m, ceiling 6 m)."""
    link = BoxCompartment("link", -1, 1, -1, 1, 0.0, 1.0, air_pipe=True)
    store = BoxCompartment("store", -1, 1, -1, 1, 1.0, 6.0, air_pipe=True,
                           initial_volume=PLAN * 1.0)                   # level 2 m
    hole = Opening("hole", SEA, 0, HOLE, "horizontal", (0.0, 0.0, 0.0), CD1)
    hatch = Opening("hatch", 0, 1, Shape("rectangular", width=0.3, height=0.2), "horizontal",
                    (0.0, 0.0, 1.0), CD2)
    return FloodingGraph([link, store], [hole, hatch], rho=RHO, g=G)


def test_the_flow_through_a_pressed_up_room_is_that_of_its_orifices_in_series():
    """(c) sea 3 m, store at 2 m, the link full between them: both openings pass the series
    flow of the 1 m head difference; then, over 20 s, the store fills by the series law with
    constant plan area (Torricelli with A_eff) while the link keeps its 4 m3."""
    graph = through_graph()
    pose_at = sea_at(3.0)
    graph.start(0.0, pose_at(0.0))
    c1, c2 = CD1 * hole_area(), CD2 * 0.06
    q = series_flow(1.0, c1, c2)
    full = np.array([4.0, 4.0])
    # The heads' root to 1e-14 m on 1 m: rtol 1e-12 on the flows.
    np.testing.assert_allclose(graph.flows(0.0, full, pose_at(0.0)), [q, q], rtol=1e-12)
    # Run: the link fills from both sides, presses up, then passes the sea's water on.
    rows = advance(graph, 0.0, 600, pose_at)
    t_pressed = graph.press_events[0][0]
    start = next(i for i, r in enumerate(rows) if r[0] >= t_pressed)
    t0, v0 = rows[start][0], rows[start][1][1]
    k = series_flow(1.0, c1, c2) / PLAN                    # A_eff sqrt(2 g) / A
    store_level0 = 1.0 + v0 / PLAN
    for t, volume, _, flow in rows[start + 1:]:
        assert volume[0] == pytest.approx(4.0, rel=1e-14)
        # the store's water: the series law integrated from the press-up state (RK4 on a
        # smooth solution, measured 1.5e-14: rtol 1e-9); the link's in- and outflow equal to
        # the balance's rounding (measured 9e-14: rtol 1e-12)
        expected = PLAN * (torricelli_level(t - t0, store_level0, 3.0, k) - 1.0)
        assert volume[1] == pytest.approx(expected, rel=1e-9)
        assert flow[0] == pytest.approx(flow[1], rel=1e-12)
    # the link's head sits between the sea and the store, above its ceiling
    assert 0.0 < graph.top_pressure(rows[-1][0], pose_at(0.0))[0] < RHO * G * 2.0


def test_two_pressed_up_rooms_in_series_pass_the_flow_of_three_orifices():
    """(c) with a chain: sea 4 m -> hole -> room 1 (0..1 m) -> hatch -> room 2 (1..2 m) ->
    grating -> store at 2.5 m: both rooms full, one flow through all three openings,
    Q = A_eff sqrt(2 g 1.5) (the two heads found by the projected Gauss-Seidel sweeps; rtol
    1e-9, their stopping change 1e-12 m on 1.5 m)."""
    rooms = [BoxCompartment("room 1", -1, 1, -1, 1, 0.0, 1.0, air_pipe=True),
             BoxCompartment("room 2", -1, 1, -1, 1, 1.0, 2.0, air_pipe=True),
             BoxCompartment("store", -1, 1, -1, 1, 2.0, 7.0, air_pipe=True)]
    openings = [Opening("hole", SEA, 0, HOLE, "horizontal", (0.0, 0.0, 0.0), CD1),
                Opening("hatch", 0, 1, Shape("rectangular", width=0.3, height=0.2),
                        "horizontal", (0.0, 0.0, 1.0), CD2),
                Opening("grating", 1, 2, Shape("circular", diameter=0.3), "horizontal",
                        (0.0, 0.0, 2.0), CD3)]
    graph = FloodingGraph(rooms, openings, rho=RHO, g=G)
    pose = Pose(height=-4.0)
    volume = np.array([4.0, 4.0, 2.0])                     # the store's level 2.5 m
    q = series_flow(1.5, CD1 * hole_area(), CD2 * 0.06, CD3 * math.pi * 0.15 ** 2)
    np.testing.assert_allclose(graph.flows(0.0, volume, pose), [q, q, q], rtol=1e-9)


CASE = """
name = "pressing-tank"
description = "the box-flooding barge with a wing tank low on its starboard side, damaged at its shell"
[ship]
length_m = 40.0
breadth_m = 12.0
depth_m = 5.0
mass_kg = 984000.0
vcg_m = 2.5
roll_period_s = 5.0
coefficient_period_s = 5.0
viscous_decrement_per_deg = 0.02
panels = 64
[flooding]
ship_motion = "free"
[[compartments]]
name = "tank"
x_min_m = -5.0
x_max_m = 5.0
y_min_m = -6.0
y_max_m = -3.0
floor_above_keel_m = 0.0
ceiling_above_keel_m = 1.0
air_pipe = true
[[openings]]
name = "damage"
first = "sea"
second = "tank"
plane = "side"
shape = "rectangular"
center_x_m = 0.0
center_y_m = -6.0
center_z_above_keel_m = 0.5
width_m = 0.8
height_m = 0.8
discharge_coefficient = 0.68
[fluid]
model = "quasi-static"
[run]
duration_s = 300.0
time_step_s = 0.05
record_every = 4
[waves]
kind = "none"
"""


def test_a_run_whose_tank_presses_up_goes_on_to_its_duration_and_says_so(tmp_path, capsys):
    """(d) a 30 m3 tank 1 m high below the barge's 2 m waterline, damaged at its shell: it
    presses up after some 15 s; the run still ends at the 30 s asked (complete archive, exit
    0), holding the box's 30 m3 (by hand) to the end, and summary and archive say when."""
    path = tmp_path / "pressing.toml"
    path.write_text(CASE)
    output = tmp_path / "pressing.h5"
    assert main(["run", str(path), "--duration", "30", "-o", str(output)]) == 0
    out = capsys.readouterr().out
    archive = read_archive(output)
    v, attributes = archive["variables"], archive["attributes"]
    assert archive["complete"]
    assert v["time"]["values"][-1] == pytest.approx(30.0, abs=1e-9)
    assert attributes["status"] == "done"
    assert attributes["pressed_up"].startswith("compartment 'tank' pressed up at t = ")
    assert attributes["pressed_up"].endswith("full to the end")
    t_pressed = float(attributes["pressed_up"].split("t = ")[1].split(" s")[0])
    assert 5.0 < t_pressed < 25.0
    assert f"pressed up: {attributes['pressed_up']}" in out
    pressed = v["compartment_pressed_up"]["values"][:, 0]
    time = v["time"]["values"]
    assert v["compartment_pressed_up"]["units"] == "1"
    np.testing.assert_array_equal(pressed, (time >= t_pressed - 1e-9).astype(float))
    volume = v["compartment_volume"]["values"][:, 0]
    np.testing.assert_allclose(volume[pressed == 1.0], 30.0, rtol=1e-14)     # 10 x 3 x 1 m
    # the water's gauge pressure at the tank top: the sea's head over it at the damage, in
    # the sinking, heeling barge, between 0 and the 1.5 m draft-to-ceiling head and more
    top = v["compartment_top_pressure"]["values"][:, 0]
    assert v["compartment_top_pressure"]["units"] == "Pa"
    assert np.all(top[pressed == 0.0] == 0.0)
    assert np.all(top[pressed == 1.0] > 0.5 * RHO * G)
    with h5py.File(output) as f:
        assert f.attrs["complete"] == 1


def test_a_room_filled_from_a_shallow_water_deck_presses_up_and_the_water_is_all_there():
    """A vented 2 x 2 x 1 m room under a swe1d deck holding 6 m3, joined by a 0.5 x 0.4 m
    hatch: the deck drains into the room until it is full (the sub-step's overflow given back
    to the deck as a rise of its level), then the room holds its 4 m3 with no flow, and the
    deck keeps the other 2 m3. References: the 6 m3 put in and the box's 4 m3, by hand;
    atol 1e-10 m3 for the sums of a few thousand solver steps' rounding (measured 5e-15 m3;
    the graph's volume against the deck solver's own, as tests/test_flooding_swe.py holds
    them)."""
    from coupling.flooding import SweCompartment
    deck = SweCompartment("deck", -1, 1, -1, 1, 1.0, 3.0, air_pipe=True, initial_volume=6.0,
                          cells=16)
    room = BoxCompartment("room", -1, 1, -1, 1, 0.0, 1.0, air_pipe=True)
    hatch = Opening("hatch", 0, 1, Shape("rectangular", width=0.5, height=0.4), "horizontal",
                    (0.0, 0.0, 1.0), CD2)
    graph = FloodingGraph([deck, room], [hatch], rho=RHO, g=G)
    pose_at = sea_at(-5.0)                          # no sea: the ship is not damaged
    graph.start(0.0, pose_at(0.0))
    rows = advance(graph, 0.0, 300, pose_at)
    t_pressed = graph.press_events[0][0]
    assert graph.press_events[0][1:] == (1, True) and len(graph.press_events) == 1
    for t, volume, _, flow in rows:
        assert volume[0] + volume[1] == pytest.approx(6.0, abs=1e-10)
        if t > t_pressed:
            assert volume[1] == pytest.approx(4.0, rel=1e-15) and flow[0] == 0.0
    depth = deck.state()[0]
    solver_volume = float(np.sum(depth)) * (2.0 / 16) * 2.0
    assert solver_volume == pytest.approx(graph.volume[0], abs=1e-10)
    assert graph.volume[0] == pytest.approx(2.0, abs=1e-10)


def test_a_shallow_water_compartment_filled_to_its_ceiling_fails_the_run_with_exit_code_1(
        tmp_path, capsys):
    """The same tank as a swe1d space cannot press up: the run stops when it is full, and
    says so as a failure (status "failed: ...", exit code 1), not as a finished run."""
    path = tmp_path / "pressing-swe.toml"
    path.write_text(CASE.replace('ceiling_above_keel_m = 1.0\n',
                                 'ceiling_above_keel_m = 1.0\nmodel = "swe1d"\ncells = 16\n'))
    output = tmp_path / "pressing-swe.h5"
    assert main(["run", str(path), "--duration", "60", "-o", str(output)]) == 1
    out = capsys.readouterr().out
    status = read_archive(output)["attributes"]["status"]
    assert status.startswith("failed: the flooding stopped at t = ")
    assert status.endswith("shallow-water compartment 'tank' filled to its ceiling: a "
                           "shallow-water compartment cannot press up (a space that presses "
                           "up must be quasi-static)")
    assert f"status: {status}" in out
    stopped = float(status.split("t = ")[1].split(" s")[0])
    # the record ends at the failure (the status rounds its time to 1 ms)
    end = read_archive(output)["variables"]["time"]["values"][-1]
    assert end == pytest.approx(stopped, abs=5e-4) and end < 60.0
