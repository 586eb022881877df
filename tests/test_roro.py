"""The damaged Ro-Ro (built-in cases roro-s1/s2/s3: the vassalos-roro hull, a swe2d vehicle deck
over a quasi-static lower hold, the SOLAS side damage opening at 20 s, JONSWAP beam seas):
mass balance over a damaged run in waves, the flooded equilibrium in calm water, determinism.

References: the flooding graph's exact conservation (docs/flooding.md: volumes and passed
volumes integrated on the same weights, the held openings' other side receiving exactly what
the solver passed); the hull's own exact hydrostatics (``ship.offsets.StationHull``) with the
flood water as an added weight whose centroid moves with heel (the hold cut to the shell,
``ship.spaces.box_in_hull``, clipped by the earth-horizontal plane and its level found here by
brentq), assembled here, not by the coupled loop; bit-identical archives for the same seed (as tests/test_cli.py).
"""
import math
from dataclasses import asdict

import h5py
import numpy as np
import pytest
from scipy.optimize import brentq

from coupling.case import SEA_NAME, load_case, parse_case, with_overrides
from coupling.run.scenario import run_scenario
from ship.spaces import box_in_hull
from coupling.results.archive import read_archive
from ship import builtin_hull

RHO = 1025.0
DAMAGE_TIME = 20.0                 # s, opens_at_s of every opening of the built-in cases


def incidence_of(case, names):
    """S[k, j] = +1 if opening j leads into compartment k (its ``second``), -1 if out of it
    (its ``first``), from the case's names (the sea is no compartment)."""
    matrix = np.zeros((len(names), len(case.openings)))
    for j, opening in enumerate(case.openings):
        if opening.first != SEA_NAME:
            matrix[names.index(opening.first), j] -= 1.0
        matrix[names.index(opening.second), j] += 1.0
    return matrix


def test_roro_s3_balances_mass_over_a_damaged_run_in_waves(tmp_path):
    """roro-s3 (deck damage, hold damage, deck-to-hold notch) in its JONSWAP sea (Hs 2.45 m)
    with waves.seed = 5, 70 s (damage at 20 s), single-period radiation (the balance does not
    depend on the radiation model; the memory table costs a minute). In this realisation of the
    moored ship in its ramped sea the vehicle deck takes in the most of the seeds tried (about
    1,000 m3 by the end, about 260 m3 through the notch); seeds 0-4 and 7-10 bring under
    180 m3 onto the deck in the 70 s, seed 6 capsizes at 60 s. Asserted: every opening has
    carried more than 1 m3.

    Reference: exact conservation of the graph's integration (docs/flooding.md). From the
    archive: every compartment's volume change equals the signed sum of its openings' passed
    volumes (incidence from the case's first / second names), and the sum over compartments
    equals the net inflow through the sea openings, and ``fluid_volume``. atol 4e-9 m3 =
    1e-12 of the volumes involved (about 4000 m3): the worst case, linear growth of the
    rounding of about 3000 sub-step sums each of eps x 4000 m3 (9e-13 m3), is 3e-9 m3
    (measured 5e-12 m3); a lost cell source or a one-sided hand-over would show in m3. The
    swe2d solver's own volume - its depth snapshots summed over the cells - equals the deck's
    graph volume to the same atol (measured 6e-12 m3). Nothing passes before the damage
    opens."""
    case = with_overrides(load_case("roro-s3"), run__duration_s=70.0, waves__seed=5,
                          ship__radiation="single-period")
    assert [o.opens_at_s for o in case.openings] == [DAMAGE_TIME] * 3
    output = tmp_path / "s3.h5"
    status = run_scenario(case, output).history.status
    assert status == "done" or status.startswith("capsized"), status
    v = read_archive(output)["variables"]
    names = [str(n) for n in v["compartment"]["values"]]
    assert names == [c.name for c in case.compartments]
    assert [str(n) for n in v["opening"]["values"]] == [o.name for o in case.openings]
    time = v["time"]["values"]
    volume = v["compartment_volume"]["values"]
    passed = v["opening_volume"]["values"]
    assert time[-1] > DAMAGE_TIME + 20.0                      # 20 s and more of flooding
    assert np.all(passed[time < DAMAGE_TIME - 1e-9] == 0.0)
    assert np.all(volume[time < DAMAGE_TIME - 1e-9] == 0.0)
    # water really came in everywhere: the deck damage, the hold damage and the notch
    carried = np.max(np.abs(passed), axis=0)
    assert np.all(carried > 1.0), dict(zip(v["opening"]["values"], carried))
    assert volume[:, names.index("vehicle deck")].max() > 1.0

    atol = 1e-12 * max(np.abs(volume).max(), np.abs(passed).max())
    change = volume - volume[0]
    np.testing.assert_allclose(change, passed @ incidence_of(case, names).T, rtol=0, atol=atol)
    sea = [j for j, o in enumerate(case.openings) if o.first == SEA_NAME]
    np.testing.assert_allclose(change.sum(axis=1), passed[:, sea].sum(axis=1), rtol=0,
                               atol=atol)
    np.testing.assert_allclose(v["fluid_volume"]["values"], volume.sum(axis=1), rtol=0,
                               atol=atol)

    # the deck solver's own water (depth snapshots, ship-axes grid) against the graph's
    depth = v["compartment_depth"]["values"]
    x, y = v["x"]["values"], v["y"]["values"]
    deck = case.compartments[names.index("vehicle deck")]
    assert depth.shape[1:] == (deck.cells_x, deck.cells)
    cell = (x[1] - x[0]) * (y[1] - y[0])
    assert cell == pytest.approx((deck.x_max_m - deck.x_min_m) * (deck.y_max_m - deck.y_min_m)
                                 / (deck.cells_x * deck.cells), rel=1e-12)
    rows = np.searchsorted(time, v["time_snapshot"]["values"])
    np.testing.assert_array_equal(time[rows], v["time_snapshot"]["values"])
    held = depth.sum(axis=(1, 2)) * cell
    assert held.max() > 1.0
    np.testing.assert_allclose(held, volume[rows, names.index("vehicle deck")], rtol=0,
                               atol=atol)


