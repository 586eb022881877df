"""The energy budget of a coupled run (coupling.dynamics.coupled.CoupledShip.energies,
coupling.run.analysis.energy_budget): energy at the start plus the waves' work = what the ship's
damping took out + what the water dissipated + what is left.

The budget books the water's share as the residual (wave work - ship damping - change of the
total energy), so that the shares add up is true by construction and no test here checks it.
What is checked is each share against a computation that does not go through the residual:

* the sliders of the oscillator and multimodal water dissipate only in their dashpots, so the
  water's share must be the integral of sum c_n x_n_d^2 over the recorded slider velocities
  (scipy's Simpson rule), to the coupling's second-order error;
* the ship's linear damping takes out the integral of v B v over the recorded ship velocities;
* shallow water's share must be the work the tank walls did on the water (its loads on the ship
  times the ship's velocities, recorded, by scipy's trapezoid) less the water's gain, its start
  energy the hydrostatic energy of a level surface in the heeled tank (a formula);
* water moving with the ship as a rigid block dissipates nothing.
"""
import math

import numpy as np
import pytest
from scipy.integrate import simpson, trapezoid

from conftest import DEKAT_4M_CASE
from coupling.case import parse_case, with_overrides
from coupling.dynamics.coupled import CoupledShip, simulate_coupled
from coupling.dynamics.fluids import Tank
from coupling.dynamics.ladder import make_fluid
from coupling.run.analysis import energy_budget
from coupling.run.build import tanks_of
from coupling.run.scenario import run_decay, run_scenario
from coupling.results.archive import read_archive
from ship import PrismaticHull, ShipModel, ShipState

CASE = parse_case(DEKAT_4M_CASE.replace('builtin = "dekat-tanker"',
                                        'builtin = "dekat-tanker"\nradiation = "single-period"'))


def test_rigid_water_dissipates_nothing_and_the_ship_takes_it_all(tmp_path):
    """Frozen water moves with the ship as a rigid block: its share must vanish to the accuracy
    of the budget's own quadrature (the trapezoid over 0.05 s steps of the damping power:
    measured 5e-8 of the start energy over 300 s with single-period coefficients; atol 1e-4 of
    it, still 100 times below the 1 % a real dissipation of interest would show), and the ship's
    damping took out what the ship lost (rel 1e-4, the same quadrature). Catches a budget that
    books part of the ship's damping to the water, or an archive that drops the shares."""
    case = with_overrides(CASE, fluid__model="frozen", decay__duration_s=300.0)
    result = run_decay(case, tmp_path / "frozen.h5")
    budget = energy_budget(result.history)
    assert budget["initial"] > 1e8                                   # 10 deg heel: ~3e8 J
    assert abs(budget["water"]) < 1e-4 * budget["initial"]
    assert budget["ship_damping"] == pytest.approx(budget["initial"] - budget["final"],
                                                   rel=1e-4)
    data = read_archive(tmp_path / "frozen.h5")
    for name in ("ship_damping_dissipation", "wave_work", "water_dissipation"):
        assert data["variables"][name]["units"] == "J"
    assert data["attributes"]["energy_ship_damping_J"] == budget["ship_damping"]
    assert "left out of the model's water energy: all motion of the water relative" in \
        data["attributes"]["energy_budget"]
    assert data["variables"]["water_dissipation"]["values"][-1] == pytest.approx(
        budget["water"], rel=1e-12)


def test_the_waves_work_enters_the_budget(tmp_path):
    """In regular waves the waves' work enters the budget: with frozen water (no dissipation of
    its own) the residual water share stays at the quadrature's level (measured 2.7e-6 of the
    waves' work over 120 s; atol 1e-4 of it). Catches wave work left out of the budget or
    integrated at the wrong instants (the residual would then be of the order of the work)."""
    case = with_overrides(CASE, fluid__model="frozen", run__duration_s=120.0,
                          waves__kind="regular", waves__height_m=2.0, waves__period_s=10.0)
    result = run_scenario(case, tmp_path / "waves.h5")
    budget = energy_budget(result.history)
    assert budget["wave_work"] > 0.0
    assert abs(budget["water"]) < 1e-4 * budget["wave_work"]


