"""Loads of the tank water on the ship: static closed forms, the quasi-static moment under slow
forced roll, and the pressure evaluation against the independent momentum balance."""
import math

import numpy as np
import pytest

from sloshing import Glimm1D, HarmonicRoll, TankMotion

from conftest import DEKAT_BREADTH, DEKAT_FLOOR_Z, GRAVITY, swe_first_mode_period

RHO = 1025.0
HEEL = math.radians(5.0)


def weight_moment(weight, y_c, z_c, roll):
    """Roll moment about G (+roll sense) of a weight acting at ship-frame point (y_c, z_c)."""
    return -weight * (y_c * np.cos(roll) - z_c * np.sin(roll))


def test_static_heel_plane_loads_equal_weight_at_the_centroid():
    # Reference: at rest the water pushes on the ship with its weight, acting at its centre of
    # volume: for a plane surface in a full-width tank y_c = -b^2 tan(phi) / (12 h0),
    # z_c = floor + h0/2 + b^2 tan^2(phi) / (24 h0). Forces: the floor sum is exact and the
    # walls' hydrostatic extrapolation is exact for a plane, so rel 1e-12. The moment's floor
    # sum is the midpoint rule on h y (quadratic): relative error (dy/b)^2 = 6e-5, rel 1e-4.
    solver = Glimm1D(128, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, density=RHO)
    motion = TankMotion(roll=HEEL)
    h, u = solver.hydrostatic_state(fill_depth=4.0, motion=motion)
    force_y, force_z, moment = solver.loads(h, u, motion)
    weight = RHO * GRAVITY * DEKAT_BREADTH * 4.0
    b, h0 = DEKAT_BREADTH, 4.0
    y_c = -b ** 2 * math.tan(HEEL) / (12 * h0)
    z_c = DEKAT_FLOOR_Z + h0 / 2 + b ** 2 * math.tan(HEEL) ** 2 / (24 * h0)
    assert force_y == pytest.approx(-weight * math.sin(HEEL), rel=1e-12)
    assert force_z == pytest.approx(-weight * math.cos(HEEL), rel=1e-12)
    assert moment == pytest.approx(weight_moment(weight, y_c, z_c, HEEL), rel=1e-4)
    # Heeled to port, the free-surface shift to starboard heels her further: the moment exceeds
    # that of the same weight frozen at the upright centroid (y = 0, z = floor + h0/2).
    assert moment > weight_moment(weight, 0.0, DEKAT_FLOOR_Z + h0 / 2, HEEL)


@pytest.mark.parametrize("n_cells", [64, 128])
def test_static_heel_wedge_loads_equal_weight_at_the_triangle_centroid(n_cells):
    # Reference: a wedge of width w and depth d at the low wall has its centre of volume at
    # (-b/2 + w/3, floor + d/3). The shoreline is resolved to a cell, which misplaces a volume
    # O(dy^2 tan(phi)) over a lever O(w): relative error (dy / w)^2 allowed (measured 1/2 of it).
    solver = Glimm1D(n_cells, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, density=RHO)
    motion = TankMotion(roll=HEEL)
    h, u = solver.hydrostatic_state(fill_depth=1.0, motion=motion)
    force_y, force_z, moment = solver.loads(h, u, motion)
    volume = DEKAT_BREADTH * 1.0
    weight = RHO * GRAVITY * volume
    width = math.sqrt(2 * volume / math.tan(HEEL))
    y_c = -DEKAT_BREADTH / 2 + width / 3
    z_c = DEKAT_FLOOR_Z + width * math.tan(HEEL) / 3
    tolerance = (solver.cell_width / width) ** 2
    assert force_z == pytest.approx(-weight * math.cos(HEEL), rel=1e-12)
    assert force_y == pytest.approx(-weight * math.sin(HEEL), rel=tolerance)
    assert moment == pytest.approx(weight_moment(weight, y_c, z_c, HEEL), rel=tolerance)


