"""Compiled kernels of the 2-D shallow-water solver (``Glimm2D``): dimensionally split sweeps of
the 1-D random-choice face solver over the deck plane.

Cache: this module inlines (and links) kernels of ``_kernels.py`` (the bulk face path
``_solve_face_record`` with ``_star_faces`` and ``_face_solution``, ``_reconstruct_jump``,
``_sample_record``, ``_sampled_state``, ``_cell_sums``, ``van_der_corput_kernel``, ``_steps_to``,
``correct_volume``, ``_wall_depth``, the face record's rows FACE_* and the source-velocity column
SOURCE_VELOCITY_ACROSS). numba's on-disk cache keys a function on its
own source file only, so a cached 2-D kernel would keep running stale copies of the 1-D kernels
after an edit of ``_kernels.py``. ``KERNELS_1D_DIGEST`` below is the digest of the ``_kernels.py``
these kernels were written against: while the file on disk has that digest the 2-D kernels are
cached, otherwise they are compiled afresh in every process (correct, only slower to start), and
tests/test_glimm2d.py fails until the digest here is brought up to date, which, as an edit of
this file, also retires its stale cache.

Layouts
-------
The state of a sweep is held as (lines, cells along the sweep): the "y-lines" layout (nx, ny) is
the user's (first index x, second y) and serves the y-sweeps; the "x-lines" layout (ny, nx), its
transpose, serves the x-sweeps, so both sweeps run along contiguous memory. Each layout holds the
depth, the velocity normal to its sweep ("normal") and the one along its lines ("tangential").
The first sweep of a step updates a copy of its lines and writes it transposed into the other
layout, chunk by chunk, so its own input stays intact (a step can be redone) and the second sweep
reads contiguous rows. Because the
splitting alternates X-Y and Y-X, the second sweep's layout is the next step's first one: one
transposition per step, folded into an update.

Floor-elevation jump of the hydrostatic reconstruction (derivation)
------------------------------------------------------------------
Along a sweep direction n the depth-averaged momentum balance at rest is
    d(G h^2 / 2)/dn = h f_n - G h db/dn,
with b the floor elevation above the tank's floor plane, f_n the along-deck apparent acceleration
and G the normal one (both at the column's mid-depth). With s = h sqrt(G) and G locally uniform,
G h^2 / 2 = s^2 / 2, so s ds/dn = s (f_n / sqrt(G) - sqrt(G) db/dn), i.e. on the wet part
    d(s + B)/dn = 0,   dB/dn = -q + sqrt(G) db/dn,   q = f_n / sqrt(G).
The ground B is the 1-D kernel's apparent potential (in units of s) plus sqrt(G) times the floor.
Per face between cells L and R, a spacing dn apart, its jump is taken with the trapezoidal rule
for q and the mean celerity scale for the floor:
    D = B_R - B_L = -dn (q_L + q_R) / 2 + (sqrt(G_L) + sqrt(G_R)) / 2 * (b_R - b_L),
and handed to ``_reconstruct_jump`` (which centres the face ground between the cells' grounds
where both columns are deep and lifts it to the upper one as a column thins, so a dry cell on a
raised floor never lends water). In equilibrium s_L - s_R = D on every face, the two face states
are equal and the face problem is trivial: the state stays at rest to rounding. A discrete
equilibrium exists on the 2-D grid when the face jumps are a discrete gradient (their sum around
every cell corner vanishes): exactly (to rounding) when q and G are uniform, i.e. any steady heel,
trim and acceleration of G, over any floor elevation and with solid cells; under steady rotation
rates G varies with position and the equilibrium holds to second order only.

Status codes returned by ``advance_glimm2d`` are listed in ``STATUS_MESSAGES_2D`` of
``glimm2d.py``.
"""
import hashlib
import math
from pathlib import Path

import numpy as np
from numba import njit, prange

from ._kernels import (BOUNDARY_OPEN, BOUNDARY_WALL, FACE_AL, FACE_AR, FACE_G, FACE_HL,
                       FACE_HR, FACE_HS, FACE_LEFT_HI, FACE_LEFT_LO, FACE_RIGHT_HI,
                       FACE_RIGHT_LO, FACE_UL, FACE_UR, FACE_US, N_FACE_FIELDS,
                       SOURCE_VELOCITY_ACROSS, STATUS_NONFINITE_STATE,
                       STATUS_NONPOSITIVE_NORMAL_GRAVITY, STATUS_OK, STATUS_STEP_LIMIT,
                       TERM_CENTRIPETAL, TERM_CORIOLIS, TERM_HEEL_GRAVITY,
                       TERM_ROLL_ACC_NORMAL, TERM_ROLL_ACC_TANGENTIAL, TERM_TRANSLATION,
                       _cell_sums, _reconstruct_jump, _sample_record,
                       _sampled_state, _solve_face_record, _steps_to, _store_face, _wall_depth,
                       any_rate, correct_volume, van_der_corput_kernel)

# See "Cache" above; tests/test_glimm2d.py prints the new value when _kernels.py has changed.
KERNELS_1D_DIGEST = "12958219a1d5ede7"


def kernels_1d_digest():
    """The digest of the ``_kernels.py`` on disk (first 16 hex digits of its SHA-256)."""
    return hashlib.sha256(Path(__file__).with_name("_kernels.py").read_bytes()).hexdigest()[:16]


CACHE_2D = kernels_1d_digest() == KERNELS_1D_DIGEST

# The second sweep of a step could not be brought within the Courant number (never seen).
STATUS_2D_SECOND_SWEEP_COURANT = 4

# Columns of the 2-D motion table (one row per time), as DeckMotion.as_row.
(DECK2D_TIME, DECK2D_ROLL, DECK2D_ROLL_RATE, DECK2D_ROLL_ACC, DECK2D_PITCH, DECK2D_PITCH_RATE,
 DECK2D_PITCH_ACC, DECK2D_SURGE_ACC, DECK2D_SWAY_ACC, DECK2D_HEAVE_ACC) = range(10)
N_DECK2D_COLUMNS = 10

# Affine forcing: rows (f_x, f_y, G), columns (constant, x, y, z, u, v): e.g.
# f_x = c[0,0] + c[0,1] x + c[0,2] y + c[0,3] z + c[0,4] u + c[0,5] v.
ROW2D_FX, ROW2D_FY, ROW2D_NORMAL = range(3)
COL2D_CONST, COL2D_X, COL2D_Y, COL2D_Z, COL2D_U, COL2D_V = range(6)
# The same per sweep direction (index 0: along x, 1: along y), as (f_n: constant, n, t, z,
# u_n, u_t; G: constant, n, t, z, u_n, u_t), n the sweep direction and t the other one.
N_SWEEP2D_COEFFICIENTS = 12
SWEEP2D_X, SWEEP2D_Y = 0, 1

# Per-line face record of a sweep, one row per field and one column per face (face f lies before
# cell f), so that the face loops run over contiguous rows: the 1-D step's rows (FACE_HL ...
# FACE_FALLBACK of _kernels.py: data, face gravity, star state, celerities, wave fronts, speed,
# fallback flag), which the 1-D ``_solve_face_record`` fills, and the tangential velocity of
# each side.
FACE2D_VL = N_FACE_FIELDS
FACE2D_VR = N_FACE_FIELDS + 1
N_FACE2D_FIELDS = N_FACE_FIELDS + 2
# Per-line cell record: G, sqrt(G), q = f_n / sqrt(G), s = h sqrt(G), the depth the update
# clipped.
CELL2D_NORMAL, CELL2D_ROOT, CELL2D_Q, CELL2D_S, CELL2D_CLIPPED = range(5)
N_CELL2D_FIELDS = 5

# Layout of the solver-state vector shared with the Python class.
(DIAG2D_STEPS, DIAG2D_VOLUME_ADDED, DIAG2D_MAX_COURANT, DIAG2D_TIME, DIAG2D_LAST_DT,
 DIAG2D_STATUS, DIAG2D_BOUNDARY_INFLOW, DIAG2D_CLIPPED_VOLUME, DIAG2D_SPEED_X, DIAG2D_SPEED_Y,
 DIAG2D_RETRIES, DIAG2D_OPENING_VOLUME) = range(12)
N_DIAGNOSTICS_2D = 12

# Column of the along-ship (x) component in the entry velocities of cell sources
# (``sloshing.sources.CellSources``: (along x, across y); the other is SOURCE_VELOCITY_ACROSS).
SOURCE_VELOCITY_ALONG = 0

# Boundary codes per side, in this order.
SIDE2D_X_MIN, SIDE2D_X_MAX, SIDE2D_Y_MIN, SIDE2D_Y_MAX = range(4)

# The time step is sized before the second sweep's state exists: on the exact speed of that
# direction's last sweep, raised by this margin; the second sweep's exact speeds are then checked
# and a step that would exceed the Courant number is redone (counted in DIAG2D_RETRIES).
SECOND_SWEEP_MARGIN_2D = 0.05
MAX_STEP_ATTEMPTS_2D = 40


# --------------------------------------------------------------------------------------------
# Motion and forcing
# --------------------------------------------------------------------------------------------
@njit(cache=CACHE_2D)
def interpolate_deck_motion2d(table, time, row_hint):
    """Linear interpolation of the 2-D motion table at ``time``: (roll, roll_rate, roll_acc,
    pitch, pitch_rate, pitch_acc, surge_acc, sway_acc, heave_acc, row); constant outside."""
    n_rows = table.shape[0]
    if n_rows == 1 or time <= table[0, DECK2D_TIME]:
        r = 0
        w = 0.0
    elif time >= table[n_rows - 1, DECK2D_TIME]:
        r = n_rows - 1
        w = 0.0
    else:
        r = row_hint
        if r < 0 or r >= n_rows - 1 or table[r, DECK2D_TIME] > time:
            r = 0
        while table[r + 1, DECK2D_TIME] < time:
            r += 1
        w = (time - table[r, DECK2D_TIME]) / (table[r + 1, DECK2D_TIME] - table[r, DECK2D_TIME])
    if w == 0.0:
        return (table[r, 1], table[r, 2], table[r, 3], table[r, 4], table[r, 5], table[r, 6],
                table[r, 7], table[r, 8], table[r, 9], r)
    s = r + 1
    return ((1.0 - w) * table[r, 1] + w * table[s, 1], (1.0 - w) * table[r, 2] + w * table[s, 2],
            (1.0 - w) * table[r, 3] + w * table[s, 3], (1.0 - w) * table[r, 4] + w * table[s, 4],
            (1.0 - w) * table[r, 5] + w * table[s, 5], (1.0 - w) * table[r, 6] + w * table[s, 6],
            (1.0 - w) * table[r, 7] + w * table[s, 7], (1.0 - w) * table[r, 8] + w * table[s, 8],
            (1.0 - w) * table[r, 9] + w * table[s, 9], r)


