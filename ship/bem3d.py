"""3-D potential-flow hydrodynamics of a hull from Capytaine's panel method (optional).

The same three-mode coefficients as ``ship.strip_stations.hull_hydrodynamics`` (sway, heave,
roll added mass, radiation damping and beam-sea wave excitation of the whole ship, zero speed,
deep water), but from a 3-D boundary-element solution on a panel mesh of the wetted hull
instead of 2-D sections summed along the length. Strip theory is the slender-body limit of this
(Newman 1977, "Marine Hydrodynamics", sec. 7.9; Salvesen, Tuck & Faltinsen 1970): the two differ
by the 3-D flow round the ends and along the hull, an effect of order B/L and largest for
heave and roll at low frequency, where the 2-D heave added mass grows without bound as
omega -> 0 and the 3-D one does not.

Capytaine (Ancellin & Dias 2019, JOSS 4(36) 1341; a rewrite of Nemoh) is an optional
dependency (version 3.0 or later: its mesh API changed in 3.0), imported only inside the
functions: ``pip install -e '.[bem]'``. Without it they raise ``HullError``.

Mesh (``hull_mesh``): each station's section polygon is clipped at the upright waterline
(``ship.radiation``'s wetted contour, the same wetted geometry as the strip theory) and
resampled along its girth at common arc-length fractions (on the corners when every station
has the same number of them, as a box does); the hull between stations is lofted linearly in
x, and quadrilateral panels join neighbouring x nodes. An end whose section has a wetted area
is closed by a flat panelled cap; a stem or stern post of zero breadth closes by itself. The
interior waterplane z = 0 is panelled as a lid, which Capytaine uses to remove the irregular
frequencies (extended boundary integral equation; Capytaine >= 2.1). In 3-D they start much
lower than in 2-D: the interior's longitudinal sloshing modes reach K = omega^2/g ~ 1/T
(T the draft), omega ~ sqrt(g/T), 0.78 rad/s (8 s) for a 16 m draft.

Conventions, mapped explicitly from Capytaine's to the project's (``ship.radiation``):

* axes: the project's x from amidships, y to port, z up. Capytaine's frame is the same but
  with z = 0 on the calm waterline, so a point z_keel above the keel is at z_keel - draft;
  the roll axis is the line through (0, 0, reference_z - draft) along +x.
* modes: Capytaine dofs "Sway" (TranslationDof (0, 1, 0)), "Heave" ((0, 0, 1)) and "Roll"
  (RotationDof about +x through the roll axis: motion direction x (r - r_axis), so the
  generalised normal is y n_z - (z - z_axis) n_y, the project's), in the project's order
  (sway, heave, roll). A_jk is Capytaine's added mass of influenced dof j due to radiating dof
  k; A and B are real and do not depend on the time convention.
* time factor: Capytaine uses exp(-i omega t), the project exp(+i omega t), so a complex
  amplitude is the complex conjugate of the other's.
* incident wave: Capytaine's wave_direction beta = pi/2 is a wave travelling toward +y with
  potential -i g/omega exp(k z) exp(i k y) and elevation Re[exp(i (k y - omega t))] =
  cos(omega t - k y): the project's beam wave from starboard, crest at y = 0 at t = 0.
  Capytaine's force of the fluid on the body is -integral of p n.dof dS with n out of the
  body, as the project's; so the project's excitation is the conjugate of Capytaine's
  (Froude-Krylov plus diffraction): X = conj(X_capytaine).

Cost: one dense complex system of the N hull + lid panels per frequency (Green function
matrices ~ N^2, LU ~ N^3), shared by the three radiation problems and the diffraction one
(docs/costs.md: seconds to tens of seconds a frequency for the tanker). The solver threads are
limited to ``n_threads`` (threadpoolctl; default one core).
"""
import logging
import math
import sys

import numpy as np

from .constants import GRAVITY, RHO_SEA
from .hydrostatics import HullError
from .radiation import _wetted_contour

log = logging.getLogger(__name__)

