"""Shallow-water (swe1d) compartments in the flooding graph: the solver's volume with its volume
correction off in waves, the trust of a run with trapped air, the same equilibrium as the
quasi-static model, no oscillation through a large opening, bad input.

References: volume conservation of the conservative scheme itself - with the solver's volume
correction switched off, its own volume (sum of depth x cell width x length) must equal the
graph's (start + what its sources passed) plus what its dry-depth clipping added, to round-off;
with the correction on, ``coupling.dynamics.trust``'s limit on what it may hand back beyond the
clipping; the quasi-static model of the same compartment, whose equilibrium the flooding
graph's tests already hold against the added-weight hydrostatics (its level is the outside
level); for the fixed rig, the calm sea level itself. The graph's bookkeeping (every
compartment's volume change is the sum of its openings' passed volumes) holds by construction
(docs/flooding.md) and checks topology and hand-over only; with the correction on, the solver's
volume equals the graph's by construction too (the correction restores start + passed every
step), which is why it is checked here with the correction off.
"""
import math
import tomllib

import numpy as np
import pytest

from coupling.results.archive import read_archive
from coupling.case import CaseError, load_case, parse_case
from coupling.app.cli import main
from coupling.dynamics.trust import CONSERVATIVE_VOLUME_LIMIT
from coupling.flooding.compartments import DeckCompartment, SweCompartment
from coupling.run.scenario import run_scenario


def toml_of(raw):
    """TOML text of a raw case dict (tables, arrays of tables, scalars)."""
    from coupling.case.schema import _toml_value
    lines = [f"{k} = {_toml_value(v)}" for k, v in raw.items() if not isinstance(v, (dict, list))]
    for key, value in raw.items():
        if isinstance(value, dict):
            lines += [f"[{key}]"] + [f"{a} = {_toml_value(b)}" for a, b in value.items()]
        elif isinstance(value, list):
            for item in value:
                lines += [f"[[{key}]]"] + [f"{a} = {_toml_value(b)}" for a, b in item.items()]
    return "\n".join(lines) + "\n"


def raw_case(name):
    return tomllib.loads(load_case(name).to_toml())


def wing_case(model, duration, cells=32):
    """box-flooding's wing alone (air pipe), flooded through the side damage in calm water."""
    raw = raw_case("box-flooding")
    raw["compartments"] = [dict(raw["compartments"][0], model=model, cells=cells)]
    raw["openings"] = [raw["openings"][0]]
    raw["run"]["duration_s"] = duration
    return parse_case(toml_of(raw))


def solver_volumes(v, length):
    """Volume of the swe1d compartment from its surface snapshots (m3) and the bookkept volume
    at the same instants."""
    t, ts = v["time"]["values"], v["time_snapshot"]["values"]
    y = v["cell"]["values"]
    rows = [int(np.argmin(np.abs(t - s))) for s in ts]
    assert np.array_equal(t[rows], ts)
    return v["compartment_surface"]["values"].sum(axis=1) * (y[1] - y[0]) * length, rows


class _Built(list):
    """A list with a ``correction`` flag (``shallow_waters``)."""
    correction = True


@pytest.fixture
def shallow_waters(monkeypatch):
    """The shallow-water compartments' water (``SweWater`` / ``DeckWater``) of the runs that
    follow, in the order they are built; ``shallow_waters.correction = False`` builds them
    with the solver's volume correction off."""
    built = _Built()

    def recording(original):
        def new_water(self):
            water = original(self)
            water.solver.volume_correction = built.correction
            built.append(water)
            return water
        return new_water

    for cls in (SweCompartment, DeckCompartment):
        monkeypatch.setattr(cls, "_new_water", recording(cls.__dict__["_new_water"]))
    return built