@njit(cache=CACHE_2D)
def deck_forcing_coefficients2d(roll, roll_rate, roll_acc, pitch, pitch_rate, pitch_acc,
                                surge_acc, sway_acc, heave_acc, gravity, weights, out):
    """The apparent acceleration f = g_ship - a_G - omega_dot x r - omega x (omega x r)
    - 2 omega x v at ship point r = (x, y, z) moving at (u, v, 0), as the affine coefficients
    ``out`` (3 x 6, rows ROW2D_*, columns COL2D_*) of f_x, f_y and G = -f_z; the trigonometry is
    done once per step here, not per cell.

    Attitude: Z-Y-X Euler angles without yaw (motion.DeckMotion): earth -> ship axes is
    R_x(roll)^T R_y(pitch)^T; body rates omega = (roll_rate, pitch_rate cos(roll),
    -pitch_rate sin(roll)) and their derivative omega_dot. Term weights (TERM_* of _kernels):
    heel_gravity scales the tilt of gravity (roll and pitch; off: g normal to the deck),
    translation -a_G, roll_acceleration the along-deck and normal_roll_acceleration the normal part
    of -omega_dot x r, centripetal -omega x (omega x r), coriolis -2 omega x v. With no pitch
    and no surge every coefficient equals the 1-D ``forcing_coefficients`` one bit for bit (the
    operations are ordered so)."""
    s = math.sin(roll)
    c = math.cos(roll)
    sp = math.sin(pitch)
    cp = math.cos(pitch)
    # Acceleration of G in ship axes: R_x^T R_y^T (surge, sway, heave).
    a_pitched_z = sp * surge_acc + cp * heave_acc
    a_x = cp * surge_acc - sp * heave_acc
    a_y = sway_acc * c + a_pitched_z * s
    a_z = -sway_acc * s + a_pitched_z * c
    wx = roll_rate
    wy = pitch_rate * c
    wz = -pitch_rate * s
    dwx = roll_acc
    dwy = pitch_acc * c - pitch_rate * roll_rate * s
    dwz = -pitch_acc * s - pitch_rate * roll_rate * c
    w_heel = weights[TERM_HEEL_GRAVITY]
    w_tr = weights[TERM_TRANSLATION]
    w_tan = weights[TERM_ROLL_ACC_TANGENTIAL]
    w_nor = weights[TERM_ROLL_ACC_NORMAL]
    w_c = weights[TERM_CENTRIPETAL]
    w_cor = weights[TERM_CORIOLIS]
    g_cp = gravity * cp
    # f_x
    out[0, 0] = w_heel * gravity * sp - w_tr * a_x
    out[0, 1] = w_c * (wy * wy + wz * wz)
    out[0, 2] = w_tan * dwz - w_c * (wx * wy)
    out[0, 3] = -w_tan * dwy - w_c * (wx * wz)
    out[0, 4] = 0.0
    out[0, 5] = w_cor * 2.0 * wz
    # f_y
    out[1, 0] = -w_heel * g_cp * s - w_tr * a_y
    out[1, 1] = -w_tan * dwz - w_c * (wx * wy)
    out[1, 2] = w_c * (wx * wx + wz * wz)
    out[1, 3] = w_tan * dwx - w_c * (wy * wz)
    out[1, 4] = -(w_cor * 2.0 * wz)
    out[1, 5] = 0.0
    # G = -f_z
    out[2, 0] = gravity * (w_heel * (c * cp) + (1.0 - w_heel)) + w_tr * a_z
    out[2, 1] = -w_nor * dwy + w_c * (wx * wz)
    out[2, 2] = w_nor * dwx + w_c * (wy * wz)
    out[2, 3] = -w_c * (wx * wx + wy * wy)
    out[2, 4] = -(w_cor * 2.0 * wy)
    out[2, 5] = w_cor * 2.0 * wx


@njit(cache=CACHE_2D)
def sweep_coefficients2d(coefficients, out):
    """Per-direction forcing rows ``out`` (2 x 12, SWEEP2D_X / SWEEP2D_Y) from the 3 x 6
    coefficients: for each sweep, (f_n | G) as (constant, n, t, z, u_n, u_t)."""
    for direction in range(2):
        row_n = ROW2D_FX if direction == SWEEP2D_X else ROW2D_FY
        col_n = COL2D_X if direction == SWEEP2D_X else COL2D_Y
        col_t = COL2D_Y if direction == SWEEP2D_X else COL2D_X
        col_un = COL2D_U if direction == SWEEP2D_X else COL2D_V
        col_ut = COL2D_V if direction == SWEEP2D_X else COL2D_U
        for block in range(2):
            row = row_n if block == 0 else ROW2D_NORMAL
            base = 6 * block
            out[direction, base + 0] = coefficients[row, COL2D_CONST]
            out[direction, base + 1] = coefficients[row, col_n]
            out[direction, base + 2] = coefficients[row, col_t]
            out[direction, base + 3] = coefficients[row, COL2D_Z]
            out[direction, base + 4] = coefficients[row, col_un]
            out[direction, base + 5] = coefficients[row, col_ut]


@njit(cache=CACHE_2D, inline="always")
def _sweep_forcing2d(c, position_n, position_t, z, u_n, u_t):
    """(f_n, G) from one sweep's coefficient row ``c`` (12 values)."""
    along = c[0] + c[1] * position_n + c[2] * position_t + c[3] * z + c[4] * u_n + c[5] * u_t
    normal = c[6] + c[7] * position_n + c[8] * position_t + c[9] * z + c[10] * u_n \
        + c[11] * u_t
    return along, normal


@njit(cache=CACHE_2D)
def forcing_fields2d(depth, velocity_x, velocity_y, floor_level, cell_x, cell_y, coefficients,
                     fx_out, fy_out, normal_out):
    """Cell values of f_x, f_y and G (arrays nx x ny) at each column's mid-depth
    z = floor_level + h/2. Returns False if G <= 0 anywhere."""
    ok = True
    c = coefficients
    for i in range(depth.shape[0]):
        for j in range(depth.shape[1]):
            z = floor_level[i, j] + 0.5 * depth[i, j]
            x = cell_x[i]
            y = cell_y[j]
            u = velocity_x[i, j]
            v = velocity_y[i, j]
            fx_out[i, j] = c[0, 0] + c[0, 1] * x + c[0, 2] * y + c[0, 3] * z + c[0, 4] * u \
                + c[0, 5] * v
            fy_out[i, j] = c[1, 0] + c[1, 2] * y + c[1, 1] * x + c[1, 3] * z + c[1, 5] * v \
                + c[1, 4] * u
            normal = c[2, 0] + c[2, 2] * y + c[2, 1] * x + c[2, 3] * z + c[2, 5] * v \
                + c[2, 4] * u
            normal_out[i, j] = normal
            if not normal > 0.0:
                ok = False
    return ok


# --------------------------------------------------------------------------------------------
# One sweep: faces, then cells, chunk by chunk
# --------------------------------------------------------------------------------------------
# A sweep is done as the 1-D step does its tank (``_kernels.py``, "Face problems in bulk"), over
# chunks of whole lines taken as one run of cells (a layout holds its lines one after the other):
# the cell forcing, the reconstruction of the faces between neighbouring cells and the sampled
# update are branch-free loops over separate contiguous rows starting at 0, so that the compiler
# runs them four cells or faces at a time, and the face problems go to the 1-D
# ``_solve_face_record`` (four at a time in ``_star_faces``, the few it flags one at a time).
# Face record slot c is the face before cell c (rows FACE_* of _kernels.py and FACE2D_VL/VR);
# the face after the last cell of each line has its own record (``ends``, one slot per line).
# The bulk loops run across the junctions of the lines, and what they compute there is replaced
# one line at a time: a line's first face (its start against the ghost; the bulk loop put the
# junction with the line before there), its faces beside solid cells, and the update of its last
# cell (whose next face is in ``ends``). Per chunk the sums are formed in four partial sums
# (``_cell_sums``) and over the chunks in chunk order, and the chunks are fixed by the grid, so
# results are the same bits serially and on any number of threads. Calls go per chunk, not per
# line: every array view a call takes costs reference counting, which for the 8-cell lines of a
# coarse grid was as much as the work.
CHUNK_CELLS_2D = 1024
# The first sweep's transposition writes CHUNK_LINES_2D consecutive values of each column (a
# cache line) per chunk.
CHUNK_LINES_2D = 8
# Chunks per tile. The second sweep of a step (its time step known) does a tile's faces and then
# its cells in tile records, which stay in the cache between the two; the first sweep (whose
# faces size the step) keeps a whole face record, shared by the two layouts. Read by Glimm2D at
# every call and passed to ``advance_glimm2d``: the result does not depend on it (the chunks,
# which fix the order of every sum, do not change), which tests/test_glimm2d.py checks.
TILE_CHUNKS_2D = 1


@njit(cache=CACHE_2D, inline="always")
def _sample_record2d(hl, ul, vl, hr, ur, vr, gravity, h_star, u_star, al, ar, left_lo, left_hi,
                     right_lo, right_hi, xi):
    """``_sample_record`` (h, u_n, u_t at x/t = xi), and for a problem trivial in (h, u_n) the
    exact data with the contact of the tangential velocity at x/t = u_n (the record's star state
    of such a problem is the data's only to a few ulps when ``_star_faces`` solved it; the 1-D
    sampler takes the data only when the tangential velocities agree too). Selections only."""
    h, u, v = _sample_record(hl, ul, vl, hr, ur, vr, gravity, h_star, u_star, al, ar, left_lo,
                             left_hi, right_lo, right_hi, xi)
    trivial = hl == hr and ul == ur
    wet = hl > 0.0
    v_contact = vl if xi <= ul else vr
    h = (hl if wet else 0.0) if trivial else h
    u = (ul if wet else 0.0) if trivial else u
    v = (v_contact if wet else 0.0) if trivial else v
    return h, u, v


@njit(cache=CACHE_2D, inline="always")
def _record_sample2d(record, slot, xi):
    """``_sample_record2d`` of one slot of a face record."""
    return _sample_record2d(record[FACE_HL, slot], record[FACE_UL, slot],
                            record[FACE2D_VL, slot], record[FACE_HR, slot],
                            record[FACE_UR, slot], record[FACE2D_VR, slot],
                            record[FACE_G, slot], record[FACE_HS, slot], record[FACE_US, slot],
                            record[FACE_AL, slot], record[FACE_AR, slot],
                            record[FACE_LEFT_LO, slot], record[FACE_LEFT_HI, slot],
                            record[FACE_RIGHT_LO, slot], record[FACE_RIGHT_HI, slot], xi)


