"""Forced roll at small amplitude against linear long-wave theory (the dynamic response).

Reference (derived here, checked independently by a modal sum and a finite-difference solve):
linearised about depth h0 in the tank -b/2 < y < b/2 rolled as phi = Phi sin(omega t) about G,
with the floor at z_f (mid-depth z_m = z_f + h0/2), shallow water obeys
    eta_t + h0 v_y = 0,    v_t + g eta_y = F(t) = -g phi + phi_dd (z_m - h0/2),
where -g phi is the heel gravity, phi_dd z_m the along-deck Euler term and -phi_dd h0/2 the
column's share of the normal Euler term (G = g + phi_dd y). With v = 0 at the walls the surface is
eta = A sin(k y), k = omega / sqrt(g h0), A = F / (g k cos(k b/2)). Linearising the floor and wall
pressures gives the roll moment of the water on the ship
    M = -rho g int(eta y) dy - rho g h0 z_m (eta(b/2) - eta(-b/2))
        - rho phi_dd [h0 b^3/12 + b (z_f h0^2/2 + h0^3/6)].
As omega -> 0 it tends to the quasi-static rho g (b^3/12 + b h0 z_m) phi.
"""
import math

import numpy as np
import pytest

from sloshing import Glimm1D, HarmonicRoll

from conftest import DEKAT_BREADTH, DEKAT_FLOOR_Z, GRAVITY, swe_first_mode_period

RHO = 1025.0


def linear_moment_per_radian(omega, depth, breadth=DEKAT_BREADTH, floor_z=DEKAT_FLOOR_Z):
    k = omega / math.sqrt(GRAVITY * depth)
    z_mean = floor_z + 0.5 * depth
    forcing = -GRAVITY - omega ** 2 * (z_mean - 0.5 * depth)     # F / Phi (phi_dd = -omega^2 phi)
    amplitude = forcing / (GRAVITY * k * math.cos(0.5 * k * breadth))
    half = 0.5 * breadth
    integral_eta_y = amplitude * 2.0 * (math.sin(k * half) / k ** 2 - half * math.cos(k * half) / k)
    jump = 2.0 * amplitude * math.sin(k * half)
    euler = RHO * omega ** 2 * (depth * breadth ** 3 / 12
                                + breadth * (floor_z * depth ** 2 / 2 + depth ** 3 / 6))
    return -RHO * GRAVITY * integral_eta_y - RHO * GRAVITY * depth * z_mean * jump + euler


def test_linear_theory_tends_to_the_quasi_static_moment():
    # Exact limit: omega -> 0 (T = 1000 T1); rel 1e-5 (the remaining (T1/T)^2 terms).
    depth = 4.0
    omega = 2 * math.pi / (1000 * swe_first_mode_period(DEKAT_BREADTH, depth))
    quasi_static = RHO * GRAVITY * (DEKAT_BREADTH ** 3 / 12
                                    + DEKAT_BREADTH * depth * (DEKAT_FLOOR_Z + depth / 2))
    assert linear_moment_per_radian(omega, depth) == pytest.approx(quasi_static, rel=1e-5)


SEQUENCE_STARTS = range(1, 21)


@pytest.mark.parametrize("depth", [1.0, 4.0])
@pytest.mark.parametrize("period_ratio", [1.6, 2.5])
def test_small_roll_moment_follows_linear_theory(depth, period_ratio):
    # 0.2 deg of roll, below resonance (T/T1 = 1.6 and 2.5, where the water amplifies the
    # quasi-static moment by 1/(1 - (T1/T)^2) = 1.64 and 1.19), started over 12 periods so the
    # free modes stay small, first harmonic fitted over the last 8 periods.
    # Tolerance: the discrete first mode is off by up to dy/b (test_glimm_tank), which moves the
    # amplification by 2 (dy/b) D with D = (T1/T)^2 / (1 - (T1/T)^2); plus 0.5 % for the
    # random-choice noise and the nonlinearity of 0.2 deg. In phase: the quadrature part within
    # the same tolerance. A random-choice statistic: the median and every one of 20 sequence
    # starts (the range) are held to it.
    n_cells = 128
    period = period_ratio * swe_first_mode_period(DEKAT_BREADTH, depth)
    omega = 2 * math.pi / period
    amplitude = math.radians(0.2)
    n_periods = 24
    times = np.linspace(0.0, n_periods * period, n_periods * 40 + 1)
    window = times >= (n_periods - 8) * period
    t = times[window]
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t)])
    expected = linear_moment_per_radian(omega, depth) * amplitude
    ratio2 = period_ratio ** -2
    tolerance = 2.0 / n_cells * ratio2 / (1.0 - ratio2) + 0.005
    in_phase, quadrature = [], []
    for start in SEQUENCE_STARTS:
        solver = Glimm1D(n_cells, DEKAT_BREADTH, g=GRAVITY, floor_z=DEKAT_FLOOR_Z, density=RHO,
                         sequence_start=start)
        h, u = solver.hydrostatic_state(fill_depth=depth)
        history = solver.solve(h, u, times, HarmonicRoll(amplitude, period,
                                                         ramp_time=12 * period))
        (a, b, _), *_ = np.linalg.lstsq(basis, history.roll_moment[window], rcond=None)
        in_phase.append(a / expected - 1.0)
        quadrature.append(b / abs(expected))
    in_phase, quadrature = np.array(in_phase), np.array(quadrature)
    assert abs(np.median(in_phase)) <= tolerance
    assert np.max(np.abs(in_phase)) <= tolerance, (in_phase.min(), in_phase.max(), tolerance)
    assert abs(np.median(quadrature)) <= tolerance
    assert np.max(np.abs(quadrature)) <= tolerance, (quadrature.min(), quadrature.max())