def test_swe1d_compartment_in_waves_keeps_its_volume_with_the_correction_off(tmp_path,
                                                                            shallow_waters):
    """deck-flooding, 40 s: regular beam waves, water pouring in and out of the tween deck
    (swe1d, conservative scheme), the solver's volume correction off. Reference: the
    finite-volume scheme conserves volume by its fluxes (they telescope over the cells) and its
    cell sources add what they report as passed, so the solver's own water must equal the
    graph's (start + the opening's passed volume) plus what the dry-depth clipping added, to
    round-off: atol 1e-12 m3 on 4 m3 (the worst case, linear growth of eps x 4 m3 over 1365
    solver steps, is 1.2e-12 m3; measured 2.9e-16 m3, against a clipping of -1.74e-7 m3). A
    solver step that changes the volume other than by what its sources report as passed -
    face fluxes that do not telescope, a wall that leaks, a source that adds other than it
    reports - breaks it by the size of the error, which the correction on restores every
    step and so hides. The correction really was off: it handed back exactly 0. (A flow of
    the wrong size passes it: the flows are held against the orifice law in
    tests/test_flooding_flows.py.)

    Bookkeeping (by construction, the module docstring): the volume change is the opening's
    passed volume, ``fluid_volume`` the volume; atol 1e-12 m3 (round-off of sums of O(1) m3
    increments; measured 0)."""
    shallow_waters.correction = False
    raw = raw_case("deck-flooding")
    raw["run"]["duration_s"] = 40.0
    out = tmp_path / "deck.h5"
    result = run_scenario(parse_case(toml_of(raw)), out)
    assert result.history.status == "done"
    water = shallow_waters[-1]                  # the run's tween deck (built last)
    assert water.solver.volume_correction is False and water.volume_handed_back() == 0.0
    v = read_archive(out)["variables"]
    volume = v["compartment_volume"]["values"][:, 0]
    passed = v["opening_volume"]["values"][:, 0]
    flow = v["opening_flow"]["values"][:, 0]
    assert volume[-1] > 1.0 and flow.min() < 0.0 < flow.max()      # in and out
    assert water.volume() == pytest.approx(volume[-1] + water.volume_clipped(), rel=0,
                                           abs=1e-12)
    # bookkeeping
    np.testing.assert_allclose(volume - volume[0], passed, rtol=0, atol=1e-12)
    np.testing.assert_allclose(v["fluid_volume"]["values"], volume, rtol=0, atol=1e-12)


def test_swe1d_behind_a_quasi_static_compartment_with_trapped_air_trust_and_bookkeeping(
        tmp_path):
    """box-flooding with its store (no air pipe) as swe1d, in regular waves: sea -> wing
    (quasi-static) -> door -> store (swe1d, its air trapped once the door is covered), 60 s,
    as built (the volume correction on).

    Trust (reference: ``coupling.dynamics.trust``): the conservative store's correction may
    hand back only what its dry-depth clipping took; beyond that, within
    ``CONSERVATIVE_VOLUME_LIMIT`` = 1e-10 of the largest volume it held (measured 7.6e-15:
    1.9e-13 m3, rounding, of 24.6 m3, no clipping at all), and the run's status flags nothing.
    A door that hands the store more or less than the wing gave would need the correction to
    make up m3 and fail by orders.

    Bookkeeping (by construction): wing = damage - door, store = door, total = the sea's
    inflow, and the store's surface snapshots (the archive's) sum to its graph volume; atol
    1e-11 m3 (round-off of O(10) m3 sums; measured 2e-13 m3). Boyle over the swe1d
    compartment: its trapped air is compressed (above 1 kPa gauge)."""
    raw = raw_case("box-flooding")
    raw["compartments"][1].update(model="swe1d", cells=32)
    raw["waves"] = dict(kind="regular", height_m=1.0, period_s=6.0)
    raw["run"].update(duration_s=60.0, snapshot_every_s=1.0)
    out = tmp_path / "box.h5"
    result = run_scenario(parse_case(toml_of(raw)), out)
    assert result.history.status == "done"
    store = next(b for b in result.trust.bodies if b.name == "compartment store")
    assert (store.model, store.scheme) == ("swe1d", "conservative") and store.volume > 10.0
    assert store.beyond_clipping <= CONSERVATIVE_VOLUME_LIMIT
    assert result.trust.reasons() == [] and result.status == "done"
    v = read_archive(out)["variables"]
    volume = v["compartment_volume"]["values"]
    damage, door = v["opening_volume"]["values"].T
    assert door[-1] > 1.0
    np.testing.assert_allclose(volume[:, 0] - volume[0, 0], damage - door, rtol=0, atol=1e-11)
    np.testing.assert_allclose(volume[:, 1] - volume[0, 1], door, rtol=0, atol=1e-11)
    np.testing.assert_allclose(volume.sum(axis=1) - volume[0].sum(), damage, rtol=0, atol=1e-11)
    solver, rows = solver_volumes(v, length=10.0)
    np.testing.assert_allclose(solver, volume[rows, 1], rtol=0, atol=1e-11)
    assert v["air_pressure"]["values"][-1, 1] > 1000.0


@pytest.fixture(scope="module")
def wing_equilibria(tmp_path_factory):
    folder = tmp_path_factory.mktemp("wing")
    out = {}
    for model in ("quasi-static", "swe1d"):
        path = folder / f"{model}.h5"
        run_scenario(wing_case(model, 200.0), path)
        out[model] = read_archive(path)["variables"]
    return out


