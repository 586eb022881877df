"""The coupled ship and water: static heel with free-surface effect under every model, frozen
water against the ship carrying the water's mass, the coupling scheme's order, the water's
volume (the walls with the volume correction off, and what the correction hands back), the
system's energy."""
import math

import numpy as np
import pytest

from coupling.dynamics.coupled import CoupledShip, simulate_coupled
from coupling.dynamics.fluids import Tank
from coupling.dynamics.ladder import make_fluid
from ship import PrismaticHull, ShipModel, ShipState, simulate_ship

G = 9.81
MASS = 202_600e3
VCG = 10.0
HULL = PrismaticHull.box(length=261.8, breadth=47.2, depth=26.07)
# de Kat's compartment: 31.76 m wide, 82.5 m long, floor 5.20 m above the keel (4.8 m below G).
TANK = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=4.0)


def loaded_model(tank=TANK, added=(0.0, 2e8, 5e9), damping=(1e7, 1e8, 2e10)):
    draft = HULL.draft(MASS + tank.mass)
    return ShipModel(HULL, MASS, VCG, MASS * 15.0 ** 2, added_mass=np.diag(added),
                     damping=np.diag(damping), draft=draft)


def loaded_gm(tank=TANK):
    """GM of the loaded ship with the water frozen (solid) and the free-surface correction
    rho i_t / Delta (i_t = l b^3 / 12)."""
    total = MASS + tank.mass
    upright = HULL.upright(total, 0.0)
    kg = (MASS * VCG + tank.mass * (VCG + tank.floor_z + 0.5 * tank.fill_depth)) / total
    solid = upright["KB"] + upright["BM"] - kg
    correction = tank.density * tank.length * tank.breadth ** 3 / 12.0 / total
    return solid, correction


def settled_heel(model_name, moment, cells=32):
    options = {"n_cells": cells} if model_name == "swe1d" else {}
    fluid = make_fluid(model_name, TANK, G, **options)

    def heeling(t, state):
        # A smooth ramp over 150 s (15 sloshing periods at 4 m) excites almost no sloshing.
        w = 0.5 * (1 - math.cos(math.pi * min(t / 150.0, 1.0)))
        return (0.0, 0.0, moment * w)

    coupled = CoupledShip(loaded_model(), [fluid], 0.1, external=heeling)
    history = simulate_coupled(coupled, 300.0)
    return history.state[history.time > 250.0, 2].mean()


@pytest.mark.parametrize("model_name, surface_share", [
    ("quasi-static", 1.0), ("swe1d", 1.0),
    # The first sloshing mode carries 96/pi^4 of the static free-surface moment of a
    # rectangular tank (m_1 g^2 / omega_1^2 = (8/pi^4) rho g l b^3 at any depth).
    ("oscillator", 96.0 / math.pi ** 4),
    ("frozen", 0.0)])
def test_slow_heel_matches_gm_reduced_by_the_free_surface(model_name, surface_share):
    # Reference: phi = M / (Delta g (GM_solid - share * rho i_t / Delta)), small angle. At 1 deg
    # the wall-sided cubic term changes GZ by 2e-4 and the residual sloshing is ~1e-4 deg:
    # rel 1e-3.
    solid, correction = loaded_gm()
    total = MASS + TANK.mass
    moment = total * G * (solid - correction) * math.radians(1.0)
    expected = moment / (total * G * (solid - surface_share * correction))
    assert settled_heel(model_name, moment) == pytest.approx(expected, rel=1e-3)


def test_quasi_static_and_shallow_water_agree_on_the_static_heel():
    # Both hold the same water volume with a plane surface at rest: rel 5e-4 (measured 1.2e-4,
    # the swe1d surface still carrying ~1e-4 deg of sloshing).
    solid, correction = loaded_gm()
    moment = (MASS + TANK.mass) * G * (solid - correction) * math.radians(1.0)
    assert settled_heel("swe1d", moment) == pytest.approx(settled_heel("quasi-static", moment),
                                                          rel=5e-4)


