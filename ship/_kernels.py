"""Compiled kernels of the ship model: everything numba compiles in ``ship`` lives here.

Only arrays and floats go in and out. One module on purpose: numba's on-disk cache keys a
function on its own source file, so a kernel calling a kernel in another module could run a
stale copy after an edit.

* ``submerged_section``: area and centroid of the part of a polygon below a horizontal level,
  after rotating it by the heel and lifting it by the heave (Sutherland-Hodgman clipping with the
  shoelace sums accumulated on the fly, so no clipped polygon is ever built);
* ``stations_submerged`` (and ``stations_submerged_shared``, each distinct section clipped
  once): the same summed over the stations of a hull with the integration weights along x;
* ``clip_below``: the clipped polygon itself (the wetted contour, for wave pressure integrals);
* ``ship_rk4_step``, ``ship_derivative``: the sway-heave-roll equations compiled (below).
"""
import math

import numpy as np
from numba import njit


@njit(cache=True)
def submerged_section(section_y, section_z, pivot_z, heel, lift, level):
    """Part of the section below ``level`` after rotating it by ``heel`` (rad, +y side up) about
    the point (0, pivot_z) and raising it by ``lift`` (m); section coordinates (y, z), m.

    Returns (area, centroid_y, centroid_z) of the submerged part in earth axes whose origin is
    the pivot's position before the lift; area 0 (and centroid 0, 0) if nothing is submerged.
    """
    c = math.cos(heel)
    s = math.sin(heel)
    n = section_y.shape[0]
    area2 = 0.0
    moment_y = 0.0
    moment_z = 0.0
    have_first = False
    first_y = 0.0
    first_z = 0.0
    last_y = 0.0
    last_z = 0.0
    y1 = section_y[n - 1] * c - (section_z[n - 1] - pivot_z) * s
    z1 = section_y[n - 1] * s + (section_z[n - 1] - pivot_z) * c + lift
    for k in range(n):
        y0, z0 = y1, z1
        y1 = section_y[k] * c - (section_z[k] - pivot_z) * s
        z1 = section_y[k] * s + (section_z[k] - pivot_z) * c + lift
        inside0 = z0 <= level
        inside1 = z1 <= level
        # Vertices emitted by this edge: the crossing (if any), then the end point if inside.
        for emit in range(2):
            if emit == 0:
                if inside0 == inside1:
                    continue
                w = (level - z0) / (z1 - z0)
                py = y0 + w * (y1 - y0)
                pz = level
            else:
                if not inside1:
                    continue
                py = y1
                pz = z1
            if have_first:
                cross = last_y * pz - py * last_z
                area2 += cross
                moment_y += (last_y + py) * cross
                moment_z += (last_z + pz) * cross
            else:
                have_first = True
                first_y = py
                first_z = pz
            last_y = py
            last_z = pz
    if not have_first:
        return 0.0, 0.0, 0.0
    cross = last_y * first_z - first_y * last_z
    area2 += cross
    moment_y += (last_y + first_y) * cross
    moment_z += (last_z + first_z) * cross
    if area2 == 0.0:
        return 0.0, 0.0, 0.0
    return 0.5 * area2, moment_y / (3.0 * area2), moment_z / (3.0 * area2)


@njit(cache=True)
def clip_below(section_y, section_z, level):
    """Vertices (y, z arrays, in order) of the part of the polygon with z <= level
    (Sutherland-Hodgman). Edges of the result with both ends on the level are the cut."""
    n = section_y.shape[0]
    out_y = np.empty(2 * n)
    out_z = np.empty(2 * n)
    count = 0
    for k in range(n):
        y0 = section_y[k - 1]
        z0 = section_z[k - 1]
        y1 = section_y[k]
        z1 = section_z[k]
        inside0 = z0 <= level
        inside1 = z1 <= level
        if inside0 != inside1:
            out_y[count] = y0 + (level - z0) / (z1 - z0) * (y1 - y0)
            out_z[count] = level
            count += 1
        if inside1:
            out_y[count] = y1
            out_z[count] = z1
            count += 1
    return out_y[:count].copy(), out_z[:count].copy()


