"""Flooding runs: the draining bucket, the Boyle equilibrium, the damaged box barge's final heel
against its hydrostatics, the flooding graph's bookkeeping, and bad flooding input.

References: the seed's draining-bucket table (opening type 1, 3 cm x 3 cm, Cd 0.694, free
surface 0.276 m2: 25 -> 20 -> 15 -> 10 -> 5 cm above the opening at 0, 10.89, 22.90, 36.99,
55.62 s); Torricelli's law for constant area and Cd, t = 2 A (sqrt(h0) - sqrt(h)) /
(Cd a sqrt(2 g)); Boyle's law with hydrostatics for the trapped compartment; the added-weight
equilibrium of the same hull with the final flood water (exact polygon hydrostatics).
The bookkeeping checks (every compartment's volume change equals its openings' passed volumes)
hold by construction - the graph integrates volumes and passed volumes with the same stage
flows and weights (docs/flooding.md) - so they check the topology (which opening leads where)
and the archive, not the flows; the flows are held against the orifice law by the bucket here
and in tests/test_flooding_flows.py.
"""
import math
import tomllib

import numpy as np
import pytest
from scipy import integrate
from scipy.optimize import brentq

from coupling.results.archive import read_archive
from coupling.case import load_case, parse_case, with_overrides
from coupling.app.cli import main
from coupling.run.scenario import run_scenario
from coupling.views.plotting import archive_figure, plt
from ship import PrismaticHull

from test_flooding_swe import toml_of

G, RHO = 9.81, 1025.0
PUBLISHED_LEVELS = np.array([0.20, 0.15, 0.10, 0.05])           # m above the opening
PUBLISHED_TIMES = np.array([10.89, 22.90, 36.99, 55.62])        # s


def crossing_times(time, head, targets):
    """Times at which the falling ``head`` passes each target (linear between records)."""
    out = []
    for target in targets:
        k = int(np.argmax(head <= target))
        w = (head[k - 1] - target) / (head[k - 1] - head[k])
        out.append(time[k - 1] + w * (time[k] - time[k - 1]))
    return np.array(out)


@pytest.fixture(scope="module")
def bucket(tmp_path_factory):
    output = tmp_path_factory.mktemp("bucket") / "bucket.h5"
    run_scenario(load_case("bucket-drain"), output)
    return read_archive(output)


def test_bucket_drains_by_the_sqrt_law_and_meets_the_published_times(bucket):
    v = bucket["variables"]
    case = load_case("bucket-drain")
    opening = case.openings[0]
    area = 0.6 * 0.46
    # the sea is at the bucket's floor: levels above calm water are heights above the floor
    head = v["compartment_level"]["values"][:, 0] - opening.center_z_above_keel_m
    times = crossing_times(v["time"]["values"], head, PUBLISHED_LEVELS)
    h0 = head[0]
    assert h0 == pytest.approx(0.25, abs=1e-12)
    # (1) the model's own law exactly: the rectangle's integrated discharge, constant area;
    # t(h) = integral A dh / Q(h) by quad. atol 1e-4 s: linear interpolation of the level
    # between 0.1 s records (measured 1.3e-5 s; RK4 at 0.05 s adds far less).
    a, w, cd = opening.height_m, opening.width_m, opening.discharge_coefficient

    def discharge(h):
        return cd * w * math.sqrt(2 * G) * (2 / 3) * ((h + a / 2) ** 1.5 - (h - a / 2) ** 1.5)

    exact = np.array([integrate.quad(lambda h: area / discharge(h), h, h0, epsrel=1e-12)[0]
                      for h in PUBLISHED_LEVELS])
    np.testing.assert_allclose(times, exact, rtol=0, atol=1e-4)
    # (2) Torricelli's sqrt(h) law (a point opening): the finite 3 cm opening differs by at most
    # (a / 2h)^2 / 24 ~ 0.4 % in discharge at 5 cm, ~0.1 % in time: rtol 2e-3.
    torricelli = 2 * area * (math.sqrt(h0) - np.sqrt(PUBLISHED_LEVELS)) / (
        cd * a * w * math.sqrt(2 * G))
    np.testing.assert_allclose(times, torricelli, rtol=2e-3)
    # (3) the published times within 4 % (the criterion; measured 3.3, 1.8, 0.8, 0.7 %)
    np.testing.assert_allclose(times, PUBLISHED_TIMES, rtol=0.04)