def test_swe1d_and_quasi_static_wing_reach_the_same_equilibrium(wing_equilibria):
    qs, swe = wing_equilibria["quasi-static"], wing_equilibria["swe1d"]
    t = swe["time"]["values"]
    late = t >= 150.0
    # The outside level is 0 (the compartment's level is archived above calm water; the ship's
    # heave is in it). The quasi-static wing meets it to 1e-4 m (measured 2e-6 m);
    # the swe1d wing's mean level over the last 50 s stays within 3 mm of it (measured 0.7 mm:
    # the explicit held flow's chatter about equal heads, bounded through swe_substeps
    # plus the wall cell's departure from the mean while the water sloshes).
    assert abs(qs["compartment_level"]["values"][-1, 0]) < 1e-4
    assert np.max(np.abs(swe["compartment_level"]["values"][late, 0])) < 3e-3
    # The same heel within 0.5 % of the angle (about 0.017 deg; measured 0.0046 deg) and
    # the same volume within 0.2 % (measured 0.05 %).
    heel_qs = math.degrees(qs["roll"]["values"][-1])
    heel_swe = np.degrees(swe["roll"]["values"][late])
    assert heel_qs > 3.0
    assert np.max(np.abs(heel_swe - heel_qs)) < 5e-3 * heel_qs
    np.testing.assert_allclose(swe["compartment_volume"]["values"][late, 0],
                               qs["compartment_volume"]["values"][-1, 0], rtol=2e-3)


def test_swe1d_compartment_fills_through_a_large_opening_without_oscillating(tmp_path):
    # A fixed rig: a 10 x 3 m swe1d compartment, floor 1 m below the sea, a 2 m x 1 m opening
    # at its floor, a coarse 0.2 s step: swe_substeps bounds the held flow's step to
    # h_max = sqrt(1e-5 m) A / (Cd a sqrt(2 g)) = 0.016 s (13 sub-steps). The level must not
    # overshoot the sea by more than 3 mm (measured 2.2 mm, at 11 s) and stay within 1.5 mm of
    # it after 30 s (measured 0.75 mm: the sloshing the inflow bore leaves pumps a little
    # through the opening). With the looser 1e-3 m target (2 sub-steps) it overshot by 15 mm
    # and kept chattering: the wall cell answers the held flow faster than the plan area does.
    text = """
name = "swe-rig"
[ship]
length_m = 20.0
breadth_m = 6.0
depth_m = 4.0
[flooding]
ship_motion = "fixed"
sea_level_above_keel_m = 1.5
[[compartments]]
name = "space"
x_min_m = -5.0
x_max_m = 5.0
y_min_m = -3.0
y_max_m = 0.0
floor_above_keel_m = 0.5
ceiling_above_keel_m = 3.0
air_pipe = true
model = "swe1d"
cells = 32
[[openings]]
name = "hole"
first = "sea"
second = "space"
plane = "side"
center_y_m = -3.0
center_z_above_keel_m = 1.0
width_m = 2.0
height_m = 1.0
[run]
duration_s = 60.0
time_step_s = 0.2
record_every = 1
"""
    path = tmp_path / "rig.toml"
    path.write_text(text)
    out = tmp_path / "rig.h5"
    assert run_scenario(load_case(str(path)), out).history.status == "done"
    v = read_archive(out)["variables"]
    t = v["time"]["values"]
    level = v["compartment_level"]["values"][:, 0]      # above the calm sea
    assert level[0] == pytest.approx(-1.0)
    assert np.max(level) < 3e-3
    assert np.max(np.abs(level[t >= 30.0])) < 1.5e-3


def write_case(tmp_path, change):
    raw = raw_case("deck-flooding")
    change(raw)
    path = tmp_path / "bad.toml"
    path.write_text(toml_of(raw))
    return path


@pytest.mark.parametrize("change, message", [
    (lambda r: r["compartments"][0].update(model="swe3d"),
     "compartments[0].model = 'swe3d': must be one of quasi-static, swe1d, swe2d"),
    (lambda r: r["compartments"][0].update(cells=1),
     "compartments[0].cells = 1: must be an integer in 2..100000"),
    (lambda r: r["compartments"][0].update(cells=12.5),
     "compartments[0].cells"),
    (lambda r: r["compartments"][0].update(model="swe2d", cells=1000, cells_x=1001),
     "compartments[0].cells_x = 1001: cells_x * cells = 1001000 must be at most 1000000"),
])
def test_bad_swe1d_input_is_one_line_and_exit_code_2(tmp_path, capsys, change, message):
    path = write_case(tmp_path, change)
    with pytest.raises(CaseError):
        load_case(str(path))
    assert main(["run", str(path), "-o", str(tmp_path / "x.h5")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
    assert not (tmp_path / "x.h5").exists()