@njit(cache=True)
def stations_submerged(all_y, all_z, offsets, weights, pivot_z, heel, lift, level):
    """``submerged_section`` of a hull of stations, at even keel: the sections (their vertices
    ``all_y``, ``all_z`` one after another, station k owning offsets[k]:offsets[k + 1]) each
    clipped as ``submerged_section`` does, their areas and first moments summed with the
    integration ``weights`` along x. Returns (volume, centroid_y, centroid_z) in the same earth
    axes; volume 0 (and centroid 0, 0) if nothing is submerged."""
    volume = 0.0
    moment_y = 0.0
    moment_z = 0.0
    for k in range(weights.shape[0]):
        area, cy, cz = submerged_section(all_y[offsets[k]:offsets[k + 1]],
                                         all_z[offsets[k]:offsets[k + 1]], pivot_z, heel,
                                         lift, level)
        volume += weights[k] * area
        moment_y += weights[k] * area * cy
        moment_z += weights[k] * area * cz
    if volume <= 0.0:
        return 0.0, 0.0, 0.0
    return volume, moment_y / volume, moment_z / volume


@njit(cache=True)
def stations_submerged_shared(all_y, all_z, offsets, weights, representative, pivot_z, heel,
                              lift, level):
    """``stations_submerged`` with each distinct section clipped once: ``representative[k]``
    is the first station whose section is identical to station k's (k itself for the first of
    its kind). The sums run over the stations in order with the same products, so the result is
    ``stations_submerged``'s to the bit; a hull whose parallel midbody repeats one section
    clips it once."""
    count = weights.shape[0]
    areas = np.empty(count)
    centroids_y = np.empty(count)
    centroids_z = np.empty(count)
    for k in range(count):
        if representative[k] == k:
            areas[k], centroids_y[k], centroids_z[k] = submerged_section(
                all_y[offsets[k]:offsets[k + 1]], all_z[offsets[k]:offsets[k + 1]], pivot_z,
                heel, lift, level)
    volume = 0.0
    moment_y = 0.0
    moment_z = 0.0
    for k in range(count):
        j = representative[k]
        volume += weights[k] * areas[j]
        moment_y += weights[k] * areas[j] * centroids_y[j]
        moment_z += weights[k] * areas[j] * centroids_z[j]
    if volume <= 0.0:
        return 0.0, 0.0, 0.0
    return volume, moment_y / volume, moment_z / volume


@njit(cache=True)
def _rectangle_moments(rect_y, rect_z, s, c, heel, level):
    """Area and first moments (ship axes, about the rectangle's centre) of the part of the
    rectangle with y sin(heel) + z cos(heel) <= level (``submerged_section`` at the heel,
    its earth-axes centroid turned back into the section's axes)."""
    area, earth_y, earth_z = submerged_section(rect_y, rect_z, 0.0, heel, 0.0, level)
    return area, area * (earth_y * c + earth_z * s), area * (-earth_y * s + earth_z * c)


