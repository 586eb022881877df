"""The coupled ship and water: static heel with free-surface effect under every model, frozen
water against the ship carrying the water's mass, the coupling scheme's order, volume."""
import math

import numpy as np
import pytest

from coupling.dynamics.coupled import CoupledShip, simulate_coupled
from coupling.dynamics.fluids import Tank
from coupling.dynamics.ladder import make_fluid
from ship import PrismaticHull, ShipModel, ShipState, simulate_ship

G = 9.81
MASS = 202_600e3
VCG = 10.0
HULL = PrismaticHull.box(length=261.8, breadth=47.2, depth=26.07)
# de Kat's compartment: 31.76 m wide, 82.5 m long, floor 5.20 m above the keel (4.8 m below G).
TANK = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=4.0)


def loaded_model(tank=TANK, added=(0.0, 2e8, 5e9), damping=(1e7, 1e8, 2e10)):
    draft = HULL.draft(MASS + tank.mass)
    return ShipModel(HULL, MASS, VCG, MASS * 15.0 ** 2, added_mass=np.diag(added),
                     damping=np.diag(damping), draft=draft)


def loaded_gm(tank=TANK):
    """GM of the loaded ship with the water frozen (solid) and the free-surface correction
    rho i_t / Delta (i_t = l b^3 / 12)."""
    total = MASS + tank.mass
    upright = HULL.upright(total, 0.0)
    kg = (MASS * VCG + tank.mass * (VCG + tank.floor_z + 0.5 * tank.fill_depth)) / total
    solid = upright["KB"] + upright["BM"] - kg
    correction = tank.density * tank.length * tank.breadth ** 3 / 12.0 / total
    return solid, correction


def settled_heel(model_name, moment, cells=32):
    options = {"n_cells": cells} if model_name == "swe1d" else {}
    fluid = make_fluid(model_name, TANK, G, **options)

    def heeling(t, state):
        # A smooth ramp over 150 s (15 sloshing periods at 4 m) excites almost no sloshing.
        w = 0.5 * (1 - math.cos(math.pi * min(t / 150.0, 1.0)))
        return (0.0, 0.0, moment * w)

    coupled = CoupledShip(loaded_model(), [fluid], 0.1, external=heeling)
    history = simulate_coupled(coupled, 300.0)
    return history.state[history.time > 250.0, 2].mean()


@pytest.mark.parametrize("model_name, surface_share", [
    ("quasi-static", 1.0), ("swe1d", 1.0),
    # The first sloshing mode carries 96/pi^4 of the static free-surface moment of a
    # rectangular tank (m_1 g^2 / omega_1^2 = (8/pi^4) rho g l b^3 at any depth).
    ("oscillator", 96.0 / math.pi ** 4),
    ("frozen", 0.0)])
def test_slow_heel_matches_gm_reduced_by_the_free_surface(model_name, surface_share):
    # Reference: phi = M / (Delta g (GM_solid - share * rho i_t / Delta)), small angle. At 1 deg
    # the wall-sided cubic term changes GZ by 2e-4 and the residual sloshing is ~1e-4 deg:
    # rel 1e-3.
    solid, correction = loaded_gm()
    total = MASS + TANK.mass
    moment = total * G * (solid - correction) * math.radians(1.0)
    expected = moment / (total * G * (solid - surface_share * correction))
    assert settled_heel(model_name, moment) == pytest.approx(expected, rel=1e-3)


def test_quasi_static_and_shallow_water_agree_on_the_static_heel():
    # Both hold the same water volume with a plane surface at rest: rel 5e-4 (measured 1.2e-4,
    # the swe1d surface still carrying ~1e-4 deg of sloshing).
    solid, correction = loaded_gm()
    moment = (MASS + TANK.mass) * G * (solid - correction) * math.radians(1.0)
    assert settled_heel("swe1d", moment) == pytest.approx(settled_heel("quasi-static", moment),
                                                          rel=5e-4)


def test_frozen_water_equals_the_ship_carrying_its_mass():
    # Reference: one rigid body, the ship plus the water block (mass at its centroid, its own
    # roll inertia), about the combined G. Roll hydrodynamics only: sway and heave added mass
    # and damping act on the motion of a reference point, which differs between the two
    # descriptions once the ship heels. The roll decays must then coincide to the integrator's
    # error: 1e-5 of the amplitude over 120 s.
    model = loaded_model(added=(0.0, 0.0, 5e9), damping=(0.0, 0.0, 2e9))
    water_z = TANK.floor_z + 0.5 * TANK.fill_depth
    total = MASS + TANK.mass
    shift = TANK.mass * water_z / total                       # combined G above the ship's G
    water_inertia = TANK.mass * (TANK.breadth ** 2 + TANK.fill_depth ** 2) / 12.0
    inertia = (model.roll_inertia + MASS * shift ** 2
               + water_inertia + TANK.mass * (water_z - shift) ** 2)
    combined = ShipModel(HULL, total, VCG + shift, inertia, added_mass=model.added_mass,
                         damping=model.damping, draft=model.draft)
    roll0 = math.radians(10.0)
    alone = simulate_ship(combined, 0.05, 120.0, ShipState(roll=roll0))
    coupled = simulate_coupled(CoupledShip(model, [make_fluid("frozen", TANK, G)], 0.05,
                                           ShipState(roll=roll0,
                                                     sway=shift * math.sin(roll0),
                                                     heave=shift * (1.0 - math.cos(roll0)))),
                               120.0)
    np.testing.assert_allclose(coupled.state[:, 2], alone.roll, rtol=0, atol=1e-5 * roll0)