def test_frozen_water_equals_the_ship_carrying_its_mass():
    # Reference: one rigid body, the ship plus the water block (mass at its centroid, its own
    # roll inertia), about the combined G. Roll hydrodynamics only: sway and heave added mass
    # and damping act on the motion of a reference point, which differs between the two
    # descriptions once the ship heels. The roll decays must then coincide to the integrator's
    # error: 1e-5 of the amplitude over 120 s.
    model = loaded_model(added=(0.0, 0.0, 5e9), damping=(0.0, 0.0, 2e9))
    water_z = TANK.floor_z + 0.5 * TANK.fill_depth
    total = MASS + TANK.mass
    shift = TANK.mass * water_z / total                       # combined G above the ship's G
    water_inertia = TANK.mass * (TANK.breadth ** 2 + TANK.fill_depth ** 2) / 12.0
    inertia = (model.roll_inertia + MASS * shift ** 2
               + water_inertia + TANK.mass * (water_z - shift) ** 2)
    combined = ShipModel(HULL, total, VCG + shift, inertia, added_mass=model.added_mass,
                         damping=model.damping, draft=model.draft)
    roll0 = math.radians(10.0)
    alone = simulate_ship(combined, 0.05, 120.0, ShipState(roll=roll0))
    coupled = simulate_coupled(CoupledShip(model, [make_fluid("frozen", TANK, G)], 0.05,
                                           ShipState(roll=roll0,
                                                     sway=shift * math.sin(roll0),
                                                     heave=shift * (1.0 - math.cos(roll0)))),
                               120.0)
    np.testing.assert_allclose(coupled.state[:, 2], alone.roll, rtol=0, atol=1e-5 * roll0)


def test_coupling_scheme_is_second_order():
    # The predictor-corrector exchanges the dynamic water's load once a step and interpolates
    # it linearly: second order. With the smooth oscillator model (16 m fill), halving the step
    # divides the largest roll error over 60 s (against dt = 0.0125 s) by ~4 (measured 3.9 and
    # 4.1; holding the load in the predictor instead gave 2.4, first order): more than 3.5.
    fluid_tank = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=16.0)
    model = loaded_model(fluid_tank)
    runs = {}
    for dt in (0.2, 0.1, 0.05, 0.0125):
        coupled = CoupledShip(model, [make_fluid("oscillator", fluid_tank, G)], dt,
                              ShipState(roll=math.radians(10.0)))
        runs[dt] = simulate_coupled(coupled, 60.0).state[:, 2]
    reference = runs[0.0125]
    errors = [np.max(np.abs(runs[dt] - reference[::round(dt / 0.0125)]))
              for dt in (0.2, 0.1, 0.05)]
    assert errors[0] / errors[1] > 3.5 and errors[1] / errors[2] > 3.5


def _one_metre_decay(scheme="glimm", correction=True, start=1):
    """A 60 s coupled decay from 10 deg with 1 m of water in the compartment (swe1d, 32 cells):
    (its history, the water model)."""
    tank = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=1.0)
    fluid = make_fluid("swe1d", tank, G, n_cells=32, scheme=scheme, sequence_start=start)
    fluid.solver.volume_correction = correction
    coupled = CoupledShip(loaded_model(tank), [fluid], 0.1, ShipState(roll=math.radians(10.0)))
    return simulate_coupled(coupled, 60.0), fluid


def test_walls_hold_the_water_without_the_volume_correction():
    """Reference: the tank's volume l b h. The finite-volume scheme conserves volume in flux
    form and the walls pass none, so with the volume correction off the water's volume stays at
    l b h to rounding over the whole coupled decay: measured 6.7e-16, allowed rtol 1e-14 (the
    rounding of a 32-cell sum is a few 1e-15). Nothing is handed back or clipped. Catches a
    leak through a wall or a coupling that changes depths outside the flux form, which the
    correction (on by default) would hand back unseen."""
    history, fluid = _one_metre_decay("conservative", correction=False)
    assert history.status == "done"
    tank_volume = fluid.tank.volume
    np.testing.assert_allclose(history.fluid_volume, tank_volume, rtol=1e-14)
    assert fluid.volume_handed_back() == 0.0 and fluid.volume_clipped() == 0.0


VOLUME_STARTS = range(1, 9)


def test_the_volume_correction_hands_back_what_the_sampling_moves():
    """Glimm's random choice is not conservative; its volume correction restores l b h after
    every step (to rounding: measured 9.8e-15 over the 60 s decay at 1 m, rtol 1e-13). What it
    hands back is compared with what the sampling moves with it off, the same decay and starts
    (8 each; random-choice statistics): with the correction off the volume wanders, |change| by
    60 s median 2.4 % of the water (range 0.1 to 4.2 %, and never more than 8.2 % on the way);
    with it on |net handed back| median 2.3 % (range 0.6 to 6.7 %). The two medians must agree
    within a factor 3 (the median of 8 draws of a spread this wide scatters by about 30 %), and
    no start may need more than 20 % (three times the largest measured). Catches a correction
    whose account is off by a factor (the tank length, the cell width) or that hands back a
    leak, and a sampling that drifts systematically."""
    corrected, drifted = [], []
    for start in VOLUME_STARTS:
        history, fluid = _one_metre_decay(start=start)
        tank_volume = fluid.tank.volume
        np.testing.assert_allclose(history.fluid_volume, tank_volume, rtol=1e-13)
        assert history.status == "done"
        corrected.append(abs(fluid.volume_handed_back()) / tank_volume)
        history, _ = _one_metre_decay(correction=False, start=start)
        drifted.append(abs(history.fluid_volume[-1] / tank_volume - 1.0))
    ratio = np.median(corrected) / np.median(drifted)
    assert 1.0 / 3.0 < ratio < 3.0
    assert max(corrected) < 0.2 and max(drifted) < 0.2