def test_bucket_flow_is_outward_and_its_bookkeeping_closes(bucket):
    """The bucket's flow is outward at every record; bookkeeping (by construction, the module
    docstring): its volume change is the opening's passed volume and ``fluid_volume`` its
    volume, which catches a sign or an archive column mixed up, not a wrong flow; the archive
    names its variables and units."""
    v = bucket["variables"]
    assert np.all(v["opening_flow"]["values"][1:, 0] < 0.0)       # + into the ship
    assert v["opening_flow"]["units"] == "m3/s"
    change = v["compartment_volume"]["values"][:, 0] - v["compartment_volume"]["values"][0, 0]
    # bookkeeping; atol 1e-15 m3 on 0.08 m3: round-off of the sums
    np.testing.assert_allclose(change, v["opening_volume"]["values"][:, 0], rtol=0, atol=1e-15)
    assert list(v["compartment"]["values"]) == ["bucket"]
    assert v["compartment"]["long_name"] and v["opening"]["long_name"]
    for name in ("compartment_volume", "air_pressure", "opening_flow"):
        assert v[name]["units"] and v[name]["long_name"], name
    np.testing.assert_allclose(v["fluid_volume"]["values"], v["compartment_volume"]["values"][:, 0])


BOTTOM_CASE = """
name = "boyle"
[ship]
length_m = 4.0
breadth_m = 4.0
depth_m = 4.0
[flooding]
ship_motion = "fixed"
sea_level_above_keel_m = 3.0
[[compartments]]
name = "room"
x_min_m = -1.0
x_max_m = 1.0
y_min_m = -1.0
y_max_m = 1.0
floor_above_keel_m = 0.0
ceiling_above_keel_m = 4.0
air_pipe = AIR_PIPE
[[openings]]
name = "hole"
first = "sea"
second = "room"
plane = "horizontal"
shape = "circular"
center_y_m = 0.0
center_z_above_keel_m = 0.0
diameter_m = 0.4
[run]
duration_s = 150.0
time_step_s = 0.05
record_every = 10
"""


@pytest.mark.parametrize("air_pipe", [True, False])
def test_bottom_opening_floods_to_the_sea_or_to_the_boyle_level(air_pipe):
    case = parse_case(BOTTOM_CASE.replace("AIR_PIPE", "true" if air_pipe else "false"))
    history = run_scenario(case).history
    level = history.fluid_volume[-1] / 4.0                 # depth above the floor (at the keel)
    sea, ceiling, p_atm = 3.0, 4.0, case.flooding.atmospheric_pressure_pa
    if air_pipe:
        expected = sea
    else:
        # Air height a = ceiling - level: p_atm (H0 / a - 1) = rho g (sea - level), i.e.
        # rho g a^2 + (rho g (sea - ceiling) + p_atm) a - p_atm H0 = 0.
        rg, h0 = RHO * G, ceiling
        b = rg * (sea - ceiling) + p_atm
        a = (-b + math.sqrt(b * b + 4 * rg * p_atm * h0)) / (2 * rg)
        expected = ceiling - a
    # atol 1e-4 m: a fixed step leaves the square-root law within about
    # (Cd a_o sqrt(2 g) dt / A)^2 = 2e-5 m of its root
    assert level == pytest.approx(expected, abs=1e-4)