@njit(cache=True)
def box_integrals(x_min, x_max, y_min, y_max, floor, ceiling, level, roll, trim):
    """Volume and first moments (x, y, z; about the box's centre, ship axes) of the part of a
    box (ship axes relative to a reference point) below the earth height ``level`` at heel
    ``roll`` and trim ``trim`` (ship.boxes: the section clipped at every x by
    the inclined waterline, Simpson's rule exact between the x where it passes a corner)."""
    sr = math.sin(roll)
    cr = math.cos(roll)
    st = math.sin(trim)
    ct = math.cos(trim)
    xc = 0.5 * (x_min + x_max)
    yc = 0.5 * (y_min + y_max)
    zc = 0.5 * (floor + ceiling)
    half_l = 0.5 * (x_max - x_min)
    half_b = 0.5 * (y_max - y_min)
    half_h = 0.5 * (ceiling - floor)
    # l(x) about the section's centre, xi = x - xc: l = l0 + slope xi.
    l0 = (level + xc * st) / ct - (yc * sr + zc * cr)
    slope = st / ct
    cuts = np.empty(6)
    cuts[0] = -half_l
    n = 1
    if slope != 0.0:
        for k in range(4):
            corner = (half_b if k & 1 else -half_b) * sr + (half_h if k & 2 else -half_h) * cr
            xi = (corner - l0) / slope
            if -half_l < xi < half_l:
                cuts[n] = xi
                n += 1
    cuts[n] = half_l
    n += 1
    for i in range(2, n - 1):            # insertion sort of the interior cuts
        v = cuts[i]
        j = i - 1
        while j >= 1 and cuts[j] > v:
            cuts[j + 1] = cuts[j]
            j -= 1
        cuts[j + 1] = v
    volume = 0.0
    moment_x = 0.0
    moment_y = 0.0
    moment_z = 0.0
    # the section about its centre; y s + z c <= l is submerged_section's clip at the heel
    rect_y = np.array([-half_b, half_b, half_b, -half_b])
    rect_z = np.array([-half_h, -half_h, half_h, half_h])
    a = cuts[0]
    area_a, my_a, mz_a = _rectangle_moments(rect_y, rect_z, sr, cr, roll, l0 + slope * a)
    for i in range(1, n):
        b = cuts[i]
        if b <= a:
            continue
        m = 0.5 * (a + b)
        area_m, my_m, mz_m = _rectangle_moments(rect_y, rect_z, sr, cr, roll, l0 + slope * m)
        area_b, my_b, mz_b = _rectangle_moments(rect_y, rect_z, sr, cr, roll, l0 + slope * b)
        w = (b - a) / 6.0
        volume += w * (area_a + 4.0 * area_m + area_b)
        moment_x += w * (a * area_a + 4.0 * m * area_m + b * area_b)
        moment_y += w * (my_a + 4.0 * my_m + my_b)
        moment_z += w * (mz_a + 4.0 * mz_m + mz_b)
        a, area_a, my_a, mz_a = b, area_b, my_b, mz_b
    return volume, moment_x, moment_y, moment_z


@njit(cache=True)
def box_volume_residual(level, x_min, x_max, y_min, y_max, floor, ceiling, roll, trim, volume):
    return box_integrals(x_min, x_max, y_min, y_max, floor, ceiling, level, roll, trim)[0] - volume


# ---- the compiled sway-heave-roll step -------------------------------------------------------
# One RK4 step of the sway-heave-roll equations, or their derivative at one instant.
# ``ship.dynamics.ShipIntegrator`` owns the configuration and calls them when every load of a
# stage is either the ship's own (hydrostatics over the hull, damping, mooring, radiation memory)
# or known before the step as a function of time only (waves, the water's exchanged load), and
# the inertia carried on board is rigid blocks rolling with the ship.
#
# The arithmetic is the Python path's, operation for operation (``ShipIntegrator.loads`` and
# ``derivative``, ``ShipModel.accelerations``, ``ship.integrate.rk4_step``), so the two paths
# give the same bits: matrix products and the mass solve call the BLAS and LAPACK routines numpy
# calls (``np.dot``, ``np.linalg.solve``), and the square in the carried blocks' roll inertia is
# taken with a run-time exponent (PARAMETER_SQUARE = 2.0), because CPython's ``**`` calls the C
# library's ``pow`` and that differs from ``x * x`` in the last bit for about one value in a
# thousand.
#
# Arguments, packed so that a call unboxes few objects:
# * ``switches`` (int64): SWITCH_* below (the hull's kind, HULL_PRISM or HULL_STATIONS, and
#   which loads are present);
# * ``parameters`` (float): PARAMETER_* below (SI units);
# * ``matrices`` (3, 3, 3): M + A, its inverse, the linear damping, about G;
# * the hull: ``section_y``, ``section_z`` (one section for a prism, of length
#   PARAMETER_LENGTH; else the stations' vertices one after another with ``offsets``,
#   ``weights``, ``representative`` as ``stations_submerged_shared``);
# * ``blocks`` (n, 4): the carried rigid blocks (``_carried_mass``);
# * ``stage_loads`` (3, 3, 3): [waves, timed external load, memory history sum][stage][dof],
#   the stage indexed by its time (0 at t_n, 1 at t_n + dt/2, 2 at t_n + dt);
#   ``memory_stage`` (3, 3, 3): the memory's matrices on the stage velocity per stage.
# Return codes: STEP_OK, or STEP_LEFT_RANGE once a stage's hull has no hydrostatic state (sunk
# or lifted clear).
HULL_PRISM, HULL_STATIONS = 0, 1
STEP_OK, STEP_LEFT_RANGE = 0, 1
(SWITCH_HULL, SWITCH_MOORING, SWITCH_IMPLICIT_MASS, SWITCH_WAVES, SWITCH_EXTERNAL,
 SWITCH_MEMORY) = range(6)