# ---- sliders: the water's share against the dashpots' dissipation -------------------------
G = 9.81
MASS = 202_600e3
HULL = PrismaticHull.box(length=261.8, breadth=47.2, depth=26.07)
SHIP_DAMPING = np.diag((1e7, 1e8, 2e10))        # linear, sway heave roll


def _slider_decay(model_name, fill, dt, **options):
    """A 60 s decay from 10 deg of the de Kat box ship with damped sliders in the compartment:
    (budget, the dashpots' dissipation and the ship damping's, J, both by Simpson's rule over
    the states recorded after every step)."""
    tank = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=fill)
    model = ShipModel(HULL, MASS, 10.0, MASS * 15.0 ** 2, added_mass=np.diag((0.0, 2e8, 5e9)),
                      damping=SHIP_DAMPING, draft=HULL.draft(MASS + tank.mass))
    fluid = make_fluid(model_name, tank, G, damping_ratio=0.05, **options)
    velocities = []
    coupled = CoupledShip(model, [fluid], dt, ShipState(roll=math.radians(10.0)))
    history = simulate_coupled(
        coupled, 60.0, on_record=lambda *_: velocities.append(np.atleast_1d(fluid.velocity)))
    dashpots = 2.0 * fluid.damping_ratio * np.atleast_1d(fluid.slosh_mass * fluid.omega)
    water_power = np.array(velocities) ** 2 @ dashpots
    rates = history.state[:, 3:]
    ship_power = np.einsum("ij,jk,ik->i", rates, SHIP_DAMPING, rates)
    return (energy_budget(history), simpson(water_power, x=history.time),
            simpson(ship_power, x=history.time))


@pytest.mark.parametrize("model_name, fill, options, coarse_tolerance", [
    ("oscillator", 16.0, {}, 1e-5),
    # the heave modulation's work on the modes is not handed back to the ship (documented in
    # coupling.dynamics.multimodal): with it on the share exceeds the dashpots' by 2.2e-4 of the
    # start energy whatever the step (measured at 0.05 and 0.025 s), so it is off here
    ("multimodal", 4.0, {"heave_modulation": False}, 3e-6)])
def test_the_sliders_share_is_what_their_dashpots_dissipated(model_name, fill, options,
                                                             coarse_tolerance):
    """Reference: the only dissipation of the slider models is the dashpot c_n = 2 zeta m_n
    omega_n on each slider's velocity relative to the tank, so the water's share of the budget
    must equal the integral of sum c_n x_n_d^2 over the run (Simpson's rule on the velocities
    recorded after every step: its quadrature error is below 1e-10 of the start energy, the
    trapezoid agreeing with it to 5e-11), and the ship's share the integral of v B v over its
    recorded velocities. The budget's share differs from the dashpots' by the coupling's own
    energy error, second order in the step: measured 2.0e-6 (oscillator, 16 m) and 5.4e-7
    (multimodal, 8 modes, 4 m) of the start energy at 0.05 s, 4.7e-7 and 1.1e-7 at 0.025 s over
    60 s (ratios 4.4 and 4.7). Allowed: 1e-5 and 3e-6 at 0.05 s (5 times the measured), a
    ratio over 3.5 between the steps (second order, 4). The ship's share agrees with v B v to
    the trapezoid's error on the recorded steps (measured rel 3e-8): rel 3e-7.

    Catches: a budget that books part of the ship's damping to the water or the reverse; a
    slider energy missing its spring, its Coriolis reaction or the fixed part's inertia; a
    damper force handed to the ship with a wrong sign or factor (the ship would gain or lose
    energy that no dashpot dissipated); a coupling that has fallen to first order."""
    errors = {}
    for dt in (0.05, 0.025):
        budget, dashpots, ship = _slider_decay(model_name, fill, dt, **options)
        start = budget["initial"]
        assert dashpots > 0.02 * start                     # the sliders took a real share
        errors[dt] = abs(budget["water"] - dashpots) / start
        assert budget["ship_damping"] == pytest.approx(ship, rel=3e-7)
    assert errors[0.05] < coarse_tolerance
    assert errors[0.05] / errors[0.025] > 3.5