@pytest.mark.parametrize("fill, period", [(4.0, 200.0), (1.0, 400.0)])
def test_slow_forced_roll_gives_the_quasi_static_moment(fill, period):
    # A roll of 3 deg, 20 times slower than the first sloshing mode, started smoothly over one
    # period. Reference: the quasi-static moment, weight at the centroid of the water below a
    # horizontal surface (free-surface shift plus the lever of the weight), at every instant.
    # Tolerance: the dynamic amplification 1/(1 - (T1/T)^2) - 1 is 0.3 %, and the random-choice
    # surface carries a noise of the depth step between neighbours, dy tan(phi_a) / h0 relative
    # (0.6 % at 4 m, 2.6 % at 1 m with 64 cells): rms error below that noise level, max below 3x.
    amplitude = math.radians(3.0)
    assert period > 19 * swe_first_mode_period(DEKAT_BREADTH, fill)
    solver = Glimm1D(64, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, density=RHO)
    h, u = solver.hydrostatic_state(fill_depth=fill)
    motion = HarmonicRoll(amplitude, period, ramp_time=period)
    times = np.linspace(0.0, 2.5 * period, 2501)
    history = solver.solve(h, u, times, motion)
    late = times >= 1.25 * period
    roll = motion.table(times[late])[:, 1]
    b = DEKAT_BREADTH
    weight = RHO * GRAVITY * b * fill
    y_c = -b ** 2 * np.tan(roll) / (12 * fill)
    z_c = DEKAT_FLOOR_Z + fill / 2 + b ** 2 * np.tan(roll) ** 2 / (24 * fill)
    expected = weight_moment(weight, y_c, z_c, roll)
    scale = np.max(np.abs(expected))
    error = history.roll_moment[late] - expected
    noise = solver.cell_width * math.tan(amplitude) / fill
    assert np.sqrt(np.mean(error ** 2)) <= noise * scale
    assert np.max(np.abs(error)) <= 3.0 * noise * scale

    # The independent evaluation: apparent body forces on the water minus the rate of change of
    # its momentum (central differences of the sampled momenta). It shares no code with the
    # pressure sums. The two differ by the wall extrapolation (O(dy^2)) and the differencing of
    # the noisy momentum; allowed 0.5 % of the moment amplitude (measured 0.1-0.2 %).
    body = np.array([solver.momentum_loads(history.depth[i], history.velocity[i], motion(t))
                     for i, t in enumerate(times)])
    moment_from_momentum = body[:, 2] - np.gradient(body[:, 4], times)
    force_from_momentum = body[:, 0] - np.gradient(body[:, 3], times)
    assert np.max(np.abs(history.roll_moment[late] - moment_from_momentum[late])) \
        <= 5e-3 * scale
    # Sway force: the wall pressures are noisier than the body sum (the wall depths come from the
    # boundary cells only), so 3x the surface noise of the sway force amplitude.
    force_scale = weight * math.sin(amplitude)
    assert np.max(np.abs(history.force_y[late] - force_from_momentum[late])) \
        <= 3.0 * noise * force_scale


def test_loads_at_rest_upright_are_the_weight_on_the_centre_line():
    # Exact: an upright tank at rest on the centre line only presses down with its weight.
    solver = Glimm1D(50, 10.0, g=GRAVITY, floor_z=-3.0, density=RHO)
    h = np.full(50, 2.0)
    force_y, force_z, moment = solver.loads(h, np.zeros(50))
    assert force_y == pytest.approx(0.0, abs=1e-9 * RHO * GRAVITY * 20.0)
    assert force_z == pytest.approx(-RHO * GRAVITY * 20.0, rel=1e-12)
    assert moment == pytest.approx(0.0, abs=1e-9 * RHO * GRAVITY * 20.0 * 5.0)


def test_off_centre_tank_weight_moment_has_the_lever_of_its_centre():
    # Exact: a tank centred 5 m to port (+y) at rest upright heels the ship to starboard:
    # moment = -W * 5 m (negative roll sense).
    solver = Glimm1D(50, 10.0, g=GRAVITY, floor_z=-3.0, center_y=5.0, density=RHO)
    h, u = solver.hydrostatic_state(fill_depth=2.0)
    _, _, moment = solver.loads(h, u)
    assert moment == pytest.approx(-RHO * GRAVITY * 20.0 * 5.0, rel=1e-12)