def test_coupling_scheme_is_second_order():
    # The predictor-corrector exchanges the dynamic water's load once a step and interpolates
    # it linearly: second order. With the smooth oscillator model (16 m fill), halving the step
    # divides the largest roll error over 60 s (against dt = 0.0125 s) by ~4 (measured 3.9 and
    # 4.1; holding the load in the predictor instead gave 2.4, first order): more than 3.5.
    fluid_tank = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=16.0)
    model = loaded_model(fluid_tank)
    runs = {}
    for dt in (0.2, 0.1, 0.05, 0.0125):
        coupled = CoupledShip(model, [make_fluid("oscillator", fluid_tank, G)], dt,
                              ShipState(roll=math.radians(10.0)))
        runs[dt] = simulate_coupled(coupled, 60.0).state[:, 2]
    reference = runs[0.0125]
    errors = [np.max(np.abs(runs[dt] - reference[::round(dt / 0.0125)]))
              for dt in (0.2, 0.1, 0.05)]
    assert errors[0] / errors[1] > 3.5 and errors[1] / errors[2] > 3.5


def test_shallow_water_keeps_its_volume_in_a_coupled_decay():
    # Walls hold the water; the solver restores the volume every step (sloshing.Glimm1D): the
    # tank volume stays at l b h to rounding (rel 1e-12).
    tank = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=1.0)
    coupled = CoupledShip(loaded_model(tank), [make_fluid("swe1d", tank, G, n_cells=32)], 0.1,
                          ShipState(roll=math.radians(10.0)))
    history = simulate_coupled(coupled, 60.0)
    np.testing.assert_allclose(history.fluid_volume, tank.volume, rtol=1e-12)
    assert history.status == "done"


def _undamped_energy(model_name, fill, dt, **options):
    tank = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=fill)
    model = loaded_model(tank, added=(0.0, 2e8, 5e9), damping=(0.0, 0.0, 0.0))
    coupled = CoupledShip(model, [make_fluid(model_name, tank, G, **options)], dt,
                          ShipState(roll=math.radians(10.0)))
    return simulate_coupled(coupled, 100.0).energies[:, 1]


def test_system_energy_is_conserved_without_damping():
    # Ship and water exchange energy but lose none when nothing dissipates. Frozen water is one
    # rigid body with the ship: conserved to the RK4 error (measured 3e-8): 1e-6. The undamped
    # oscillator (its slider's Coriolis reaction included) to the coupling's second order
    # (measured 7.7e-5 at 0.05 s, 1.7e-5 at 0.025 s): below 2e-4, and falling by more than 3.
    frozen = _undamped_energy("frozen", 4.0, 0.05)
    assert np.max(np.abs(frozen - frozen[0])) < 1e-6 * frozen[0]
    coarse = _undamped_energy("oscillator", 16.0, 0.05, damping_ratio=0.0)
    fine = _undamped_energy("oscillator", 16.0, 0.025, damping_ratio=0.0)
    coarse_error = np.max(np.abs(coarse - coarse[0])) / coarse[0]
    fine_error = np.max(np.abs(fine - fine[0])) / fine[0]
    assert coarse_error < 2e-4 and coarse_error / fine_error > 3.0


def test_shallow_water_does_not_create_energy():
    # Bores dissipate; the random-choice sampling and the volume correction are not exactly
    # conservative, so the system energy may wander, but not grow: measured at most +0.3 % of the
    # initial energy at 4 m (and a loss of 98 % by 100 s): below 1 %.
    energy = _undamped_energy("swe1d", 4.0, 0.05, n_cells=64)
    assert energy.max() < 1.01 * energy[0]
    assert energy[-1] < 0.5 * energy[0]


def test_impulsive_roll_inertia_tends_to_the_columns_riding_the_floor():
    # Shallow limit of the Stokes-Joukowski inertia with a free surface (Phi = 0 there): each
    # column moves vertically with the floor, J -> m b^2 / 12. The first correction is O(h/b):
    # at h/b = 0.01 within 0.2 % (measured 0.12 %), at 0.001 within 0.02 %.
    from coupling.dynamics.fluids import impulsive_roll_inertia
    for ratio, tolerance in ((0.01, 2e-3), (0.001, 2e-4)):
        mass = ratio * 1.0
        inertia = impulsive_roll_inertia(1.0, ratio, 1.0, 1.0)
        assert inertia == pytest.approx(mass / 12.0, rel=tolerance)
    # Deeper water cannot follow the floor's rotation as freely: J / (m b^2) falls with h/b.
    values = [impulsive_roll_inertia(1.0, r, 1.0, 1.0) / r for r in (0.03, 0.13, 0.5)]
    assert values[0] > values[1] > values[2] > 0.0
