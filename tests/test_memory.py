"""Radiation memory (ship.memory): the Cummins equation of the sway-heave-roll ship.

References (each test names its own):
* the transform pair K(t) = (2/pi) int B cos, B = int K cos, A = A_inf - (1/omega) int K sin
  (Ogilvie 1964) - exact identities, checked on the BEM table of the de Kat box and on a kernel
  with a closed-form transform;
* the constant-coefficient model of ship.dynamics (today's equations) as the limit K = 2 B
  delta(t);
* the frequency-domain solution (-omega^2 (M + A(omega)) + i omega B(omega) + C) x = X zeta_a with
  the BEM's own A, B and excitation at each wave period;
* the Laplace-domain characteristic equation s^2 (M + A_inf) + s K^(s) + C = 0 of the same
  kernel for a free decay (its roots are the modes of the convolution equation).
"""
import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad, simpson

from ship import (Sea, ShipIntegrator, ShipState, WaveForcing, analyse_decay, harmonic_response,
                  simulate_ship)
from ship.dekat import PUBLISHED, dekat_hull
from ship.memory import MemoryConvolution, RadiationMemory, _tail_profile
from ship.radiation import first_irregular_frequency
from ship.strip import _symmetric_section_coefficients, strip_theory_ship

MASS, VCG, ROLL_PERIOD = PUBLISHED["displacement"][0], PUBLISHED["vcg"][0], 10.0
PAIRS = ((0, 0), (1, 1), (2, 2), (0, 2))


@pytest.fixture(scope="module")
def hull():
    return dekat_hull()


@pytest.fixture(scope="module")
def memory_ship(hull):
    # The de Kat box (261.8 x 47.2 x 26.07 m at 16 m), no viscous damping (linear comparisons).
    return strip_theory_ship(hull, MASS, VCG, ROLL_PERIOD, ROLL_PERIOD, 0.0, radiation="memory")


@pytest.fixture(scope="module")
def single_ship(hull):
    return strip_theory_ship(hull, MASS, VCG, ROLL_PERIOD, ROLL_PERIOD, 0.0)


def pair_scale(matrices):
    """sqrt(|M_ii M_jj|) of (n, 3, 3) matrices: the scale of entry ij across mixed units."""
    diagonal = np.abs(np.diagonal(matrices, axis1=-2, axis2=-1))
    return np.sqrt(diagonal[..., :, None] * diagonal[..., None, :])


# ---- 1. the transforms -------------------------------------------------------------------------

def test_kernel_back_transforms_to_the_bem_coefficients_of_the_dekat_box(memory_ship):
    # B(omega) = int_0^Tc K cos and A(omega) = A_inf - (1/omega) int_0^Tc K sin of the truncated
    # kernel against the BEM table it was made from, at the table frequencies from 0.1 rad/s
    # (below, the heave kernel's 1/t^2 tail cut at Tc = 112 s shows: 1-6 % at 0.024-0.07
    # rad/s, periods beyond 90 s) and outside +-0.05 rad/s of the first irregular frequency
    # (0.911 rad/s).
    # B: within 1 % of sqrt(B_ii B_jj) at the frequency, or of 5 % of its peak over the table
    # where B is smaller (heave falls to 1e-4 of its peak above 1.6 rad/s, where the BEM's
    # values are noise, some negative). Measured: sway 1.2e-4, roll 2.2e-3, sway-roll 1.1e-3,
    # heave 6.4e-3 (where B33 is below 5 % of its peak: the truncation ripple, 3e-4 of the peak).
    # A: within 1 % of sqrt(A_ii A_jj) at the frequency or of the same for A_inf if larger
    # (sway added mass dips to 14 % of A_inf near 1 rad/s and A24 changes sign). Measured sway
    # 2.6e-3, heave 3.0e-3, roll 4.8e-4, sway-roll 1.3e-3: the spread of Ogilvie's A_inf over
    # omega, i.e. how far the BEM table obeys Kramers-Kronig.
    memory = memory_ship.model.memory
    omega = memory.frequencies
    irregular = first_irregular_frequency(47.2, memory_ship.model.draft)
    use = (omega >= 0.1) & (np.abs(omega - irregular) >= 0.05)
    assert use.sum() >= 60
    damping, added = memory.damping[use], memory.added_mass[use]
    b_scale = np.maximum(pair_scale(damping), 0.05 * pair_scale(memory.damping).max(axis=0))
    b_error = np.abs(memory.damping_from_kernel(omega[use]) - damping) / b_scale
    a_scale = np.maximum(pair_scale(added), pair_scale(memory.infinite_added_mass))
    a_error = np.abs(memory.added_mass_from_kernel(omega[use]) - added) / a_scale
    for i, j in PAIRS:
        assert b_error[:, i, j].max() < 0.01, (i, j)
        assert a_error[:, i, j].max() < 0.01, (i, j)
    # The heave couplings are zero in the table (symmetric section) and stay zero.
    assert np.all(memory.kernel[:, 1, [0, 2]] == 0.0)
    # Ogilvie's A_inf estimates over the upper half of the table agree within 0.5 % of
    # sqrt(A_inf,ii A_inf,jj) (measured 0.26 % sway, 0.05 % heave and roll).
    assert np.max(memory.consistency["infinite_added_mass_spread"]) < 0.005
    # The cutoff criterion: at the cutoff every entry is below 1e-3 of its largest |K| (the
    # heave tail sets it, 112 s; sway and roll are there below 1e-4).
    largest = np.abs(memory.kernel).max(axis=0)
    for i, j in PAIRS:
        assert abs(memory.kernel[-1, i, j]) <= 1e-3 * largest[i, j]
    assert 60.0 < memory.cutoff < 200.0