(PARAMETER_LENGTH, PARAMETER_VCG, PARAMETER_DRAFT, PARAMETER_MASS, PARAMETER_RHO, PARAMETER_G,
 PARAMETER_CAPACITY, PARAMETER_ROLL_QUADRATIC, PARAMETER_MOORING_STIFFNESS,
 PARAMETER_MOORING_DAMPING, PARAMETER_SQUARE) = range(11)
N_SWITCHES, N_PARAMETERS = 6, 11


@njit(cache=True)
def _hydrostatic(switches, parameters, section_y, section_z, offsets, weights, representative,
                 heave, roll, out):
    vcg = parameters[PARAMETER_VCG]
    g = parameters[PARAMETER_G]
    weight = parameters[PARAMETER_MASS] * g
    lift = vcg - parameters[PARAMETER_DRAFT] + heave
    if switches[SWITCH_HULL] == HULL_PRISM:
        area, centroid_y, _ = submerged_section(section_y, section_z, vcg, roll, lift, 0.0)
        volume = parameters[PARAMETER_LENGTH] * area
    else:
        volume, centroid_y, _ = stations_submerged_shared(section_y, section_z, offsets,
                                                          weights, representative, vcg, roll,
                                                          lift, 0.0)
    if volume <= 0.0 or volume >= parameters[PARAMETER_CAPACITY] * (1.0 - 1e-12):
        return False
    buoyancy = parameters[PARAMETER_RHO] * g * volume
    out[0] = 0.0
    out[1] = buoyancy - weight
    out[2] = buoyancy * centroid_y
    return True


@njit(cache=True)
def _carried_mass(blocks, roll, square_exponent):
    """Sum of the rigid blocks' mass matrices about G at ``roll``; ``blocks`` rows (mass kg,
    centroid y m, centroid z m in ship axes from G, roll inertia about the centroid kg m2)."""
    extra = np.zeros((3, 3))
    c, s = math.cos(roll), math.sin(roll)
    for k in range(blocks.shape[0]):
        mass, y, z, inertia = blocks[k, 0], blocks[k, 1], blocks[k, 2], blocks[k, 3]
        offset_y = y * c - z * s
        offset_z = y * s + z * c
        roll_term = offset_y ** square_exponent + offset_z ** square_exponent + inertia / mass
        extra[0, 0] += mass * 1.0
        extra[0, 1] += mass * 0.0
        extra[0, 2] += mass * -offset_z
        extra[1, 0] += mass * 0.0
        extra[1, 1] += mass * 1.0
        extra[1, 2] += mass * offset_y
        extra[2, 0] += mass * -offset_z
        extra[2, 1] += mass * offset_y
        extra[2, 2] += mass * roll_term
    return extra


@njit(cache=True)
def ship_derivative(state, stage, stage_loads, memory_stage, switches, parameters, matrices,
                    section_y, section_z, offsets, weights, representative, blocks, out):
    """d(state)/dt into ``out`` (6) at RK stage ``stage`` (its rows of the stage tables); False
    if the hull left its hydrostatic range. Arguments as the section's comment says."""
    loads = np.empty(3)
    if not _hydrostatic(switches, parameters, section_y, section_z, offsets, weights,
                        representative, state[1], state[2], loads):
        return False
    velocity = state[3:]
    if switches[SWITCH_MOORING]:
        loads[0] = loads[0] + (-parameters[PARAMETER_MOORING_STIFFNESS] * state[0]
                               - parameters[PARAMETER_MOORING_DAMPING] * state[3])
        loads[1] = loads[1] + 0.0
        loads[2] = loads[2] + 0.0
    if switches[SWITCH_WAVES]:
        loads = loads + stage_loads[0, stage]
    if switches[SWITCH_EXTERNAL]:
        loads = loads + stage_loads[1, stage]
    if switches[SWITCH_MEMORY]:
        loads = loads + -(stage_loads[2, stage] + np.dot(memory_stage[stage], velocity))
    resisting = np.dot(matrices[2], velocity)
    resisting[2] += parameters[PARAMETER_ROLL_QUADRATIC] * velocity[2] * abs(velocity[2])
    if switches[SWITCH_IMPLICIT_MASS]:
        extra = _carried_mass(blocks, state[2], parameters[PARAMETER_SQUARE])
        acceleration = np.linalg.solve(matrices[0] + extra, loads - resisting)
    else:
        acceleration = np.dot(matrices[1], loads - resisting)
    out[:3] = velocity
    out[3:] = acceleration
    return True