def added_weight_heel(case, volumes, roll_guess):
    """Equilibrium heel (rad) of the intact hull carrying the ship and the given flood water as
    added weight: buoyancy of the whole displacement, moment balance about the keel, water
    surfaces horizontal (exact polygon hydrostatics, shoelace clipping of the hull's section
    and of each compartment's)."""
    s = case.ship
    hull = PrismaticHull.box(s.length_m, s.breadth_m, s.depth_m)
    total = s.mass_kg + RHO * float(np.sum(volumes))
    rooms = []
    for c, volume in zip(case.compartments, volumes):
        section = np.array([(c.y_min_m, c.floor_above_keel_m), (c.y_max_m, c.floor_above_keel_m),
                            (c.y_max_m, c.ceiling_above_keel_m),
                            (c.y_min_m, c.ceiling_above_keel_m)])
        length = c.x_max_m - c.x_min_m
        # a permeable room: its water stands where volume / permeability of the empty room would
        rooms.append((PrismaticHull(length, section), volume / (length * c.permeability),
                      RHO * volume))

    def moment(phi):
        # earth Y of the weights minus that of the buoyancy, keel origin
        y_ship = -s.vcg_m * math.sin(phi)
        y_water = sum(m * room.submerged_centroid(phi, area)[0] for room, area, m in rooms)
        y_buoyancy = hull.submerged_centroid(phi, total / (RHO * s.length_m))[0]
        return s.mass_kg * y_ship + y_water - total * y_buoyancy

    return brentq(moment, roll_guess - 0.1, roll_guess + 0.1, xtol=1e-13)


@pytest.fixture(scope="module")
def box_flooding(tmp_path_factory):
    case = with_overrides(load_case("box-flooding"), run__duration_s=150.0)
    output = tmp_path_factory.mktemp("box") / "box.h5"
    result = run_scenario(case, output)
    return case, result, read_archive(output)


def test_box_flooding_final_heel_matches_the_added_weight_hydrostatics(box_flooding):
    """The damaged barge after 150 s against the added-weight equilibrium of the same hull with
    its final flood water (``added_weight_heel``, exact polygon hydrostatics): the same model,
    so its only error is that the run is not at rest. The equilibrium must lie within the range
    the roll swept over the last 20 s (4 roll periods; measured a range of 7.8e-7 rad, the
    last roll 3.6e-8 rad = 5.4e-7 of the angle off the equilibrium). The old rel 1 % was
    6.7e-4 rad: a 0.1 % error in the flood water's mass or its centroid's shift with heel
    passes that but not this. The wing's level is the sea's (air pipe) within 1e-4 m
    (measured 6e-6 m) and the store's gauge pressure holds its water below the wing's:
    p = rho g (L_wing - L_store) within rtol 1e-3 (measured 1.6e-5)."""
    case, result, data = box_flooding
    v = data["variables"]
    assert result.history.status == "done"
    roll = v["roll"]["values"]
    volumes = v["compartment_volume"]["values"][-1]
    assert np.ptp(roll[-100:]) < 1e-5                         # settled (rad, last 20 s)
    expected = added_weight_heel(case, volumes, roll[-1])
    assert roll[-100:].min() <= expected <= roll[-100:].max()
    assert math.degrees(roll[-1]) > 2.0                       # starboard damage: + roll
    # the wing (air pipe) is at the sea level at its opening; the store's trapped air holds
    # its water below the wing's by its gauge pressure: p = rho g (L_wing - L_store)
    level = v["compartment_level"]["values"][-1]
    pressure = v["air_pressure"]["values"][-1]
    assert level[0] == pytest.approx(0.0, abs=1e-4)
    assert pressure[0] == 0.0 and pressure[1] > 5e3
    assert pressure[1] == pytest.approx(RHO * G * (level[0] - level[1]), rel=1e-3)


def test_a_permeable_wing_floods_to_the_sea_and_heels_the_ship_by_its_water(box_flooding,
                                                                            tmp_path):
    """box-flooding with the damaged wing 60 % permeable (cargo spread evenly): the wing still
    floods to the sea level at its opening (communicating vessels: abs 1e-4 m, as the empty
    wing), and the final heel is the added-weight heel of its water standing where volume / 0.6
    of the empty wing would (the closed-form reference above with the permeability; rel 1 %,
    as for the empty wing). Its water is 0.5 to 0.7 of the empty wing's (0.6 at the same
    waterline; the lighter ship floats a little higher)."""
    case = load_case("box-flooding")
    text = case.to_toml()
    assert text.index('name = "wing"') < text.index("permeability = 1.0")   # the first space
    text = text.replace("permeability = 1.0", "permeability = 0.6", 1)
    permeable = with_overrides(parse_case(text), run__duration_s=150.0)
    assert permeable.compartments[0].permeability == 0.6
    output = tmp_path / "permeable.h5"
    assert run_scenario(permeable, output).history.status == "done"
    v = read_archive(output)["variables"]
    roll = v["roll"]["values"]
    volumes = v["compartment_volume"]["values"][-1]
    assert np.ptp(roll[-100:]) < 1e-5
    assert v["compartment_level"]["values"][-1][0] == pytest.approx(0.0, abs=1e-4)
    assert roll[-1] == pytest.approx(added_weight_heel(permeable, volumes, roll[-1]), rel=0.01)
    empty_wing = box_flooding[2]["variables"]["compartment_volume"]["values"][-1][0]
    assert 0.5 < volumes[0] / empty_wing < 0.7