def test_kernel_at_zero_is_the_integral_of_the_damping_with_its_tail(memory_ship):
    # K(0) = (2/pi) int_0^inf B d omega: Simpson on the BEM table (with B(0) = 0) plus the tail
    # B(W) (W/omega)^3, integral B(W) W / 2, independently of the transform's closed forms.
    # Within 0.5 % of sqrt(K_ii(0) K_jj(0)) (the table is 0.024 rad/s apart); measured 1e-5.
    # The tail is 14 % of K(0) in sway and roll.
    memory = memory_ship.model.memory
    omega = np.concatenate([[0.0], memory.frequencies])
    damping = np.concatenate([np.zeros((1, 3, 3)), memory.damping])
    top = omega[-1]
    expected = 2.0 / math.pi * (simpson(damping, x=omega, axis=0) + damping[-1] * top / 2.0)
    scale = pair_scale(expected)
    for i, j in PAIRS:
        assert memory.kernel[0, i, j] == pytest.approx(expected[i, j], abs=5e-3 * scale[i, j])


def test_tail_transform_matches_quadrature():
    # The tail's cosine transform int_W^inf (W/omega)^n cos(omega t) d omega = W x^(n-1)
    # int_x^inf cos(u) u^-n du (x = W t) by the recursion from Ci and Si, against QUADPACK's
    # Fourier-integral rule (qawf); rel 1e-7 (QUADPACK's own tolerance is ~1e-10).
    top = 1.9
    for power in (2, 3, 4):
        for t in (0.0, 0.01, 0.3, 1.0, 7.5, 40.0):
            profile = top * float(_tail_profile(np.array([top * t]), power)[0])
            if t == 0.0:
                expected = top / (power - 1)
            else:
                expected, _ = quad(lambda w: (top / w) ** power, top, np.inf, weight="cos",
                                   wvar=t, limlst=200)
            assert profile == pytest.approx(expected, rel=1e-7, abs=1e-12)


def test_closed_form_kernel_is_recovered_from_its_coefficients():
    # K(t) = (1 - t) e^(-t) (s^-1 units) has B(omega) = 2 omega^2 / (1 + omega^2)^2 (B(0) = 0,
    # tail 2/omega^2: power 2) and A(omega) - A_inf = (1 - omega^2) / (1 + omega^2)^2 (Laplace
    # transform 1/(1 + s) - 1/(1 + s)^2 at s = i omega). From 200 frequencies, 0.2 to 40 rad/s:
    # K within 1e-3 of K(0) (measured 6e-4: the spline's slope at 0 rad/s, where the true B is
    # flat, and the tail B(W)(W/omega)^2, 2/W^2 = 1e-3 off B), A_inf within 1e-3 of 5 (measured
    # 6e-7).
    omega = np.linspace(0.2, 40.0, 200)
    profile = 2.0 * omega ** 2 / (1.0 + omega ** 2) ** 2
    scale = np.diag([1.0, 2.0, 3.0])
    damping = profile[:, None, None] * scale
    added = (5.0 + (1.0 - omega ** 2) / (1.0 + omega ** 2) ** 2)[:, None, None] * scale
    memory = RadiationMemory.from_coefficients(omega, added, damping, tail_power=2,
                                               tolerance=1e-4)
    t = np.linspace(0.0, 15.0, 301)
    exact = (1.0 - t) * np.exp(-t)
    for mode in range(3):
        k = memory.retardation(t)[:, mode, mode] / scale[mode, mode]
        assert np.max(np.abs(k - exact)) < 1e-3
    assert np.allclose(np.diag(memory.infinite_added_mass), 5.0 * np.diag(scale), rtol=1e-3)