# Share of cosine spacing in the x and girth panel distributions (0 uniform, 1 full cosine),
# as ship.radiation.CLUSTERING: panels toward the ends (where the form and the 3-D flow change
# fastest) and toward the waterline and the corners, never more than ~2x their neighbours.
CLUSTERING = 0.5
# A contour vertex where the direction turns by more than this is a corner (ship.radiation).
CORNER_ANGLE = math.radians(15.0)
# An end section is closed by a cap if its waterline breadth is at least this share of the
# widest (the built-in forms' end stations are slivers: a sliver cap is harmless, a hole in
# the mesh is not, so the limit only drops the truly knife-edged ends).
CAP_BREADTH_FRACTION = 1e-3
MODES = ("Sway", "Heave", "Roll")
# Default mesh. Measured on a 200 m x 20 m x 8 m box at omega = 0.5 to 1.1 rad/s (strip theory
# alongside): 24 -> 36 girth panels moves the coefficients by up to 3 % of themselves (sway
# added mass near its high-frequency dip by more), 40 -> 80 panels along x by < 1 %, so the
# girth gets the finer division.
LENGTH_PANELS = 40
GIRTH_PANELS = 32
MAX_PANELS = 2000
INSTALL_HINT = "capytaine is not installed: pip install -e '.[bem]'"


def _capytaine():
    """The capytaine module, imported on first use. Its import configures the root logger
    (a rich handler at WARNING) when the root has no handler; a temporary null handler stops
    that, so the caller's logging setup is left as it was."""
    guard = None
    if "capytaine" not in sys.modules and not logging.root.handlers:
        guard = logging.NullHandler()
        logging.root.addHandler(guard)
    try:
        import capytaine
    except ImportError as error:
        raise HullError(INSTALL_HINT) from error
    finally:
        if guard is not None:
            logging.root.removeHandler(guard)
    major = capytaine.__version__.split(".")[0]
    if not (major.isdigit() and int(major) >= 3):
        raise HullError(f"capytaine {capytaine.__version__} is too old (its mesh API changed in "
                        "3.0): pip install -e '.[bem]'")
    return capytaine


def _clustered(n):
    """n + 1 fractions of [0, 1], clustered toward both ends (CLUSTERING)."""
    u = np.linspace(0.0, 1.0, n + 1)
    return (1.0 - CLUSTERING) * u + CLUSTERING * 0.5 * (1.0 - np.cos(math.pi * u))


def _arc(chain):
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(chain, axis=0).T))])


def _corners(chain):
    """Indices of the chain's ends and of its vertices where it turns sharply."""
    edges = np.diff(chain, axis=0)
    keep = np.hypot(*edges.T) > 0.0
    index = np.flatnonzero(keep)
    heading = np.arctan2(edges[keep, 1], edges[keep, 0])
    turn = np.abs(np.angle(np.exp(1j * np.diff(heading))))
    return np.concatenate([[0], index[1:][turn > CORNER_ANGLE], [len(chain) - 1]])


def _split(total, weights):
    """Integers >= 1 proportional to ``weights`` summing to about ``total``."""
    share = total * np.asarray(weights, dtype=float) / np.sum(weights)
    counts = np.maximum(1, np.floor(share).astype(int))
    for k in np.argsort(counts - share)[: max(0, total - counts.sum())]:
        counts[k] += 1
    return counts


def _resample(chain, fractions):
    """Points of ``chain`` at the given fractions of its arc length."""
    arc = _arc(chain)
    s = fractions * arc[-1]
    return np.column_stack([np.interp(s, arc, chain[:, 0]), np.interp(s, arc, chain[:, 1])])


def _resample_by_stretch(chain, corners, counts):
    """``counts[i]`` clustered panels on each stretch between consecutive corners."""
    arc = _arc(chain)
    points = [chain[:1]]
    for (a, b), n in zip(zip(corners[:-1], corners[1:]), counts):
        piece = chain[a:b + 1]
        points.append(_resample(piece, _clustered(n))[1:] if arc[b] > arc[a]
                      else np.repeat(chain[b:b + 1], n, axis=0))
    return np.vstack(points)


