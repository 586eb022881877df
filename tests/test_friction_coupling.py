"""Bed friction from the case file to the solver: the fluid keys manning_s_m13 and
laminar_viscosity_m2_s parse, round-trip, are refused when negative or not finite, reach
sloshing.Glimm1D through SweWater, and the laminar drag damps a sloshing mode at the rate linear
theory gives without ever reversing the flow by itself."""
import math

import numpy as np
import pytest

from conftest import DEKAT_4M_CASE
from coupling.case import CaseError, FluidCase, parse_case, with_overrides
from coupling.dynamics.fluids import SweWater, Tank
from coupling.dynamics.ladder import make_fluid
from coupling.run.build import fluids_for, prepare
from sloshing.glimm1d import DEFAULT_CFL

G = 9.81
FRICTION = DEKAT_4M_CASE + "[fluid]\nmanning_s_m13 = 0.012\nlaminar_viscosity_m2_s = 7.5e-4\n"

# A small tank for the physics: 1 m wide, 2 cm deep (h/b = 0.02, long waves), first mode
# omega_0 = pi sqrt(g h) / b = 1.39 rad/s (period 4.5 s).
BREADTH, DEPTH = 1.0, 0.02
SMALL_TANK = Tank(breadth=BREADTH, length=1.0, height=0.2, floor_z=0.0, fill_depth=DEPTH)
OMEGA_0 = math.pi * math.sqrt(G * DEPTH) / BREADTH
K = math.pi / BREADTH


def test_friction_keys_parse_and_round_trip():
    case = parse_case(FRICTION)
    assert case.fluid.manning_s_m13 == 0.012
    assert case.fluid.laminar_viscosity_m2_s == 7.5e-4
    text = case.to_toml()
    assert "manning_s_m13 = 0.012\n" in text and "laminar_viscosity_m2_s = 0.00075\n" in text
    assert parse_case(text) == case


def test_friction_defaults_off_and_cfl_default_is_the_solvers():
    fluid = parse_case(DEKAT_4M_CASE).fluid
    assert fluid.manning_s_m13 == 0.0 and fluid.laminar_viscosity_m2_s == 0.0
    assert FluidCase().cfl == DEFAULT_CFL == fluid.cfl
    water = SweWater(SMALL_TANK)
    assert water.solver.cfl == DEFAULT_CFL
    assert water.solver.manning == 0.0 and water.solver.laminar_viscosity == 0.0


@pytest.mark.parametrize("key, value, shown", [
    ("manning_s_m13", "-0.01", "fluid.manning_s_m13 = -0.01 s/m^(1/3)"),
    ("laminar_viscosity_m2_s", "-1e-6", "fluid.laminar_viscosity_m2_s = -1e-06 m2/s"),
    ("manning_s_m13", "nan", "fluid.manning_s_m13 = nan"),
    ("laminar_viscosity_m2_s", "inf", "fluid.laminar_viscosity_m2_s = inf"),
])
def test_bad_friction_is_named(key, value, shown):
    with pytest.raises(CaseError) as error:
        parse_case(DEKAT_4M_CASE + f"[fluid]\n{key} = {value}\n")
    assert shown in str(error.value) and "finite" in str(error.value)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize("value", [-1.0, math.nan, math.inf])
def test_bad_friction_override_is_named_with_unit_and_range(value):
    # Overrides skip the TOML number check, so _validate itself must refuse nan and inf.
    case = parse_case(DEKAT_4M_CASE)
    with pytest.raises(CaseError, match=r"fluid\.laminar_viscosity_m2_s = .* m2/s: must be "
                                        r"finite and >= 0"):
        with_overrides(case, fluid__laminar_viscosity_m2_s=value)


def test_case_friction_reaches_the_solver():
    fluids = fluids_for(prepare(parse_case(FRICTION)))
    assert len(fluids) == 1 and isinstance(fluids[0], SweWater)
    assert fluids[0].solver.manning == 0.012
    assert fluids[0].solver.laminar_viscosity == 7.5e-4
    assert fluids[0].solver.cfl == DEFAULT_CFL


def _first_mode_run(viscosity, amplitude, periods, samples=200, cells=64):
    """The small tank released from rest with a first-mode surface tilt (surface up at +y),
    fixed frame. Returns times, surface-mode amplitude A (m), velocity-mode amplitude B (m/s)
    of eta = A sin(k y), u = B cos(k y), and the smallest and largest cell velocity seen."""
    water = make_fluid("swe1d", SMALL_TANK, G, n_cells=cells, laminar_viscosity=viscosity)
    y = water.solver.cell_y
    water.depth = DEPTH * (1.0 + amplitude * np.sin(K * y))
    water.velocity = np.zeros(cells)
    times = np.linspace(0.0, periods * 2.0 * math.pi / OMEGA_0, samples + 1)
    surface, flow = [], []
    low, high = 0.0, 0.0
    for i, t in enumerate(times):
        if i:
            water.advance(times[i - 1], t, None)
            low, high = min(low, water.velocity.min()), max(high, water.velocity.max())
        surface.append(2.0 / cells * np.sum((water.depth - DEPTH) * np.sin(K * y)))
        flow.append(2.0 / cells * np.sum(water.velocity * np.cos(K * y)))
    return times, np.array(surface), np.array(flow), low, high