@njit(cache=True)
def ship_rk4_step(state, time_step, stage_loads, memory_stage, switches, parameters, matrices,
                  section_y, section_z, offsets, weights, representative, blocks, out):
    """One classical RK4 step from ``state`` into ``out`` (6); a return code (the section's
    comment). The stages take the stage tables' rows 0, 1, 1, 2."""
    slopes = np.empty((4, 6))
    half = 0.5 * time_step
    stage_state = state
    for k in range(4):
        if k == 1:
            stage_state = state + half * slopes[0]
        elif k == 2:
            stage_state = state + half * slopes[1]
        elif k == 3:
            stage_state = state + time_step * slopes[2]
        if not ship_derivative(stage_state, (k + 1) // 2, stage_loads, memory_stage, switches,
                               parameters, matrices, section_y, section_z, offsets, weights,
                               representative, blocks, slopes[k]):
            return STEP_LEFT_RANGE
    out[:] = state + time_step / 6.0 * (slopes[0] + 2.0 * slopes[1] + 2.0 * slopes[2]
                                        + slopes[3])
    return STEP_OK


# ---- a station hull's solid below a trimmed plane ----------------------------------------------
@njit(cache=True)
def _bisect_right(values, start, stop, x):
    low, high = start, stop
    while low < high:
        middle = (low + high) // 2
        if x < values[middle]:
            high = middle
        else:
            low = middle + 1
    return low - start


@njit(cache=True)
def _bisect_left(values, start, stop, x):
    low, high = start, stop
    while low < high:
        middle = (low + high) // 2
        if values[middle] < x:
            low = middle + 1
        else:
            high = middle
    return low - start