# The Ro-Ro's lower hold restricted to its starboard half (y from -11.35 m to the centre line),
# opened to the sea by roro-s2's damage below the bulkhead deck; no vehicle deck (no swe2d, so
# the run is fast). KG 7.0 m (intact GM 4.62 m) instead of 9.86 m: with KG 9.86 m the flooded
# ship heels to 30 deg (the capsize criterion), here it settles near 15 deg. Roll period by the
# IMO weather criterion's estimate at that GM, T = 2 C B / sqrt(GM), C = 0.4116: 8.69 s.
# Bertin's N = 0.1 per degree (5 x the built-in cases') so the roll settles within the run.
# Four flooding sub-steps per coupling step: the fixed-step square-root law then chatters
# about equal heads by less than (Cd a sqrt(2 g) h / A)^2 = 0.15 mm (h = 0.025 s). The hull is
# wall-sided (no flare): there the coupled model's trim stiffness, the upright waterplane's at
# the mean draft, is the heeled one's too; with roro-s2's flare (0.3) the heeled waterplane's
# longitudinal inertia differs and the run's trim is 3.2 % off the free trim (measured).
HOLD_CASE = """
name = "roro-half-hold-calm"
description = "the vassalos-roro hull, its lower hold's starboard half flooded in calm water"
[ship]
hull = "vassalos-roro"
mass_kg = 8.807e6
vcg_m = 7.0
roll_period_s = 8.69
coefficient_period_s = 8.69
viscous_decrement_per_deg = 0.1
radiation = "single-period"
[flooding]
ship_motion = "free"
substeps = 4
[[compartments]]
name = "lower hold"
x_min_m = -19.0
x_max_m = 8.7
y_min_m = -11.35
y_max_m = 0.0
floor_above_keel_m = 1.2
ceiling_above_keel_m = 8.036
air_pipe = true
[[openings]]
name = "damage, lower hold"
first = "sea"
second = "lower hold"
plane = "side"
shape = "trapezoidal"
center_x_m = 0.0
center_y_m = -11.35
center_z_above_keel_m = 4.6180
width_m = 4.412
height_m = 6.836
side_angle_deg = 15.0
discharge_preset = "both-sides"
opens_at_s = 20.0
[fluid]
model = "quasi-static"
[run]
duration_s = 300.0
time_step_s = 0.1
record_every = 5
[waves]
kind = "none"
"""


def hold_room(hull, c):
    """The compartment as the part of its box inside the hull, in keel axes (heights above the
    keel, x from amidships): ship.spaces, the exact polygon clip."""
    return box_in_hull(hull, c.x_min_m, c.x_max_m, c.y_min_m, c.y_max_m, c.floor_above_keel_m,
                       c.ceiling_above_keel_m)


def room_water(room, volume, heel, trim):
    """(level, (x, y, z) ship-axes centroid) of ``volume`` m3 in ``room`` at heel and trim: the
    plane found by brentq on the room's exact submerged volume."""
    low, high = room.level_range(heel, trim)
    level = brentq(lambda lv: room.submerged(lv, heel, trim)[0] - volume, low, high,
                   xtol=1e-13)
    return level, room.submerged(level, heel, trim)[1]