def _girth_points(chains, girth_panels):
    """(n_stations, m + 1, 2) resampled contours, starboard waterline to port waterline."""
    lengths = [_arc(c)[-1] for c in chains]
    reference = chains[int(np.argmax([c[-1, 0] - c[0, 0] for c in chains]))]
    ref_corners = _corners(reference)
    same_corners = all(len(_corners(c)) == len(ref_corners) for c, s in zip(chains, lengths)
                       if s > 0.0)
    if same_corners and len(ref_corners) > 2:
        stretch = np.diff(_arc(reference)[ref_corners])
        counts = _split(girth_panels, stretch)
        if np.allclose(stretch, stretch[::-1], rtol=1e-9, atol=1e-9):
            counts = np.maximum(counts, counts[::-1])   # keep a symmetric section symmetric
        out = []
        for chain, s in zip(chains, lengths):
            corners = _corners(chain) if s > 0.0 else np.linspace(0, len(chain) - 1,
                                                                  len(ref_corners)).astype(int)
            out.append(_resample_by_stretch(chain, corners, counts))
        return np.array(out)
    fractions = _clustered(girth_panels)
    return np.array([_resample(c, fractions) if s > 0.0 else np.repeat(c[:1], len(fractions), 0)
                     for c, s in zip(chains, lengths)])


def _interpolate_stations(stations, contours, x):
    """Contours at the x nodes, linear in x between the bracketing stations."""
    k = np.clip(np.searchsorted(stations, x, side="right") - 1, 0, len(stations) - 2)
    w = ((x - stations[k]) / (stations[k + 1] - stations[k]))[:, None, None]
    return (1.0 - w) * contours[k] + w * contours[k + 1]


