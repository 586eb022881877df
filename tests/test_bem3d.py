"""3-D hydrodynamic coefficients from Capytaine (ship.bem3d) against the project's strip theory.

Reference: strip theory is the slender-body limit of the 3-D problem (Newman 1977, "Marine
Hydrodynamics", sec. 7.9; Salvesen, Tuck & Faltinsen 1970): for a long body in beam seas the
3-D added mass, damping and wave excitation approach the 2-D section values times the length,
the difference being the 3-D flow round the ends, of relative order B/L. The body is a
200 m x 20 m box at 8 m draft (L/B = 10), for which ``ship.strip_stations.hull_hydrodynamics``
is the 2-D Frank close-fit solution of its section times the length. Each 3-D coefficient must
lie within B/L = 0.1 of the largest strip value of that coefficient over the frequencies
tested (a scale, not the value itself, since sway added mass passes through a dip near
K B/2 ~ 1 where its relative error means nothing); the panel methods' own discretisation
errors (measured ~3 % for the 3-D mesh used, < 1 % for the 2-D one) fit inside that.

The roll axis is 4 m above the waterline, so that the sway-roll coupling is large and its sign
set by the axis position: a roll axis on the wrong side of the waterline, a sign or a mode-order
error changes A24/B24 by far more than the tolerance; an excitation in the wrong time
convention (not conjugated) or from the wrong side turns its phase by 2-3.5 rad or by pi,
against the 0.15 rad allowed (B/L plus the mesh error, in radians of phase).

Capytaine is optional: the tests that need it are skipped cleanly without it; the message of the
missing-capytaine error is tested in any case.
"""
import math
import sys
import types

import numpy as np
import pytest

from ship import HullError, PrismaticHull
from ship.radiation import section_hydrodynamics
from ship.strip_stations import hull_hydrodynamics

LENGTH, BREADTH, DEPTH, DRAFT = 200.0, 20.0, 12.0, 8.0
REFERENCE_Z = 12.0                 # roll axis 4 m above the waterline
SLENDERNESS = BREADTH / LENGTH     # B/L: the order of the end effects
# Beam-sea frequencies from lambda = 1.2 L down to 0.18 L (K B/2 = 0.25 to 1.7).
OMEGA = np.array([0.5, 0.7, 0.9, 1.1, 1.3])
# Short waves only (lambda <= L/4) for the midship slice, where the ends' waves are weak.
SHORT = OMEGA >= 0.9
PHASE_TOLERANCE = 0.15             # rad
PAIRS = [(0, 0), (1, 1), (2, 2), (0, 2)]
NAMES = {(0, 0): "22", (1, 1): "33", (2, 2): "44", (0, 2): "24"}


def box():
    return PrismaticHull.box(LENGTH, BREADTH, DEPTH)


@pytest.fixture(scope="module")
def cpt():
    return pytest.importorskip("capytaine")


@pytest.fixture(scope="module")
def mesh(cpt):
    from ship.bem3d import hull_mesh
    return hull_mesh(box(), DRAFT)


@pytest.fixture(scope="module")
def whole_ship(mesh):
    from ship.bem3d import hull_hydrodynamics_3d
    return hull_hydrodynamics_3d(box(), DRAFT, OMEGA, REFERENCE_Z, mesh=mesh)


@pytest.fixture(scope="module")
def strip():
    return hull_hydrodynamics(box(), DRAFT, OMEGA, REFERENCE_Z)


def test_mesh_closes_the_wetted_box(mesh):
    """Reference: Gauss's theorem on the closed wetted surface plus the waterplane: the integral
    of z n_z (and of x n_x, y n_y) dS over the hull is the displaced volume L B T exactly for
    flat panels; the lid covers the waterplane L B with its normal down."""
    hull, lid = mesh
    c, n, a = hull.faces_centers, hull.faces_normals, hull.faces_areas
    volume = LENGTH * BREADTH * DRAFT
    for axis in range(3):
        assert np.sum(c[:, axis] * n[:, axis] * a) == pytest.approx(volume, rel=1e-9)
    assert np.all(c[:, 2] <= 0.0)
    assert np.sum(a) == pytest.approx(LENGTH * (BREADTH + 2 * DRAFT) + 2 * BREADTH * DRAFT,
                                      rel=1e-9)
    assert np.sum(lid.faces_areas) == pytest.approx(LENGTH * BREADTH, rel=1e-9)
    assert np.allclose(lid.faces_normals, [0.0, 0.0, -1.0])
    assert np.allclose(lid.faces_centers[:, 2], 0.0)


def test_whole_ship_coefficients_approach_strip_theory(whole_ship, strip):
    added3, damping3, _ = whole_ship
    added2, damping2, _ = strip
    for name, three, two in (("A", added3, added2), ("B", damping3, damping2)):
        for j, k in PAIRS:
            scale = np.max(np.abs(two[:, j, k]))
            error = np.abs(three[:, j, k] - two[:, j, k]) / scale
            assert np.all(error < SLENDERNESS), \
                f"{name}{NAMES[j, k]}: 3-D {three[:, j, k]} vs strip {two[:, j, k]}, " \
                f"error {error} of the largest"
    # Fore-aft and port-starboard symmetry of the box: A and B symmetric, sway/roll decoupled
    # from heave (to the Green function's accuracy, against the coefficients' size).
    for three in (added3, damping3):
        assert np.allclose(three, np.swapaxes(three, 1, 2), rtol=0.0,
                           atol=1e-2 * np.max(np.abs(three)))
        assert np.max(np.abs(three[:, 1, [0, 2]])) < 1e-3 * np.max(np.abs(three[:, [0, 2], 0]))