def test_laminar_drag_damps_sloshing_at_the_linear_rate():
    # Reference: linearised depth-averaged equations with the drag, eta_t + h u_y = 0,
    # u_t + g eta_y = -r u, r = 3 nu / h^2, give for the mode A'' + r A' + omega_0^2 A = 0:
    # amplitude ~ exp(-r t / 2) = exp(-3 nu t / (2 h^2)) (exactly, for r < 2 omega_0), so the
    # mode energy g A^2 + h B^2 decays as exp(-r t) on average over whole periods. Here
    # r / omega_0 = 0.054 (weak drag), 1 % surface amplitude (linear), three periods.
    # Tolerance 5 % of r: the energy dips only while the water moves (dE/dt = -2 r h B^2), a
    # ripple of relative size r / omega_0 over 3 periods, plus the random-choice sampling
    # noise; the frictionless run (same sampling sequence) must keep its energy to within 1 %
    # of that rate (the scheme itself is not what damps the mode).
    viscosity = 1.0e-5
    rate = 3.0 * viscosity / DEPTH ** 2
    slopes = {}
    for nu in (0.0, viscosity):
        t, surface, flow, _, _ = _first_mode_run(nu, amplitude=0.01, periods=3)
        energy = G * surface ** 2 + DEPTH * flow ** 2
        slopes[nu] = np.polyfit(t, np.log(energy), 1)[0]
    assert abs(slopes[0.0]) < 0.01 * rate
    assert slopes[viscosity] < slopes[0.0]
    assert slopes[viscosity] - slopes[0.0] == pytest.approx(-rate, rel=0.05)


def test_strong_laminar_drag_never_reverses_the_flow():
    # r = 3 nu / h^2 = 100 omega_0, and r dt ~ 2.3 per solver step (an explicit drag
    # u (1 - r dt) would reverse every velocity each step). Linear theory, overdamped: the tilt
    # creeps back without overshoot and the water keeps flowing one way (towards -y, B <= 0),
    # where the frictionless tank has swung through (its surface mode crosses zero within
    # half a period and the flow reverses).
    viscosity = 100.0 * OMEGA_0 * DEPTH ** 2 / 3.0
    _, surface, flow, low, high = _first_mode_run(viscosity, amplitude=0.05, periods=2)
    # No cell ever flows towards +y (beyond rounding: 1e-12 of the flow speed).
    assert low < 0.0 and high <= 1e-12 * abs(low)
    assert np.all(flow <= 0.0)
    assert surface.min() > 0.5 * surface[0]    # no overshoot: the tilt never crosses zero
    _, free_surface, free_flow, _, free_high = _first_mode_run(0.0, amplitude=0.05, periods=2)
    assert free_surface.min() < -0.5 * free_surface[0] and free_flow.max() > 0.0
    assert free_high > 0.0


def test_one_step_laminar_drag_is_the_implicit_factor():
    # One solver step from the same state with and without the drag: the split step scales
    # every velocity by 1 / (1 + dt 3 nu / h^2), here about 1 / 3.1, never past zero.
    viscosity = 100.0 * OMEGA_0 * DEPTH ** 2 / 3.0
    results = {}
    for nu in (0.0, viscosity):
        water = make_fluid("swe1d", SMALL_TANK, G, n_cells=64, laminar_viscosity=nu)
        y = water.solver.cell_y
        depth = DEPTH * (1.0 + 0.05 * np.sin(K * y))
        velocity = 0.05 * np.cos(K * y)
        depth, velocity = water.solver.run(depth, velocity, 0.015)
        # Every cell is wet, so the volume correction raised them all by the same level.
        level = water.solver.volume_added / water.solver.length
        results[nu] = depth, velocity, level, water.solver.steps
    (_, free, _, _), (depth, damped, level, steps) = results[0.0], results[viscosity]
    assert steps == 1
    # The drag acts on the depths after the sample, before the volume correction.
    factor = 1.0 / (1.0 + 0.015 * 3.0 * viscosity / (depth - level) ** 2)
    assert np.all(factor < 0.5)
    # Same sign as the frictionless step (or both zero), smaller by the implicit factor.
    assert np.all(damped * free >= 0.0) and np.any(free != 0.0)
    np.testing.assert_allclose(damped, factor * free, rtol=1e-9, atol=0.0)
