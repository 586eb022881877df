"""Station keeping and a gentle start: the soft sway mooring, the wave ramp, one earth position for
the wave loads and the openings' sea level, and the centre of mass of ship plus water in calm
water under every rung of the fluid-model ladder."""
import math

import numpy as np
import pytest

from ship import PrismaticHull, Sea, ShipModel, ShipState, SwayMooring, WaveForcing, simulate_ship
from ship.waves import FroudeKrylovExcitation

from coupling.case import CaseError, load_case, parse_case, with_overrides
from coupling.dynamics.coupled import CoupledShip
from coupling.dynamics.fluids import Tank
from coupling.dynamics.ladder import make_fluid
from coupling.dynamics.trust import CENTRE_CORRECTION_LIMIT, Trust, centre_correction_of
from coupling.flooding.graph import Pose
from coupling.results.archive import read_archive
from coupling.run.build import flooding_of, moored, prepare, sea_of
from coupling.run.scenario import run_scenario

RHO = 1025.0


def bare_box_ship(mooring=None):
    """A wall-sided box ship with no added mass and no damping, so that sway is decoupled from
    heave and roll and the only sway forces are the mooring's and the water's."""
    hull = PrismaticHull.box(length=261.8, breadth=47.2, depth=26.07)
    mass = RHO * 261.8 * 47.2 * 16.0
    return ShipModel(hull=hull, mass=mass, vcg=10.0, roll_inertia=mass * (0.4 * 47.2) ** 2,
                     mooring=mooring)


def test_mooring_gives_the_stated_sway_period_and_damping_ratio():
    ship = bare_box_ship()
    period, ratio = 120.0, 0.2
    mooring = SwayMooring.from_period(ship.mass, period, ratio)
    history = simulate_ship(bare_box_ship(mooring), 0.5, 240.0, ShipState(sway=1.0))
    # Reference: the exact free decay of m Y_dd + c Y_d + k Y = 0 from Y = 1 m at rest.
    omega = 2.0 * math.pi / period
    damped = omega * math.sqrt(1.0 - ratio ** 2)
    t = history.time
    exact = np.exp(-ratio * omega * t) * (np.cos(damped * t)
                                          + ratio * omega / damped * np.sin(damped * t))
    # RK4 at omega dt = 0.026: global error ~ (omega dt)^4 omega t = 6e-6 of the 1 m start.
    np.testing.assert_allclose(history.sway, exact, rtol=0.0, atol=2e-5)
    # no heave force and no roll moment from the mooring: both stay at the calm equilibrium,
    # up to the draft's own equilibrium residual (rounding, ~1e-15 m)
    assert np.max(np.abs(history.heave)) < 1e-12 and np.max(np.abs(history.roll)) < 1e-12


def test_mooring_spring_energy_is_the_potential_of_its_force():
    mooring = SwayMooring(stiffness=7.5e5, damping=0.0)
    ship = bare_box_ship(mooring)
    sway, step = 2.0, 1e-4
    # F = -dV/dY, central difference: exact for the quadratic energy up to rounding.
    derivative = (ship.potential_energy(0.0, 0.0, sway + step)
                  - ship.potential_energy(0.0, 0.0, sway - step)) / (2.0 * step)
    assert ship.mooring_loads(np.array([sway, 0, 0, 0, 0, 0]))[0] == pytest.approx(
        -derivative, rel=1e-9)


def test_wave_ramp_is_a_half_cosine_from_calm():
    sea = Sea.regular(2.0, 10.0).ramped(30.0)
    t = np.array([-1.0, 0.0, 7.5, 15.0, 22.5, 30.0, 45.0])
    np.testing.assert_allclose(sea.ramp(t), 0.5 * (1.0 - np.cos(math.pi * np.clip(t, 0, 30)
                                                                 / 30.0)), rtol=0, atol=1e-15)
    assert sea.ramp(0.0) == 0.0 and sea.ramp(15.0) == pytest.approx(0.5, abs=1e-15)
    assert sea.ramp(30.0) == 1.0 and sea.ramp(300.0) == 1.0
    # Zero slope at both ends (C1 start): one-sided differences over 1 ms are ~pi^2/2 (1e-3/30)^2.
    assert sea.ramp(1e-3) / 1e-3 < 1e-3 and (1.0 - sea.ramp(30.0 - 1e-3)) / 1e-3 < 1e-3
    full = Sea.regular(2.0, 10.0)
    times = np.linspace(0.0, 60.0, 121)
    np.testing.assert_allclose(sea.elevation(5.0, times),
                               sea.ramp(times) * full.elevation(5.0, times), rtol=0, atol=1e-12)
    excitation = FroudeKrylovExcitation(PrismaticHull.box(100.0, 20.0, 12.0), 6.0, 5.0)
    ramped, unramped = WaveForcing(sea, excitation), WaveForcing(full, excitation)
    for time in (0.0, 10.0, 20.0, 40.0):
        np.testing.assert_allclose(ramped.loads(time), sea.ramp(time) * unramped.loads(time),
                                   rtol=1e-12, atol=0.0)
    assert "ramped up from calm over 30 s" in sea.description