@njit(cache=CACHE_2D, inline="always")
def _sampled_tangential2d(h, h_old, v_old, h_own, v_own, h_sample, v_sample, q_minus, v_minus,
                          q_plus, v_plus, dt_over_d):
    """A cell's new tangential velocity, for its new depth h from ``_sampled_state`` (0 when dry):
    the tangential momentum h u_t updated as ``_sampled_state`` updates h u_n, with the advective
    flux A = h u_n u_t (q = h u_n of the cell's two face states)."""
    momentum = h_old * v_old + (h_sample * v_sample - h_own * v_own) \
        - dt_over_d * (q_plus * v_plus - q_minus * v_minus)
    return momentum / h if h > 0.0 else 0.0


@njit(cache=CACHE_2D, error_model="numpy")
def _cell_pass2d(count, c, root_uniform, along, across, floor_level, depth, normal_velocity,
                 tangential_velocity, solid, normal_out, root_out, q_out, s_out):
    """(G, sqrt(G), q = f_n / sqrt(G), s = h sqrt(G)) of ``count`` cells into the cell record's
    rows (solid cells too: they are never read as fluid). ``c``: the sweep's 12 coefficients as
    a tuple; ``along``, ``across``: each cell's position along and across its line;
    ``root_uniform`` > 0 is sqrt(G) when G is uniform. Returns False if G <= 0 in a fluid
    cell."""
    if root_uniform > 0.0:
        for k in range(count):
            h = depth[k]
            along_force, normal = _sweep_forcing2d(c, along[k], across[k],
                                                   floor_level[k] + 0.5 * h, normal_velocity[k],
                                                   tangential_velocity[k])
            normal_out[k] = normal
            root_out[k] = root_uniform
            q_out[k] = along_force / root_uniform
            s_out[k] = h * root_uniform
        return True
    positive = True
    for k in range(count):
        h = depth[k]
        along_force, normal = _sweep_forcing2d(c, along[k], across[k], floor_level[k] + 0.5 * h,
                                               normal_velocity[k], tangential_velocity[k])
        root = math.sqrt(normal)
        positive = positive & ((normal > 0.0) | (solid[k] != 0))
        normal_out[k] = normal
        root_out[k] = root
        q_out[k] = along_force / root
        s_out[k] = h * root
    return positive


@njit(cache=CACHE_2D, error_model="numpy")
def _face_pass2d(count, spacing, depth_left, normal_left, tangential_left, s_left, q_left,
                 root_left, floor_left, depth_right, normal_right, tangential_right, s_right,
                 q_right, root_right, floor_right, hl_out, ul_out, vl_out, hr_out, ur_out, vr_out,
                 gravity_out):
    """``_reconstruct_jump`` of ``count`` faces with the ground jump of the module note, from the
    cell rows (views: the cells before the faces, the cells after them) into the face record's
    rows, each side's tangential velocity carried where its face depth is wet."""
    for f in range(count):
        root_l = root_left[f]
        root_r = root_right[f]
        jump = -0.5 * spacing * (q_left[f] + q_right[f]) \
            + 0.5 * (root_l + root_r) * (floor_right[f] - floor_left[f])
        hl, ul, hr, ur, g_face = _reconstruct_jump(
            jump, depth_left[f], s_left[f], root_l, normal_left[f], depth_right[f], s_right[f],
            root_r, normal_right[f])
        hl_out[f] = hl
        ul_out[f] = ul
        vl_out[f] = tangential_left[f] if hl > 0.0 else 0.0
        hr_out[f] = hr
        ur_out[f] = ur
        vr_out[f] = tangential_right[f] if hr > 0.0 else 0.0
        gravity_out[f] = g_face


@njit(cache=CACHE_2D, inline="always")
def _ghost_face2d(left_fluid, right_fluid, kind, h_left, u_left, v_left, g_left, h_right,
                  u_right, v_right, g_right):
    """Data (hl, ul, vl, hr, ur, vr, G_f) of a face not between two fluid cells: the fluid
    cell's state, gravity and tangential velocity against its ghost (the normal velocity
    mirrored for ``kind`` BOUNDARY_WALL: a wall or a solid cell, copied at an open end), or a
    dry record when neither side is fluid."""
    if right_fluid:
        ul = -u_right if kind == BOUNDARY_WALL else u_right
        return h_right, ul, v_right, h_right, u_right, v_right, g_right
    if left_fluid:
        ur = -u_left if kind == BOUNDARY_WALL else u_left
        return h_left, u_left, v_left, h_left, ur, v_left, g_left
    return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0


@njit(cache=CACHE_2D, inline="always")
def _store_face2d(record, slot, hl, ul, vl, hr, ur, vr, gravity):
    _store_face(record, slot, hl, ul, hr, ur, gravity)
    record[FACE2D_VL, slot] = vl
    record[FACE2D_VR, slot] = vr


@njit(cache=CACHE_2D, error_model="numpy")
def _solve_chunk2d(first_line, last_line, n, depth, normal_velocity, tangential_velocity,
                   floor_level, floor_elevation, solid, solid_count, along, across, c,
                   root_uniform, spacing, boundary_lo, boundary_hi, cells, cell_base, faces,
                   face_base, ends, end_base, line_flux):
    """Forcing of the cells of lines first_line..last_line-1 (n cells each; state arrays flat)
    and the exact solution of each of their n + 1 faces. Faces between two fluid cells are
    reconstructed with the ground jump of the module note; a face next to a solid cell or a wall
    is posed against the mirrored ghost (h, -u_n, u_t), an open end against the copied one, with
    the fluid cell's own state and gravity; a face with no fluid on either side is a dry record.
    The records may hold a tile of the sweep only: cell k is column k - ``cell_base`` of
    ``cells``, the face before it column k - ``face_base`` of ``faces``, the last face of line l
    column l - ``end_base`` of ``ends``. Writes each line's h u_n at x/t = 0 on its open first
    face minus that on its open last face (m^2/s) into ``line_flux``; returns the fastest wave
    speed, or -1 if G <= 0 in a fluid cell."""
    c0 = first_line * n
    c1 = last_line * n
    r0 = c0 - cell_base
    r1 = c1 - cell_base
    if not _cell_pass2d(c1 - c0, c, root_uniform, along[c0:c1], across[c0:c1],
                        floor_level[c0:c1], depth[c0:c1], normal_velocity[c0:c1],
                        tangential_velocity[c0:c1], solid[c0:c1], cells[CELL2D_NORMAL, r0:r1],
                        cells[CELL2D_ROOT, r0:r1], cells[CELL2D_Q, r0:r1],
                        cells[CELL2D_S, r0:r1]):
        return -1.0
    lo = c0
    hi = c1 - 1
    a = lo - cell_base
    b = hi - cell_base
    fa = lo + 1 - face_base
    fb = hi + 1 - face_base
    _face_pass2d(hi - lo, spacing, depth[lo:hi], normal_velocity[lo:hi],
                 tangential_velocity[lo:hi], cells[CELL2D_S, a:b], cells[CELL2D_Q, a:b],
                 cells[CELL2D_ROOT, a:b], floor_elevation[lo:hi], depth[lo + 1:hi + 1],
                 normal_velocity[lo + 1:hi + 1], tangential_velocity[lo + 1:hi + 1],
                 cells[CELL2D_S, a + 1:b + 1], cells[CELL2D_Q, a + 1:b + 1],
                 cells[CELL2D_ROOT, a + 1:b + 1], floor_elevation[lo + 1:hi + 1],
                 faces[FACE_HL, fa:fb], faces[FACE_UL, fa:fb], faces[FACE2D_VL, fa:fb],
                 faces[FACE_HR, fa:fb], faces[FACE_UR, fa:fb], faces[FACE2D_VR, fa:fb],
                 faces[FACE_G, fa:fb])
    normal = cells[CELL2D_NORMAL]
    for line in range(first_line, last_line):
        # The line's first face (the bulk loop put the junction with the line before there),
        # its last face (into ``ends``) and its faces beside solid cells.
        k = line * n
        hl, ul, vl, hr, ur, vr, g_face = _ghost_face2d(
            False, solid[k] == 0, boundary_lo, 0.0, 0.0, 0.0, 1.0, depth[k],
            normal_velocity[k], tangential_velocity[k], normal[k - cell_base])
        _store_face2d(faces, k - face_base, hl, ul, vl, hr, ur, vr, g_face)
        k = line * n + n - 1
        hl, ul, vl, hr, ur, vr, g_face = _ghost_face2d(
            solid[k] == 0, False, boundary_hi, depth[k], normal_velocity[k],
            tangential_velocity[k], normal[k - cell_base], 0.0, 0.0, 0.0, 1.0)
        _store_face2d(ends, line - end_base, hl, ul, vl, hr, ur, vr, g_face)
        if solid_count[line] > 0:
            for k in range(line * n + 1, line * n + n):
                left_fluid = solid[k - 1] == 0
                right_fluid = solid[k] == 0
                if not (left_fluid and right_fluid):
                    hl, ul, vl, hr, ur, vr, g_face = _ghost_face2d(
                        left_fluid, right_fluid, BOUNDARY_WALL, depth[k - 1],
                        normal_velocity[k - 1], tangential_velocity[k - 1],
                        normal[k - 1 - cell_base], depth[k], normal_velocity[k],
                        tangential_velocity[k], normal[k - cell_base])
                    _store_face2d(faces, k - face_base, hl, ul, vl, hr, ur, vr, g_face)
    fastest = max(_solve_face_record(c0 - face_base, c1 - face_base, faces),
                  _solve_face_record(first_line - end_base, last_line - end_base, ends))
    for line in range(first_line, last_line):
        base = line * n
        flux = 0.0
        if boundary_lo == BOUNDARY_OPEN and solid[base] == 0:
            hb, ub, _ = _record_sample2d(faces, base - face_base, 0.0)
            flux += hb * ub
        if boundary_hi == BOUNDARY_OPEN and solid[base + n - 1] == 0:
            hb, ub, _ = _record_sample2d(ends, line - end_base, 0.0)
            flux -= hb * ub
        line_flux[line] = flux
    return fastest


