"""Flows through openings against the hydraulic law, integrated independently: the flooding
graph's flows, not its bookkeeping (the bookkeeping - every volume change is the sum of the
passed volumes - holds by construction, docs/flooding.md, and cannot see a wrong flow).

References (docs/flooding.md, coupling/flooding/openings.py: dQ = Cd sign(dh) sqrt(2 g |dh|) dA
over the wetted part of the opening, vented compartments, fixed rigs):

* two prismatic compartments joined by a door submerged on both sides: the head difference
  obeys d(dh)/dt = -Cd a sqrt(2 g dh) (1 / A1 + 1 / A2), so sqrt(dh) falls linearly,
  sqrt(dh(t)) = sqrt(dh0) - K t / 2 (closed form; the Runge-Kutta path of the graph);
* a prismatic swe1d space draining through a floor hatch that spans its breadth (every cell
  under it alike, so its surface stays flat and the inside head is its level): Torricelli,
  h(t) = (sqrt(h0) - k t / 2)^2, k = Cd a sqrt(2 g) / A (closed form; the held, explicit path
  of the shallow-water compartments, whose Euler error is bounded in closed form below);
* a shallow-water bucket draining through a small side opening: each step's flow is the
  integrated law of the rectangle, Cd w sqrt(2 g) (2/3) ((h + a/2)^1.5 - (h - a/2)^1.5), at the
  head recorded at the step's start (closed form, not the library's Gauss-Legendre rule).
"""
import math
import tomllib

import numpy as np
import pytest

from coupling.case import load_case, parse_case
from coupling.results.archive import read_archive
from coupling.run.build import flooding_of
from coupling.run.scenario import run_scenario

from test_flooding_swe import toml_of

G = 9.81


TWO_TANKS = """
name = "two-tanks"
[ship]
length_m = 6.0
breadth_m = 4.0
depth_m = 4.0
[flooding]
ship_motion = "fixed"
sea_level_above_keel_m = 0.0
substeps = {substeps}
[[compartments]]
name = "aft"
x_min_m = -2.0
x_max_m = 0.0
y_min_m = -1.0
y_max_m = 1.0
floor_above_keel_m = 0.0
ceiling_above_keel_m = 2.5
fill_depth_m = 1.6
air_pipe = true
[[compartments]]
name = "fore"
x_min_m = 0.0
x_max_m = 1.0
y_min_m = -1.0
y_max_m = 1.0
floor_above_keel_m = 0.0
ceiling_above_keel_m = 2.5
fill_depth_m = 0.4
air_pipe = true
[[openings]]
name = "door"
first = "aft"
second = "fore"
plane = "transverse"
center_x_m = 0.0
center_y_m = 0.0
center_z_above_keel_m = 0.15
width_m = 0.2
height_m = 0.2
discharge_coefficient = 0.6
[run]
duration_s = 30.0
time_step_s = 0.2
record_every = 1
"""


def _levels(substeps, tmp_path):
    output = tmp_path / f"two-{substeps}.h5"
    assert run_scenario(parse_case(TWO_TANKS.format(substeps=substeps)),
                        output).history.status == "done"
    v = read_archive(output)["variables"]
    return v["time"]["values"], v["compartment_level"]["values"], v["opening_flow"]["values"]


