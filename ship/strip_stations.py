"""Strip theory over a hull's stations: the 2-D BEM on every station's wetted section, summed
along the length.

For each station the section below the upright waterline is solved by ``ship.radiation``
(Frank close-fit, irregular frequencies removed), giving per metre of hull the added mass and
radiation damping (sway, heave, roll and their couplings, about the roll axis at
``reference_z`` above the keel) and the beam-sea excitation (Froude-Krylov plus diffraction,
from the Haskind relations). The whole-ship values are the trapezoidal integrals of these over
the station positions x (zero speed, beam seas: the strips do not interact, no end
corrections). The excitation of beam waves is the same at every x (the crest line runs along
the ship), so it integrates like the coefficients.

Stations narrower at the waterline than ``MIN_BREADTH_FRACTION`` of the widest one are taken
as contributing nothing (the end stations of the built-in forms are slivers; a plate of the
ship's draft still has sway added mass, so the cut-off is kept small and its effect is a
trapezoid panel at each end).
"""
from dataclasses import dataclass

import numpy as np
from threadpoolctl import threadpool_limits

from .constants import GRAVITY, RHO_SEA
from .radiation import longest_panel, section_hydrodynamics

MIN_BREADTH_FRACTION = 0.01


@dataclass(frozen=True)
class StripCoefficients:
    """Whole-ship hydrodynamic coefficients (SI): ``omega`` (n,) rad/s; ``added_mass``,
    ``damping`` (n, 3, 3) about the roll axis (kg, kg m, kg m2; N s/m, N s, N m s/rad);
    ``excitation`` (n, 3) complex, N and N m per m of wave amplitude (``ship.radiation``
    conventions); ``stations`` the x (m) of the stations that contributed."""
    omega: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    excitation: np.ndarray
    stations: np.ndarray


def waterline_breadth(section, draft):
    """Breadth (m) of a section polygon at the height ``draft`` (its extent in y there)."""
    y, z = section[:, 0], section[:, 1]
    crossings = []
    for k in range(len(y)):
        y0, z0, y1, z1 = y[k - 1], z[k - 1], y[k], z[k]
        if (z0 - draft) * (z1 - draft) <= 0.0 and z0 != z1:
            crossings.append(y0 + (draft - z0) / (z1 - z0) * (y1 - y0))
        elif z0 == z1 == draft:
            crossings += [y0, y1]
    return max(crossings) - min(crossings) if crossings else 0.0


def strip_coefficients(stations, sections, draft, omega, reference_z, rho=RHO_SEA, g=GRAVITY,
                       panels=64):
    """``StripCoefficients`` of the hull given by ``stations`` (x, m, increasing) and their
    section polygons, upright at ``draft`` (m above the keel), at the frequencies ``omega``."""
    x = np.asarray(stations, dtype=float)
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    breadths = np.array([waterline_breadth(np.asarray(s, dtype=float), draft)
                         for s in sections])
    active = breadths >= MIN_BREADTH_FRACTION * breadths.max()
    n = omega.size
    added = np.zeros((len(x), n, 3, 3))
    damping = np.zeros((len(x), n, 3, 3))
    excitation = np.zeros((len(x), n, 3), dtype=complex)
    # Stations with the same polygon (a parallel middle body, the mirrored ends of a fore-aft
    # symmetric form) share one solve: same input, same numbers, bit for bit.
    solved = {}
    for k in np.flatnonzero(active):
        polygon = np.asarray(sections[k], dtype=float)
        key = polygon.tobytes() + np.int64(polygon.shape[0]).tobytes()
        if key not in solved:
            # the resolution is checked once for the whole hull (hull_longest_panel)
            result = section_hydrodynamics(polygon, draft, omega, reference_z, rho, g,
                                           panels=panels, warn_resolution=False)
            solved[key] = (result.added_mass, result.damping, result.excitation)
        added[k], damping[k], excitation[k] = solved[key]
    return StripCoefficients(omega, np.trapezoid(added, x, axis=0),
                             np.trapezoid(damping, x, axis=0),
                             np.trapezoid(excitation, x, axis=0), x[active])


def hull_hydrodynamics(hull, draft, omega, reference_z, rho=RHO_SEA, g=GRAVITY, panels=64):
    """Whole-ship (added mass (n, 3, 3), damping (n, 3, 3), excitation (n, 3) complex) at the
    frequencies ``omega``: a prism's one section times its length, or strip theory over a
    ``StationHull``'s stations (``strip_coefficients``). Solved with one BLAS thread: a
    multithreaded LAPACK solve rounds differently with the thread count, and these numbers are
    kept (BEM tables on disk) and must be the same bits wherever they were computed."""
    with threadpool_limits(limits=1, user_api="blas"):
        return _hull_hydrodynamics(hull, draft, omega, reference_z, rho, g, panels)


def _hull_hydrodynamics(hull, draft, omega, reference_z, rho, g, panels):
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if hasattr(hull, "stations"):
        strips = strip_coefficients(hull.stations, hull.sections, draft, omega, reference_z,
                                    rho, g, panels)
        return strips.added_mass, strips.damping, strips.excitation
    result = section_hydrodynamics(hull.section, draft, omega, reference_z, rho, g,
                                   panels=panels, warn_resolution=False)
    return (hull.length * result.added_mass, hull.length * result.damping,
            hull.length * result.excitation)


def hull_longest_panel(hull, draft, panels):
    """The longest panel (m) the BEM lays on any section of ``hull`` it solves at ``draft``: a
    prism's one section, or every station that ``strip_coefficients`` keeps."""
    if not hasattr(hull, "stations"):
        return longest_panel(hull.section, draft, panels)
    sections = [np.asarray(s, dtype=float) for s in hull.sections]
    breadths = np.array([waterline_breadth(s, draft) for s in sections])
    active = np.flatnonzero(breadths >= MIN_BREADTH_FRACTION * breadths.max())
    return max(longest_panel(sections[k], draft, panels) for k in active)


def hull_key(hull):
    """Bytes that identify a hull's geometry (for caching its hydrodynamic tables)."""
    if hasattr(hull, "stations"):
        return np.asarray(hull.stations, dtype=float).tobytes() + b"".join(
            np.asarray(s, dtype=float).tobytes() for s in hull.sections)
    return hull.section.tobytes() + np.float64(hull.length).tobytes()


def hull_waterline_beam(hull, draft):
    """The largest waterline breadth (m) of the hull upright at ``draft``."""
    sections = hull.sections if hasattr(hull, "stations") else [hull.section]
    return max(waterline_breadth(np.asarray(s, dtype=float), draft) for s in sections)