@njit(cache=CACHE_2D, error_model="numpy")
def _sampled_cells2d(count, use_left_face, xi, dt_over_d, dry_depth, depth, normal_velocity,
                     tangential_velocity, clipped, hl, ul, vl, hr, ur, vr, gravity, h_star, u_star,
                     al, ar, left_lo, left_hi, right_lo, right_hi):
    """The sampled update of ``count`` cells in place (the 1-D ``_sampled_state``, with the
    tangential momentum h u_t carried along):
        U_new = U_k + (W_f(xi) - U_k^f) - dt/dn (A(U_k^+) - A(U_k^-)),
        A = (h u_n, h u_n^2, h u_n u_t),
    from the face record's rows (views from the face before the first cell), as separate
    contiguous arrays and a loop from 0, so that the cells go four at a time (as
    ``_sampled_cells``). ``dry_depth`` > 0: a new depth below it is set dry and counted in
    ``clipped``."""
    offset = 0 if use_left_face else 1
    for i in range(count):
        f = i + offset
        h_sample, u_sample, v_sample = _sample_record2d(
            hl[f], ul[f], vl[f], hr[f], ur[f], vr[f], gravity[f], h_star[f], u_star[f], al[f],
            ar[f], left_lo[f], left_hi[f], right_lo[f], right_hi[f], xi)
        h_own = hr[f] if use_left_face else hl[f]
        u_own = ur[f] if use_left_face else ul[f]
        v_own = vr[f] if use_left_face else vl[f]
        h_old = depth[i]
        h_minus = hr[i]
        u_minus = ur[i]
        h_plus = hl[i + 1]
        u_plus = ul[i + 1]
        h, u, cut = _sampled_state(h_old, normal_velocity[i], h_own, u_own, h_sample, u_sample,
                                   h_minus, u_minus, h_plus, u_plus, dt_over_d, dry_depth)
        v = _sampled_tangential2d(h, h_old, tangential_velocity[i], h_own, v_own, h_sample,
                                  v_sample, h_minus * u_minus, vr[i], h_plus * u_plus,
                                  vl[i + 1], dt_over_d)
        depth[i] = h
        normal_velocity[i] = u
        tangential_velocity[i] = v
        clipped[i] = cut


@njit(cache=CACHE_2D, error_model="numpy")
def _last_cells2d(first_line, last_line, n, use_left_face, xi, dt_over_d, dry_depth, depth,
                  state_base, normal_velocity, tangential_velocity, faces, face_base, ends,
                  end_base, last, last_base):
    """The sampled update of the last cell of each line, whose next face is in ``ends``, into
    ``last`` (rows: depth, normal and tangential velocity, clipped depth; line l in column
    l - ``last_base``), from the state before the update (cell k at k - ``state_base``; the
    record bases as in ``_solve_chunk2d``)."""
    for line in range(first_line, last_line):
        k = line * n + n - 1
        f = k - face_base
        e = line - end_base
        s = k - state_base
        if use_left_face:
            h_sample, u_sample, v_sample = _record_sample2d(faces, f, xi)
            h_own = faces[FACE_HR, f]
            u_own = faces[FACE_UR, f]
            v_own = faces[FACE2D_VR, f]
        else:
            h_sample, u_sample, v_sample = _record_sample2d(ends, e, xi)
            h_own = ends[FACE_HL, e]
            u_own = ends[FACE_UL, e]
            v_own = ends[FACE2D_VL, e]
        h_minus = faces[FACE_HR, f]
        u_minus = faces[FACE_UR, f]
        h_plus = ends[FACE_HL, e]
        u_plus = ends[FACE_UL, e]
        h, u, cut = _sampled_state(depth[s], normal_velocity[s], h_own, u_own, h_sample,
                                   u_sample, h_minus, u_minus, h_plus, u_plus, dt_over_d,
                                   dry_depth)
        column = line - last_base
        last[0, column] = h
        last[1, column] = u
        last[2, column] = _sampled_tangential2d(h, depth[s], tangential_velocity[s], h_own,
                                                v_own, h_sample, v_sample, h_minus * u_minus,
                                                faces[FACE2D_VR, f], h_plus * u_plus,
                                                ends[FACE2D_VL, e], dt_over_d)
        last[3, column] = cut


@njit(cache=CACHE_2D, error_model="numpy")
def _all_finite2d(values):
    """Whether every value is finite: their sum in four partial sums (as ``_cell_sums``)."""
    n = values.shape[0]
    s0 = s1 = s2 = s3 = 0.0
    for i in range(0, n - 3, 4):
        s0 += values[i]
        s1 += values[i + 1]
        s2 += values[i + 2]
        s3 += values[i + 3]
    for i in range(n - n % 4, n):
        s0 += values[i]
    return math.isfinite((s0 + s1) + (s2 + s3))


@njit(cache=CACHE_2D, error_model="numpy")
def _update_chunk2d(first_line, last_line, n, use_left_face, xi, dt_over_d, dry_depth, depth,
                    state_base, normal_velocity, tangential_velocity, solid, solid_count, cells,
                    cell_base, faces, face_base, ends, end_base, last, last_base):
    """Sampled update in place of the cells of lines first_line..last_line-1 (state arrays
    flat, cell k at k - ``state_base``; ``solid`` the whole layout's; records and ``last`` as in
    ``_solve_chunk2d`` and ``_last_cells2d``); solid cells stay dry. Returns the depth clipped
    (m), the sum of the new depths (m), the number of wet cells and whether every new state is
    finite."""
    c0 = first_line * n
    c1 = last_line * n
    s0 = c0 - state_base
    s1 = c1 - state_base
    r0 = c0 - cell_base
    r1 = c1 - cell_base
    f0 = c0 - face_base
    e = c1 + 1 - face_base
    # A depth exactly 0 is dry even with dry_depth = 0 (_sampled_state keeps h >= its threshold).
    threshold = dry_depth if dry_depth > 0.0 else 5e-324
    _last_cells2d(first_line, last_line, n, use_left_face, xi, dt_over_d, threshold, depth,
                  state_base, normal_velocity, tangential_velocity, faces, face_base, ends,
                  end_base, last, last_base)
    _sampled_cells2d(c1 - c0, use_left_face, xi, dt_over_d, threshold, depth[s0:s1],
                     normal_velocity[s0:s1], tangential_velocity[s0:s1],
                     cells[CELL2D_CLIPPED, r0:r1], faces[FACE_HL, f0:e], faces[FACE_UL, f0:e],
                     faces[FACE2D_VL, f0:e], faces[FACE_HR, f0:e], faces[FACE_UR, f0:e],
                     faces[FACE2D_VR, f0:e], faces[FACE_G, f0:e], faces[FACE_HS, f0:e],
                     faces[FACE_US, f0:e], faces[FACE_AL, f0:e], faces[FACE_AR, f0:e],
                     faces[FACE_LEFT_LO, f0:e], faces[FACE_LEFT_HI, f0:e],
                     faces[FACE_RIGHT_LO, f0:e], faces[FACE_RIGHT_HI, f0:e])
    for line in range(first_line, last_line):
        k = line * n + n - 1
        column = line - last_base
        depth[k - state_base] = last[0, column]
        normal_velocity[k - state_base] = last[1, column]
        tangential_velocity[k - state_base] = last[2, column]
        cells[CELL2D_CLIPPED, k - cell_base] = last[3, column]
        if solid_count[line] > 0:
            for j in range(line * n, (line + 1) * n):
                if solid[j] != 0:
                    depth[j - state_base] = 0.0
                    normal_velocity[j - state_base] = 0.0
                    tangential_velocity[j - state_base] = 0.0
                    cells[CELL2D_CLIPPED, j - cell_base] = 0.0
    clipped_sum, total_depth, n_wet, finite = _cell_sums(depth[s0:s1], normal_velocity[s0:s1],
                                                         cells[CELL2D_CLIPPED, r0:r1])
    finite = finite and _all_finite2d(tangential_velocity[s0:s1]) \
        and math.isfinite(clipped_sum)
    return clipped_sum, total_depth, n_wet, finite


@njit(cache=CACHE_2D, error_model="numpy")
def _update_block2d(chunk, lines_per_chunk, n_lines, n, use_left_face, xi, dt_over_d, dry_depth,
                    depth, normal_velocity, tangential_velocity, solid, solid_count, cells,
                    cell_base, faces, face_base, ends, end_base, last, transposed, stage,
                    out_depth, out_normal, out_tangential, chunk_values, chunk_counts):
    """``_update_chunk2d`` of one chunk (records as in ``_solve_chunk2d``; ``cells``, ``last``
    and ``stage`` those of its tile, which starts at cell ``cell_base``): in place, or
    (``transposed``) on a copy in the staging rows (the input stays intact: a step can be
    redone), written as a block of columns into the other layout ``out[k, line]``."""
    first_line = chunk * lines_per_chunk
    last_line = min(n_lines, first_line + lines_per_chunk)
    last_base = cell_base // n
    if transposed:
        c0 = first_line * n
        c1 = last_line * n
        r0 = c0 - cell_base
        r1 = c1 - cell_base
        stage_depth = stage[0]
        stage_normal = stage[1]
        stage_tangential = stage[2]
        stage_depth[r0:r1] = depth[c0:c1]
        stage_normal[r0:r1] = normal_velocity[c0:c1]
        stage_tangential[r0:r1] = tangential_velocity[c0:c1]
        values = _update_chunk2d(first_line, last_line, n, use_left_face, xi, dt_over_d,
                                 dry_depth, stage_depth, cell_base, stage_normal,
                                 stage_tangential, solid, solid_count, cells, cell_base, faces,
                                 face_base, ends, end_base, last, last_base)
        for k in range(n):
            for line in range(first_line, last_line):
                out_depth[k, line] = stage_depth[line * n + k - cell_base]
                out_normal[k, line] = stage_normal[line * n + k - cell_base]
                out_tangential[k, line] = stage_tangential[line * n + k - cell_base]
    else:
        values = _update_chunk2d(first_line, last_line, n, use_left_face, xi, dt_over_d,
                                 dry_depth, depth, 0, normal_velocity, tangential_velocity, solid,
                                 solid_count, cells, cell_base, faces, face_base, ends, end_base,
                                 last, last_base)
    chunk_values[chunk, 0] = values[0]
    chunk_values[chunk, 1] = values[1]
    chunk_counts[chunk, 0] = values[2]
    chunk_counts[chunk, 1] = values[3]


@njit(cache=CACHE_2D, error_model="numpy")
def _friction_line2d(line, dt, manning2, depth, normal_velocity, tangential_velocity,
                     floor_level, solid, along, across, coefficients):
    """Manning bed friction of one line, implicit in the velocity (as the 1-D update):
    (u_n, u_t) <- (u_n, u_t) / (1 + dt G n^2 |U| / h^(4/3)), |U| the full speed."""
    c = coefficients
    position_t = across[line]
    for k in range(depth.shape[1]):
        h = depth[line, k]
        if solid[line, k] or not h > 0.0:
            continue
        un = normal_velocity[line, k]
        ut = tangential_velocity[line, k]
        _, normal = _sweep_forcing2d(c, along[k], position_t, floor_level[line, k] + 0.5 * h,
                                     un, ut)
        speed = math.sqrt(un * un + ut * ut)
        factor = 1.0 + dt * (normal * manning2 * speed / h ** (4.0 / 3.0))
        normal_velocity[line, k] = un / factor
        tangential_velocity[line, k] = ut / factor


