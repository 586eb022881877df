"""Roll-decay analysis against exact and synthetic decays."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ship import DecayError, analyse_decay


def test_linear_decay_period_and_decrement_are_exact():
    # Reference: phi = phi0 exp(-zeta w t) cos(w_d t) has damped period 2 pi / w_d and successive
    # extrema in the ratio exp(-delta), delta = pi zeta / sqrt(1 - zeta^2), so the fitted
    # dphi / phi_m = 2 tanh(delta / 2) with b = 0. Sampling at 0.005 s and parabolic peaks: the
    # period to rel 1e-5, a to rel 2e-4, b below 1e-3 a.
    omega, zeta = 2 * math.pi / 10.0, 0.05
    damped = omega * math.sqrt(1 - zeta ** 2)
    t = np.arange(0.0, 120.0, 0.005)
    phi = math.radians(10.0) * np.exp(-zeta * omega * t) * np.cos(damped * t)
    d = analyse_decay(t, phi)
    delta = math.pi * zeta / math.sqrt(1 - zeta ** 2)
    assert d.period == pytest.approx(2 * math.pi / damped, rel=1e-5)
    assert d.a == pytest.approx(2 * math.tanh(delta / 2), rel=2e-4)
    assert abs(d.b) * math.radians(10.0) < 1e-3 * d.a


@pytest.mark.parametrize("zeta, quadratic", [(0.02, 0.5), (0.01, 0.6), (0.04, 0.2)])
def test_nonlinear_decay_recovers_zeta_and_quadratic_damping(zeta, quadratic):
    # Synthetic decay of phi_dd + 2 zeta w phi_d + (B2/(I+A)) phi_d |phi_d| + w^2 phi = 0 from
    # 15 deg (rtol 1e-11). The energy-balance relations a = pi zeta, b = (4/3) B2/(I+A) hold to
    # first order in the damping (decrements here up to ~25 % per half cycle at 15 deg, as in
    # ship roll decays), so the 2 % is the tolerance.
    omega = 2 * math.pi / 10.0

    def rhs(_, y):
        return [y[1], -2 * zeta * omega * y[1] - quadratic * y[1] * abs(y[1]) - omega ** 2 * y[0]]

    t = np.linspace(0.0, 200.0, 40001)
    solution = solve_ivp(rhs, (0.0, 200.0), [math.radians(15.0), 0.0], t_eval=t, rtol=1e-11,
                         atol=1e-13)
    d = analyse_decay(t, solution.y[0])
    assert d.damping_ratio == pytest.approx(zeta, rel=0.02)
    assert d.quadratic_damping(1.0) == pytest.approx(quadratic, rel=0.02)
    assert d.linear_damping(1.0) == pytest.approx(2 * zeta * omega, rel=0.02)
    # Equivalent linear damping at 10 deg, from its definition.
    expected = 2 * zeta * omega + 8 / (3 * math.pi) * omega * math.radians(10.0) * quadratic
    assert d.equivalent_linear_damping(1.0, math.radians(10.0)) == pytest.approx(expected,
                                                                                 rel=0.02)


def test_too_short_a_record_is_refused():
    t = np.linspace(0.0, 8.0, 801)
    with pytest.raises(DecayError, match="peaks"):
        analyse_decay(t, 0.1 * np.cos(2 * math.pi * t / 10.0))
    with pytest.raises(DecayError, match="finite"):
        analyse_decay(t, np.full_like(t, np.nan))


def test_a_listed_decay_is_analysed_about_its_final_heel():
    """The linear decay of the first test about a list of 0.5 deg (an off-centre weight): the
    analysis finds the list (from the record's last three extrema, where the swing has decayed
    to 2 % of its start: (1 - r)^2 / 4 of it remains, within 2e-3 deg of 0.5 deg) and the same
    period (rel 1e-3) and a (rel 3e-3: the residual heel shifts the late, small peaks by
    +-delta, their decrements by 2 delta / phi_m; measured 1.5e-3)."""
    omega, zeta = 2 * math.pi / 10.0, 0.05
    damped = omega * math.sqrt(1 - zeta ** 2)
    t = np.arange(0.0, 120.0, 0.005)
    swing = math.radians(10.0) * np.exp(-zeta * omega * t) * np.cos(damped * t)
    about_zero = analyse_decay(t, swing)
    listed = analyse_decay(t, swing + math.radians(0.5))
    assert math.degrees(listed.mean_heel) == pytest.approx(0.5, abs=2e-3)
    assert about_zero.mean_heel == 0.0
    assert listed.period == pytest.approx(about_zero.period, rel=1e-3)
    assert listed.a == pytest.approx(about_zero.a, rel=3e-3)


def test_first_cycles_and_negative_damping_are_reported():
    """A growing oscillation (zeta = -0.01) is flagged; the period of the first two cycles of a
    record whose later cycles are slower is that of the start (reference: the chirp's own
    cycle lengths, 10 s then 14 s: first_period 10 s within 1e-3)."""
    omega = 2 * math.pi / 10.0
    t = np.arange(0.0, 100.0, 0.005)
    growing = math.radians(2.0) * np.exp(0.01 * omega * t) * np.cos(omega * t)
    assert analyse_decay(t, growing).negative_damping
    # 4 cycles of 10 s, then cycles of 14 s, decaying
    phase = np.where(t < 40.0, omega * t, 8 * math.pi + 2 * math.pi / 14.0 * (t - 40.0))
    chirp = math.radians(10.0) * np.exp(-0.01 * t) * np.cos(phase)
    d = analyse_decay(t, chirp)
    assert d.first_period == pytest.approx(10.0, rel=1e-3)
    assert d.period > 11.0 and d.mean_heel == 0.0