def test_two_compartments_level_out_through_a_door_by_the_orifice_law(tmp_path):
    """Two vented boxes, aft 2 x 2 m (A1 = 4 m2) filled 1.6 m and fore 1 x 2 m (A2 = 2 m2)
    filled 0.4 m, joined by a 0.2 x 0.2 m door (Cd 0.6, top 0.25 m above the floor, under both
    levels throughout) in the bulkhead between them: no sea opening. Reference: the closed form
    of the module docstring, dh0 = 1.2 m, K = Cd a sqrt(2 g) (1/A1 + 1/A2) = 0.0797 /sqrt(s);
    the levels L1 = L + dh A2 / (A1 + A2), L2 = L - dh A1 / (A1 + A2) about the common level
    L = 1.2 m, reached at T = 2 sqrt(dh0) / K = 27.5 s.

    Tolerance from the integrator's error: classical RK4 (one step of 0.2 s per coupling step,
    then two of 0.1 s, ``flooding.substeps``) is fourth order, so the coarse run's error is
    estimated by Richardson, 16/15 |L(0.2 s) - L(0.1 s)|; the coarse run must meet the closed
    form within twice that estimate (plus 1e-13 m of rounding) while dh > 1 cm (at equal heads
    the square root is not Lipschitz), and the error must fall by at least 8 from 0.2 to 0.1 s
    (measured: at most 2.2e-9 m and 1.4e-10 m, a ratio of 16). After T the two levels agree
    within the fixed-step chatter bound (Cd a sqrt(2 g) h / A_series)^2 = 2.5e-4 m (A_series =
    (1/A1 + 1/A2)^-1; measured 1.5e-5 m). The flow is positive, from the first side (aft) to
    the second. A flow into the wrong compartment, a wrong Cd, area or g, a head taken from the
    wrong side, or RK4 stages evaluated at the wrong volumes all break it; the bookkeeping
    checks pass with any of them."""
    a, cd, area1, area2 = 0.2 * 0.2, 0.6, 4.0, 2.0
    rate = cd * a * math.sqrt(2.0 * G) * (1.0 / area1 + 1.0 / area2)
    dh0, common = 1.2, (area1 * 1.6 + area2 * 0.4) / (area1 + area2)
    end = 2.0 * math.sqrt(dh0) / rate
    time, coarse, flow = _levels(1, tmp_path)
    time_fine, fine, _ = _levels(2, tmp_path)
    np.testing.assert_array_equal(time, time_fine)
    dh = np.where(time < end, (math.sqrt(dh0) - 0.5 * rate * time) ** 2, 0.0)
    exact = np.column_stack([common + dh * area2 / (area1 + area2),
                             common - dh * area1 / (area1 + area2)])
    ahead = dh > 0.01
    error_coarse = np.abs(coarse[ahead] - exact[ahead])
    error_fine = np.abs(fine[ahead] - exact[ahead])
    estimate = 16.0 / 15.0 * np.abs(coarse[ahead] - fine[ahead])
    assert np.all(error_coarse <= 2.0 * estimate + 1e-13)
    assert error_fine.max() <= error_coarse.max() / 8.0
    assert error_coarse.max() < 1e-8                         # the estimate is not vacuous
    assert np.all(flow[1:][ahead[1:], 0] > 0.0)
    chatter = (cd * a * math.sqrt(2.0 * G) * 0.2 / (1.0 / (1.0 / area1 + 1.0 / area2))) ** 2
    settled = time > end + 1.0
    assert np.max(np.abs(coarse[settled, 0] - coarse[settled, 1])) <= chatter


HATCH = """
name = "hatch-drain"
[ship]
length_m = 4.0
breadth_m = 4.0
depth_m = 4.0
[flooding]
ship_motion = "fixed"
sea_level_above_keel_m = 0.0
substeps = {substeps}
[[compartments]]
name = "space"
x_min_m = -0.75
x_max_m = 0.75
y_min_m = -1.0
y_max_m = 1.0
floor_above_keel_m = 0.0
ceiling_above_keel_m = 1.0
fill_depth_m = 0.4
air_pipe = true
model = "swe1d"
cells = 16
[[openings]]
name = "hatch"
first = "sea"
second = "space"
plane = "horizontal"
center_x_m = 0.0
center_y_m = 0.0
center_z_above_keel_m = 0.0
width_m = 0.02
height_m = 2.0
discharge_coefficient = 0.6
[run]
duration_s = 24.0
time_step_s = 0.05
record_every = 1
"""


@pytest.mark.parametrize("substeps", [1, 4])
def test_a_swe1d_space_drains_through_a_floor_hatch_by_torricelli(tmp_path, substeps):
    """A 1.5 x 2 m swe1d space (A = 3 m2, 16 cells across) holding 0.4 m drains through a
    floor hatch 2 cm along the ship and the full 2 m across (a = 0.04 m2, Cd 0.6) into a sea
    at its floor. Every cell lies under the hatch alike, so the surface stays flat (the inside head
    is the level: measured within 3e-15 m) and the held flow is the orifice law of the level.
    Reference: Torricelli in closed form, h(t) = (sqrt(h0) - k t / 2)^2, k = Cd a sqrt(2 g) /
    A = 0.0354 /sqrt(s); compared while h > 5 cm (to 23.1 s).

    Tolerance from the integrator's error: the held flow is explicit Euler over sub-steps of
    length D (0.05 s, one per coupling step: ``swe_substeps`` = 1 here; or 4 of 0.0125 s,
    ``flooding.substeps``). For h' = -k sqrt(h) the exact solution gains exactly k^2 D^2 / 4
    on an Euler step from the same state, and the error shrinks the next flow, so
    -k^2 D t / 4 <= h_Euler(t) - h(t) <= 0: asserted with 1e-12 m of rounding (measured
    between 0.57 and 1.00 of the bound; at most 2.1e-4 m for D = 0.05 s, 5.2e-5 m for D/4, the
    first order). The flow is the library's (the solver's cell sources, the graph's held
    rate); the reference's is the law alone: a sub-step that passes its flow for the whole
    coupling step, a cross-section's flow not divided by its 1.5 m length, a wrong Cd, or a
    head taken from the floor or the ceiling fails it."""
    case = parse_case(HATCH.format(substeps=substeps))
    dt = case.run.time_step_s
    assert flooding_of(case, 0.0).swe_substeps(dt) == 1
    step = dt / substeps
    output = tmp_path / "hatch.h5"
    assert run_scenario(case, output).history.status == "done"
    v = read_archive(output)["variables"]
    time = v["time"]["values"]
    level = v["compartment_level"]["values"][:, 0]            # above the floor (sea at it)
    inside = v["opening_inside_level"]["values"][:, 0]
    opening = case.openings[0]
    room = case.compartments[0]
    area = (room.x_max_m - room.x_min_m) * (room.y_max_m - room.y_min_m)
    k = opening.discharge_coefficient * opening.width_m * opening.height_m * math.sqrt(
        2.0 * G) / area
    h0 = 0.4
    assert level[0] == pytest.approx(h0, abs=1e-15)
    exact = (math.sqrt(h0) - 0.5 * k * time) ** 2
    compared = (time < 2.0 * math.sqrt(h0) / k) & (exact > 0.05)
    assert time[compared][-1] > 20.0
    error = level[compared] - exact[compared]
    bound = 0.25 * k ** 2 * step * time[compared]
    assert np.all(error <= 1e-12)
    assert np.all(error >= -bound - 1e-12)
    assert np.min(error) < -0.5 * bound[-1]                 # the bound is not vacuous
    np.testing.assert_allclose(inside[compared], level[compared], rtol=0, atol=1e-12)