def test_excitation_magnitude_and_phase_follow_strip_theory(whole_ship, strip):
    """Same incidence (from starboard) and phase convention (crest at y = 0 at t = 0,
    exp(+i omega t)) as ship.radiation: magnitudes within B/L of the largest, phases within
    PHASE_TOLERANCE, and the roll moment in phase with the sway force about an axis above the
    waterline (both driven by the same horizontal pressure)."""
    excitation3 = whole_ship[2]
    excitation2 = strip[2]
    for j in range(3):
        scale = np.max(np.abs(excitation2[:, j]))
        error = np.abs(np.abs(excitation3[:, j]) - np.abs(excitation2[:, j])) / scale
        assert np.all(error < SLENDERNESS), (j, excitation3[:, j], excitation2[:, j])
        phase = np.angle(excitation3[:, j] / excitation2[:, j])
        assert np.all(np.abs(phase) < PHASE_TOLERANCE), (j, phase)
    # Sign of roll relative to sway: same sign as strip theory's ratio.
    assert np.all(np.real(excitation3[:, 2] / excitation3[:, 0])
                  * np.real(excitation2[:, 2] / excitation2[:, 0]) > 0.0)


def test_midship_slice_approaches_the_section_per_metre(mesh):
    """Loads per metre on the panels within L/8 of amidships against the 2-D section values
    (short waves, lambda <= L/4), with the same tolerance as the whole ship: B/L of the
    section's largest value over all of OMEGA. Local loads are not closer to 2-D than the
    whole ship's: the ends radiate waves that run along the sides, so the sectional values
    ripple along x (measured: A22 per metre amidships 20 % above the 2-D value at 0.9 rad/s,
    in its dip, i.e. 5 % of its largest), which the whole-ship integral averages out."""
    from ship.bem3d import hull_hydrodynamics_3d
    hull = mesh[0]
    half = LENGTH / 8.0
    inside = np.abs(hull.faces_centers[:, 0]) <= half
    x = hull.vertices[hull.faces[inside]][..., 0]
    covered = x.max() - x.min()           # the slice's length, panel edge to panel edge
    assert covered == pytest.approx(2.0 * half, rel=0.1)
    omega = OMEGA[SHORT]
    added3, damping3, excitation3 = hull_hydrodynamics_3d(
        box(), DRAFT, omega, REFERENCE_Z, mesh=mesh, x_range=(-half, half))
    section = section_hydrodynamics(box().section, DRAFT, OMEGA, REFERENCE_Z)
    for name, three, two in (("A", added3, section.added_mass),
                             ("B", damping3, section.damping)):
        for j, k in PAIRS:
            scale = np.max(np.abs(two[:, j, k]))
            error = np.abs(three[:, j, k] / covered - two[SHORT, j, k]) / scale
            assert np.all(error < SLENDERNESS), (name, NAMES[j, k], error)
    for j in range(3):
        ratio = excitation3[:, j] / covered / section.excitation[SHORT, j]
        assert np.all(np.abs(np.abs(ratio) - 1.0) < SLENDERNESS), (j, ratio)
        assert np.all(np.abs(np.angle(ratio)) < PHASE_TOLERANCE), (j, ratio)


def test_station_hull_and_prismatic_hull_give_the_same_mesh(cpt, mesh):
    from ship.bem3d import hull_mesh
    stations = hull_mesh(box().as_stations(), DRAFT)
    for a, b in zip(stations, mesh):
        assert np.allclose(a.faces_centers, b.faces_centers, rtol=0.0, atol=1e-9)


def test_without_capytaine_a_one_line_install_hint(monkeypatch):
    """A None entry in sys.modules makes ``import capytaine`` raise ImportError, as when it is
    not installed (whether or not it is)."""
    from ship import bem3d
    monkeypatch.setitem(sys.modules, "capytaine", None)
    with pytest.raises(HullError) as error:
        bem3d.hull_mesh(box(), DRAFT)
    message = str(error.value)
    assert "pip install -e '.[bem]'" in message and "\n" not in message
    with pytest.raises(HullError, match=r"pip install -e '\.\[bem\]'"):
        bem3d.hull_hydrodynamics_3d(box(), DRAFT, [1.0], REFERENCE_Z)


def test_an_old_capytaine_is_refused_with_the_install_hint(monkeypatch):
    """The mesh API used here is Capytaine 3.0's; a 2.x module is refused, not half-used."""
    from ship import bem3d
    monkeypatch.setitem(sys.modules, "capytaine", types.SimpleNamespace(__version__="2.3"))
    with pytest.raises(HullError, match=r"capytaine 2\.3 is too old.*pip install -e '\.\[bem\]'"):
        bem3d.hull_mesh(box(), DRAFT)


def test_bad_mesh_arguments_are_refused(cpt):
    from ship.bem3d import hull_mesh
    for bad in (3, 2.5, True, 10 ** 6):
        with pytest.raises(HullError, match="girth_panels"):
            hull_mesh(box(), DRAFT, girth_panels=bad)
    with pytest.raises(HullError, match="draft"):
        hull_mesh(box(), math.nan)