# ---- 2. constant coefficients as memory ---------------------------------------------------------

def test_constant_coefficients_as_memory_reproduce_todays_decay(single_ship):
    # K = 2 B delta(t) kept as the instantaneous damping -B x_d: the same equations as today's
    # constant-coefficient model, only summed in another order, so the 300 s roll decay from
    # 10 deg agrees to rounding (measured 1e-16 rad): atol 1e-12 in every motion.
    model = single_ship.model
    memory = RadiationMemory.constant(model.added_mass, model.damping)
    as_memory = dataclasses.replace(model, added_mass=None, damping=None, memory=memory)
    state = ShipState(roll=math.radians(10.0), heave=0.2)
    today = simulate_ship(model, 0.05, 300.0, state)
    again = simulate_ship(as_memory, 0.05, 300.0, state)
    for name in ("sway", "heave", "roll", "roll_rate"):
        assert np.max(np.abs(getattr(again, name) - getattr(today, name))) < 1e-12, name


def test_a_short_kernel_reproduces_todays_decay(single_ship):
    # K(t) = B exp(-t^2 / 2 sigma^2) / (sigma sqrt(pi/2)), sigma = 0.05 s: int_0^inf K = B, and
    # B(omega) = B exp(-omega^2 sigma^2 / 2) (2.5e-4 below B at the roll frequency),
    # A(omega) = A_inf - B sigma sqrt(2/pi) (1 - (omega sigma)^2 / 3 + ...), so with A_inf =
    # A + B sigma sqrt(2/pi) the memory model is today's to (omega sigma)^2 / 2 ~ 5e-4 in
    # the damping. The convolution runs at dt = 0.01 s (5 steps per sigma). Expected: the linear
    # roll decay's period within 1e-4 and its mean decrement within 2e-3 of today's (measured
    # 6e-6 and 2e-4).
    model = single_ship.model
    sigma = 0.05
    times = np.arange(0.0, 8.0 * sigma + 1e-12, 0.0025)
    kernel = (np.exp(-0.5 * (times / sigma) ** 2) / (sigma * math.sqrt(0.5 * math.pi))
              )[:, None, None] * model.damping
    memory = RadiationMemory(model.added_mass + model.damping * sigma * math.sqrt(2.0 / math.pi),
                             times, kernel)
    short = dataclasses.replace(model, added_mass=None, damping=None, memory=memory)
    state = ShipState(roll=math.radians(5.0))
    today = analyse_decay(*_roll(simulate_ship(model, 0.01, 200.0, state)))
    memory_decay = analyse_decay(*_roll(simulate_ship(short, 0.01, 200.0, state)))
    assert memory_decay.period == pytest.approx(today.period, rel=1e-4)
    assert memory_decay.a == pytest.approx(today.a, rel=2e-3)


def _roll(history):
    return history.time, history.roll


# ---- 3. the integrator's history ---------------------------------------------------------------

def test_rewind_discards_the_last_step_of_the_history(memory_ship):
    # A predictor-corrector (coupling.dynamics.coupled) steps, rewinds and steps again from the same
    # state: with the history's last record dropped on rewind, the run is bit for bit the plain
    # run's.
    model = memory_ship.model
    start = ShipState(roll=math.radians(5.0), sway_velocity=0.1)
    plain = ShipIntegrator(model, 0.05, start)
    twice = ShipIntegrator(model, 0.05, start)
    for _ in range(200):
        plain.step()
        t0, s0 = twice.time, twice.state.copy()
        twice.step()
        twice.derivative(twice.time, twice.state)       # as the coupling asks after a step
        twice.rewind(t0, s0)
        twice.step()
    assert np.array_equal(plain.state, twice.state)
    assert plain.steps == twice.steps == 200
    assert np.array_equal(plain.memory_force(plain.time + 0.025, plain.state),
                          twice.memory_force(twice.time + 0.025, twice.state))