def _undamped_energy(model_name, fill, dt, duration=100.0, **options):
    tank = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=fill)
    model = loaded_model(tank, added=(0.0, 2e8, 5e9), damping=(0.0, 0.0, 0.0))
    coupled = CoupledShip(model, [make_fluid(model_name, tank, G, **options)], dt,
                          ShipState(roll=math.radians(10.0)))
    return simulate_coupled(coupled, duration).energies[:, 1]


def test_system_energy_is_conserved_without_damping():
    # Ship and water exchange energy but lose none when nothing dissipates. Frozen water is one
    # rigid body with the ship: conserved to the RK4 error (measured 3e-8): 1e-6. The undamped
    # oscillator (its slider's Coriolis reaction included) to the coupling's second order
    # (measured 7.7e-5 at 0.05 s, 1.7e-5 at 0.025 s): below 2e-4, and falling by more than 3.
    frozen = _undamped_energy("frozen", 4.0, 0.05)
    assert np.max(np.abs(frozen - frozen[0])) < 1e-6 * frozen[0]
    coarse = _undamped_energy("oscillator", 16.0, 0.05, damping_ratio=0.0)
    fine = _undamped_energy("oscillator", 16.0, 0.025, damping_ratio=0.0)
    coarse_error = np.max(np.abs(coarse - coarse[0])) / coarse[0]
    fine_error = np.max(np.abs(fine - fine[0])) / fine[0]
    assert coarse_error < 2e-4 and coarse_error / fine_error > 3.0


ENERGY_STARTS = range(1, 9)


def test_shallow_water_sampling_adds_no_energy():
    """The undamped ship with 4 m of swe1d water (64 cells) over 30 s: bores dissipate 90 % of the
    energy. Reference: the conservative scheme, the same equations without random sampling or
    volume correction. Both first gain energy, in the quarter roll period before the bores
    form: the conservative run 0.284 % of the start energy, the same at 128 cells and for 2.5
    to 10 deg of heel (Glimm's the same at 0.025 s as at 0.05 s), growing with the fill
    (0.015 % at 1 m, 1.2 % at 8 m): a mismatch of the depth-averaged model's loads and energy at
    linear order in the amplitude, not a numerical error and not the sampling's. Glimm's
    largest gain over 8 sequence starts: median 0.322 %, range 0.316 to 0.332 %; its energy
    left at 30 s median 0.0942 of the start energy, range 0.0914 to 0.0952 (the conservative
    run's 0.0954).
    Allowed: the median gain within 0.1 % of the start energy of the conservative one (2.6
    times the measured excess), none above it by 0.2 %; the median energy at 30 s within 0.01
    of the conservative one's (8 times the measured). Catches a sampling biased to one side of
    the Riemann fans or a volume correction that feeds energy (handing back 0.3 % of the water
    at 4 m lifts its potential energy by about 0.5 % of the start energy), and a Glimm scheme
    that dissipates at its bores differently from the finite-volume one."""
    def energy(scheme, start=1):
        values = _undamped_energy("swe1d", 4.0, 0.05, duration=30.0, n_cells=64,
                                  scheme=scheme, sequence_start=start)
        return values.max() / values[0] - 1.0, values[-1] / values[0]

    reference_gain, reference_end = energy("conservative")
    gains, ends = zip(*(energy("glimm", start) for start in ENERGY_STARTS))
    assert abs(np.median(gains) - reference_gain) < 1e-3
    assert max(gains) < reference_gain + 2e-3
    assert np.median(ends) == pytest.approx(reference_end, abs=0.01)
    assert max(ends) < 0.5


def test_impulsive_roll_inertia_tends_to_the_columns_riding_the_floor():
    # Shallow limit of the Stokes-Joukowski inertia with a free surface (Phi = 0 there): each
    # column moves vertically with the floor, J -> m b^2 / 12. The first correction is O(h/b):
    # at h/b = 0.01 within 0.2 % (measured 0.12 %), at 0.001 within 0.02 %.
    from coupling.dynamics.fluids import impulsive_roll_inertia
    for ratio, tolerance in ((0.01, 2e-3), (0.001, 2e-4)):
        mass = ratio * 1.0
        inertia = impulsive_roll_inertia(1.0, ratio, 1.0, 1.0)
        assert inertia == pytest.approx(mass / 12.0, rel=tolerance)
    # Deeper water cannot follow the floor's rotation as freely: J / (m b^2) falls with h/b.
    values = [impulsive_roll_inertia(1.0, r, 1.0, 1.0) / r for r in (0.03, 0.13, 0.5)]
    assert values[0] > values[1] > values[2] > 0.0
