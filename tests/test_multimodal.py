"""The linear multimodal tank water (coupling.dynamics.multimodal): one mode against the
first-mode oscillator, the static free-surface moment against rho g i_t phi, the forced
steady state against linear modal theory, and energy conservation of free sloshing."""
import math

import numpy as np
import pytest

from coupling.dynamics.fluids import FrozenWater, Tank, impulsive_roll_inertia
from coupling.dynamics.ladder import make_fluid
from sloshing import TankMotion

G = 9.81
# de Kat's compartment (31.76 m wide, 82.5 m long, floor 4.8 m below G).
DEKAT = dict(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8)


class Prescribed:
    """A prescribed tank motion in the ``table(times)`` form the water models take:
    ``motion(t)`` returns (roll, roll_rate, roll_acc, sway_acc, heave_acc)."""

    def __init__(self, motion):
        self.motion = motion

    def table(self, times):
        return np.array([(t,) + tuple(self.motion(t)) for t in times])


def harmonic(roll_amplitude, sway_amplitude, omega, heave_acc=0.0):
    """Roll phi_a sin(omega t) and sway Y_a sin(omega t) (rad, m)."""
    def motion(t):
        s, c = math.sin(omega * t), math.cos(omega * t)
        return (roll_amplitude * s, roll_amplitude * omega * c, -roll_amplitude * omega ** 2 * s,
                -sway_amplitude * omega ** 2 * s, heave_acc)
    return motion


def run(fluids, motion, duration, interval, record=None):
    """Advance every model along ``motion`` in steps of ``interval`` (s), started at rest in the
    initial heel; returns the times and, per model, the loads at the end of each step."""
    path = Prescribed(motion)
    for fluid in fluids:
        fluid.start(TankMotion(*motion(0.0)))
    times, loads = [], [[] for _ in fluids]
    steps = round(duration / interval)
    for i in range(steps):
        t0, t1 = i * interval, (i + 1) * interval
        state = TankMotion(*motion(t1))
        times.append(t1)
        for fluid, out in zip(fluids, loads):
            fluid.advance(t0, t1, path)
            out.append(fluid.loads(state))
        if record is not None:
            record(t1)
    return np.array(times), [np.array(out) for out in loads]


# ---- one mode: the oscillator -------------------------------------------------------------------
def test_one_mode_is_the_oscillator_but_for_the_frozen_modes_inertia():
    # Reference: OscillatorWater. With the heave modulation off, one mode is the oscillator's
    # slider by construction (same masses, heights, frequency, forcing and substeps); the only
    # difference is the fixed part's roll inertia, larger by the frozen modes' potential-flow
    # inertia sum_(n >= 3) mu_n a_n^2 (module docstring), so the moments differ by exactly
    # -frozen_inertia * roll_acc. A forced roll, sway and heave of an off-centre 16 m tank for
    # 60 s: the slider states identical to the bit (measured: 0 difference), the loads with that
    # term added back to 1e-13 relative (rounding of the add-back; measured 3e-16).
    tank = Tank(**DEKAT, fill_depth=16.0, center_y=3.0)
    oscillator = make_fluid("oscillator", tank, G)
    multimodal = make_fluid("multimodal", tank, G, modes=1, heave_modulation=False)
    base = harmonic(math.radians(2.0), 0.5, 0.8)

    def motion(t):
        roll, rate, acc, sway, _ = base(t)
        return roll + 0.01, rate, acc, sway, 0.3 * math.sin(1.3 * t)

    records = []
    times, (expected, got) = run([oscillator, multimodal], motion, 60.0, 0.1,
                                 record=lambda t: records.append(
                                     (oscillator.displacement - multimodal.displacement[0],
                                      oscillator.velocity - multimodal.velocity[0])))
    assert np.all(np.array(records) == 0.0)
    roll_acc = np.array([motion(t)[2] for t in times])
    got[:, 2] += multimodal.frozen_inertia * roll_acc
    np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-13 * np.abs(expected).max())
    assert multimodal.frozen_inertia > 0.0