@njit(cache=CACHE_2D, inline="always")
def _chunking2d(n_lines, n):
    """(lines per chunk, number of chunks) of a sweep: whole lines, about CHUNK_CELLS_2D cells
    and at least CHUNK_LINES_2D lines."""
    lines_per_chunk = max(CHUNK_LINES_2D, (CHUNK_CELLS_2D + n - 1) // n)
    return lines_per_chunk, (n_lines + lines_per_chunk - 1) // lines_per_chunk


@njit(cache=CACHE_2D, inline="always")
def _tiling2d(n_lines, n, tile_chunks):
    """(lines per chunk, chunks, chunks per tile, tiles) of a sweep."""
    lines_per_chunk, n_chunks = _chunking2d(n_lines, n)
    per_tile = max(1, min(tile_chunks, n_chunks))
    return lines_per_chunk, n_chunks, per_tile, (n_chunks + per_tile - 1) // per_tile


# Every chunk of a sweep depends on the state before the sweep alone and writes its own results
# (its faces, its cells, its entries of the per-chunk and per-line sums), so the chunks run in
# any order on any number of threads. A thread ("slot") takes a run of whole tiles, each in its
# own tile records, so the result does not depend on the number of slots either.
@njit(cache=CACHE_2D, error_model="numpy")
def _faces_slot2d(slot, n_slots, n_lines, n, depth, normal_velocity, tangential_velocity,
                  floor_level, floor_elevation, solid, scratch, c, root_uniform, spacing,
                  boundary_lo, boundary_hi):
    """The face pass of slot ``slot``'s tiles into the sweep's whole face record."""
    (solid_count, along, across, line_flux, chunk_speed, _, _, faces, ends, tile_cells, _, _, _,
     _, tile_chunks) = scratch
    lines_per_chunk, n_chunks, per_tile, n_tiles = _tiling2d(n_lines, n, tile_chunks)
    cells = tile_cells[slot]
    for tile in range(slot * n_tiles // n_slots, (slot + 1) * n_tiles // n_slots):
        cell_base = tile * per_tile * lines_per_chunk * n
        for chunk in range(tile * per_tile, min(n_chunks, (tile + 1) * per_tile)):
            first_line = chunk * lines_per_chunk
            chunk_speed[chunk] = _solve_chunk2d(
                first_line, min(n_lines, first_line + lines_per_chunk), n, depth,
                normal_velocity, tangential_velocity, floor_level, floor_elevation, solid,
                solid_count, along, across, c, root_uniform, spacing, boundary_lo, boundary_hi,
                cells, cell_base, faces, 0, ends, 0, line_flux)


@njit(cache=CACHE_2D, error_model="numpy")
def _update_slot2d(slot, n_slots, n_lines, n, use_left_face, xi, dt_over_d, dry_depth, depth,
                   normal_velocity, tangential_velocity, solid, scratch, transposed, out_depth,
                   out_normal, out_tangential):
    """The update of slot ``slot``'s tiles from the sweep's whole face record."""
    (solid_count, _, _, _, _, chunk_values, chunk_counts, faces, ends, tile_cells, _, _,
     tile_last, tile_stage, tile_chunks) = scratch
    lines_per_chunk, n_chunks, per_tile, n_tiles = _tiling2d(n_lines, n, tile_chunks)
    for tile in range(slot * n_tiles // n_slots, (slot + 1) * n_tiles // n_slots):
        cell_base = tile * per_tile * lines_per_chunk * n
        for chunk in range(tile * per_tile, min(n_chunks, (tile + 1) * per_tile)):
            _update_block2d(chunk, lines_per_chunk, n_lines, n, use_left_face, xi, dt_over_d,
                            dry_depth, depth, normal_velocity, tangential_velocity, solid,
                            solid_count, tile_cells[slot], cell_base, faces, 0, ends, 0,
                            tile_last[slot], transposed, tile_stage[slot], out_depth,
                            out_normal, out_tangential, chunk_values, chunk_counts)


@njit(cache=CACHE_2D, error_model="numpy")
def _fused_slot2d(slot, n_slots, n_lines, n, use_left_face, xi, dt_over_d, dry_depth, depth,
                  normal_velocity, tangential_velocity, floor_level, floor_elevation, solid,
                  scratch, c, root_uniform, spacing, boundary_lo, boundary_hi):
    """Faces and in-place update of slot ``slot``'s tiles, tile by tile in the tile records
    (they stay in the cache between the two): all faces of a tile, then all its cells."""
    (solid_count, along, across, line_flux, chunk_speed, chunk_values, chunk_counts, _, _,
     tile_cells, tile_faces, tile_ends, tile_last, tile_stage, tile_chunks) = scratch
    lines_per_chunk, n_chunks, per_tile, n_tiles = _tiling2d(n_lines, n, tile_chunks)
    cells = tile_cells[slot]
    faces = tile_faces[slot]
    ends = tile_ends[slot]
    for tile in range(slot * n_tiles // n_slots, (slot + 1) * n_tiles // n_slots):
        line_base = tile * per_tile * lines_per_chunk
        cell_base = line_base * n
        chunks = range(tile * per_tile, min(n_chunks, (tile + 1) * per_tile))
        for chunk in chunks:
            first_line = chunk * lines_per_chunk
            chunk_speed[chunk] = _solve_chunk2d(
                first_line, min(n_lines, first_line + lines_per_chunk), n, depth,
                normal_velocity, tangential_velocity, floor_level, floor_elevation, solid,
                solid_count, along, across, c, root_uniform, spacing, boundary_lo, boundary_hi,
                cells, cell_base, faces, cell_base, ends, line_base, line_flux)
        for chunk in chunks:
            if chunk_speed[chunk] < 0.0:
                # G <= 0: the step ends here (its state is not used).
                chunk_values[chunk, 0] = 0.0
                chunk_values[chunk, 1] = 0.0
                chunk_counts[chunk, 0] = 0
                chunk_counts[chunk, 1] = 1
                continue
            _update_block2d(chunk, lines_per_chunk, n_lines, n, use_left_face, xi, dt_over_d,
                            dry_depth, depth, normal_velocity, tangential_velocity, solid,
                            solid_count, cells, cell_base, faces, cell_base, ends, line_base,
                            tile_last[slot], False, tile_stage[slot], tile_stage[slot],
                            tile_stage[slot], tile_stage[slot], chunk_values, chunk_counts)


@njit(cache=CACHE_2D, error_model="numpy", parallel=True)
def _faces_parallel2d(n_slots, n_lines, n, depth, normal_velocity, tangential_velocity,
                      floor_level, floor_elevation, solid, scratch, c, root_uniform, spacing,
                      boundary_lo, boundary_hi):
    for slot in prange(n_slots):
        _faces_slot2d(slot, n_slots, n_lines, n, depth, normal_velocity, tangential_velocity,
                      floor_level, floor_elevation, solid, scratch, c, root_uniform, spacing,
                      boundary_lo, boundary_hi)


@njit(cache=CACHE_2D, error_model="numpy", parallel=True)
def _update_parallel2d(n_slots, n_lines, n, use_left_face, xi, dt_over_d, dry_depth, depth,
                       normal_velocity, tangential_velocity, solid, scratch, transposed,
                       out_depth, out_normal, out_tangential):
    for slot in prange(n_slots):
        _update_slot2d(slot, n_slots, n_lines, n, use_left_face, xi, dt_over_d, dry_depth,
                       depth, normal_velocity, tangential_velocity, solid, scratch, transposed,
                       out_depth, out_normal, out_tangential)


@njit(cache=CACHE_2D, error_model="numpy", parallel=True)
def _fused_parallel2d(n_slots, n_lines, n, use_left_face, xi, dt_over_d, dry_depth, depth,
                      normal_velocity, tangential_velocity, floor_level, floor_elevation, solid,
                      scratch, c, root_uniform, spacing, boundary_lo, boundary_hi):
    for slot in prange(n_slots):
        _fused_slot2d(slot, n_slots, n_lines, n, use_left_face, xi, dt_over_d, dry_depth,
                      depth, normal_velocity, tangential_velocity, floor_level, floor_elevation,
                      solid, scratch, c, root_uniform, spacing, boundary_lo, boundary_hi)


@njit(cache=CACHE_2D, error_model="numpy", parallel=True)
def _friction_parallel2d(dt, manning2, depth, normal_velocity, tangential_velocity, floor_level,
                         solid, along, across, coefficients):
    for line in prange(depth.shape[0]):
        _friction_line2d(line, dt, manning2, depth, normal_velocity, tangential_velocity,
                         floor_level, solid, along, across, coefficients)


@njit(cache=CACHE_2D, error_model="numpy")
def _friction_serial2d(dt, manning2, depth, normal_velocity, tangential_velocity, floor_level,
                       solid, along, across, coefficients):
    for line in range(depth.shape[0]):
        _friction_line2d(line, dt, manning2, depth, normal_velocity, tangential_velocity,
                         floor_level, solid, along, across, coefficients)


@njit(cache=CACHE_2D)
def _transpose_into2d(source, target):
    for i in range(source.shape[0]):
        for j in range(source.shape[1]):
            target[j, i] = source[i, j]


@njit(cache=CACHE_2D)
def _line_cells2d(solid, along, across, solid_count, along_out, across_out):
    """Per layout (lines, n): the solid cells of each line, and each cell's position along and
    across its line (flat, as the chunks read them)."""
    n = solid.shape[1]
    for line in range(solid.shape[0]):
        count = 0
        for k in range(n):
            count += solid[line, k] != 0
            along_out[line * n + k] = along[k]
            across_out[line * n + k] = across[line]
        solid_count[line] = count


@njit(cache=CACHE_2D)
def _zero_dry_velocity2d(depth, velocity):
    """Zero ``velocity`` where the depth is 0 (cells the volume correction emptied)."""
    for i in range(depth.shape[0]):
        for j in range(depth.shape[1]):
            if depth[i, j] == 0.0:
                velocity[i, j] = 0.0


@njit(cache=CACHE_2D, inline="always")
def _cell_source2d(h, u_n, u_t, discharge, entry_n, entry_t, dt, cell_area):
    """The 1-D ``_opening_source`` with both velocity components: a cell's (depth, normal and
    tangential velocity) after a source of ``discharge`` (m^3/s) over dt, and the volume that
    passed (m^3, + in). Inflow brings the momentum of its entry velocity (entry_n, entry_t);
    outflow leaves at the cell's own velocity and never takes more than the cell holds."""
    volume = discharge * dt
    if volume < -h * cell_area:
        volume = -h * cell_area
    depth = h + volume / cell_area
    if depth <= 0.0:
        return 0.0, 0.0, 0.0, volume
    if volume > 0.0:
        added = volume / cell_area
        return (depth, (h * u_n + added * entry_n) / depth, (h * u_t + added * entry_t) / depth,
                volume)
    return depth, u_n, u_t, volume


@njit(cache=CACHE_2D)
def _apply_sources2d(depth, normal_velocity, tangential_velocity, y_lines, cells, weights,
                     offsets, rates, entry_velocities, dt, cell_area, passed):
    """The cell sources (``sloshing.sources``) over dt, group by group in order, on the state in
    one layout: ``y_lines`` the (nx, ny) y-lines layout (normal v, tangential u), otherwise the
    (ny, nx) x-lines layout (normal u, tangential v). The cells are flat indices i * ny + j of
    the (nx, ny) deck either way. Adds each group's passed volume (m^3, + in) to ``passed`` and
    returns the total."""
    ny = depth.shape[1] if y_lines else depth.shape[0]
    column_n = SOURCE_VELOCITY_ACROSS if y_lines else SOURCE_VELOCITY_ALONG
    column_t = SOURCE_VELOCITY_ALONG if y_lines else SOURCE_VELOCITY_ACROSS
    total = 0.0
    for group in range(rates.shape[0]):
        rate = rates[group]
        if rate == 0.0:
            continue
        entry_n = entry_velocities[group, column_n]
        entry_t = entry_velocities[group, column_t]
        group_total = 0.0
        for m in range(offsets[group], offsets[group + 1]):
            i = cells[m] // ny
            j = cells[m] - i * ny
            line, k = (i, j) if y_lines else (j, i)
            h, u_n, u_t, volume = _cell_source2d(depth[line, k], normal_velocity[line, k],
                                                 tangential_velocity[line, k], rate * weights[m],
                                                 entry_n, entry_t, dt, cell_area)
            depth[line, k] = h
            normal_velocity[line, k] = u_n
            tangential_velocity[line, k] = u_t
            group_total += volume
        passed[group] += group_total
        total += group_total
    return total


# --------------------------------------------------------------------------------------------
# Time loop
# --------------------------------------------------------------------------------------------
@njit(cache=CACHE_2D)
def _tile_lines2d(n_lines, n, tile_chunks):
    """Lines in one tile of a sweep of n_lines lines of n cells."""
    lines_per_chunk, _, per_tile, _ = _tiling2d(n_lines, n, tile_chunks)
    return min(n_lines, per_tile * lines_per_chunk)


@njit(cache=CACHE_2D)
def _shared_scratch2d(nx, ny, n_slots, tile_chunks):
    """The records both layouts' sweeps use in turn, allocated once per call: the whole face
    record of a first sweep and its end faces, and per slot (thread) the tile records (cells,
    faces, end faces, last cells, staging rows of the first sweep's copy), sized for the larger
    tile of the two layouts."""
    size = nx * ny
    lines = max(_tile_lines2d(ny, nx, tile_chunks), _tile_lines2d(nx, ny, tile_chunks))
    cells = max(_tile_lines2d(ny, nx, tile_chunks) * nx, _tile_lines2d(nx, ny, tile_chunks) * ny)
    return (np.empty((N_FACE2D_FIELDS, size + 1)), np.empty((N_FACE2D_FIELDS, max(nx, ny))),
            np.zeros((n_slots, N_CELL2D_FIELDS, cells)),
            np.empty((n_slots, N_FACE2D_FIELDS, cells + 1)),
            np.empty((n_slots, N_FACE2D_FIELDS, lines)), np.empty((n_slots, 4, lines)),
            np.empty((n_slots, 3, cells)))


@njit(cache=CACHE_2D)
def _sweep_scratch2d(solid, along, across, shared, tile_chunks):
    """The records and scratch of one layout's sweeps (``solid`` in that layout, ``along`` and
    ``across`` the cell positions along and across its lines; ``shared`` from
    ``_shared_scratch2d``): (solid cells per line, flat positions along and across, flux per
    line, speed, sums and counts per chunk, the whole face and end-face records, the tile
    records per slot: cells, faces, end faces, last cells, staging rows; chunks per tile)."""
    n_lines, n = solid.shape
    size = n_lines * n
    solid_count = np.empty(n_lines, dtype=np.int64)
    along_flat = np.empty(size)
    across_flat = np.empty(size)
    _line_cells2d(solid, along, across, solid_count, along_flat, across_flat)
    _, n_chunks = _chunking2d(n_lines, n)
    faces, ends, tile_cells, tile_faces, tile_ends, tile_last, tile_stage = shared
    return (solid_count, along_flat, across_flat, np.empty(n_lines), np.empty(n_chunks),
            np.empty((n_chunks, 2)), np.empty((n_chunks, 2), dtype=np.int64), faces, ends,
            tile_cells, tile_faces, tile_ends, tile_last, tile_stage, tile_chunks)


@njit(cache=CACHE_2D, inline="always")
def _sweep_rows2d(coefficients):
    """The sweep's 12 coefficients as a tuple, and sqrt(G) if G is uniform (else 0)."""
    k = coefficients
    c = (k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], k[8], k[9], k[10], k[11])
    root_uniform = 0.0
    if c[7] == 0.0 and c[8] == 0.0 and c[9] == 0.0 and c[10] == 0.0 and c[11] == 0.0 \
            and c[6] > 0.0:
        root_uniform = math.sqrt(c[6])
    return c, root_uniform


@njit(cache=CACHE_2D, inline="always")
def _sweep_speed_flux2d(scratch, n_lines):
    """(fastest speed over the chunks, or -1 if one found G <= 0; open-end flux summed over the
    lines in line order)."""
    line_flux = scratch[3]
    chunk_speed = scratch[4]
    fastest = 0.0
    for chunk in range(chunk_speed.shape[0]):
        if chunk_speed[chunk] < 0.0:
            return -1.0, 0.0
        if chunk_speed[chunk] > fastest:
            fastest = chunk_speed[chunk]
    flux = 0.0
    for line in range(n_lines):
        flux += line_flux[line]
    return fastest, flux


@njit(cache=CACHE_2D, inline="always")
def _sweep_sums2d(scratch):
    """(clipped depth, total depth, wet cells, all finite), summed over the chunks in order."""
    chunk_values = scratch[5]
    chunk_counts = scratch[6]
    clipped = 0.0
    total = 0.0
    n_wet = 0
    finite = True
    for chunk in range(chunk_values.shape[0]):
        clipped += chunk_values[chunk, 0]
        total += chunk_values[chunk, 1]
        n_wet += chunk_counts[chunk, 0]
        finite = finite and chunk_counts[chunk, 1] != 0
    return clipped, total, n_wet, finite


@njit(cache=CACHE_2D, error_model="numpy")
def _sweep_faces2d(parallel, depth, normal_velocity, tangential_velocity, floor_level,
                   floor_elevation, solid, coefficients, spacing, boundary_lo, boundary_hi,
                   scratch):
    """All faces of one sweep into its whole face record (state arrays in the sweep's layout,
    ``scratch`` from ``_sweep_scratch2d``); returns (fastest speed or -1 if G <= 0, sum over
    the lines in line order of the open-end flux h u_n, m^2/s)."""
    n_lines, n = depth.shape
    size = n_lines * n
    c, root_uniform = _sweep_rows2d(coefficients)
    n_slots = scratch[9].shape[0] if parallel else 1
    if parallel:
        _faces_parallel2d(n_slots, n_lines, n, depth.reshape(size),
                          normal_velocity.reshape(size), tangential_velocity.reshape(size),
                          floor_level.reshape(size), floor_elevation.reshape(size),
                          solid.reshape(size), scratch, c, root_uniform, spacing, boundary_lo,
                          boundary_hi)
    else:
        _faces_slot2d(0, 1, n_lines, n, depth.reshape(size), normal_velocity.reshape(size),
                      tangential_velocity.reshape(size), floor_level.reshape(size),
                      floor_elevation.reshape(size), solid.reshape(size), scratch, c,
                      root_uniform, spacing, boundary_lo, boundary_hi)
    return _sweep_speed_flux2d(scratch, n_lines)


@njit(cache=CACHE_2D, error_model="numpy")
def _sweep_update2d(parallel, use_left_face, xi, dt_over_d, dry_depth, depth, normal_velocity,
                    tangential_velocity, solid, scratch, transposed, out_depth, out_normal,
                    out_tangential):
    """All cells of one sweep (in place, or ``transposed`` into ``out``) from the faces its
    ``_sweep_faces2d`` left in the whole face record; returns (clipped depth, total depth, wet
    cells, all finite), summed over the chunks in chunk order."""
    n_lines, n = depth.shape
    size = n_lines * n
    n_slots = scratch[9].shape[0] if parallel else 1
    if parallel:
        _update_parallel2d(n_slots, n_lines, n, use_left_face, xi, dt_over_d, dry_depth,
                           depth.reshape(size), normal_velocity.reshape(size),
                           tangential_velocity.reshape(size), solid.reshape(size), scratch,
                           transposed, out_depth, out_normal, out_tangential)
    else:
        _update_slot2d(0, 1, n_lines, n, use_left_face, xi, dt_over_d, dry_depth,
                       depth.reshape(size), normal_velocity.reshape(size),
                       tangential_velocity.reshape(size), solid.reshape(size), scratch,
                       transposed, out_depth, out_normal, out_tangential)
    return _sweep_sums2d(scratch)


@njit(cache=CACHE_2D, error_model="numpy")
def _sweep_fused2d(parallel, use_left_face, xi, dt_over_d, dry_depth, depth, normal_velocity,
                   tangential_velocity, floor_level, floor_elevation, solid, coefficients,
                   spacing, boundary_lo, boundary_hi, scratch):
    """A second sweep, in place, tile by tile: each tile's faces and then its cells, so that its
    records stay in the cache (the time step is known before a second sweep). Returns (fastest
    speed or -1 if G <= 0, open-end flux, clipped depth, total depth, wet cells, all finite):
    ``_sweep_faces2d`` then ``_sweep_update2d`` bit for bit. A step whose second sweep exceeds
    the Courant number is redone from the first sweep, which rewrites this layout."""
    n_lines, n = depth.shape
    size = n_lines * n
    c, root_uniform = _sweep_rows2d(coefficients)
    n_slots = scratch[9].shape[0] if parallel else 1
    if parallel:
        _fused_parallel2d(n_slots, n_lines, n, use_left_face, xi, dt_over_d, dry_depth,
                          depth.reshape(size), normal_velocity.reshape(size),
                          tangential_velocity.reshape(size), floor_level.reshape(size),
                          floor_elevation.reshape(size), solid.reshape(size), scratch, c,
                          root_uniform, spacing, boundary_lo, boundary_hi)
    else:
        _fused_slot2d(0, 1, n_lines, n, use_left_face, xi, dt_over_d, dry_depth,
                      depth.reshape(size), normal_velocity.reshape(size),
                      tangential_velocity.reshape(size), floor_level.reshape(size),
                      floor_elevation.reshape(size), solid.reshape(size), scratch, c,
                      root_uniform, spacing, boundary_lo, boundary_hi)
    fastest, flux = _sweep_speed_flux2d(scratch, n_lines)
    clipped, total, n_wet, finite = _sweep_sums2d(scratch)
    return fastest, flux, clipped, total, n_wet, finite


@njit(cache=CACHE_2D, inline="always")
def friction2d(parallel, dt, manning2, depth, normal_velocity, tangential_velocity, floor_level,
               solid, along, across, coefficients):
    """Bed friction over every line of a layout (both schemes), over numba's threads or not."""
    if parallel:
        _friction_parallel2d(dt, manning2, depth, normal_velocity, tangential_velocity,
                             floor_level, solid, along, across, coefficients)
    else:
        _friction_serial2d(dt, manning2, depth, normal_velocity, tangential_velocity,
                           floor_level, solid, along, across, coefficients)


@njit(cache=CACHE_2D, inline="always")
def sources_and_correction2d(depth, normal_velocity, tangential_velocity, y_lines, cell_area, dt,
                             has_sources, source_cells, source_weights, source_offsets,
                             source_rates, source_velocities, source_passed, volume_correction,
                             target_volume, opening_volume, total_depth, n_wet):
    """The end of a deck step (both schemes), the state in the layout of its second sweep
    (``y_lines``: lines along y): the openings' sources, then the volume correction to
    ``target_volume`` (start volume plus what came through open sides) plus ``opening_volume``
    (what the openings passed before this step) and what they pass in it. Returns (the
    openings' volume after this step, volume the correction added), m^3."""
    if has_sources:
        opening_volume += _apply_sources2d(depth, normal_velocity, tangential_velocity, y_lines,
                                           source_cells, source_weights, source_offsets,
                                           source_rates, source_velocities, dt, cell_area,
                                           source_passed)
        total_depth = -1.0          # the sums of the second sweep are out of date
        n_wet = -1
    added = 0.0
    if volume_correction:
        added = correct_volume(depth.reshape(depth.size), normal_velocity.reshape(depth.size),
                               cell_area, target_volume + opening_volume, total_depth, n_wet)
        if added < 0.0:
            # A lowering may have emptied cells: correct_volume zeroed their normal velocity.
            # (Told by what it took, not by the sums, which sources leave out of date.)
            _zero_dry_velocity2d(depth, tangential_velocity)
    return opening_volume, added


@njit(cache=CACHE_2D, inline="always")
def store_diagnostics2d(diagnostics, steps, added_volume, max_courant, t, dt, status, inflow,
                        clipped_volume, speed_x, speed_y, retries, opening_volume):
    """A deck call's totals into its diagnostics (both schemes)."""
    diagnostics[DIAG2D_STEPS] += steps
    diagnostics[DIAG2D_VOLUME_ADDED] += added_volume
    diagnostics[DIAG2D_MAX_COURANT] = max_courant
    diagnostics[DIAG2D_TIME] = t
    diagnostics[DIAG2D_LAST_DT] = dt
    diagnostics[DIAG2D_STATUS] = status
    diagnostics[DIAG2D_BOUNDARY_INFLOW] += inflow
    diagnostics[DIAG2D_CLIPPED_VOLUME] += clipped_volume
    diagnostics[DIAG2D_SPEED_X] = speed_x
    diagnostics[DIAG2D_SPEED_Y] = speed_y
    diagnostics[DIAG2D_RETRIES] += retries
    diagnostics[DIAG2D_OPENING_VOLUME] += opening_volume


@njit(cache=CACHE_2D, error_model="numpy")
def advance_glimm2d(depth, velocity_x, velocity_y, floor_elevation, floor_level, solid, cell_x,
                    cell_y, dx, dy, t_start, t_end, cfl, gravity, weights, motion_table,
                    boundaries, sequence_index, k1_x, k2_x, k1_y, k2_y, dry_depth,
                    target_volume, volume_correction, manning, parallel, max_steps,
                    diagnostics, source_cells, source_weights, source_offsets, source_rates,
                    source_velocities, source_passed, n_slots, tile_chunks):
    """Advance the deck from t_start to t_end in place (arrays nx x ny; glimm2d.py, module
    docstring, for the scheme). ``floor_elevation`` b (m above the floor plane) and
    ``floor_level`` = floor_z + b (m relative to G) are given per cell, ``solid`` as uint8,
    ``boundaries`` as int64[4] (SIDE2D_* order). Step n sweeps X then Y for even sequence index
    n, Y then X for odd n, each over the full dt, with theta_x = vdc(n; k1_x, k2_x) and
    theta_y = vdc(n; k1_y, k2_y). ``target_volume`` (m^3) is the volume at t_start; the water
    through open sides is added to it, and with ``volume_correction`` every step ends on that
    target. ``diagnostics`` (float64[N_DIAGNOSTICS_2D], DIAG2D_*) carries the counters, the last
    time step and each direction's last exact wave speed from call to call. ``source_*``: the
    cell sources (``sloshing.sources.CellSources.arrays``, cells i * ny + j), held over the
    call, applied after every step's sweeps and friction (``_apply_sources2d``; each group's
    passed volume is added to ``source_passed``) and added to the volume target.
    ``n_slots``: how many runs of tiles a sweep with ``parallel`` hands to numba's threads (the
    thread count), ``tile_chunks``: chunks per tile (TILE_CHUNKS_2D); neither changes the result.
    Returns (status, next sequence index)."""
    nx, ny = depth.shape
    # Layout per direction d (SWEEP2D_X: lines j, cells i; SWEEP2D_Y: lines i, cells j).
    h_x = np.empty((ny, nx))
    un_x = np.empty((ny, nx))
    ut_x = np.empty((ny, nx))
    b_x = np.empty((ny, nx))
    level_x = np.empty((ny, nx))
    solid_x = np.empty((ny, nx), dtype=np.uint8)
    _transpose_into2d(depth, h_x)
    _transpose_into2d(velocity_x, un_x)
    _transpose_into2d(velocity_y, ut_x)
    _transpose_into2d(floor_elevation, b_x)
    _transpose_into2d(floor_level, level_x)
    _transpose_into2d(solid, solid_x)
    h_y = depth
    un_y = velocity_y
    ut_y = velocity_x
    # Per layout: its sweeps' records and scratch (_sweep_scratch2d); the records proper are
    # shared by the two layouts, whose sweeps take turns.
    shared = _shared_scratch2d(nx, ny, max(1, n_slots) if parallel else 1, tile_chunks)
    scratch_x = _sweep_scratch2d(solid_x, cell_x, cell_y, shared, tile_chunks)
    scratch_y = _sweep_scratch2d(solid, cell_y, cell_x, shared, tile_chunks)
    coefficients = np.zeros((3, 6))
    sweep_rows = np.zeros((2, N_SWEEP2D_COEFFICIENTS))
    spacing = np.array([dx, dy])
    cell_area = dx * dy
    manning2 = manning * manning
    status = STATUS_OK
    t = t_start
    row = 0
    dt = diagnostics[DIAG2D_LAST_DT]
    last_speed = np.array([diagnostics[DIAG2D_SPEED_X], diagnostics[DIAG2D_SPEED_Y]])
    if not dt > 0.0 or not (last_speed[0] > 0.0 and last_speed[1] > 0.0):
        # First call: the exact face speeds of the start state in both directions (to size the
        # first step's second sweep) and a provisional step to place the first forcing time.
        roll, rate, acc, pitch, prate, pacc, surge, sway, heave, row = \
            interpolate_deck_motion2d(motion_table, t_start, row)
        deck_forcing_coefficients2d(roll, rate, acc, pitch, prate, pacc, surge, sway, heave,
                                    gravity, weights, coefficients)
        sweep_coefficients2d(coefficients, sweep_rows)
        speed_x, _ = _sweep_faces2d(parallel, h_x, un_x, ut_x, level_x, b_x, solid_x,
                                    sweep_rows[SWEEP2D_X], dx, boundaries[SIDE2D_X_MIN],
                                    boundaries[SIDE2D_X_MAX], scratch_x)
        speed_y, _ = _sweep_faces2d(parallel, h_y, un_y, ut_y, floor_level, floor_elevation,
                                    solid, sweep_rows[SWEEP2D_Y], dy, boundaries[SIDE2D_Y_MIN],
                                    boundaries[SIDE2D_Y_MAX], scratch_y)
        if speed_x < 0.0 or speed_y < 0.0:
            diagnostics[DIAG2D_STATUS] = STATUS_NONPOSITIVE_NORMAL_GRAVITY
            diagnostics[DIAG2D_TIME] = t
            return STATUS_NONPOSITIVE_NORMAL_GRAVITY, sequence_index
        last_speed[0] = speed_x
        last_speed[1] = speed_y
        limit = t_end - t_start
        if speed_x > 0.0:
            limit = min(limit, cfl * dx / speed_x)
        if speed_y > 0.0:
            limit = min(limit, cfl * dy / speed_y)
        if not dt > 0.0:
            dt = limit
    layout = SWEEP2D_Y      # where the current state lives
    steps = 0
    retries = 0
    added_volume = 0.0
    clipped_volume = 0.0
    inflow = 0.0
    opening_volume = 0.0
    has_sources = any_rate(source_rates)
    max_courant = diagnostics[DIAG2D_MAX_COURANT]
    while t < t_end:
        if steps >= max_steps:
            status = STATUS_STEP_LIMIT
            break
        remaining = t_end - t
        t_mid = t + 0.5 * min(dt, remaining)
        roll, rate, acc, pitch, prate, pacc, surge, sway, heave, row = \
            interpolate_deck_motion2d(motion_table, t_mid, row)
        deck_forcing_coefficients2d(roll, rate, acc, pitch, prate, pacc, surge, sway, heave,
                                    gravity, weights, coefficients)
        sweep_coefficients2d(coefficients, sweep_rows)
        first = SWEEP2D_X if sequence_index % 2 == 0 else SWEEP2D_Y
        second = 1 - first
        if layout != first:
            # Only at the start of a call: the state is in the y-lines layout.
            _transpose_into2d(h_y, h_x)
            _transpose_into2d(ut_y, un_x)
            _transpose_into2d(un_y, ut_x)
            layout = first
        if first == SWEEP2D_X:
            h1, un1, ut1, b1, lev1, sol1 = h_x, un_x, ut_x, b_x, level_x, solid_x
            h2, un2, ut2, b2, lev2, sol2 = h_y, un_y, ut_y, floor_elevation, floor_level, solid
            scratch1, scratch2 = scratch_x, scratch_y
            along2, across2 = cell_y, cell_x
            lo1, hi1 = boundaries[SIDE2D_X_MIN], boundaries[SIDE2D_X_MAX]
            lo2, hi2 = boundaries[SIDE2D_Y_MIN], boundaries[SIDE2D_Y_MAX]
            theta1 = van_der_corput_kernel(sequence_index, k1_x, k2_x)
            theta2 = van_der_corput_kernel(sequence_index, k1_y, k2_y)
        else:
            h1, un1, ut1, b1, lev1, sol1 = h_y, un_y, ut_y, floor_elevation, floor_level, solid
            h2, un2, ut2, b2, lev2, sol2 = h_x, un_x, ut_x, b_x, level_x, solid_x
            scratch1, scratch2 = scratch_y, scratch_x
            along2, across2 = cell_x, cell_y
            lo1, hi1 = boundaries[SIDE2D_Y_MIN], boundaries[SIDE2D_Y_MAX]
            lo2, hi2 = boundaries[SIDE2D_X_MIN], boundaries[SIDE2D_X_MAX]
            theta1 = van_der_corput_kernel(sequence_index, k1_y, k2_y)
            theta2 = van_der_corput_kernel(sequence_index, k1_x, k2_x)
        d1 = spacing[first]
        d2 = spacing[second]
        fastest1, flux1 = _sweep_faces2d(parallel, h1, un1, ut1, lev1, b1, sol1,
                                         sweep_rows[first], d1, lo1, hi1, scratch1)
        if fastest1 < 0.0:
            status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
            break
        dt_cap = remaining
        if fastest1 > 0.0:
            dt_cap = min(dt_cap, cfl * d1 / fastest1)
        estimate2 = last_speed[second] * (1.0 + SECOND_SWEEP_MARGIN_2D)
        if estimate2 > 0.0:
            dt_cap = min(dt_cap, cfl * d2 / estimate2)
        accepted = False
        clipped1 = 0.0
        finite1 = True
        fastest2 = 0.0
        flux2 = 0.0
        clipped2 = 0.0
        total_depth = 0.0
        n_wet = 0
        finite2 = True
        for attempt in range(MAX_STEP_ATTEMPTS_2D):
            dt = _steps_to(remaining, dt_cap)
            use_left1 = theta1 < 0.5
            xi1 = (theta1 if use_left1 else theta1 - 1.0) * d1 / dt
            # First sweep: from layout 1 (kept intact) into layout 2, transposed.
            clipped1, _, _, finite1 = _sweep_update2d(
                parallel, use_left1, xi1, dt / d1, dry_depth, h1, un1, ut1, sol1, scratch1,
                True, h2, ut2, un2)
            if not finite1:
                break
            # Second sweep, faces and update together (in place: a redo rewrites layout 2).
            use_left2 = theta2 < 0.5
            xi2 = (theta2 if use_left2 else theta2 - 1.0) * d2 / dt
            fastest2, flux2, clipped2, total_depth, n_wet, finite2 = _sweep_fused2d(
                parallel, use_left2, xi2, dt / d2, dry_depth, h2, un2, ut2, lev2, b2, sol2,
                sweep_rows[second], d2, lo2, hi2, scratch2)
            if fastest2 < 0.0:
                break
            if fastest2 * dt <= cfl * d2 * (1.0 + 1e-12):
                accepted = True
                break
            # The second sweep would exceed the Courant number: redo the step, sized on its
            # exact speeds (halved after a few attempts, which always ends).
            retries += 1
            dt_cap = min(dt_cap, cfl * d2 / fastest2)
            if attempt >= 3:
                dt_cap *= 0.5
        if not finite1:
            status = STATUS_NONFINITE_STATE
            break
        if fastest2 < 0.0:
            status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
            break
        if not accepted:
            status = STATUS_2D_SECOND_SWEEP_COURANT
            break
        courant1 = fastest1 * dt / d1
        courant2 = fastest2 * dt / d2
        if courant1 > max_courant:
            max_courant = courant1
        if courant2 > max_courant:
            max_courant = courant2
        last_speed[first] = fastest1
        last_speed[second] = fastest2
        # Water through open sides: the exact face flux at x/t = 0 of each sweep, times dt and
        # the face length.
        inflow += dt * (flux1 * d2 + flux2 * d1)
        layout = second
        if not finite2:
            status = STATUS_NONFINITE_STATE
            break
        clipped_volume += (clipped1 + clipped2) * cell_area
        if manning2 > 0.0:
            friction2d(parallel, dt, manning2, h2, un2, ut2, lev2, sol2, along2, across2,
                       sweep_rows[second])
        opening_volume, added = sources_and_correction2d(
            h2, un2, ut2, second == SWEEP2D_Y, cell_area, dt, has_sources, source_cells,
            source_weights, source_offsets, source_rates, source_velocities, source_passed,
            volume_correction, target_volume + inflow, opening_volume, total_depth, n_wet)
        added_volume += added
        sequence_index += 1
        steps += 1
        t = t_end if dt == remaining else t + dt
    if layout == SWEEP2D_X:
        _transpose_into2d(h_x, depth)
        _transpose_into2d(un_x, velocity_x)
        _transpose_into2d(ut_x, velocity_y)
    store_diagnostics2d(diagnostics, steps, added_volume, max_courant, t, dt, status, inflow,
                        clipped_volume, last_speed[SWEEP2D_X], last_speed[SWEEP2D_Y], retries,
                        opening_volume)
    return status, sequence_index


@njit(cache=CACHE_2D)
def volume_of2d(depth, solid, cell_area):
    """Water volume (m^3) over the non-solid cells, summed in index order."""
    total = 0.0
    for i in range(depth.shape[0]):
        for j in range(depth.shape[1]):
            if not solid[i, j]:
                total += depth[i, j]
    return total * cell_area


# --------------------------------------------------------------------------------------------
# Loads of the water on the ship
# --------------------------------------------------------------------------------------------
@njit(cache=CACHE_2D, inline="always")
def _add_load2d(loads, fx, fy, fz, x, y, z):
    """Add the force (fx, fy, fz) acting at (x, y, z) and its moment about G (r x F)."""
    loads[0] += fx
    loads[1] += fy
    loads[2] += fz
    loads[3] += y * fz - z * fy
    loads[4] += z * fx - x * fz
    loads[5] += x * fy - y * fx


@njit(cache=CACHE_2D, inline="always")
def _step_load2d(h, normal, rise):
    """Force per unit face length / density (m^3/s2) of the water of depth h (gravity ``normal``)
    on a floor step rising ``rise`` > 0 beside it, and its lever above that water's floor: the
    hydrostatic pressure over the wetted part min(h, rise) of the step."""
    exposed = min(h, rise)
    force = normal * (h * exposed - 0.5 * exposed * exposed)
    if force <= 0.0:
        return 0.0, 0.0
    moment = normal * (0.5 * h * exposed * exposed - exposed * exposed * exposed / 3.0)
    return force, moment / force


@njit(cache=CACHE_2D)
def pressure_loads2d(depth, velocity_x, velocity_y, floor_elevation, floor_level, solid,
                     cell_x, cell_y, dx, dy, boundaries, coefficients, density, loads):
    """Force (N) and moments about G (N m) exerted by the water on the ship, ship axes, into
    ``loads`` = (force_x, force_y, force_z, roll, pitch, yaw moments): the floor pressure
    rho G h on every wet cell; the side force rho G_w h_w^2 / 2 on every wall face (a "wall"
    side of the deck or a solid cell's face), h_w the hydrostatic extrapolation to the wall as in
    the 1-D ``pressure_loads``, acting h_w / 3 above the floor; and the pressure of the water on
    the wetted part of each floor step between two fluid cells. Open sides carry no force."""
    nx, ny = depth.shape
    for m in range(6):
        loads[m] = 0.0
    c = coefficients
    for i in range(nx):
        for j in range(ny):
            if solid[i, j]:
                continue
            h = depth[i, j]
            x = cell_x[i]
            y = cell_y[j]
            z_mid = floor_level[i, j] + 0.5 * h
            u = velocity_x[i, j]
            v = velocity_y[i, j]
            fx = c[0, 0] + c[0, 1] * x + c[0, 2] * y + c[0, 3] * z_mid + c[0, 4] * u \
                + c[0, 5] * v
            fy = c[1, 0] + c[1, 2] * y + c[1, 1] * x + c[1, 3] * z_mid + c[1, 5] * v \
                + c[1, 4] * u
            normal = c[2, 0] + c[2, 2] * y + c[2, 1] * x + c[2, 3] * z_mid + c[2, 5] * v \
                + c[2, 4] * u
            if h > 0.0:
                _add_load2d(loads, 0.0, 0.0, -density * normal * h * dx * dy, x, y,
                            floor_level[i, j])
            if not normal > 0.0:
                continue
            root = math.sqrt(normal)
            # The four faces of the cell: (direction, side): wall faces get the side force,
            # faces to a fluid neighbour on a higher floor the step force.
            for direction in range(2):
                for side in range(2):
                    if direction == 0:
                        ni = i - 1 if side == 0 else i + 1
                        nj = j
                        inside = 0 <= ni < nx
                        kind = boundaries[SIDE2D_X_MIN + side]
                        half = 0.5 * dx
                        length = dy
                        along = fx
                    else:
                        ni = i
                        nj = j - 1 if side == 0 else j + 1
                        inside = 0 <= nj < ny
                        kind = boundaries[SIDE2D_Y_MIN + side]
                        half = 0.5 * dy
                        length = dx
                        along = fy
                    sign = -1.0 if side == 0 else 1.0
                    wx = x + sign * half if direction == 0 else x
                    wy = y + sign * half if direction == 1 else y
                    wall = (not inside and kind == BOUNDARY_WALL) or (inside and solid[ni, nj])
                    if wall:
                        if not h > 0.0:
                            continue
                        normal_wall = c[2, 0] + c[2, 2] * wy + c[2, 1] * wx + c[2, 3] * z_mid
                        if not normal_wall > 0.0:
                            continue
                        h_wall = _wall_depth(h, root, along / root, sign * half, normal_wall)
                        force = 0.5 * density * normal_wall * h_wall * h_wall * length
                        lever = floor_level[i, j] + h_wall / 3.0
                        if direction == 0:
                            _add_load2d(loads, sign * force, 0.0, 0.0, wx, wy, lever)
                        else:
                            _add_load2d(loads, 0.0, sign * force, 0.0, wx, wy, lever)
                    elif inside:
                        rise = floor_elevation[ni, nj] - floor_elevation[i, j]
                        if rise > 0.0 and h > 0.0:
                            per_length, lever = _step_load2d(h, normal, rise)
                            force = density * per_length * length
                            z = floor_level[i, j] + lever
                            if direction == 0:
                                _add_load2d(loads, sign * force, 0.0, 0.0, wx, wy, z)
                            else:
                                _add_load2d(loads, 0.0, sign * force, 0.0, wx, wy, z)
