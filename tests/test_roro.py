"""The damaged Ro-Ro (built-in cases roro-s1/s2/s3: the vassalos-roro hull, a swe2d vehicle deck
over a quasi-static lower hold, the SOLAS side damage opening at 20 s, JONSWAP beam seas): the
flooding graph's bookkeeping and the run's trust over a damaged run in waves, the capsize
criterion ending a run, the flooded equilibrium in calm water, determinism.

References: the hull's own exact hydrostatics (``ship.offsets.StationHull``) with the flood water
as an added weight whose centroid moves with heel (the hold cut to the shell,
``ship.spaces.box_in_hull``, clipped by the earth-horizontal plane and its level found here by
brentq), assembled here, not by the coupled loop; the capsize criterion's 30 deg of roll (the
Stockholm Agreement's model-test criterion, ``coupling.survival.capsize``); the trust limits of
``coupling.dynamics.trust`` (what a conservative deck's volume correction may hand back);
bit-identical archives for the same seed (as tests/test_cli.py). The graph's bookkeeping
(volumes and passed volumes integrated on the same weights, docs/flooding.md) holds by
construction: it checks the topology and the hand-over between the deck solver and the graph,
not the flows (those are held against the orifice law in tests/test_flooding_flows.py).
"""
import math
from dataclasses import asdict

import h5py
import numpy as np
import pytest
from scipy.optimize import brentq

from coupling.case import SEA_NAME, damage_time, load_case, parse_case, with_overrides
from coupling.dynamics.trust import CONSERVATIVE_VOLUME_LIMIT
from coupling.run.scenario import run_scenario
from coupling.run.survival import msc141_case
from coupling.survival.capsize import ROLL_LIMIT_DEG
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


@pytest.mark.slow
def test_roro_s3_bookkeeping_and_trust_over_a_damaged_run_in_waves(tmp_path):
    """roro-s3 (deck damage, hold damage, deck-to-hold notch) in its JONSWAP sea (Hs 2.45 m)
    with waves.seed = 5, 70 s (damage at 20 s), single-period radiation (neither check depends
    on the radiation model; the memory table costs a minute; slow: 60-90 s with the hull's
    radiation table computed, about 30 s without). In this realisation of the moored
    ship in its ramped sea the vehicle deck takes in about 1,000 m3 by the end (about 260 m3
    through the notch). The run's outcome is not asserted here (measured: "done", its largest
    roll 27.6 deg, 2.4 deg short of the capsize criterion; the criterion end to end is
    ``test_roro_s2_capsize_regression_ends_the_run_at_the_30_deg_roll_criterion``). Asserted:
    every opening has carried more than 1 m3; nothing passes before the damage opens.

    Trust (reference: ``coupling.dynamics.trust``). The deck is on the conservative scheme,
    whose fluxes keep the volume, so its volume correction may hand back only what the
    dry-depth clipping took: the archive's ``volume_beyond_clipping`` (|handed back + clipped|
    over the largest volume the deck held) within ``CONSERVATIVE_VOLUME_LIMIT`` = 1e-10
    (measured 5.9e-15: the correction returned 2.6e-6 m3, the clipped films, of a deck that
    held 1,035 m3; a source that loses or doubles water, or a flux that does not telescope,
    would need the correction to hand back m3 and fail by orders); ``volume_correction`` (the
    Glimm bodies' share) exactly 0, there is none; the status flags nothing but the steady
    state (the deck water has not settled 50 s after the damage, which is why it is flagged).

    Bookkeeping, not flows (true by construction: the graph integrates volumes and passed
    volumes on the same weights, and the deck's correction restores start + what its sources
    passed): every compartment's volume change equals the signed sum of its openings' passed
    volumes (incidence from the case's first / second names), their sum the net inflow through
    the sea openings and ``fluid_volume``; the deck's depth snapshots summed over the
    ship-axes cells equal its graph volume. It catches a wrong incidence, a one-sided hand-over,
    or an archive whose snapshot rows or cell sizes do not match the time series. atol 4e-9 m3
    = 1e-12 of the volumes involved (about 4000 m3): the worst case, linear growth of the
    rounding of about 3000 sub-step sums each of eps x 4000 m3 (9e-13 m3), is 3e-9 m3
    (measured 5e-12 m3; the snapshots 6e-12 m3)."""
    case = with_overrides(load_case("roro-s3"), run__duration_s=70.0, waves__seed=5,
                          ship__radiation="single-period")
    assert [o.opens_at_s for o in case.openings] == [DAMAGE_TIME] * 3
    output = tmp_path / "s3.h5"
    result = run_scenario(case, output)
    data = read_archive(output)
    v, attributes = data["variables"], data["attributes"]
    names = [str(n) for n in v["compartment"]["values"]]
    assert names == [c.name for c in case.compartments]
    assert [str(n) for n in v["opening"]["values"]] == [o.name for o in case.openings]

    # trust: what the correction handed back beyond the clipping, and the flags
    deck_body = next(b for b in result.trust.bodies if b.name == "compartment vehicle deck")
    assert (deck_body.model, deck_body.scheme) == ("swe2d", "conservative")
    assert deck_body.volume > 500.0                         # the deck really held water
    assert attributes["volume_beyond_clipping"] <= CONSERVATIVE_VOLUME_LIMIT
    assert attributes["volume_beyond_clipping"] == result.trust.volume_beyond_clipping
    assert attributes["volume_correction"] == 0.0
    assert result.trust.reasons() == [result.trust.steady_state]
    assert result.trust.steady_state.startswith("the water on deck had not settled")
    assert attributes["status"] == result.status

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

    # bookkeeping (by construction, see the docstring)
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


