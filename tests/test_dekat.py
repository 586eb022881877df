"""The built-in intact de Kat (1996) tanker: published particulars, stated assumptions, 10 s roll."""
import math

import numpy as np
import pytest

from ship import FroudeKrylovExcitation, ShipState, analyse_decay, simulate_ship
from ship.dekat import PUBLISHED, dekat_tanker


@pytest.fixture(scope="module")
def tanker():
    return dekat_tanker()


def test_hydrostatics_match_the_published_particulars(tanker):
    # validation README: the equivalent box floats 202,600 t at T = 16.00 m (the box gives
    # 15.996 m: L_eq rounded to 261.8 m), KB 8.0, BM 11.6, KM 19.6; GM 9.60 against the published
    # 9.50 (a box carries more waterplane inertia than the real hull) - documented, within 1.1 %.
    model = tanker.model
    upright = model.upright
    assert model.mass == PUBLISHED["displacement"][0]
    assert upright["draft"] == pytest.approx(16.0, abs=0.01)
    assert upright["KB"] == pytest.approx(8.0, abs=0.01)
    assert upright["BM"] == pytest.approx(11.6, abs=0.01)
    assert upright["GM"] == pytest.approx(PUBLISHED["metacentric_height"][0], rel=0.011)
    assert upright["GM"] > PUBLISHED["metacentric_height"][0]


def test_every_assumption_has_a_value_and_a_source(tanker):
    names = {a.quantity for a in tanker.assumptions}
    for needed in ("hull_length", "roll_inertia", "damping_roll_quadratic", "wave_excitation",
                   "added_mass_heave", "damping_heave", "metacentric_height"):
        assert needed in names
    for assumption in tanker.assumptions:
        assert assumption.source.strip() and assumption.unit.strip()
    assert all(line.count("(") >= 1 for line in tanker.assumption_table())


@pytest.mark.parametrize("roll0_deg", [2.0, 10.0])
def test_intact_roll_decay_has_the_published_10_s_period(tanker, roll0_deg):
    # de Kat (1996): intact natural roll period 10 s. The inertia is sized on the linearised
    # coupled equations; the nonlinear 3-DOF decay (exact hydrostatics, quadratic damping) keeps
    # it within 0.1 % at 2 and 10 deg (measured 10.0001 and 9.9988 s): rel 2e-3.
    history = simulate_ship(tanker.model, 0.05, 300.0, ShipState(roll=math.radians(roll0_deg)))
    assert history.status == "done"
    decay = analyse_decay(history.time, history.roll)
    assert decay.period == pytest.approx(PUBLISHED["roll_period"][0], rel=2e-3)


def test_diffraction_reduces_the_roll_moment_near_resonance(tanker):
    # The issue: Froude-Krylov alone overpredicts the roll moment of so wide a hull near
    # resonance. The BEM excitation (Haskind) at 10 s is 0.67 of the closed-form Froude-Krylov
    # moment (measured 0.666): it must be well below it (< 0.8) yet the same order (> 0.4).
    model = tanker.model
    omega = 2 * math.pi / 10.0
    froude_krylov = FroudeKrylovExcitation(model.hull, model.draft, model.vcg)
    ratio = abs(tanker.excitation.coefficients(omega)[0, 2]) / abs(
        froude_krylov.coefficients(omega)[0, 2])
    assert 0.4 < ratio < 0.8


def test_damping_is_positive_semi_definite_and_heave_decoupled(tanker):
    damping = tanker.model.damping
    assert np.min(np.linalg.eigvalsh(damping)) >= -1e-9 * np.abs(damping).max()
    assert damping[0, 1] == damping[1, 2] == 0.0