def test_the_flooding_plot_gives_each_compartments_water_in_tonnes(tmp_path):
    """The plot's second panel: each compartment's water in tonnes of sea water, its volume
    times 1.025 t/m3 (exact arithmetic on the archived volumes: rtol 1e-15)."""
    path = tmp_path / "box.h5"
    run_scenario(with_overrides(load_case("box-flooding"), run__duration_s=10.0), path)
    volumes = read_archive(path)["variables"]["compartment_volume"]["values"]
    figure = archive_figure(path)
    try:
        lines = figure.axes[1].get_lines()
        assert [line.get_label() for line in lines] == ["wing", "store"]
        for k, line in enumerate(lines):
            np.testing.assert_allclose(line.get_ydata(), volumes[:, k] * 1025.0 * 1e-3,
                                       rtol=1e-15)
        assert figure.axes[1].get_ylabel().startswith("water in the\ncompartment (t")
    finally:
        plt.close(figure)


def test_box_flooding_bookkeeping_in_calm_water(box_flooding):
    """Bookkeeping (by construction, the module docstring): the wing gains the damage's
    passed volume less the door's, the store the door's; it catches a wrong incidence."""
    _, _, data = box_flooding
    check_bookkeeping(data["variables"])


def check_bookkeeping(v):
    # wing <- damage - door, store <- door; atol 1e-11 m3 on ~80 m3 (round-off of ~1e4 sums)
    passed = v["opening_volume"]["values"]
    change = v["compartment_volume"]["values"] - v["compartment_volume"]["values"][0]
    expected = np.column_stack([passed[:, 0] - passed[:, 1], passed[:, 1]])
    np.testing.assert_allclose(change, expected, rtol=0, atol=1e-11)
    np.testing.assert_allclose(v["fluid_volume"]["values"], change.sum(axis=1), rtol=0,
                               atol=1e-11)


def test_box_flooding_bookkeeping_in_waves(tmp_path):
    """Bookkeeping (by construction) in regular waves: as in calm water, the heads now moving
    with the waves and the ship."""
    case = with_overrides(load_case("box-flooding"), run__duration_s=40.0, waves__kind="regular",
                          waves__height_m=1.0, waves__period_s=6.0)
    output = tmp_path / "waves.h5"
    result = run_scenario(case, output)
    v = read_archive(output)["variables"]
    assert result.history.status == "done"
    assert np.ptp(v["roll"]["values"]) > 0.01                # the waves move the ship
    check_bookkeeping(v)


def test_cli_runs_and_plots_a_flooding_case(tmp_path, capsys):
    output = tmp_path / "bucket.h5"
    assert main(["run", "bucket-drain", "-o", str(output)]) == 0
    out = capsys.readouterr().out
    assert "bucket:" in out and "m3" in out
    assert main(["plot", str(output)]) == 0
    assert (tmp_path / "bucket.png").stat().st_size > 10_000
    assert main(["decay", "bucket-drain", "-o", str(tmp_path / "d.h5")]) == 2


BOX = load_case("box-flooding").to_toml()


@pytest.mark.parametrize("name", ["bucket-drain", "box-flooding"])
def test_flooding_cases_round_trip(name):
    case = load_case(name)
    text = case.to_toml()
    assert "[[compartments]]" in text and "[[openings]]" in text
    # (unset sizes are nan, which never compares equal: compare the resolved text)
    again = parse_case(text)
    assert again.to_toml() == text
    assert [o.name for o in again.openings] == [o.name for o in case.openings]