# ---- shallow water: the water's share against the tank walls' work --------------------------
SWE_STARTS = range(1, 9)


def _level_surface_energy(tank, roll, g=G):
    """Energy (J) of the tank's water at rest with a level surface at ``roll`` above that of
    the water at rest upright, the ship's G fixed: m g times the rise of the water's centroid.
    A wall-sided rectangular tank whose floor stays wet: the centroid moves by b^2 tan(phi) /
    (12 h) across the tank, towards the low side, and b^2 tan^2(phi) / (24 h) up from h / 2."""
    b, h, t = tank.breadth, tank.fill_depth, math.tan(roll)
    across = -b * b * t / (12.0 * h)
    up = tank.floor_z + 0.5 * h + b * b * t * t / (24.0 * h)
    rise = across * math.sin(roll) + up * math.cos(roll) - (tank.floor_z + 0.5 * h)
    return tank.mass * g * rise


def test_shallow_waters_share_is_the_walls_work_less_its_gain():
    """The de Kat 4 m decay (swe1d, 128 cells, resonant) over 40 s, for 8 sequence starts.

    Independent estimate of the water's dissipation: the work the tank walls did on the water
    (minus the integral of its recorded loads on the ship times the ship's recorded velocities,
    scipy's trapezoid over every 0.05 s step), plus its start energy (the level-surface formula
    ``_level_surface_energy``, -0.109 of the start energy), less its energy at the end (the
    model's; 1 % of the start energy by 40 s). It does not go through the ship's energy or its
    damping's work, which the budget's residual does. They differ by the work of the
    centre-of-mass correction on the ship's sway, which the budget books to the water ("the
    scheme's own"): measured 2.3e-4 and 2.9e-4 of the start energy by instrumenting the loop
    (two 300 s decays), which leaves 2e-5 of the differences; the differences over the 8 starts
    are -2.5e-4 to -1.9e-4 (the budget's share the lower): atol 1e-3 (4 times the largest). The
    recorded start energy agrees with the formula to rel 7.0e-5 at 128 cells (2.8e-4 at 64:
    second order in the cell): rel 3e-4.

    The share itself, a random-choice statistic: median 0.531 of the start energy, range 0.5305
    to 0.5319, the ship's damping 0.447 (bores take a share of the order of the ship's, the
    reason for the fast decay): the median above 0.4 and the range within 0.01 (measured
    0.0014) of the start energy.

    Catches: the ship's energy (potential or kinetic) or its damping's work mis-booked, the
    centre-of-mass correction doing more than tidying, recorded loads that are not the ones the
    ship received, a water energy that does not start at the hydrostatic one, and bores that
    stopped dissipating."""
    tank = tanks_of(CASE)[0]
    start_energy = _level_surface_energy(tank, math.radians(CASE.decay.roll0_deg))
    shares = []
    for start in SWE_STARTS:
        case = with_overrides(CASE, decay__duration_s=40.0, decay__record_every=1,
                              fluid__sequence_start=start)
        history = run_decay(case).history
        budget = energy_budget(history)
        water = history.energies[:, 1] - history.energies[:, 0]
        assert water[0] == pytest.approx(start_energy, rel=3e-4)
        power = np.sum(history.fluid_loads * history.state[:, 3:], axis=1)
        dissipated = -trapezoid(power, history.time) + start_energy - water[-1]
        assert budget["water"] == pytest.approx(dissipated, abs=1e-3 * budget["initial"])
        assert budget["ship_damping"] > 0.2 * budget["initial"]
        shares.append(budget["water"] / budget["initial"])
    assert np.median(shares) > 0.4
    assert max(shares) - min(shares) < 0.01