def test_case_ramp_and_mooring_keys_resolve_validate_and_round_trip():
    case = load_case("dekat-4m")
    assert case.mooring.use == "waves" and case.waves.ramp_periods == 3.0
    assert sea_of(case).ramp_duration == pytest.approx(30.0)
    again = parse_case(case.to_toml())
    assert again.mooring == case.mooring and again.waves == case.waves
    text = case.to_toml()
    with pytest.raises(CaseError, match=r"mooring\.spring: unknown key"):
        parse_case(text.replace("[mooring]\n", "[mooring]\nspring = 1.0\n"))
    with pytest.raises(CaseError, match=r"mooring\.sway_period_s = 5 s: must lie in \[10, 3600\]"):
        parse_case(text.replace("sway_period_s = 120.0", "sway_period_s = 5.0"))
    with pytest.raises(CaseError, match=r"mooring\.use = 'sometimes': must be one of"):
        parse_case(text.replace('use = "waves"', 'use = "sometimes"'))
    with pytest.raises(CaseError, match=r"waves\.ramp_periods = -1 wave periods"):
        parse_case(text.replace("ramp_periods = 3.0", "ramp_periods = -1.0"))
    # moored in waves, free in calm water unless asked
    model = prepare(case).strip.model
    assert moored(case, model, in_waves=True).mooring is not None
    assert moored(case, model, in_waves=False).mooring is None
    always = with_overrides(case, mooring__use="always")
    assert moored(always, model, in_waves=False).mooring is not None
    never = with_overrides(case, mooring__use="never")
    assert moored(never, model, in_waves=True).mooring is None


def test_moored_wave_run_holds_station():
    # de Kat's intact tanker in its 2 m, 10 s beam wave. Free and hit at full height, it drifted
    # at 0.27 m/s; moored and ramped, sway stays at its wave-frequency oscillation (the linear
    # sway amplitude is about 0.5 m here) about a mean near zero.
    case = with_overrides(load_case("dekat-intact"), run__duration_s=200.0)
    result = run_scenario(case)
    assert result.status == "done"
    time, sway = result.history.time, result.history.state[:, 0]
    assert "natural period 120 s" in result.mooring
    assert np.max(np.abs(sway)) < 2.0            # m: a few times the wave-frequency amplitude
    after = time >= 60.0                          # the 30 s ramp and a quarter sway period on
    # the mean sway velocity after the ramp, over 140 s (more than a sway period)
    mean_velocity = (sway[after][-1] - sway[after][0]) / (time[after][-1] - time[after][0])
    assert abs(mean_velocity) < 0.01             # m/s, against 0.27 m/s free
    assert abs(np.mean(sway[after])) < 0.5       # m


def test_openings_see_the_sea_at_the_ships_calm_position_like_its_wave_loads():
    case = load_case("deck-flooding")
    sea = sea_of(case)
    graph = flooding_of(case, 10.0, sea)
    for opening in graph.openings:
        for t in (35.0, 47.3, 81.0):
            calm = graph.sea_level(opening, t, Pose(sway=0.0, height=0.2, roll=0.05))
            drifted = graph.sea_level(opening, t, Pose(sway=-50.0, height=0.2, roll=0.05))
            assert drifted == calm
            # the incident wave at the opening's own earth offset from the calm G
            expected = float(sea.elevation(opening.earth_y(0.05), t)) - 0.2
            assert calm == pytest.approx(expected, rel=0, abs=1e-12)


def test_deck_flooding_inflow_has_no_drift_beat(tmp_path):
    # deck-flooding: a side opening onto the deck in a regular beam wave. With the ship free
    # and the openings' sea taken at the drifted position, the largest inflow per 6 s window
    # swung 4.9 -> -0.4 -> 4.7 m3/s over 120 s (a beat at 2 pi / (k V) of the drift); now the
    # loads and the openings see the same wave and the window maxima settle.
    output = tmp_path / "deck.h5"
    case = with_overrides(load_case("deck-flooding"), run__duration_s=120.0)
    run_scenario(case, output=output)
    variables = read_archive(output)["variables"]
    time = np.asarray(variables["time"]["values"])
    flow = np.asarray(variables["opening_flow"]["values"])[:, 0]
    windows = [flow[(time >= start) & (time < start + 6.0)].max()
               for start in np.arange(60.0, 120.0 - 1e-9, 6.0)]
    # after the ramp and the first filling (60 s on): every window within 15 % of their mean
    # (measured 0.50-0.54 m3/s, within 4 %)
    assert min(windows) > 0.0
    assert (max(windows) - min(windows)) / np.mean(windows) < 0.15