@pytest.mark.parametrize("stored", [10, 3000])
def test_convolution_at_an_arbitrary_stage_matches_the_rk4_ones(memory_ship, stored):
    # The three RK4 offsets (c = 0, 1/2, 1) use one precomputed product; any other c is summed
    # directly with K at those offsets. Both are the same trapezoid rule: at c = 0, 1/2, 1 the
    # two agree to rounding (1e-12 of the force), and off them the force is continuous
    # (c = 0.5 + 1e-4 within 1e-3 of the force). With a history shorter (10 steps) and longer
    # (3000 steps, 150 s) than the kernel (112 s).
    memory = memory_ship.model.memory
    rng = np.random.default_rng(3)
    convolution = MemoryConvolution(memory, 0.05, rng.normal(size=3))
    for _ in range(stored):
        convolution.push(rng.normal(size=3))
    velocity = rng.normal(size=3)
    for c in (0.0, 0.5, 1.0):
        fast = convolution.force(c, velocity)
        scale = np.abs(fast).max()
        direct = -(convolution._slow_sum(c)
                   + 0.5 * c * 0.05 * memory.retardation(0.0) @ velocity)
        assert np.allclose(fast, direct, rtol=0.0, atol=1e-12 * scale)
    near = convolution.force(0.5 + 1e-4, velocity)
    fast = convolution.force(0.5, velocity)
    assert np.allclose(near, fast, rtol=0.0, atol=1e-3 * np.abs(fast).max())


# ---- 4. the time-domain RAO --------------------------------------------------------------------

@pytest.mark.parametrize("period", [8.0, 9.0, 10.0, 11.0, 12.0, 14.0])
def test_time_domain_rao_with_memory_equals_the_frequency_domain_one(memory_ship, hull, period):
    # Regular beam waves of 2 cm (linear: hydrostatic nonlinearity ~1e-6), no viscous damping,
    # one memory model for every period (no per-period coefficients). Frequency domain: the
    # BEM's A(omega), B(omega) and excitation at this period, cleaned as in ship.strip, with
    # the rigid mass and the hull's linear stiffness. Time domain: dt = 0.1 s, the waves
    # ramped in over 10 periods (cosine) to keep the start-up small, 900 s, the harmonic fitted
    # over the last 5 periods (steady: the two last windows agree within 1e-3). Sway has no
    # restoring and, with memory, no damping at zero frequency, so the start-up leaves a
    # constant drift velocity: its amplitude is fitted on the sway velocity (omega |Y|).
    # Measured against the BEM: roll within 0.18 %, heave 0.23 %, sway 0.06 %, phases within
    # 0.003 rad (against the memory's own back-transforms 0.02 %: the rest is the Kramers-Kronig
    # consistency of the BEM table). 1 % and 0.01 rad allowed.
    model = memory_ship.model
    omega = 2.0 * math.pi / period
    added, damping, _ = _symmetric_section_coefficients(hull, model.draft, omega, model.vcg,
                                                        model.rho, model.g, memory_ship.panels)
    table = memory_ship.excitation([period])
    sea = Sea.regular(0.02, period)
    rigid = np.diag([model.mass, model.mass, model.roll_inertia])
    system = -omega ** 2 * (rigid + added) + 1j * omega * damping + model.stiffness
    expected = np.linalg.solve(system, table.coefficients(omega)[0] * 0.01)
    waves = WaveForcing(sea, table)
    ramp = 10.0 * period

    def ramped(t, state):
        return (0.5 - 0.5 * math.cos(math.pi * min(t / ramp, 1.0))) * waves.loads(t)

    integrator = ShipIntegrator(model, 0.1, external=ramped)
    record = [np.concatenate([[0.0], integrator.state])]
    while integrator.time < 900.0 - 1e-9:
        assert integrator.step()
        record.append(np.concatenate([[integrator.time], integrator.state]))
    record = np.array(record)
    time = record[:, 0]
    for mode, signal, scale, shift in ((0, record[:, 4], omega, 0.5 * math.pi),
                                       (1, record[:, 2], 1.0, 0.0),
                                       (2, record[:, 3], 1.0, 0.0)):
        fit = harmonic_response(time, signal, period)
        assert fit.steady, mode
        assert fit.amplitude / scale == pytest.approx(abs(expected[mode]), rel=0.01), mode
        assert math.remainder(fit.phase - shift - np.angle(expected[mode]), 2.0 * math.pi) \
            == pytest.approx(0.0, abs=0.01), mode