def test_heave_modulation_changes_the_one_mode_model_at_second_order_only():
    # With the modulation on, the stiffness is multiplied by G_s / g = cos(phi) - phi_d^2 z_s / g
    # for a centred tank in pure roll: 1 + O(phi^2). The largest moment difference from the
    # unmodulated model, relative to the largest moment, must then fall by 4 when the roll
    # amplitude is halved (measured 4.00): between 3.6 and 4.4 (the next term is O(phi^2) of it).
    tank = Tank(**DEKAT, fill_depth=16.0)
    differences = []
    for amplitude in (4.0, 2.0):
        on = make_fluid("multimodal", tank, G, modes=1)
        off = make_fluid("multimodal", tank, G, modes=1, heave_modulation=False)
        _, (a, b) = run([on, off], harmonic(math.radians(amplitude), 0.0, 0.9), 60.0, 0.1)
        differences.append(np.max(np.abs(a[:, 2] - b[:, 2])) / np.max(np.abs(b[:, 2])))
    assert 3.6 < differences[0] / differences[1] < 4.4


# ---- static free-surface moment -----------------------------------------------------------------
def _free_surface_share(modes, fill, roll):
    tank = Tank(**DEKAT, fill_depth=fill)
    water = make_fluid("multimodal", tank, G, modes=modes)
    water.start(TankMotion(roll=roll))
    still = TankMotion(roll=roll)
    moment = water.loads(still)[2] - FrozenWater(tank, G).static_loads(still)[2]
    i_t = tank.length * tank.breadth ** 3 / 12.0
    return moment / (tank.density * G * i_t * math.sin(roll))


@pytest.mark.parametrize("fill", [1.0, 4.0, 16.0])
def test_static_free_surface_moment_tends_to_rho_g_it_phi(fill):
    # Reference: the free-surface moment rho g i_t phi (i_t = l b^3 / 12) of a level surface in
    # a wall-sided tank at small heel. The N-mode model carries sum_(odd n <= 2N-1) 96 / (n pi)^4
    # of it at any depth (m_n g^2 / omega_n^2 = rho g l b^3 8 / (n pi)^4): the partial sum to
    # 1e-12 (rounding; the model's level surface makes the moment exactly proportional to
    # sin(phi), phi = 1e-3 rad, 1.7e-7 from phi). Its deficit falls as N^-3, ~2 / (pi^4 N^3):
    # doubling N from 8 to 16 divides it by 8 within 3 % (the tail's next term is O(N^-2):
    # measured 7.95), at N = 16 it is below 1e-5 (measured 5.0e-6) and N^3 times it is
    # 2 / pi^4 within 1 % (measured 0.2 %).
    roll = 1e-3
    shares = {}
    for modes in (1, 2, 4, 8, 16):
        shares[modes] = _free_surface_share(modes, fill, roll)
        n = 2.0 * np.arange(1, modes + 1) - 1.0
        assert shares[modes] == pytest.approx(np.sum(96.0 / (math.pi * n) ** 4), rel=1e-12)
    deficit = {modes: 1.0 - share for modes, share in shares.items()}
    assert deficit[1] > deficit[2] > deficit[4] > deficit[8] > deficit[16] > 0.0
    assert deficit[8] / deficit[16] == pytest.approx(8.0, rel=0.03)
    assert deficit[16] < 1e-5
    assert deficit[16] * 16 ** 3 == pytest.approx(2.0 / math.pi ** 4, rel=0.01)