def added_weight_equilibrium(hull, mass, kg, room, volume, water_trim):
    """Heel (rad) and floating position of the hull at even keel (the coupled ship has no
    pitch) carrying its own ``mass`` at (0, 0, ``kg``) and ``volume`` m3 of water in ``room``,
    the water's surface horizontal at ``water_trim``: buoyancy of the whole displacement at
    the heel (free sinkage), earth-transverse moment balance about the keel point."""
    total = mass + RHO * volume

    def moment(phi):
        position = hull.floating_position(total, kg, heel=phi, trim=0.0, rho=RHO)
        _, (x, y, z) = room_water(room, volume, phi, water_trim)
        water_y = y * math.cos(phi) - z * math.sin(phi)
        return (mass * (-kg * math.sin(phi)) + RHO * volume * water_y
                - total * position.buoyancy_earth_y)

    phi = brentq(moment, math.radians(1.0), math.radians(29.0), xtol=1e-13)
    return phi, hull.floating_position(total, kg, heel=phi, trim=0.0, rho=RHO)


def free_trim_equilibrium(hull, mass, kg, room, volume):
    """(heel, trim) rad of the hull floating freely (sinkage, heel and trim: ``equilibrium``'s
    free trim) with its own mass at (0, 0, kg) - the hull is fore-aft symmetric, LCB 0 - and
    the water's centroid in the room under that heel and trim, found by iterating on the
    trim."""
    total = mass + RHO * volume
    trim = 0.0
    for _ in range(30):
        def position_at(phi):
            _, (x, y, z) = room_water(room, volume, phi, trim)
            return hull.floating_position(total, (mass * kg + RHO * volume * z) / total,
                                          lcg=RHO * volume * x / total, heel=phi, rho=RHO,
                                          tcg=RHO * volume * y / total)

        phi = brentq(lambda p: position_at(p).gz, math.radians(1.0), math.radians(29.0),
                     xtol=1e-13)
        previous, trim = trim, position_at(phi).trim
        if abs(trim - previous) < 1e-13:
            break
    return phi, trim


def _given(item):
    """A case item's fields without the unset (nan) ones, which never compare equal."""
    return {key: value for key, value in asdict(item).items()
            if not (isinstance(value, float) and math.isnan(value))}


@pytest.mark.slow
def test_half_hold_flooded_in_calm_water_settles_at_its_hydrostatic_equilibrium(tmp_path):
    """Calm water, the starboard half of the lower hold opened to the sea at 20 s (HOLD_CASE):
    the ship floods, heels to starboard and settles within 300 s (the roll over the last 30 s
    within 0.05 deg; measured 0.011 deg of a slow 70 s oscillation).

    References, from the final flood volume of the run (1984.4 m3) alone:
    (1) the added-weight equilibrium of the same hull, as the coupled ship floats it - even
        keel (no pitch), exact station hydrostatics at the heel, free sinkage -, the ship's own
        mass and KG plus the water in the hold cut to the shell, its centroid moving with heel,
        its surface at the quasi-static trim of the run (the trim moves the transverse centroid
        at second order only). Heel within 1 % of the angle (the issue's criterion; measured
        14.4915 deg against 14.4923 deg, 5.7e-5). Sinkage (heave of G, earth) within 1 mm: the
        residual slow oscillation and the level's chatter, 0.1 % of the 0.932 m sinkage
        (measured 2.5e-5 m).
    (2) the exact free-floating equilibrium - the hull trimming freely as well, the water's
        centroid at that heel and trim -, which the coupled model approximates by its
        quasi-static trim (Delta g GM_L at the mean draft) and an even-keel hull: heel within
        1 % (measured 14.4965 deg, 3.4e-4) and the run's trim within 1 % of the free trim
        (measured -0.0053975 rad against -0.0053958 rad, by the stern: the hold lies aft).
    (3) lost-buoyancy consistency: the hold's level equals the sea level at the opening (calm:
        the calm waterline, 0) within 0.5 mm (the chatter bound 0.15 mm; measured 0.04 mm), so
        the hold below the reference's sea plane, at the run's trim, holds the run's volume
        within rtol 5e-4 (1 mm of level over the 307 m2 hold is 1.5e-4 of it; measured
        6.4e-6)."""
    case = parse_case(HOLD_CASE)
    s2 = load_case("roro-s2")
    damage = next(o for o in s2.openings if o.second == "lower hold")
    assert _given(case.openings[0]) == _given(damage)        # the same SOLAS side damage
    output = tmp_path / "hold.h5"
    assert run_scenario(case, output).history.status == "done"
    v = read_archive(output)["variables"]
    time, roll = v["time"]["values"], v["roll"]["values"]
    heave, trim = v["heave"]["values"], v["trim"]["values"]
    volume = v["compartment_volume"]["values"][:, 0]
    last = time >= time[-1] - 30.0
    assert np.ptp(np.degrees(roll[last])) < 0.05                # settled
    np.testing.assert_allclose(volume - volume[0], v["opening_volume"]["values"][:, 0],
                               rtol=0, atol=1e-12 * volume.max())

    hull = builtin_hull("vassalos-roro")
    s = case.ship
    room = hold_room(hull, case.compartments[0])
    heel, position = added_weight_equilibrium(hull, s.mass_kg, s.vcg_m, room, volume[-1],
                                              trim[-1])
    assert math.degrees(heel) > 10.0                        # a definite heel, to starboard
    assert roll[-1] == pytest.approx(heel, rel=0.01)
    # heave: the earth height of G above the sea plane, against the intact calm draft
    draft = hull.draft(s.mass_kg, RHO)
    sinkage = (s.vcg_m * math.cos(heel) - position.level) - (s.vcg_m - draft)
    assert sinkage < -0.5
    assert heave[-1] == pytest.approx(sinkage, abs=1e-3)

    free_heel, free_trim = free_trim_equilibrium(hull, s.mass_kg, s.vcg_m, room, volume[-1])
    assert roll[-1] == pytest.approx(free_heel, rel=0.01)
    assert free_trim < -1e-3                                # by the stern (the hold lies aft)
    assert trim[-1] == pytest.approx(free_trim, rel=0.01)

    level = v["compartment_level"]["values"][-1, 0]
    assert level == pytest.approx(0.0, abs=5e-4)
    below, _ = room.submerged(position.level, heel, trim[-1])
    assert below == pytest.approx(volume[-1], rel=5e-4)