@njit(cache=True)
def trimmed_station_integrals(level, heel, trim, all_y, all_z, vertex_offsets, stations,
                              heights, height_offsets, ranges, whole, panel_first,
                              panel_count, panel_lo, panel_hi, gauss_points, gauss_basis,
                              gauss_x, gauss_w):
    """Volume and first moments (x, Y', Z') of a station hull below the earth plane at
    ``level`` (m) at ``heel`` and a nonzero ``trim`` (rad): ``ship.offsets.StationHull``'s
    integrals at a trim, operation for operation (the same bits). Stations j: vertices
    ``all_y``/``all_z`` [vertex_offsets[j]:vertex_offsets[j + 1]], x ``stations[j]``; at this
    heel their sorted distinct vertex heights ``heights`` [height_offsets[j]:...], their
    range (low, high) and the whole section's (area, area y', area z'). Panels p: stations
    panel_first[p] .. + panel_count[p] (their x the Lagrange nodes), x from panel_lo[p] to
    panel_hi[p], the one-piece Gauss points (p, g) and basis x weights (p, row, g)."""
    st, ct = math.sin(trim), math.cos(trim)
    volume = moment_x = moment_y = moment_z = 0.0
    n_gauss = gauss_x.shape[0]
    for p in range(panel_first.shape[0]):
        lo, hi = panel_lo[p], panel_hi[p]
        first_station, count = panel_first[p], panel_count[p]
        l_lo, l_hi = (level + lo * st) / ct, (level + hi * st) / ct
        if l_lo > l_hi:
            l_lo, l_hi = l_hi, l_lo
        for row in range(count):
            j = first_station + row
            area_j, my_j, mz_j = whole[j, 0], whole[j, 1], whole[j, 2]
            if area_j == 0.0:
                continue
            low, high = ranges[j, 0], ranges[j, 1]
            if l_hi <= low:
                continue
            h0, h1 = height_offsets[j], height_offsets[j + 1]
            first = _bisect_right(heights, h0, h1, l_lo)
            last = _bisect_left(heights, h0, h1, l_hi)
            if first >= last:
                points = gauss_points[p]
                weights = gauss_basis[p, row]
            else:
                cuts = np.empty(last - first)
                n_cuts = 0
                for k in range(first, last):
                    x = (heights[h0 + k] * ct - level) / st
                    if lo < x < hi:
                        cuts[n_cuts] = x
                        n_cuts += 1
                edges = np.empty(n_cuts + 2)
                edges[0] = lo
                edges[1:n_cuts + 1] = np.sort(cuts[:n_cuts])
                edges[n_cuts + 1] = hi
                points = np.empty((n_cuts + 1) * n_gauss)
                gauss_weights = np.empty((n_cuts + 1) * n_gauss)
                n_points = 0
                for e in range(n_cuts + 1):
                    a, b = edges[e], edges[e + 1]
                    mid, half = 0.5 * (a + b), 0.5 * (b - a)
                    if half > 0.0:
                        for g in range(n_gauss):
                            points[n_points] = mid + half * gauss_x[g]
                            gauss_weights[n_points] = half * gauss_w[g]
                            n_points += 1
                points = points[:n_points]
                weights = np.empty(n_points)
                node = stations[j]
                for q in range(n_points):
                    value = 1.0
                    for other in range(count):
                        if other != row:
                            xj = stations[first_station + other]
                            value *= (points[q] - xj) / (node - xj)
                    weights[q] = gauss_weights[q] * value
            y_j = all_y[vertex_offsets[j]:vertex_offsets[j + 1]]
            z_j = all_z[vertex_offsets[j]:vertex_offsets[j + 1]]
            for q in range(points.shape[0]):
                x, w = points[q], weights[q]
                line = (level + x * st) / ct
                if line <= low:
                    continue
                if line >= high:
                    wa = w * area_j
                    volume += wa
                    moment_x += wa * x
                    moment_y += w * my_j
                    moment_z += w * mz_j
                    continue
                a, cy, cz = submerged_section(y_j, z_j, 0.0, heel, 0.0, line)
                wa = w * a
                volume += wa
                moment_x += wa * x
                moment_y += wa * cy
                moment_z += wa * cz
    return volume, moment_x, moment_y, moment_z


@njit(cache=True)
def station_heel_tables(all_y, all_z, vertex_offsets, heel):
    """Per station of a station hull at ``heel`` (rad): its distinct vertex heights
    y sin(heel) + z cos(heel), sorted, one station after another (``heights``, station j's at
    [offsets[j]:offsets[j + 1]], ``offsets`` returned too), their (lowest, highest) and the
    whole section's (area, area y', area z') in heeled axes (``submerged_section`` below an
    infinite level). As numpy's ``unique`` on each station's heights, value for value."""
    s, c = math.sin(heel), math.cos(heel)
    count = vertex_offsets.shape[0] - 1
    heights = np.empty(vertex_offsets[-1])
    offsets = np.zeros(count + 1, dtype=np.int64)
    ranges = np.empty((count, 2))
    whole = np.empty((count, 3))
    filled = 0
    for j in range(count):
        y = all_y[vertex_offsets[j]:vertex_offsets[j + 1]]
        z = all_z[vertex_offsets[j]:vertex_offsets[j + 1]]
        station = np.sort(y * s + z * c)
        start = filled
        for k in range(station.shape[0]):
            if k == 0 or station[k] != station[k - 1]:
                heights[filled] = station[k]
                filled += 1
        offsets[j + 1] = filled
        ranges[j, 0] = heights[start]
        ranges[j, 1] = heights[filled - 1]
        area, centroid_y, centroid_z = submerged_section(y, z, 0.0, heel, 0.0, math.inf)
        whole[j, 0] = area
        whole[j, 1] = area * centroid_y
        whole[j, 2] = area * centroid_z
    return heights[:filled].copy(), offsets, ranges, whole
