"""1-DOF nonlinear roll: analytic linear decay, integrator order, energy, capsize, bad data."""
import math

import numpy as np
import pytest

from ship import GZCurve, HullError, PrismaticHull, RollModel, analyse_decay, simulate_roll

G = 9.81


def linear_model(damping_ratio=0.0, gm=2.0, inertia=1e6, displacement=1e5):
    heel = np.linspace(0.0, math.radians(60.0), 61)
    stiffness = displacement * G * gm
    omega = math.sqrt(stiffness / inertia)
    return RollModel(inertia=inertia, linear_damping=2 * damping_ratio * omega * inertia,
                     quadratic_damping=0.0, displacement=displacement,
                     gz=GZCurve(heel, gm * heel)), omega


def test_linear_decay_matches_the_analytic_solution():
    # Exact: phi = phi0 e^(-zeta w t) (cos w_d t + zeta w / w_d sin w_d t). RK4 at w dt = 0.044
    # has a global error ~ (w dt)^4 * w t ~ 4e-6 relative over 20 periods: rel 1e-5 of phi0.
    zeta = 0.03
    model, omega = linear_model(zeta)
    history = simulate_roll(model, 0.1, 0.0, 0.01, 200.0)
    damped = omega * math.sqrt(1 - zeta ** 2)
    t = history.time
    exact = 0.1 * np.exp(-zeta * omega * t) * (np.cos(damped * t)
                                               + zeta * omega / damped * np.sin(damped * t))
    assert history.status == "done"
    assert np.max(np.abs(history.roll - exact)) < 1e-5 * 0.1
    d = analyse_decay(t, history.roll)
    assert d.period == pytest.approx(2 * math.pi / damped, rel=1e-5)
    assert d.damping_ratio == pytest.approx(zeta, rel=0.01)


def test_integrator_is_fourth_order():
    # Halving the step divides the error by 2^4 = 16 (measured 15.2 and 15.6): at least 14.
    model, omega = linear_model()
    errors = []
    for dt in (0.1, 0.05, 0.025):
        history = simulate_roll(model, 0.1, 0.0, dt, 50.0)
        errors.append(abs(history.roll[-1] - 0.1 * math.cos(omega * history.time[-1])))
    assert errors[0] / errors[1] > 14.0 and errors[1] / errors[2] > 14.0


def test_undamped_nonlinear_roll_conserves_energy_to_the_integrators_order():
    # Box hull GZ (deck edge at 23 deg) from 30 deg, no damping: the energy (potential = exact
    # integral of the interpolated GZ) drifts only by the RK4 truncation. The tabulated GZ is
    # interpolated C1 (PCHIP), which caps RK4 below its nominal order 4 (measured 3.2-3.7; the
    # order-4 test above uses a smooth GZ): halving the step must cut the largest drift by more
    # than 2^3 = 8, and at dt = 0.025 s the drift stays below 1e-7.
    hull = PrismaticHull.box(length=261.8, breadth=47.2, depth=26.07)
    displacement = 197_660 * 1025.0
    gz = GZCurve.from_hull(hull, displacement, 10.0)
    model = RollModel(inertia=displacement * 18.0 ** 2, linear_damping=0.0,
                      quadratic_damping=0.0, displacement=displacement, gz=gz)
    drifts = []
    for dt in (0.05, 0.025):
        history = simulate_roll(model, math.radians(30.0), 0.0, dt, 100.0)
        e0 = model.energy(history.roll[0], history.roll_rate[0])
        every = max(1, history.time.size // 400)
        drifts.append(max(abs(model.energy(phi, rate) - e0) / e0 for phi, rate in
                          zip(history.roll[::every], history.roll_rate[::every])))
    assert drifts[1] < 1e-7
    assert drifts[0] / drifts[1] > 8.0


def test_capsize_ends_the_run_with_a_status():
    heel = np.radians(np.arange(0.0, 106.0, 5.0))
    gz = GZCurve(heel, 0.5 * np.sin(2 * heel))          # vanishes at 90 deg
    # Linear interpolation between the table points around the root; the table holds sin(2 phi)
    # at 85 and 95 deg, symmetric about 90, so the root is found to rounding: rel 1e-12.
    assert gz.vanishing_angle == pytest.approx(math.pi / 2, rel=1e-12)
    model = RollModel(inertia=1e6, linear_damping=0.0, quadratic_damping=0.0,
                      displacement=1e5, gz=gz)
    history = simulate_roll(model, math.radians(60.0), 1.0, 0.01, 100.0)
    assert history.status.startswith("capsized")
    assert abs(history.roll[-1]) > math.pi / 2 and history.time[-1] < 100.0


@pytest.mark.parametrize("kwargs, field", [
    (dict(inertia=0.0), "inertia"),
    (dict(linear_damping=-1.0), "linear_damping"),
    (dict(displacement=float("nan")), "displacement"),
])
def test_bad_roll_data_is_named(kwargs, field):
    heel = np.linspace(0.0, 1.0, 11)
    arguments = dict(inertia=1e6, linear_damping=0.0, quadratic_damping=0.0, displacement=1e5,
                     gz=GZCurve(heel, heel))
    arguments.update(kwargs)
    with pytest.raises(HullError, match=field):
        RollModel(**arguments)


def test_negative_gm_is_refused():
    heel = np.linspace(0.0, 1.0, 11)
    with pytest.raises(HullError, match="positive GM"):
        GZCurve(heel, -0.1 * heel)
