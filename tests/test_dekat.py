"""The built-in intact de Kat (1996) tanker: published particulars, stated assumptions, 10 s roll."""
import math

import numpy as np
import pytest

from ship import FroudeKrylovExcitation, ShipState, analyse_decay, simulate_ship
from ship.constants import RHO_SEA
from ship.dekat import PUBLISHED, dekat_tanker


@pytest.fixture(scope="module")
def tanker():
    return dekat_tanker()


def test_hydrostatics_are_the_equivalent_boxs_closed_form(tanker):
    """``dekat_tanker``'s equivalent box (L_eq 261.8 m, B 47.2 m, square bilges) at 202,600 t:
    the reference is the closed form of a rectangular section, T = m / (rho L B), KB = T / 2,
    BM = B^2 / (12 T), GM = KB + BM - KG; rel 1e-12 (the model integrates the same section: measured 4e-16).
    Catches a wrong draft solve, waterplane inertia or reference height in the hydrostatics.
    Against the published particulars (validation/README.md) the box's departures are its
    assumptions, not a tolerance: T 15.996 m against 16.00 m (L_eq rounded up from 261.73 m:
    dT = T dL / L = 0.004 m; asserted within 0.005 m), GM 9.604 m against 9.50 m (a full
    rectangle carries more waterplane inertia than the real hull's fine ends: the box's GM must
    lie above the published one)."""
    model = tanker.model
    upright = model.upright
    length, breadth = model.hull.length, PUBLISHED["breadth"][0]
    draft = model.mass / (RHO_SEA * length * breadth)
    assert model.mass == PUBLISHED["displacement"][0] and length == 261.8
    assert upright["draft"] == pytest.approx(draft, rel=1e-12)
    assert upright["KB"] == pytest.approx(draft / 2.0, rel=1e-12)
    assert upright["BM"] == pytest.approx(breadth ** 2 / (12.0 * draft), rel=1e-12)
    assert upright["GM"] == pytest.approx(draft / 2.0 + breadth ** 2 / (12.0 * draft)
                                          - PUBLISHED["vcg"][0], rel=1e-12)
    assert upright["draft"] == pytest.approx(PUBLISHED["draft"][0], abs=0.005)
    assert upright["GM"] > PUBLISHED["metacentric_height"][0]


def test_every_assumption_has_a_value_and_a_source(tanker):
    names = {a.quantity for a in tanker.assumptions}
    for needed in ("hull_length", "roll_inertia", "damping_roll_quadratic", "wave_excitation",
                   "added_mass_heave", "damping_heave", "metacentric_height"):
        assert needed in names
    for assumption in tanker.assumptions:
        assert assumption.source.strip() and assumption.unit.strip()
    assert all(line.count("(") >= 1 for line in tanker.assumption_table())


@pytest.mark.parametrize("roll0_deg, rtol", [(2.0, 1e-4), (10.0, 5e-4)])
def test_calibration_check_intact_decay_keeps_the_10_s_period_its_inertia_was_sized_for(
        tanker, roll0_deg, rtol):
    """Calibration check, not a prediction: the roll inertia is sized so that the linearised
    coupled ship has de Kat's 10 s; the nonlinear 3-DOF decay (exact hydrostatics, quadratic
    damping, dt 0.05 s) must keep it. Measured 10.000132 s from 2 deg and 9.998790 s from
    10 deg (the same to 1e-8 at dt 0.025 s: the departures are the nonlinear terms', growing
    with the amplitude, not the time step's). rtol 1e-4 at 2 deg and 5e-4 at 10 deg: 7.5x and
    4x the measured. Catches an inertia sized on other equations (on the undamped uncoupled
    roll period, ``natural_period``: 9.87 s for this inertia, 1.3 % off) or a decay analysis
    miscounting its periods."""
    history = simulate_ship(tanker.model, 0.05, 300.0, ShipState(roll=math.radians(roll0_deg)))
    assert history.status == "done"
    assert tanker.model.damped_roll_period() == pytest.approx(10.0, rel=1e-12)
    decay = analyse_decay(history.time, history.roll)
    assert decay.period == pytest.approx(PUBLISHED["roll_period"][0], rel=rtol)


def test_regression_diffraction_reduces_the_roll_moment_near_resonance(tanker):
    """Regression (no independent reference for the number): the BEM excitation (Haskind) at
    10 s over the closed-form Froude-Krylov roll moment of so wide a hull, recorded 0.66563 with
    64 panels per section; rel 1e-3: above the panel refinement's effect (128 panels: 0.66576,
    +2e-4), below a coarser section's (32 panels: 0.66862, +4.5e-3) or a lost diffraction
    term (ratio 1). The physics the number illustrates, Froude-Krylov alone overpredicting the
    roll moment near resonance, is the ratio's being well below 1."""
    model = tanker.model
    omega = 2 * math.pi / 10.0
    froude_krylov = FroudeKrylovExcitation(model.hull, model.draft, model.vcg)
    ratio = abs(tanker.excitation.coefficients(omega)[0, 2]) / abs(
        froude_krylov.coefficients(omega)[0, 2])
    assert ratio == pytest.approx(0.66563, rel=1e-3)


def test_damping_is_positive_semi_definite_and_heave_decoupled(tanker):
    damping = tanker.model.damping
    assert np.min(np.linalg.eigvalsh(damping)) >= -1e-9 * np.abs(damping).max()
    assert damping[0, 1] == damping[1, 2] == 0.0