# ---- 5. the decay --------------------------------------------------------------------------------

def _newton(characteristic, root):
    """A root of the scalar function ``characteristic`` of complex s near ``root`` (Newton,
    central-difference slope)."""
    for _ in range(40):
        step = 1e-7
        slope = (characteristic(root + step) - characteristic(root - step)) / (2.0 * step)
        change = characteristic(root) / slope
        root -= change
        if abs(change) < 1e-13:
            break
    return root


def _memory_roll_root(model):
    """The roll root of det[s^2 (M + A_inf) + s K^(s) + C] = 0, K^(s) = int_0^Tc K e^(-s t) dt
    (Simpson on the table)."""
    memory = model.memory
    mass = np.diag([model.mass, model.mass, model.roll_inertia]) + memory.infinite_added_mass

    def characteristic(s):
        laplace = simpson(memory.kernel * np.exp(-s * memory.times)[:, None, None],
                          x=memory.times, axis=0)
        return np.linalg.det(s * s * mass + s * laplace + model.stiffness)

    return _newton(characteristic, complex(-0.0128, 2.0 * math.pi / ROLL_PERIOD))


def _single_period_roll_root(model):
    """The roll root of det[s^2 (M + A) + s B + C] = 0 with the constant A, B of the
    single-period model (its exact linear free decay)."""
    mass = np.diag([model.mass, model.mass, model.roll_inertia]) + model.added_mass
    return _newton(lambda s: np.linalg.det(s * s * mass + s * model.damping + model.stiffness),
                   complex(-0.0128, 2.0 * math.pi / ROLL_PERIOD))


def _decrement(root):
    """Log decrement per half cycle of the mode e^(s t): pi Re(-s) / Im(s)."""
    return math.pi * -root.real / root.imag


def _half_cycle_logs(model):
    history = simulate_ship(model, 0.05, 400.0, ShipState(roll=math.radians(2.0)))
    decay = analyse_decay(history.time, history.roll)
    return decay, -np.log(decay.peaks[1:] / decay.peaks[:-1])


def test_memory_decay_follows_the_laplace_root_of_the_convolution_equation(memory_ship,
                                                                          single_ship):
    """A free decay of x_dd (M + A_inf) + int K x_d + C x = 0 decays in its modes e^(s t), the
    roots of det[s^2 (M + A_inf) + s K^(s) + C] = 0; a single-period model's in those of
    det[s^2 (M + A) + s B + C] = 0. The linear decays of both from 2 deg (dt = 0.05 s, 400 s, no
    viscous damping) against their own roots: mean period within 2e-4 and the half-cycle log
    decrements from the fourth on within 1e-3 (measured: memory 3e-6 and 3.7e-4, single period
    2.3e-5 and 2.5e-4; the first cycles carry the sway start-up).
    The memory ship decays faster than the single-period one (coefficients at 10 s): a
    decaying oscillation e^(s t) sees the kernel at the complex frequency, B(omega) - sigma
    (A(omega) - A_inf + omega A'(omega)) to first order in sigma = -Re s. Reference for the
    ratio of the mean decrements: the ratio of the two roots' decrements, 1.02880 (measured
    from the decays 1.02873, 7e-5 off); rel 5e-4, 7x that, under the 1e-3 of each decrement
    since the means average the cycle-to-cycle scatter. Catches a convolution that drops or
    doubles part of the kernel, a decay whose memory is the 10 s coefficients' in disguise
    (ratio 1), or a wrong Laplace transform in the reference."""
    memory_root = _memory_roll_root(memory_ship.model)
    single_root = _single_period_roll_root(single_ship.model)
    decay, logs = _half_cycle_logs(memory_ship.model)
    single, single_logs = _half_cycle_logs(single_ship.model)
    assert decay.period == pytest.approx(2.0 * math.pi / memory_root.imag, rel=2e-4)
    assert np.allclose(logs[3:], _decrement(memory_root), rtol=1e-3, atol=0.0)
    assert single.period == pytest.approx(2.0 * math.pi / single_root.imag, rel=2e-4)
    assert np.allclose(single_logs[3:], _decrement(single_root), rtol=1e-3, atol=0.0)
    assert np.mean(logs[3:]) / np.mean(single_logs[3:]) == pytest.approx(
        _decrement(memory_root) / _decrement(single_root), rel=5e-4)