# ---- forced steady state against modal theory ---------------------------------------------------
def modal_steady_state(tank, modes, damping_ratio, omega, roll_amplitude, sway_amplitude, g):
    """Complex amplitudes (coefficient of e^(i omega t)) of the water's sway force and roll
    moment about G for roll phi_a sin(omega t) and sway Y_a sin(omega t) of a tank on the centre
    line, from the Lagrangian of linear modal theory with the modes above ``modes`` frozen
    (module docstring of coupling.dynamics.multimodal; Faltinsen & Timokha 2009, ch. 5),
    written here from its potential-flow coefficients, not from the model's sliders."""
    b, h, rho, l = tank.breadth, tank.fill_depth, tank.density, tank.length
    n = 2.0 * np.arange(1, 4001) - 1.0
    k = n * math.pi / b
    t = np.tanh(k * h)
    sign = (-1.0) ** ((n - 1) // 2)
    mu = rho * l * b / (2 * k * t)                         # modal mass
    lam = rho * l * 2 * sign / k ** 2                      # rho l integral y' sin(k y') dy'
    a = -(8 * sign / (k ** 2 * b)) * (1 - 1 / np.cosh(np.minimum(k * h, 700.0)))
    w2 = g * k * t
    kept = slice(0, modes)
    mass = rho * l * b * h
    surface_z = tank.floor_z + h                           # O above G
    centroid_z = tank.floor_z + 0.5 * h
    a_n = 0.5 * mass * h + np.sum(lam[kept] * a[kept])     # u phi_d coefficient, modes kept
    inertia = impulsive_roll_inertia(b, h, rho, l) + np.sum(mu[modes:] * a[modes:] ** 2)
    s = 1j * omega
    roll = -1j * roll_amplitude                            # sin(omega t) = Re(-i e^(i omega t))
    sway = -1j * sway_amplitude
    u = s * (sway - surface_z * roll)                      # horizontal velocity of O
    lam, mu, a, w2 = lam[kept], mu[kept], a[kept], w2[kept]
    denominator = w2 - omega ** 2 + 2j * damping_ratio * np.sqrt(w2) * omega
    r = (-(lam / mu) * s * u + a * s ** 2 * roll - g * (lam / mu) * roll) / denominator
    r_d = s * r
    momentum = mass * u + s * roll * a_n + np.sum(lam * (r_d - a * s * roll))
    roll_momentum = (-surface_z * momentum + u * a_n + inertia * s * roll
                     - np.sum(a * lam * u + a * mu * (r_d - a * s * roll)))
    force = -s * momentum
    moment = -s * roll_momentum + mass * g * centroid_z * roll - g * np.sum(lam * r)
    return force, moment


def _fitted(times, values, omega):
    """Complex amplitude at omega of ``values`` (least squares with a constant, whole periods)."""
    basis = np.column_stack([np.cos(omega * times), np.sin(omega * times), np.ones_like(times)])
    c, s_, _ = np.linalg.lstsq(basis, values, rcond=None)[0]
    return c - 1j * s_                                     # c cos + s sin = Re((c - i s) e^(iwt))


@pytest.mark.parametrize("fill, frequency, roll_deg, sway_m", [
    (16.0, "first", 0.05, 0.0),         # at the first resonance
    (16.0, "third", 0.05, 0.0),         # at the third mode's resonance
    (16.0, 0.5, 0.05, 0.0),             # well below the first
    (4.0, "first", 0.0, 0.01),          # sway at resonance, shallower fill
    (4.0, 1.3, 0.05, 0.01),             # roll and sway between the first and third modes
])
def test_forced_response_matches_the_modal_steady_state(fill, frequency, roll_deg, sway_m):
    # Reference: the analytic steady state of linear modal theory (modal_steady_state above),
    # four modes, damping ratio 0.1 (the transients decay as exp(-zeta omega_1 t): e^-16 or
    # less of the response by the fitting window), the motion small (0.05 deg, 1 cm) so the
    # model's exact kinematics and heave-modulated stiffness are linear to ~phi^2 / zeta
    # ~ 8e-6. The roll moment's and sway force's amplitude at the forcing frequency, fitted
    # over the last 8 periods, within 2e-5 of the reference's magnitude (measured at most
    # 6.3e-6, at the first resonance; RK4 at 50 substeps per period of the fastest mode adds
    # ~1e-7). Leaving out the frozen modes' inertia (the oscillator's choice) errs by 1.3e-5 to
    # 2.8e-4 in the roll cases; a slider 1 cm too high by 5e-4 to 3e-3.
    tank = Tank(**DEKAT, fill_depth=fill)
    modes, zeta = 4, 0.1
    water = make_fluid("multimodal", tank, G, modes=modes, damping_ratio=zeta)
    if frequency == "first":
        omega = float(water.omega[0])
    elif frequency == "third":
        omega = float(water.omega[1])
    else:
        omega = frequency * float(water.omega[0])
    roll_amplitude = math.radians(roll_deg)
    period = 2 * math.pi / omega
    settle = 16.0 / (zeta * float(water.omega[0]))
    duration = period * (math.ceil(settle / period) + 8)
    interval = period / 40
    times, (loads,) = run([water], harmonic(roll_amplitude, sway_m, omega), duration, interval)
    window = times > duration - 8 * period - 1e-9
    force, moment = modal_steady_state(tank, modes, zeta, omega, roll_amplitude, sway_m, G)
    fitted_moment = _fitted(times[window], loads[window, 2], omega)
    fitted_force = _fitted(times[window], loads[window, 0], omega)
    assert abs(fitted_moment - moment) < 2e-5 * abs(moment)
    assert abs(fitted_force - force) < 2e-5 * abs(force)


def test_the_modes_resonate_at_the_finite_depth_frequencies():
    # Reference: omega_n^2 = (n pi g / b) tanh(n pi h / b), odd n (exact linear dispersion):
    # to rounding (rel 1e-14).
    tank = Tank(**DEKAT, fill_depth=4.0)
    water = make_fluid("multimodal", tank, G, modes=5)
    n = np.array([1, 3, 5, 7, 9])
    expected = np.sqrt(n * math.pi * G / tank.breadth * np.tanh(n * math.pi * 4.0 / tank.breadth))
    np.testing.assert_allclose(water.omega, expected, rtol=1e-14)


# ---- energy -----------------------------------------------------------------------------------
def _free_energy_drift(steps_per_period):
    """Largest relative energy change of undamped free sloshing over 100 s, and the number of
    RK4 substeps the model takes per 1 s advance."""
    tank = Tank(**DEKAT, fill_depth=16.0)
    water = make_fluid("multimodal", tank, G, modes=8, damping_ratio=0.0,
                       steps_per_period=steps_per_period)
    water.start(TankMotion(roll=math.radians(2.0)))      # released from a 2 deg level surface
    rest = Prescribed(lambda t: (0.0, 0.0, 0.0, 0.0, 0.0))
    energy = [water.energy(np.zeros(6))]
    for i in range(100):
        water.advance(float(i), float(i + 1), rest)
        energy.append(water.energy(np.zeros(6)))
    energy = np.array(energy)
    sloshing = energy[0] - FrozenWater(tank, G).energy(np.zeros(6))
    substeps = math.ceil(float(np.max(water.omega)) / (2 * math.pi) * steps_per_period)
    return np.max(np.abs(energy - energy[0])) / sloshing, substeps


def test_free_sloshing_conserves_its_energy_to_the_integrators_order():
    # Reference: the undamped modes in a tank at rest conserve their energy (earth frame, the
    # model's own energy(), here the slider and spring energy above the still water). RK4 on an
    # oscillator loses (omega dt)^6 / 72 of its energy per step, so over 100 s the relative
    # drift falls as dt^5: from 25 to 50 substeps per period of the fastest mode (16 and 31
    # substeps a second) by (31 / 16)^5 = 27.3, within 5 % (measured 27.3; 50 to 100: 29.5
    # against (61 / 31)^5 = 29.5); at the default 50 below 1e-6 (measured 7.9e-8).
    (coarse, coarse_steps), (fine, fine_steps) = _free_energy_drift(25), _free_energy_drift(50)
    assert fine < 1e-6
    assert coarse / fine == pytest.approx((fine_steps / coarse_steps) ** 5, rel=0.05)


def test_coupled_undamped_decay_conserves_energy_without_the_heave_modulation():
    # Reference: ship and water exchange energy but lose none (tests/test_coupling.py's 10 deg
    # decay of the de Kat box ship with a 16 m fill, no damping anywhere). Without the heave
    # modulation the sliders are conservative and the coupling's error is second order
    # (measured 3.9e-5 at 0.05 s, 9.1e-6 at 0.025 s, ratio 4.3): below 1e-4, falling by more
    # than 3. With it on, the modulated stiffness does work the ship does not see (module
    # docstring): measured 3.4e-3 at both steps, which the model accepts as an O(phi^2) term.
    from test_coupling import _undamped_energy
    errors = []
    for dt in (0.05, 0.025):
        energy = _undamped_energy("multimodal", 16.0, dt, damping_ratio=0.0,
                                  heave_modulation=False)
        errors.append(np.max(np.abs(energy - energy[0])) / energy[0])
    assert errors[0] < 1e-4 and errors[0] / errors[1] > 3.0


def test_the_case_keys_reach_the_model_and_bad_ones_are_one_line():
    """fluid.model = "multimodal" with fluid.modes from a case (the key round-trips in the
    resolved case); modes outside 1..200 are refused naming the field."""
    from conftest import DEKAT_4M_CASE
    from coupling.case import CaseError, parse_case
    from coupling.run.build import fluids_for, prepare
    text = DEKAT_4M_CASE + '\n[fluid]\nmodel = "multimodal"\nmodes = 3\n'
    case = parse_case(text.replace('builtin = "dekat-tanker"',
                                   'builtin = "dekat-tanker"\nradiation = "single-period"'))
    assert parse_case(case.to_toml()) == case
    (water,) = fluids_for(prepare(case))
    assert water.name == "multimodal" and len(water.amplitudes()) == 3
    with pytest.raises(CaseError) as error:
        parse_case(text.replace("modes = 3", "modes = 0"))
    assert "fluid.modes = 0" in str(error.value) and "\n" not in str(error.value)
