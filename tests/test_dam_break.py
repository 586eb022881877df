"""Dam breaks against their exact solutions (Stoker: wet downstream; Ritter: dry downstream).

Reference: the exact self-similar solution (Stoker 1957; Toro 2001 ch. 5), evaluated with the
solver's own exact Riemann solution at x/t (itself checked against an independent root finder in
test_riemann.py) and, for Ritter, with the closed form h = (2 sqrt(g h0) - x/t)^2 / (9 g).

Tolerance: the random-choice method samples exact states, so its error is where it puts the waves:
each wave lies within a few cells of its exact position (the discrepancy of the van der Corput
sequence grows only like log N). The L1 error is then at most a few cell widths times the total
variation of the solution. The bound allowed, 3 dy TV, shrinks like 1/N, so holding it from
N = 100 to 1600 shows first-order convergence up to that logarithm (a van der Corput sequence in
base 5 places a wave within about log_5(steps) ~ 2-5 cells; measured: 0.3 to 1.1 dy TV).
"""
import math

import numpy as np
import pytest

from sloshing import Glimm1D
from sloshing.riemann import sample

G = 9.81
LENGTH = 2.0     # m; waves travel < 0.9 m in T, so they never reach the open ends
T = 0.2          # s


def dam_break_errors(depth_right, n_cells, **options):
    solver = Glimm1D(n_cells, LENGTH, g=G, boundary="open", **options)
    y = solver.cell_y
    h0 = np.where(y < 0.0, 1.0, depth_right)
    h, u = solver.run(h0, np.zeros(n_cells), T)
    exact_h, exact_u = sample(1.0, 0.0, depth_right, 0.0, y / T, G)
    dy = solver.cell_width
    return np.sum(np.abs(h - exact_h)) * dy, np.sum(np.abs(u - exact_u)) * dy, solver


@pytest.mark.parametrize("volume_correction", [False, True], ids=["sampler", "corrected"])
@pytest.mark.parametrize("depth_right", [0.1, 0.0], ids=["stoker", "ritter"])
def test_dam_break_l1_error_within_a_few_cells_of_the_waves(depth_right, volume_correction):
    # The sampler alone, and with the default volume correction, which restores the volume to
    # its initial value plus the (here zero) flux through the open ends: it spreads the volume a
    # misplaced wave moves as a level change, which must keep the same bound.
    exact_h, exact_u = sample(1.0, 0.0, depth_right, 0.0, np.linspace(-10, 10, 20001), G)
    variation_h = np.sum(np.abs(np.diff(exact_h)))
    variation_u = np.sum(np.abs(np.diff(exact_u)))
    for n in (100, 200, 400, 800, 1600):
        error_h, error_u, solver = dam_break_errors(depth_right, n,
                                                    volume_correction=volume_correction)
        assert solver.max_courant <= solver.cfl + 1e-12
        assert error_h <= 3.0 * solver.cell_width * variation_h, (n, error_h)
        assert error_u <= 3.0 * solver.cell_width * variation_u, (n, error_u)


def test_ritter_closed_form_matches_exact_sampler():
    # Ritter (1892): h = (2 c0 - x/t)^2 / (9 g) inside the fan; exact algebra, so rel=1e-12.
    c0 = math.sqrt(G * 1.0)
    xi = np.linspace(-c0 + 1e-9, 2 * c0 - 1e-9, 101)
    h, u = sample(1.0, 0.0, 0.0, 0.0, xi, G)
    assert h == pytest.approx((2 * c0 - xi) ** 2 / (9 * G), rel=1e-12, abs=1e-15)
    assert u == pytest.approx(2.0 * (c0 + xi) / 3.0, rel=1e-12, abs=1e-14)


def test_stoker_plateau_is_exact_in_the_solution():
    # Random choice copies exact states: the plateau between rarefaction and shock carries the
    # exact star depth 0.396175 (Stoker table, 6 digits) in most of its cells.
    # The sampler alone: the volume correction would shift every level by the volume the
    # sampled waves' positions move, so the plateau would no longer hold the exact star depth.
    solver = Glimm1D(400, LENGTH, g=G, boundary="open", volume_correction=False)
    y = solver.cell_y
    h, _ = solver.run(np.where(y < 0.0, 1.0, 0.1), np.zeros(400), T)
    plateau = (y > 0.2 * 0.9) & (y < 0.2 * 2.6)      # inside (u*-a*, S) * T with margin
    assert np.median(h[plateau]) == pytest.approx(0.396175, rel=1e-6, abs=0)