# ---- centre of mass of ship plus water in calm water ---------------------------------------
DECAY_TANK = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=5.2 - 10.0, fill_depth=4.0)
RUNGS = {"frozen": {}, "quasi-static": {}, "oscillator": {}, "multimodal": {"modes": 4},
         "swe1d": {"n_cells": 64}, "swe2d": {"n_cells_x": 2, "n_cells_y": 64}}


@pytest.mark.parametrize("rung", list(RUNGS))
def test_ship_and_water_keep_their_centre_of_mass_in_calm_water(rung):
    """A free ship (no mooring, no added mass, no damping) rolled 10 deg and let go in calm
    water: the only sway forces are between ship and water, so m_ship Y + m_water Y_water stays
    where it started (Y_water the earth Y of the water's centre of mass)."""
    ship = bare_box_ship()
    fluid = make_fluid(rung, DECAY_TANK, **RUNGS[rung])
    time_step = 0.05
    coupled = CoupledShip(ship, [fluid], time_step, ShipState(roll=math.radians(10.0)))
    total_mass = ship.mass + DECAY_TANK.mass

    def centre():
        state = coupled.integrator.state
        return (ship.mass * state[0] + DECAY_TANK.mass * state[0]
                + fluid.first_moment(state[2])) / total_mass

    start = centre()
    shifts = []
    # 60 s, six roll periods; the shallow-water rungs 120 s, two periods of the account's
    # correction (coupling.dynamics.coupled.CENTRE_SERVO_PERIOD)
    duration = 120.0 if rung.startswith("swe") else 60.0
    for _ in range(round(duration / time_step)):
        assert coupled.step()
        shifts.append(centre() - start)
    shifts = np.array(shifts)
    last = shifts[-800:]                          # the last 40 s, four roll periods
    if fluid.instantaneous:
        # Exact in the equations; the RK4 truncation of the rolled water's sway momentum
        # (nonlinear in the state) is ~1e-12 of the metre-scale offsets per step.
        assert np.max(np.abs(shifts)) < 1e-7      # m
        assert centre_correction_of(coupled) is None          # nothing to correct
    elif rung in ("oscillator", "multimodal"):
        # The sliders' loads are their momentum balance; what is left is the once-a-step
        # exchange's truncation, measured at 0.03 mm (and 0.03 mm before the account).
        assert np.max(np.abs(shifts)) < 1e-4      # m
        # and the correction that removes it is tiny: 2.5e-5 of the sway load (measured)
        assert 0.0 < coupled.centre_correction_share < 1e-3
    else:
        # The depth-averaged flow's sway reaction misses the water's vertical acceleration
        # and Coriolis force at the roll frequency (and Glimm's sampling moves the water by up
        # to a cell per step): the centre of mass oscillates, measured within 8 mm (swe1d)
        # and 31 mm (swe2d), but the account removes its drift (the last 40 s average within
        # 4 mm). Before it, swe1d had moved 0.66 m and swe2d 0.36 m by 120 s, and both kept
        # going.
        assert np.max(np.abs(shifts)) < 0.05      # m
        assert abs(np.mean(last)) < 0.01          # m: no drift
        # The correction's weight: measured 1.7 % (swe1d) of the water's largest sway load,
        # under the limit at which a run is marked unreliable.
        assert 1e-3 < coupled.centre_correction_share < CENTRE_CORRECTION_LIMIT


def test_a_correction_that_carries_weight_marks_the_run_unreliable():
    """The oscillator's exchanged sway load with a steady 2 MN it should not have (7.7 % of its
    largest sway load; the bug it stands for: a rigid-block term with its sign slipped): the
    centre-of-mass account must take it up, and its share must say so. Reference: in the
    steady state the correction cancels the bias, so its share is at least 2 MN over the
    largest load; measured 0.11 against 2.5e-5 without the bias."""
    bias = 2.0e6                                  # N
    ship = bare_box_ship()
    fluid = make_fluid("oscillator", DECAY_TANK)
    exchanged = fluid.loads
    fluid.loads = lambda motion: exchanged(motion) + np.array([bias, 0.0, 0.0])
    coupled = CoupledShip(ship, [fluid], 0.05, ShipState(roll=math.radians(10.0)))
    for _ in range(1200):                         # 60 s, the correction's own period
        assert coupled.step()
    share = centre_correction_of(coupled)
    assert share > max(CENTRE_CORRECTION_LIMIT, bias / coupled._largest_departure)
    trust = Trust.of([], centre_correction=share)
    assert trust.status("done").startswith("done (unreliable: the centre-of-mass correction "
                                           "reached ")
    assert f"{100 * share:.2f} % of the water's largest sway load" in \
        "\n".join(trust.summary_lines())