def bucket_case(model, cells, cells_x):
    """bucket-drain (the seed's bucket: 0.6 x 0.46 m, a 3 x 3 cm side opening 5 cm above its
    floor, Cd 0.694, the sea at its floor) with the bucket as a shallow-water compartment,
    recorded every 0.05 s step."""
    raw = tomllib.loads(load_case("bucket-drain").to_toml())
    raw["compartments"][0].update(model=model, cells=cells, cells_x=cells_x)
    raw["run"].update(record_every=1)
    return parse_case(toml_of(raw))


@pytest.mark.parametrize("model, cells, cells_x", [("swe1d", 32, 8), ("swe2d", 16, 16)])
def test_held_flow_of_a_shallow_water_bucket_is_the_orifice_law_at_the_recorded_head(
        tmp_path, model, cells, cells_x):
    """The seed's bucket as a swe1d cross-section (32 cells) or a swe2d deck (16 x 16 cells)
    drains for 60 s through its 3 x 3 cm side opening. The held flow of a step is the law at
    the inside head at the step's start (one sub-step per 0.05 s coupling step here:
    ``swe_substeps`` = 1), and the archive records every step, so each step's mean flow
    (``opening_flow``) must be the closed-form integrated law of the rectangle at the previous
    record's ``opening_inside_level`` (the surface over the wall cells it drains), minus for
    outflow. rtol 2e-12: the library integrates the law by a 12-node Gauss-Legendre rule,
    1e-13 of the closed form for a rectangle (openings.py), and the head carries the rounding
    of the surface (measured 4.7e-13 and 3.1e-13); while the opening is under water (inside
    head above its top; it is, down to 3.9 cm at 60 s).

    What it does not check: the draining time against Torricelli for the mean level - the
    wall cells it drains stand below the mean level (measured by up to 1.4 mm in swe1d, 8.7
    mm in swe2d, the drawdown of the shallow-water surface near the outflow), so these
    buckets empty 0.1 % and 1.2 % slower than the quasi-static one, a difference of the model,
    not of the integration. Caught: a flow from the mean level instead of the local surface (a
    0.4-10 % error), the swe1d flow not divided by the bucket's 0.6 m length, the wrong
    discharge coefficient of a situational preset, a held rate passed for the wrong time."""
    case = bucket_case(model, cells, cells_x)
    assert flooding_of(case, 0.0).swe_substeps(case.run.time_step_s) == 1
    output = tmp_path / "bucket.h5"
    assert run_scenario(case, output).history.status == "done"
    v = read_archive(output)["variables"]
    opening = case.openings[0]
    a, w, cd = opening.height_m, opening.width_m, opening.discharge_coefficient
    head = v["opening_inside_level"]["values"][:, 0] - opening.center_z_above_keel_m
    flow = v["opening_flow"]["values"][:, 0]
    assert head[0] == pytest.approx(0.25, abs=1e-12)
    assert np.all(head[:-1] > a / 2)                           # under water throughout
    law = -cd * w * math.sqrt(2.0 * G) * (2.0 / 3.0) * ((head[:-1] + a / 2) ** 1.5
                                                        - (head[:-1] - a / 2) ** 1.5)
    np.testing.assert_allclose(flow[1:], law, rtol=2e-12, atol=0)
    mean_head = v["compartment_level"]["values"][:, 0] - opening.center_z_above_keel_m
    assert np.max(mean_head - head) > 1e-4                    # the drawdown is really there