def test_regression_memory_roll_root_of_the_dekat_box(memory_ship):
    """Regression (a recorded number, no independent reference): the roll root of the memory
    model of the de Kat box, s = -0.0133183 + 0.6284595i, period 9.997757 s, decrement per half
    cycle 0.0665767. rel 1e-5 on both: far above rounding and the Newton iteration's 1e-13,
    20x below the memory model's departure from the single-period one (period -2.2e-4,
    decrement +2.9 %). Catches a change of the kernel (its BEM table, truncation, tail) or of
    the Laplace transform that moves the memory decay and its reference together, which the
    decay test cannot see."""
    root = _memory_roll_root(memory_ship.model)
    assert 2.0 * math.pi / root.imag == pytest.approx(9.997757, rel=1e-5)
    assert _decrement(root) == pytest.approx(0.0665767, rel=1e-5)


def test_calibration_check_memory_model_keeps_the_sized_10_s_period(memory_ship, single_ship):
    """Calibration check: the roll inertia was sized to give the single-period model (A, B at
    10 s) a 10 s damped period of its linearised coupled equations (rel 1e-9: the sizing's
    own solve, measured 1e-15). With memory the period takes A(omega), B(omega) at its own
    frequency (fixed point) from the kernel's back-transforms, whose roll added inertia is
    the BEM's within 4.8e-4 (the back-transform test); the period moves 1.9e-4 per 1e-3 of
    added mass (measured), so by 1e-4 from it, plus the damping's share: rel 2e-4 (measured
    10.00042 s, 4.2e-5). The undamped uncoupled natural periods of both agree within 1e-3
    (measured 3.1e-4: the memory's A(omega) at 9.87 s against A at 10 s). Catches a period
    taken at A_inf with B(10 s) (10.098 s, +1 %) or without the radiation damping (9.868 s,
    -1.3 %), or a fixed point that does not converge."""
    assert single_ship.model.damped_roll_period() == pytest.approx(ROLL_PERIOD, rel=1e-9)
    assert memory_ship.model.damped_roll_period() == pytest.approx(ROLL_PERIOD, rel=2e-4)
    assert memory_ship.model.natural_period("roll") == pytest.approx(
        single_ship.model.natural_period("roll"), rel=1e-3)


def test_added_mass_other_than_a_inf_is_refused_with_memory(single_ship):
    from ship import HullError
    model = single_ship.model
    memory = RadiationMemory.constant(model.added_mass, model.damping)
    with pytest.raises(HullError, match="infinite-frequency"):
        dataclasses.replace(model, added_mass=2.0 * model.added_mass, memory=memory)
    with pytest.raises(HullError, match="radiation"):
        strip_theory_ship(dekat_hull(), MASS, VCG, ROLL_PERIOD, radiation="cummins")


def test_coupled_predictor_corrector_stays_second_order_with_memory(memory_ship, hull):
    # coupling.dynamics.coupled steps the ship twice a step (predictor, rewind, corrector); the memory's
    # history must drop the predictor's record. With the oscillator tank model (16 m fill in de
    # Kat's compartment) on the memory ship, halving the step divides the largest roll error
    # over 60 s (against dt = 0.0125 s) by ~4, as without memory (tests/test_coupling.py):
    # measured 3.96 and 4.16, more than 3.5 required. (The trapezoid convolution is second
    # order itself.)
    from coupling.dynamics.coupled import CoupledShip, simulate_coupled
    from coupling.dynamics.fluids import Tank
    from coupling.dynamics.ladder import make_fluid
    tank = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=16.0)
    model = dataclasses.replace(memory_ship.model, draft=hull.draft(MASS + tank.mass))
    runs = {}
    for dt in (0.2, 0.1, 0.05, 0.0125):
        coupled = CoupledShip(model, [make_fluid("oscillator", tank, 9.81)], dt,
                              ShipState(roll=math.radians(10.0)))
        history = simulate_coupled(coupled, 60.0)
        assert history.status == "done"
        runs[dt] = history.state[:, 2]
    reference = runs[0.0125]
    errors = [np.max(np.abs(runs[dt] - reference[::round(dt / 0.0125)]))
              for dt in (0.2, 0.1, 0.05)]
    assert errors[0] / errors[1] > 3.5 and errors[1] / errors[2] > 3.5
