"""The quasi-static model is de Kat's: a level free surface and the water a point mass at the
centroid of that volume, without rotation of its own.

Reference: the linearised point-mass model. At small heel the water's centroid swings as a
pendulum hung at the tank's metacentre, L = z_c + i_t / V - KG above G (i_t = l b^3 / 12 its
free surface's inertia), so the water adds m_w [[1, 0, -L], [0, 1, 0], [-L, 0, L^2]] to the
mass matrix of (sway, heave, roll) and -m_w g L to the roll stiffness (the free-surface
correction and the weight of the water below G together). With the ship's own added mass,
radiation damping and hydrostatics at the loaded draft, the damped roll period of that linear
system (``ship.dynamics.damped_roll_period``) is what a decay from 0.5 deg must show: the issue
asks 0.5 %; measured -1.2e-5 (1 m, 12.235 s), -3.1e-5 (4 m, 10.660 s), -3.0e-5 (16 m, 10.338 s);
rtol 1e-3 leaves room for the period estimate over four cycles and the 0.5 deg nonlinearity,
and still fails the earlier rigid-block variant by a factor 40 at 16 m.
"""
import math

import numpy as np
import pytest

from conftest import DEKAT_4M_CASE
from coupling.case import parse_case, with_overrides
from coupling.run.build import prepare
from coupling.run.scenario import run_decay
from coupling.dynamics.fluids import QuasiStaticWater, Tank
from ship.dynamics import HEAVE, ROLL, damped_roll_period

BASE = parse_case(DEKAT_4M_CASE.replace(
    'builtin = "dekat-tanker"',
    'builtin = "dekat-tanker"\nradiation = "single-period"\nviscous_decrement_per_deg = 0.0'))


def linear_point_mass_period(case):
    prepared = prepare(case)
    model = prepared.strip.model
    (tank,) = case.tanks
    water = tank.density_kg_m3 * tank.breadth_m * tank.length_m * tank.fill_depth_m
    z0 = tank.floor_above_keel_m + 0.5 * tank.fill_depth_m - model.vcg     # centroid above G
    pendulum = z0 + tank.breadth_m ** 2 / (12.0 * tank.fill_depth_m)        # z0 + i_t / V
    mass = np.diag([model.mass, model.mass, model.roll_inertia]) + model.added_mass
    mass += water * np.array([[1.0, 0.0, -pendulum], [0.0, 1.0, 0.0],
                              [-pendulum, 0.0, pendulum ** 2]])
    upright = model.upright
    stiffness = np.zeros((3, 3))
    stiffness[HEAVE, HEAVE] = model.rho * model.g * upright["waterplane_area"]
    stiffness[ROLL, ROLL] = model.g * (model.displacement * upright["GM"] - water * pendulum)
    return damped_roll_period(mass, model.damping, stiffness)


@pytest.mark.parametrize("fill", [1.0, 4.0, 16.0])
def test_small_slow_roll_has_the_point_mass_linear_period(fill):
    (tank,) = BASE.tanks
    case = with_overrides(BASE, fluid__model="quasi-static", decay__roll0_deg=0.5,
                          decay__duration_s=100.0)
    case = type(case)(**{**case.__dict__, "tanks": (type(tank)(**{**tank.__dict__,
                                                                  "fill_depth_m": fill}),)})
    expected = linear_point_mass_period(case)
    periods = run_decay(case).decay.periods[:4]
    assert np.mean(periods) == pytest.approx(expected, rel=1e-3)


def test_the_point_mass_has_no_rotation_of_its_own_and_its_energy_is_its_lagrangian():
    """Its mass matrix at rest is the pendulum's (exact but for the central differences of
    the centroid, rel 1e-6), and energy() is T + V of the point with velocity v_G + J phi_d."""
    tank = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=4.0)
    water = QuasiStaticWater(tank)
    assert water.centroidal_inertia == 0.0
    pendulum = (-4.8 + 2.0) + 31.76 ** 2 / (12.0 * 4.0)
    expected = tank.mass * np.array([[1.0, 0.0, -pendulum], [0.0, 1.0, 0.0],
                                     [-pendulum, 0.0, pendulum ** 2]])
    np.testing.assert_allclose(water.instantaneous_mass(0.0), expected, rtol=1e-6,
                               atol=1e-6 * tank.mass)
    state = np.array([0.0, 0.1, math.radians(3.0), 0.2, -0.1, 0.05])
    offset, jacobian, _ = water.kinematics(state[2])
    velocity = state[3:5] + jacobian * state[5]
    assert water.energy(state) == pytest.approx(
        0.5 * tank.mass * velocity @ velocity + tank.mass * 9.81 * (state[1] + offset[1]),
        rel=1e-14)