WALL_CLOCK_ATTRIBUTES = {"created"}          # the archive's creation time (UTC)


def _bits(value):
    """A comparable form of an HDF5 attribute or dataset value: text as text, numbers as their
    bytes (so nan equals nan, and -0.0 differs from 0.0)."""
    if isinstance(value, (str, bytes)):
        return value
    array = np.asarray(value)
    if array.dtype.kind in "OSU":
        return [str(item) for item in array.ravel()]
    return array.dtype.str, array.shape, array.tobytes()


def _contents(path):
    """Every dataset's values and attributes, and the root attributes but the wall-clock
    ones."""
    with h5py.File(path, "r") as archive:
        datasets = {}
        for name, dataset in archive.items():
            if h5py.check_string_dtype(dataset.dtype) is not None:
                values = [str(item) for item in dataset.asstr()[...].ravel()]
            else:
                values = _bits(dataset[...])
            attributes = {key: _bits(value) for key, value in dataset.attrs.items()
                          if key not in ("DIMENSION_LIST", "REFERENCE_LIST")}
            datasets[name] = (values, attributes)
        root = {key: _bits(value) for key, value in archive.attrs.items()
                if key not in WALL_CLOCK_ATTRIBUTES}
        assert WALL_CLOCK_ATTRIBUTES <= set(archive.attrs)
    return datasets, root


@pytest.mark.slow
def test_roro_s2_is_deterministic_and_its_seed_matters(tmp_path):
    """roro-s2 as built in (radiation memory, swe2d deck, seed 1) shortened to 35 s (damage at
    20 s), run twice: bit-identical archives - every dataset (the deck's depth snapshots
    included) and every attribute but the creation time (the reference: a deterministic
    program gives the same bits for the same input, as tests/test_cli.py checks for a decay).
    waves.seed = 2 gives another realisation: its roll differs by more than 0.01 rad
    (measured 0.59 rad: the flooded ship heels the other way) while the time axis is the
    same."""
    case = with_overrides(load_case("roro-s2"), run__duration_s=35.0)
    assert case.ship.radiation == "memory" and case.waves.seed == 1
    paths = [tmp_path / "a.h5", tmp_path / "b.h5", tmp_path / "seed2.h5"]
    for path, c in zip(paths, (case, case, with_overrides(case, waves__seed=2))):
        run_scenario(c, path)
    first, second = _contents(paths[0]), _contents(paths[1])
    assert set(first[0]) == set(second[0])
    assert {"compartment_depth", "opening_volume", "roll", "wave_elevation"} <= set(first[0])
    for name in first[0]:
        assert first[0][name] == second[0][name], name
    assert first[1] == second[1]
    a, b = read_archive(paths[0])["variables"], read_archive(paths[2])["variables"]
    np.testing.assert_array_equal(a["time"]["values"], b["time"]["values"])
    assert np.max(np.abs(a["wave_elevation"]["values"] - b["wave_elevation"]["values"])) > 0.1
    assert np.max(np.abs(a["roll"]["values"] - b["roll"]["values"])) > 0.01