@pytest.mark.slow
def test_roro_s2_capsize_regression_ends_the_run_at_the_30_deg_roll_criterion(tmp_path):
    """roro-s2 under the MSC.141(76) protocol (``msc141_case``: Tp = 4 sqrt(Hs), heeled 1 deg
    towards the damage, the damage at 42.27 s), waves.seed = 1, single-period radiation (5 s
    instead of 18 s with the memory table), run to 60 s after the damage: the flooded ship
    capsizes and the capsize criterion ends the run. Slow: 10 s once the session holds the
    hull's radiation table, 67 s when it computes it.

    The outcome is a regression of the model, not an independent number: seeds 1-8 of this
    configuration capsized 7 times within 60 s of the damage, 16.6-21.6 s after it (median
    20.1 s; seed 8 was still afloat at 60 s), seed 1 at 20.03 s; the memory-radiation run of
    seed 1 at 24.1 s; the validation table (memory radiation, 30 min) 10 of 10, 20-72 s after
    the damage. Asserted: it capsized within the 60 s (3 times the measured time).

    References for the rest: the criterion (``coupling.survival.capsize``, the Stockholm
    Agreement's 30 deg of roll, checked after every step, the run stopped on the first step
    beyond it and that step recorded) and the outcome attributes' definitions
    (``coupling.survival.outcomes``). Asserted exactly: the status names the roll rule and the
    time of the last record; the last record's |roll| is beyond 30 deg and every earlier one's
    within it (a criterion in the wrong unit, checked late or on the records only would fail);
    the archive's ``capsized`` 1, ``capsize_time_s`` the last record's time, ``time_to_capsize_s``
    that minus the damage time, ``capsize_rule`` "roll", the side (+1, starboard down) that of
    the last roll and towards the starboard damage; the trust flags nothing (the conservative
    deck's ``volume_beyond_clipping`` within 1e-10; measured 2.9e-15), so the capsize did not
    lean on a safeguard."""
    base = msc141_case(load_case("roro-s2"))
    damage = damage_time(base)
    assert damage == pytest.approx(42.27, abs=0.01)
    case = with_overrides(base, waves__seed=1, ship__radiation="single-period",
                          run__duration_s=damage + 60.0)
    output = tmp_path / "s2.h5"
    result = run_scenario(case, output)
    data = read_archive(output)
    v, attributes = data["variables"], data["attributes"]
    time, roll = v["time"]["values"], np.degrees(v["roll"]["values"])

    status = result.history.status
    assert status.startswith("capsized at t = ") and "beyond 30 deg" in status, status
    assert result.trust.reasons() == []
    assert attributes["status"] == status
    assert attributes["volume_beyond_clipping"] <= CONSERVATIVE_VOLUME_LIMIT
    assert time[-1] < damage + 60.0 - 1.0                   # stopped early, by the criterion
    assert float(status.split()[4]) == pytest.approx(time[-1], abs=5e-4)    # "%.3f" s
    assert abs(roll[-1]) > ROLL_LIMIT_DEG
    assert np.all(np.abs(roll[:-1]) <= ROLL_LIMIT_DEG)
    assert attributes["capsized"] == 1 and attributes["capsize_rule"] == "roll"
    assert attributes["capsize_time_s"] == pytest.approx(time[-1], abs=5e-4)
    assert attributes["damage_time_s"] == damage
    assert attributes["time_to_capsize_s"] == pytest.approx(attributes["capsize_time_s"]
                                                            - damage, rel=0, abs=1e-12)
    assert 0.0 < attributes["time_to_capsize_s"] < 60.0
    assert attributes["capsize_heel_sign"] == np.sign(roll[-1]) == 1
    assert attributes["capsize_towards_damage"] == 1.0
    assert result.outcomes["time_to_capsize_s"] == attributes["time_to_capsize_s"]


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
    within 0.05 deg; measured 0.011 deg of a slow oscillation of about 70 s, still decaying).

    References, from the final flood volume of the run (1984.4 m3) alone:
    (1) the added-weight equilibrium of the same hull, as the coupled ship floats it - even
        keel (no pitch), exact station hydrostatics at the heel, free sinkage -, the ship's own
        mass and KG plus the water in the hold cut to the shell, its centroid moving with heel,
        its surface at the quasi-static trim of the run (the trim moves the transverse centroid
        at second order only). The same model, so its only error is that the run is not yet
        at rest: the reference must lie within the range the roll swept over the last 35 s
        (half the slow period, so one swing through the equilibrium; measured -0.0064 to
        +0.0059 deg about 14.4923 deg, the last roll 14.4915 deg, 5.7e-5 of the angle; the old
        1 % was 0.14 deg). Sinkage (heave of G, earth) likewise within the range the heave
        swept over the last 35 s (measured -8.0e-5 to +8.5e-5 m about 0.9324 m; the last
        2.5e-5 m off).
    (2) the exact free-floating equilibrium - the hull trimming freely as well, the water's
        centroid at that heel and trim -, which the coupled model approximates by its
        quasi-static trim (Delta g GM_L at the mean draft) and an even-keel hull. Heel: the
        run's departs from the free heel by the even-keel approximation, which is the
        difference of the two references (computed here: 2.9e-4 of the angle), plus the swing
        of (1): bound |roll - free| <= |even-keel - free| + the 35 s range (measured 3.4e-4 of
        the angle against a bound of 1.1e-3). Trim: within rtol 1e-3 of the free trim, 3 x
        the measured 3.3e-4 (-0.0053975 rad against -0.0053958 rad, by the stern: the hold lies
        aft): the quasi-static trim's linearisation about the upright waterplane has no
        closed-form error here; its error is of the size of the even-keel heel's departure
        from the free heel (2.9e-4), and the trim still swings by 5e-5 of itself over the
        last 30 s.
    (3) lost-buoyancy consistency: the hold's level equals the sea level at the opening (calm:
        the calm waterline, 0) within the fixed-step chatter bound of the square-root law,
        (Cd a sqrt(2 g) h / A)^2 = 0.15 mm (measured 0.036 mm), so the hold below the
        reference's sea plane, at the run's trim, holds the run's volume within that level
        over the 307 m2 hold, rtol 0.15 mm x 307 m2 / 1984 m3 = 2.3e-5 (measured 6.4e-6).

    Bookkeeping (by construction, as in the Ro-Ro run in waves): the hold's volume change is
    the damage's passed volume."""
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
    swing = time >= time[-1] - 35.0                             # half the slow period
    # bookkeeping
    np.testing.assert_allclose(volume - volume[0], v["opening_volume"]["values"][:, 0],
                               rtol=0, atol=1e-12 * volume.max())

    hull = builtin_hull("vassalos-roro")
    s = case.ship
    room = hold_room(hull, case.compartments[0])
    heel, position = added_weight_equilibrium(hull, s.mass_kg, s.vcg_m, room, volume[-1],
                                              trim[-1])
    assert math.degrees(heel) > 10.0                        # a definite heel, to starboard
    assert roll[swing].min() <= heel <= roll[swing].max()
    assert abs(roll[-1] - heel) <= np.ptp(roll[swing])
    # heave: the earth height of G above the sea plane, against the intact calm draft
    draft = hull.draft(s.mass_kg, RHO)
    sinkage = (s.vcg_m * math.cos(heel) - position.level) - (s.vcg_m - draft)
    assert sinkage < -0.5
    assert heave[swing].min() <= sinkage <= heave[swing].max()

    free_heel, free_trim = free_trim_equilibrium(hull, s.mass_kg, s.vcg_m, room, volume[-1])
    assert abs(roll[-1] - free_heel) <= abs(heel - free_heel) + np.ptp(roll[swing])
    assert free_trim < -1e-3                                # by the stern (the hold lies aft)
    assert trim[-1] == pytest.approx(free_trim, rel=1e-3)

    level = v["compartment_level"]["values"][-1, 0]
    assert level == pytest.approx(0.0, abs=1.5e-4)
    below, _ = room.submerged(position.level, heel, trim[-1])
    assert below == pytest.approx(volume[-1], rel=2.3e-5)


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