@pytest.mark.parametrize("change, field", [
    (("center_y_m = -6.0", "center_y_m = -5.0"), "openings[0].center_y_m = -5 m: outside the "
                                                "boundary of compartment 'wing'"),
    (("center_z_above_keel_m = 1.0", "center_z_above_keel_m = 4.3"),
     "openings[0].center_z_above_keel_m = 4.3 m"),
    (("discharge_coefficient = 0.68", "discharge_coefficient = 2.0"),
     "openings[0].discharge_coefficient = 2"),
    (("discharge_coefficient = 0.68", "discharge_coefficient = 0.0"),
     "openings[0].discharge_coefficient = 0"),
    (("discharge_coefficient = 0.68", 'discharge_preset = "sideways"'),
     "openings[0].discharge_preset = 'sideways': must be one of inflow-only"),
    (("discharge_coefficient = 0.68",
      'discharge_coefficient = 0.68\ndischarge_preset = "both-sides"'),
     "give either discharge_preset or discharge_coefficient"),
    (("width_m = 0.8", "width_m = -0.8"), "openings[0].width_m = -0.8 m: must be > 0"),
    (('second = "store"', 'second = "hold"'), "openings[1].second = 'hold': no such compartment"),
    (('first = "wing"', 'first = "engine"'), "openings[1].first = 'engine': no such compartment"),
    (("air_pipe = true", "air_pipe = 1"), "compartments[0].air_pipe = 1: must be true or false"),
    (("air_pipe = true", "air_pipe = true\nvent_m = 1.0"), "compartments[0].vent_m: unknown key"),
    (('shape = "trapezoidal"', 'shape = "oval"'), "openings[0].shape = 'oval'"),
    (("permeability = 1.0", "permeability = 0.0"),
     "compartments[0].permeability = 0: must lie in (0, 1]"),
    (("ceiling_above_keel_m = 4.5", "ceiling_above_keel_m = 6.0"),
     "compartments[0].ceiling_above_keel_m = 6 m"),
])
def test_bad_flooding_input_is_one_line_and_exit_code_2(change, field, tmp_path, capsys):
    old, new = change
    assert old in BOX
    path = tmp_path / "bad.toml"
    path.write_text(BOX.replace(old, new, 1))
    assert main(["run", str(path), "-o", str(tmp_path / "out.h5")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and field in lines[0], lines


@pytest.mark.parametrize("preset, value", [("inflow-only", 1.4), ("both-sides", 0.8),
                                           ("away-from-waves", 1.0), ("bucket-type-1", 0.694)])
def test_discharge_presets_resolve_to_their_coefficient(preset, value):
    """A named discharge coefficient (Vassalos & Letizia's K for side-shell damage, the seed's
    bucket opening) becomes the number in the resolved case, which round-trips."""
    case = parse_case(BOX.replace("discharge_coefficient = 0.68",
                                  f'discharge_preset = "{preset}"', 1))
    assert case.openings[0].discharge_coefficient == value
    assert parse_case(case.to_toml()).openings[0].discharge_coefficient == value


def fore_flooding_case(duration):
    """box-flooding's barge with one full-breadth compartment forward (x from 10 to 18 m,
    floor 0.5 m, air pipe) flooded through the side damage: it settles bow down, upright."""
    raw = tomllib.loads(BOX)
    raw["compartments"] = [dict(raw["compartments"][0], name="fore", x_min_m=10.0,
                                x_max_m=18.0, y_min_m=-6.0, y_max_m=6.0)]
    raw["openings"] = [dict(raw["openings"][0], second="fore", center_x_m=14.0)]
    raw["run"]["duration_s"] = duration
    return parse_case(toml_of(raw))


def free_trim_of_the_box(case, volume):
    """Reference: the exact free-trim equilibrium of the wall-sided box (no bilge) carrying
    ``volume`` m3 in its forward compartment, upright. The hull displaces L B T under the
    trimmed waterline (mean draft T at mid-length, T = total mass / (rho L B)); its centre of
    buoyancy is at x_B = L^2 tan(t) / (12 T), z_B = (T^2 + L^2 tan^2(t) / 12) / (2 T) (ship
    axes, keel origin); the water's centroid comes from the exact box hydrostatics under the
    trim (ship.boxes); the trim t puts the total G and B on one vertical:
    X_G = X_B with X = x cos(t) + z sin(t)."""
    from ship.boxes import box_level, box_water
    s, c = case.ship, case.compartments[0]
    mass_water = RHO * volume
    total = s.mass_kg + mass_water
    draft = total / (RHO * s.length_m * s.breadth_m)
    box = (c.x_min_m, c.x_max_m, c.y_min_m, c.y_max_m, c.floor_above_keel_m,
           c.ceiling_above_keel_m)

    def imbalance(t):
        _, (x_w, _, z_w) = box_water(*box, box_level(volume, *box, 0.0, t), 0.0, t)
        x_g = mass_water * x_w / total
        z_g = (s.mass_kg * s.vcg_m + mass_water * z_w) / total
        x_b = s.length_m ** 2 * math.tan(t) / (12.0 * draft)
        z_b = (draft ** 2 + s.length_m ** 2 * math.tan(t) ** 2 / 12.0) / (2.0 * draft)
        return (x_g - x_b) * math.cos(t) + (z_g - z_b) * math.sin(t)

    return brentq(imbalance, -0.2, 0.2, xtol=1e-14)


def test_flooding_forward_trims_the_ship_to_its_free_trim_equilibrium(tmp_path):
    """The quasi-static trim (Delta g GM_L at the intact loaded draft, linear in the moment)
    against the exact free-trim equilibrium of the same box with the final flood water: within
    2 % of the angle (the linearisation and GM_L taken at the intact draft: the flooded mean
    draft is 30 % deeper; measured 3.7515 deg against 3.7329 deg, 0.5 %). Upright (a full-breadth compartment): |heel| < 1e-4
    deg. The compartment's level meets the sea at the opening (air pipe), the head that the
    trim changes: within 1 mm."""
    case = fore_flooding_case(200.0)
    output = tmp_path / "fore.h5"
    assert run_scenario(case, output).history.status == "done"
    v = read_archive(output)["variables"]
    trim, volume = v["trim"]["values"], v["compartment_volume"]["values"][:, 0]
    assert v["trim"]["units"] == "rad"
    assert np.ptp(trim[-50:]) < 1e-6 * abs(trim[-1])          # settled
    expected = free_trim_of_the_box(case, volume[-1])
    assert math.degrees(expected) > 1.0                     # bow down by more than a degree
    assert trim[-1] == pytest.approx(expected, rel=0.02)
    assert abs(math.degrees(v["roll"]["values"][-1])) < 1e-4
    # the compartment's plane (earth height above calm water) at the sea's level
    assert v["compartment_level"]["values"][-1, 0] == pytest.approx(0.0, abs=1e-3)
    # bookkeeping (by construction): the volume change is the damage's passed volume
    np.testing.assert_allclose(volume - volume[0], v["opening_volume"]["values"][:, 0],
                               rtol=0, atol=1e-11)


def test_a_swe2d_forward_compartment_trims_the_ship_as_the_quasi_static_one(tmp_path):
    """The same forward flooding with the compartment as a swe2d deck (12 x 24 cells): its
    water runs forward under the trim (a steady pitch in its forcing) and the trim from its
    depth field's centroid meets the exact free-trim equilibrium within 1 % of the angle after
    200 s (measured 3.7405 deg against 3.7256 deg, 0.4 %, still settling by 0.01 deg over the
    last 10 s as the deck water's sloshing dies out)."""
    raw = tomllib.loads(fore_flooding_case(200.0).to_toml())
    raw["compartments"][0].update(model="swe2d", cells=24, cells_x=12)
    case = parse_case(toml_of(raw))
    output = tmp_path / "fore2.h5"
    assert run_scenario(case, output).history.status == "done"
    v = read_archive(output)["variables"]
    volume = v["compartment_volume"]["values"][:, 0]
    expected = free_trim_of_the_box(case, volume[-1])
    assert v["trim"]["values"][-1] == pytest.approx(expected, rel=0.01)
    # bookkeeping (by construction): the volume change is the damage's passed volume
    np.testing.assert_allclose(volume - volume[0], v["opening_volume"]["values"][:, 0],
                               rtol=0, atol=1e-11)
