"""The compiled ship step (ship._kernels.ship_rk4_step) against the Python path it replaces.

Reference: the Python path itself (``ShipIntegrator(compiled=False)``: ``rk4_step`` over
``ShipIntegrator.derivative``), kept as the reference. The compiled kernel does the same
operations in the same order and calls the BLAS/LAPACK routines numpy calls, so the two must
agree bit for bit (atol 0, rtol 0): any difference means the kernel's arithmetic has drifted
from the reference's (a term dropped, reordered, or a load taken at the wrong stage time).
Bit identity is also what keeps a coupled Glimm run unchanged: random choice decides each
cell's state by the sign of a wave speed against a sample, so a difference in the last bit of a
load can move a bore by a cell later in the run.
"""
import math
from dataclasses import replace

import numpy as np
import pytest

from coupling.case.parse import load_case, with_overrides
from coupling.dynamics.coupled import CoupledShip, simulate_coupled
from coupling.run.build import fluids_for, moored, prepare
from ship import Sea, ShipState, WaveForcing
from ship._kernels import stations_submerged, stations_submerged_shared
from ship.dynamics import ShipIntegrator, ShipModel, SwayMooring, simulate_ship
from ship.hull import PrismaticHull
from ship.roll import GZCurve


def _coupled(case, compiled, roll0_deg=8.0, sea_period=None):
    prepared = prepare(case)
    waves = None
    if sea_period is not None:
        sea = Sea.regular(2.0, sea_period).ramped(2.0 * sea_period)
        waves = WaveForcing(sea, prepared.strip.excitation([sea_period]))
    model = moored(case, prepared.strip.model, in_waves=waves is not None)
    state = ShipState(roll=math.radians(roll0_deg))
    return CoupledShip(model, fluids_for(prepared), 0.05, state, waves, compiled=compiled)


def _assert_same_run(case, duration, **options):
    reference = _coupled(case, False, **options)
    compiled = _coupled(case, True, **options)
    assert not reference.integrator.compiled
    assert compiled.integrator.compiled, "this case should take the compiled step"
    a = simulate_coupled(reference, duration)
    b = simulate_coupled(compiled, duration)
    assert a.status == b.status == "done"
    for name in ("time", "state", "fluid_loads", "fluid_volume", "energies"):
        np.testing.assert_array_equal(getattr(b, name), getattr(a, name), err_msg=name)
    # the run must have moved: a step that left the state alone would agree trivially
    assert np.ptp(a.state[:, 2]) > math.radians(4.0)


@pytest.mark.parametrize("name, fluid, scheme", [
    ("dekat-intact", None, None),            # no water: the ship's own equations, memory
    ("dekat-4m", "swe1d", "glimm"),          # random choice: the bit-sensitive case
    ("dekat-4m", "swe1d", "conservative"),
    ("dekat-1m", "swe2d", None),
    ("dekat-16m", "oscillator", None),
    ("dekat-4m", "multimodal", None),
])
def test_compiled_decay_is_the_python_decay_bit_for_bit(name, fluid, scheme):
    case = load_case(name)
    if fluid is not None:
        case = with_overrides(case, fluid__model=fluid)
    if scheme is not None:
        case = with_overrides(case, fluid__scheme=scheme)
    _assert_same_run(case, 12.0)


def test_compiled_run_in_waves_with_mooring_is_the_python_run_bit_for_bit():
    # waves at the stage times, the mooring's spring and damper, swe1d water
    _assert_same_run(load_case("dekat-4m"), 12.0, roll0_deg=6.0, sea_period=9.0)


def test_the_compiled_step_is_taken_only_where_every_load_is_known_before_the_step():
    case = load_case("dekat-4m")
    assert _coupled(case, True).integrator.compiled
    for fluid in ("quasi-static", "frozen"):     # evaluated at every stage from the stage state
        assert not _coupled(with_overrides(case, fluid__model=fluid), True).integrator.compiled
    prepared = prepare(case)
    model = prepared.strip.model
    booklet = GZCurve(np.linspace(0.0, 1.0, 11), 2.0 * np.sin(np.linspace(0.0, 1.0, 11)))
    gz_model = replace(model, restoring=booklet)
    assert not ShipIntegrator(gz_model, 0.05).compiled
    assert not ShipIntegrator(model, 0.05, external=lambda t, s: np.zeros(3)).compiled
    assert ShipIntegrator(model, 0.05).compiled


PRISM = PrismaticHull.box(length=60.0, breadth=14.0, depth=8.0)


@pytest.mark.parametrize("hull", [PRISM, PRISM.as_stations()], ids=["prism", "stations"])
def test_ship_alone_compiled_is_the_python_path_with_damping_and_mooring(hull):
    added = np.diag([2.0e6, 6.0e6, 5.0e7])
    added[0, 2] = added[2, 0] = -1.0e6
    damping = np.diag([1.0e5, 4.0e5, 2.0e6])
    model = ShipModel(hull, 4.0e6, 4.5, 9.0e7, added, damping, roll_quadratic_damping=3.0e7,
                      mooring=SwayMooring(2.0e5, 1.0e4))
    start = ShipState(sway=0.5, heave=0.3, roll=math.radians(20.0), roll_rate=0.05)
    fast = simulate_ship(model, 0.05, 30.0, start)
    slow_integrator = ShipIntegrator(model, 0.05, start, compiled=False)
    record = [slow_integrator.state.copy()]
    for _ in range(600):
        assert slow_integrator.step()
        record.append(slow_integrator.state.copy())
    record = np.array(record)
    assert fast.status == "done"
    np.testing.assert_array_equal(np.column_stack([fast.sway, fast.heave, fast.roll,
                                                   fast.sway_velocity, fast.heave_velocity,
                                                   fast.roll_rate]), record)


def test_both_paths_stop_at_the_same_step_when_the_hull_leaves_the_water():
    model = ShipModel(PRISM, 4.0e6, 4.5, 9.0e7, np.diag([2e6, 6e6, 5e7]))
    start = ShipState(heave_velocity=12.0)      # thrown up: lifted clear within a second
    outcomes = []
    for compiled in (True, False):
        integrator = ShipIntegrator(model, 0.05, start, compiled=compiled)
        while integrator.step():
            pass
        outcomes.append((integrator.status, integrator.steps, integrator.state.tobytes()))
    assert outcomes[0] == outcomes[1]
    assert outcomes[0][0].startswith("left the hydrostatic range")


def test_shared_station_clipping_is_the_per_station_clipping_to_the_bit():
    # A hull with a repeated midbody section and tapered ends (the de Kat tanker's shape).
    rng = np.random.default_rng(7)
    mid = np.array([(-7.0, 0.0), (7.0, 0.0), (7.0, 9.0), (-7.0, 9.0)])
    sections = [0.4 * mid, 0.8 * mid] + [mid] * 9 + [0.7 * mid]
    all_y = np.concatenate([s[:, 0] for s in sections])
    all_z = np.concatenate([s[:, 1] for s in sections])
    offsets = np.cumsum([0] + [len(s) for s in sections]).astype(np.int64)
    weights = rng.uniform(1.0, 3.0, len(sections))
    representative = np.array([0, 1] + [2] * 9 + [11], dtype=np.int64)
    for _ in range(200):
        heel, lift = rng.uniform(-1.5, 1.5), rng.uniform(-9.0, 2.0)
        args = (4.0, heel, lift, 0.0)
        assert stations_submerged_shared(all_y, all_z, offsets, weights, representative,
                                         *args) == stations_submerged(all_y, all_z, offsets,
                                                                      weights, *args)