def _quads(nx, ny, offset=0):
    """Faces (i, j), (i, j + 1), (i + 1, j + 1), (i + 1, j) of an (nx + 1) x (ny + 1) grid of
    vertices numbered i * (ny + 1) + j."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    a = i * (ny + 1) + j
    return offset + np.stack([a, a + 1, a + ny + 2, a + ny + 1], axis=-1).reshape(-1, 4)


def _cap(contour, x, columns, stern):
    """Vertices and faces of a flat cap closing the contour (m + 1, 2) at ``x``: rows join the
    girth points j and m - j, each cut into ``columns`` panels; the normal points out of the
    hull (-x at the stern, +x at the bow)."""
    m = len(contour) - 1
    rows = np.arange(m // 2 + 1)
    c = np.linspace(0.0, 1.0, columns + 1)[None, :, None]
    grid = contour[rows][:, None, :] + c * (contour[m - rows] - contour[rows])[:, None, :]
    vertices = np.column_stack([np.full(grid.shape[0] * grid.shape[1], x),
                                grid.reshape(-1, 2)])
    faces = _quads(len(rows) - 1, columns)
    return vertices, (faces if stern else faces[:, ::-1])


def _as_stations(hull):
    if hasattr(hull, "stations"):
        return np.asarray(hull.stations, dtype=float), [np.asarray(s, dtype=float)
                                                         for s in hull.sections]
    half = 0.5 * float(hull.length)
    section = np.asarray(hull.section, dtype=float)
    return np.array([-half, half]), [section, section]


def _waterline_breadth(chain):
    return float(chain[-1, 0] - chain[0, 0])


def hull_mesh(hull, draft, length_panels=LENGTH_PANELS, girth_panels=GIRTH_PANELS, lid=True):
    """Capytaine meshes (hull, lid) of ``hull`` upright at ``draft`` (m above the keel).

    hull: a ``StationHull`` (``stations``, ``sections``) or a ``PrismaticHull``.
    length_panels: panels along x (clustered toward the ends, CLUSTERING), at least 4.
    girth_panels: panels round every station's wetted girth, starboard waterline to port
        waterline (clustered toward the waterline and the corners), at least 4. Beam seas vary
        little along x, so the girth needs the finer division (see ``GIRTH_PANELS``).
    lid: also return a mesh of the interior waterplane for irregular-frequency removal
        (the hull's x division, panels across about as wide as the girth panels); else None.

    Returns (hull mesh, lid mesh or None), Capytaine ``Mesh`` objects in Capytaine's frame
    (z = 0 on the waterline, see the module docstring), hull normals out of the body, lid
    normals down. Raises HullError if capytaine is missing or the hull/draft is unusable.
    """
    cpt = _capytaine()
    stations, sections = _as_stations(hull)
    draft = float(draft)
    if not math.isfinite(draft) or draft <= 0.0:
        raise HullError(f"draft = {draft!r} m: must be finite and > 0")
    widest = max(sections, key=lambda s: np.ptp(s[:, 0]))
    if not widest[:, 1].min() < draft < widest[:, 1].max():
        raise HullError(f"draft = {draft!r} m: must lie strictly between the keel "
                        f"({widest[:, 1].min():g} m) and the top ({widest[:, 1].max():g} m) "
                        "of the widest section")
    chains = [_wetted_contour(s, draft) for s in sections]
    breadths = np.array([_waterline_breadth(c) for c in chains])
    girth = max(_arc(c)[-1] for c in chains)
    length = float(stations[-1] - stations[0])
    for name, value in (("length_panels", length_panels), ("girth_panels", girth_panels)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) \
                or not 4 <= value <= MAX_PANELS:
            raise HullError(f"{name} = {value!r}: must be an integer from 4 to {MAX_PANELS}")
    nx, ng = int(length_panels), int(girth_panels)
    size = girth / ng          # the girth panels' mean length (m): caps and lid alike

    contours = _girth_points(chains, ng)                       # (n_stations, m + 1, 2)
    m = contours.shape[1] - 1
    x = stations[0] + length * _clustered(nx)
    x[-1] = stations[-1]
    loft = _interpolate_stations(stations, contours, x)         # (nx + 1, m + 1, 2)
    vertices = [np.column_stack([np.repeat(x, m + 1), loft.reshape(-1, 2)])]
    faces = [_quads(nx, m)]
    count = vertices[0].shape[0]
    caps = []
    for end, stern in ((0, True), (-1, False)):
        if breadths[end] >= CAP_BREADTH_FRACTION * breadths.max():
            columns = max(1, math.ceil(breadths[end] / size))
            v, f = _cap(loft[end], x[end], columns, stern)
            vertices.append(v)
            faces.append(f + count)
            count += v.shape[0]
            caps.append("stern" if stern else "bow")
    vertices = np.vstack(vertices)
    vertices[:, 2] = np.minimum(vertices[:, 2], 0.0)
    mesh = cpt.Mesh(vertices, np.vstack(faces), name="hull", auto_check=False)
    log.debug("hull mesh: %d x %d panels along x and girth, caps %s, %d faces after cleaning",
              nx, m, caps or "none", mesh.nb_faces)

    lid_mesh = None
    if lid:
        across = max(2, math.ceil(breadths.max() / size))
        c = _clustered(across)[None, :]
        y = loft[:, 0, 0][:, None] + c * (loft[:, -1, 0] - loft[:, 0, 0])[:, None]
        lid_vertices = np.column_stack([np.repeat(x, across + 1), y.ravel(),
                                        np.zeros(y.size)])
        lid_mesh = cpt.Mesh(lid_vertices, _quads(nx, across), name="lid", auto_check=False)
        log.debug("lid mesh: %d faces", lid_mesh.nb_faces)
    return mesh, lid_mesh


def hull_hydrodynamics_3d(hull, draft, omega, reference_z, rho=RHO_SEA, g=GRAVITY,
                          length_panels=LENGTH_PANELS, girth_panels=GIRTH_PANELS, lid=True, mesh=None,
                          x_range=None, n_threads=1):
    """Whole-ship (added mass (n, 3, 3), damping (n, 3, 3), excitation (n, 3) complex) at the
    frequencies ``omega`` (rad/s) from Capytaine's 3-D BEM: the return contract of
    ``ship.strip_stations.hull_hydrodynamics``.

    Modes (sway, heave, roll), roll about the axis at ``reference_z`` m above the keel on the
    centre line; kg, kg m, kg m^2 and N s/m, N s, N m s/rad; excitation N and N m per m of
    amplitude of the beam wave zeta_a cos(omega t - k y) from starboard, with the project's
    exp(+i omega t) (the mapping from Capytaine's conventions is in the module docstring).

    length_panels, girth_panels, lid: the mesh, as ``hull_mesh``; or ``mesh``, a
        (hull mesh, lid mesh or None) pair from ``hull_mesh`` for this hull and draft.
    x_range: (x0, x1) m, integrate the pressure only over the hull panels whose centres lie in
        x0 <= x <= x1 (the loads of that slice; the whole hull if None).
    n_threads: threads for Capytaine's Green function and linear algebra (None: its default).
    """
    cpt = _capytaine()
    from capytaine.bem.airy_waves import airy_waves_pressure

    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if omega.ndim != 1 or omega.size == 0 or not np.all(np.isfinite(omega)) \
            or not np.all(omega > 0.0):
        raise HullError(f"omega = {omega!r}: must be finite frequencies > 0 (rad/s)")
    if not math.isfinite(float(reference_z)):
        raise HullError(f"reference_z = {reference_z!r} m: must be a finite height above the keel")
    hull_panels, lid_panels = mesh if mesh is not None else hull_mesh(
        hull, draft, length_panels, girth_panels, lid)
    axis = (0.0, 0.0, float(reference_z) - float(draft))
    body = cpt.FloatingBody(mesh=hull_panels, lid_mesh=lid_panels,
                            dofs=cpt.rigid_body_dofs(only=MODES, rotation_center=axis),
                            name="hull")
    centres = hull_panels.faces_centers
    selected = np.ones(hull_panels.nb_faces, dtype=bool) if x_range is None else \
        (centres[:, 0] >= x_range[0]) & (centres[:, 0] <= x_range[1])
    # -n.dof dS per panel and mode: the generalised force is the pressure times this, summed
    # (Capytaine's FloatingBody.integrate_pressure restricted to the selected panels).
    weights = np.stack([-np.sum(body.dofs[mode].evaluate_motion(hull_panels)
                                * hull_panels.faces_normals, axis=1) * hull_panels.faces_areas
                        for mode in MODES], axis=1) * selected[:, None]

    problems = []
    for w in omega:
        problems += [cpt.RadiationProblem(body=body, radiating_dof=mode, omega=w, rho=rho, g=g)
                     for mode in MODES]
        problems.append(cpt.DiffractionProblem(body=body, wave_direction=0.5 * math.pi,
                                               omega=w, rho=rho, g=g))
    solver = cpt.BEMSolver()
    log.info("Capytaine: %d hull + %d lid panels, %d frequencies", hull_panels.nb_faces,
             0 if lid_panels is None else lid_panels.nb_faces, omega.size)
    results = solver.solve_all(problems, n_threads=n_threads, progress_bar=False)

    n = omega.size
    added = np.empty((n, 3, 3))
    damping = np.empty((n, 3, 3))
    excitation = np.empty((n, 3), dtype=complex)
    for result in results:
        if hasattr(result, "exception"):
            raise HullError(f"Capytaine failed at omega = {result.omega:.4g} rad/s: "
                            f"{result.exception}")
        index = int(np.argmin(np.abs(omega - result.omega)))
        pressure = np.asarray(result.pressure)[body.hull_mask]
        if isinstance(result.problem, cpt.DiffractionProblem):
            total = pressure + airy_waves_pressure(centres, result.problem)
            # exp(-i omega t) -> exp(+i omega t): the complex conjugate.
            excitation[index] = np.conj(total @ weights)
        else:
            force = pressure @ weights       # Capytaine: omega^2 A + i omega B per unit motion
            k = MODES.index(result.radiating_dof)
            added[index, :, k] = force.real / result.omega ** 2
            damping[index, :, k] = force.imag / result.omega
    return added, damping, excitation
