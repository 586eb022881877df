"""Compiled kernels of the conservative scheme: MUSCL-Hancock finite volumes on the exact face
solver, in 1-D (one tank section) and on the deck plane (dimensionally split sweeps).

Cache: these kernels inline (and link) kernels of ``_kernels.py`` (the face record and its bulk
solver ``_solve_face_record``, ``_sample_record``, ``_column_forcing``, ``forcing_coefficients``,
``interpolate_motion``, ``_steps_to``, ``_friction``, ``apply_sources``, ``correct_volume``) and of
``_kernels2d.py`` (the deck forcing, its sources, friction and transposition). numba's on-disk
cache keys a function on its own source file only, so ``DEPENDENCY_DIGEST`` below is the digest
of the two files these kernels were written against: while both files on disk match it the
kernels here are cached, otherwise compiled afresh in every process (correct, only slower to
start), and tests/test_conservative.py fails until the digest is brought up to date.

The scheme (one sweep along a line of cells, spacing d, step dt)
---------------------------------------------------------------
Variables as in the random-choice kernels: s = h sqrt(G) (G the effective gravity normal to the
floor), q = f / sqrt(G) (f the along-floor apparent acceleration), and the ground B, the apparent
potential of the forcing plus sqrt(G) times the floor elevation b, whose jump across the face
between cells L and R is
    D = B_R - B_L = -d (q_L + q_R) / 2 + (sqrt(G_L) + sqrt(G_R)) / 2 (b_R - b_L).
At rest the momentum balance d(s^2/2)/dn = s (q - sqrt(G) db/dn) reads d(s + B)/dn = 0: the
"surface" eta = s + B is uniform. B is never summed along the line; only face jumps are used, so
a periodic line (a uniformly heeled ring) needs nothing special.

1. Reconstruction (second order). In a wet cell whose two neighbours are wet (a wall or an open
   end counts as a mirrored or copied neighbour), eta, the normal velocity u and the tangential
   velocity v are linear, with slopes from the monotonised-central limiter (van Leer 1977)
       mc(a, b) = sign(a) min(2|a|, 2|b|, |a + b| / 2) if a b > 0, else 0,
   of the differences across the two faces (eta_R - eta_L = s_R - s_L + D). The cell's ground
   is linear with the one slope beta = minmod(D_left, D_right) (a wall or an open end, jump 0,
   lends the other face's jump), so that
       s_+ = s + (sigma - beta)/2,   s_- = s - (sigma - beta)/2,   (s_+ + s_-)/2 = s:
   the edges hold the cell's own water (the condition of positivity; edge grounds offset by
   D_right/2 and -D_left/2 gave s_+ + s_- = 2 s + (D_left - D_right)/2, at a floor step or a
   heeled wall cell many times a thin cell's content). Where the ground is linear
   (D_left = D_right) the ground is continuous at the faces; at a kink (a step, a wall in a
   heel) the face's hydrostatic reconstruction takes the rest of the jump.
   A cell next to a dry cell, or one whose reconstruction would give a negative edge depth, is
   first order: its edges carry its own state and its edge grounds are its own.
2. Hancock predictor (second-order cells): both edges advance dt/2 with the cell's flux
   difference and the well-balanced source,
       h_+- -= dt/(2d) (h_+ u_+ - h_- u_-),
       (h u)_+- -= dt/(2d) ((h u^2)_+ - (h u^2)_- + (s_+ + s_-)/2 (eta_+ - eta_-)),
       v_+- -= dt/(2d) u sigma_v,
   which leaves the slope of eta unchanged; a cell whose predicted edge depth is not positive
   falls back to first order.
3. Hydrostatic reconstruction at each face (Audusse, Bouchut, Bristeau, Klein & Perthame 2004):
   the face ground is the higher of the two edge grounds, B_f = max(B_L+, B_R-), and
       s_L^f = max(0, s_L+ - (B_f - B_L+)),   s_R^f = max(0, s_R- - (B_f - B_R-)),
   face depths h = s^f / sqrt(G_f) with G_f = ((sqrt(G_L) + sqrt(G_R)) / 2)^2. Between two
   second-order cells on a linear ground the edge grounds coincide and nothing is lifted;
   against a first-order (shoreline) cell the upper ground keeps a dry cell from lending water.
   A wall or a solid cell poses the mirrored edge state, an open end the copied one.
4. Flux: the exact Riemann solution of the face problem at x/t = 0 (Toro 2001; the same bulk
   solver as the random-choice step), F = (h u, h u^2 + G_f h^2/2, h u v); a wall face passes no
   water and no tangential momentum.
5. Update:
       h_new     = h - dt/d (F_h,right - F_h,left)
       (h u)_new = h u - dt/d (F_hu,right - F_hu,left)
                   + dt/d ((s_+^f)^2/2 - (s_-^f)^2/2 - (s_+ + s_-)/2 (eta_+ - eta_-))
       (h v)_new = h v - dt/d (F_hv,right - F_hv,left),
   the second-order Audusse form: the face-pressure difference of the hydrostatic reconstruction
   plus the centred source -s_mean d(eta) of the cell's own linear profile, which cancels its
   pressure difference s_mean d(s) and leaves s q = h f. Mass is updated by differences of one
   flux per face, so it is conserved to rounding; only a depth that the update leaves below the
   dry threshold is clipped (counted). At rest eta is uniform, every slope is zero, every face
   problem is trivial and every source cancels its pressure difference: any steady heel, trim,
   acceleration of G or roll rate, over floor elevations, solid cells and wet/dry wedges, stays at
   rest to rounding.

Time step. The predictor needs dt before the face problems exist: a step is sized on the last
step's exact fastest wave (raised by ``STEP_SPEED_MARGIN``; at the first step on |u| + 2 sqrt(Gh)
of the cells) and shared equally by the steps left to the end of the call; once the faces are
solved a step whose exact waves would cross more than ``cfl`` of a cell is redone on those speeds
(counted in the retries).

On the deck the sweeps alternate X-Y and Y-X from step to step (as the random-choice deck), each
over the full step with the forcing at mid-step; the first sweep writes its result transposed
into the other layout, so its input stays intact and a step can be redone. A sweep solves its
lines in batches: the lines of a batch are laid end to end with one solid cell between two of
them (its faces are the two lines' end faces, walls or open ends as the sides are), so that
every pass of ``line_faces`` runs once per batch, not once per line; per cell the arithmetic is
that of one line at a time.
"""
import hashlib
import math
from pathlib import Path

import numpy as np
from numba import njit, prange

from ._kernels import (BOUNDARY_OPEN, DIAG_LAST_DT, DIAG_MAX_COURANT, FACE_AL, FACE_AR, FACE_G,
                       FACE_HL, FACE_HR, FACE_HS, FACE_LEFT_HI, FACE_LEFT_LO, FACE_RIGHT_HI,
                       FACE_RIGHT_LO, FACE_UL, FACE_UR, FACE_US, N_DIAGNOSTICS, N_FACE_FIELDS,
                       STATUS_NONFINITE_STATE, STATUS_NONPOSITIVE_NORMAL_GRAVITY, STATUS_OK,
                       STATUS_STEP_LIMIT, _column_forcing, _friction, _sample_record,
                       _solve_face_record, _steps_to, any_rate, forcing_coefficients,
                       interpolate_motion, sources_and_correction, store_diagnostics)
from ._kernels2d import (DIAG2D_LAST_DT, DIAG2D_MAX_COURANT, DIAG2D_SPEED_X, DIAG2D_SPEED_Y,
                         N_SWEEP2D_COEFFICIENTS, SIDE2D_X_MAX, SIDE2D_X_MIN, SIDE2D_Y_MAX,
                         SIDE2D_Y_MIN, SWEEP2D_X, SWEEP2D_Y, _sweep_forcing2d, _transpose_into2d,
                         deck_forcing_coefficients2d, friction2d, interpolate_deck_motion2d,
                         sources_and_correction2d, store_diagnostics2d, sweep_coefficients2d)

# See "Cache" above; tests/test_conservative.py prints the new value when a dependency changed.
DEPENDENCY_DIGEST = "bcf757a9a18d71e9"


def dependency_digest():
    """The digest of the ``_kernels.py`` and ``_kernels2d.py`` on disk (first 16 hex digits of
    the SHA-256 of the two, in that order)."""
    here = Path(__file__)
    data = here.with_name("_kernels.py").read_bytes() + here.with_name("_kernels2d.py").read_bytes()
    return hashlib.sha256(data).hexdigest()[:16]


CACHE_FV = dependency_digest() == DEPENDENCY_DIGEST

# A third boundary kind, for the conservative 1-D scheme only: the line closes on itself.
BOUNDARY_PERIODIC = 2

# The 1-D solver-state vector is the random-choice one (``_kernels.DIAG_*``) and two more slots.
DIAG_FV_LAST_SPEED = N_DIAGNOSTICS
DIAG_FV_RETRIES = N_DIAGNOSTICS + 1
N_DIAGNOSTICS_FV = N_DIAGNOSTICS + 2

# A step is sized on the last step's fastest exact wave times (1 + this margin).
STEP_SPEED_MARGIN = 0.05
MAX_STEP_ATTEMPTS = 40

# Face kinds of a line.
FACE_INTERIOR, FACE_WALL, FACE_OPEN, FACE_NONE = range(4)

# Rows of a line's face record beyond the exact solver's FACE_* rows: the tangential velocity
# of each side, the ground jump D, the face kind, the differences (right - left) of eta, u and v
# across the face (with the mirrored or copied ghost at a wall or an open end), whether both
# sides can lend a second-order slope, and the three fluxes.
FV_VL = N_FACE_FIELDS
FV_VR = N_FACE_FIELDS + 1
FV_JUMP = N_FACE_FIELDS + 2
FV_KIND = N_FACE_FIELDS + 3
FV_DETA = N_FACE_FIELDS + 4
FV_DU = N_FACE_FIELDS + 5
FV_DV = N_FACE_FIELDS + 6
FV_OK = N_FACE_FIELDS + 7
FV_FLUX_H = N_FACE_FIELDS + 8
FV_FLUX_HU = N_FACE_FIELDS + 9
FV_FLUX_HV = N_FACE_FIELDS + 10
N_FV_FACE_FIELDS = N_FACE_FIELDS + 11

# Rows of a line's cell record: sqrt(G), 1/sqrt(G), q, s; the two edges' (h, u, v, s, ground
# offset from the cell's own); the face depths s^f of the hydrostatic reconstruction at the left
# and right faces; the centred source -(s_+ + s_-)/2 (eta_+ - eta_-); and the reconstruction's
# intermediates: the limited slopes of eta, u and v, whether the cell may be second order and
# whether it is.
(CV_ROOT, CV_INV, CV_Q, CV_S, CV_HM, CV_UM, CV_VM, CV_SM, CV_BM, CV_HP, CV_UP, CV_VP, CV_SP,
 CV_BP, CV_SFM, CV_SFP, CV_SOURCE, CV_SIGMA, CV_SIGMA_U, CV_SIGMA_V, CV_CANDIDATE,
 CV_GOOD, CV_BETA) = range(23)
N_FV_CELL_FIELDS = 23

# The passes below loop from 0 over separate contiguous rows, with selections instead of
# branches, so that the compiler runs them four cells or faces at a time (as the random-choice
# passes of ``_kernels.py``); the few faces at walls, open ends, solid cells and a periodic seam
# are then set one at a time. Each pass writes few rows: the compiler proves rows distinct by
# run-time checks, one per pair of a written row and another row, and gives up vectorising a
# loop that would need more than a few dozen (a single pass of the reconstruction with its 11
# outputs and 16 inputs ran scalar, 4x slower than the same work in the passes below).


@njit(cache=CACHE_FV, inline="always")
def _mc(a, b):
    """Monotonised-central limited slope of the two one-sided differences a and b."""
    m = min(min(2.0 * abs(a), 2.0 * abs(b)), 0.5 * abs(a + b))
    m = m if a > 0.0 else -m
    return m if a * b > 0.0 else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _cell_values(count, h, normal, along, solid, root_out, inverse_out, q_out, s_out):
    """sqrt(G), 1/sqrt(G), q = f / sqrt(G) and s = h sqrt(G) of ``count`` cells (solid cells:
    G taken as 1, q = s = 0). Returns the number of solid cells."""
    n_solid = 0
    for k in range(count):
        fluid = solid[k] == 0
        root = math.sqrt(normal[k] if fluid else 1.0)
        inverse = 1.0 / root
        root_out[k] = root
        inverse_out[k] = inverse
        q_out[k] = along[k] * inverse if fluid else 0.0
        s_out[k] = h[k] * root if fluid else 0.0
        n_solid += not fluid
    return n_solid


@njit(cache=CACHE_FV, error_model="numpy")
def _interior_jumps(count, spacing, s_left, q_left, root_left, floor_left, s_right, q_right,
                    root_right, floor_right, jump_out, deta_out):
    """Ground jump D and the difference of eta of ``count`` faces between two fluid cells
    (views: the cells left of the faces, the cells right of them, the faces' rows)."""
    for f in range(count):
        jump = -0.5 * spacing * (q_left[f] + q_right[f]) \
            + 0.5 * (root_left[f] + root_right[f]) * (floor_right[f] - floor_left[f])
        jump_out[f] = jump
        deta_out[f] = s_right[f] - s_left[f] + jump


@njit(cache=CACHE_FV, error_model="numpy")
def _interior_differences(count, h_left, u_left, h_right, u_right, du_out, ok_out, kind_out):
    """Normal-velocity differences, slope flag and kind of ``count`` faces between two fluid
    cells."""
    for f in range(count):
        du_out[f] = u_right[f] - u_left[f]
        ok_out[f] = 1.0 if (h_left[f] > 0.0) & (h_right[f] > 0.0) else 0.0
        kind_out[f] = FACE_INTERIOR


@njit(cache=CACHE_FV, error_model="numpy")
def _tangential_differences(count, v_left, v_right, dv_out):
    """Tangential-velocity differences of ``count`` faces between two fluid cells."""
    for f in range(count):
        dv_out[f] = v_right[f] - v_left[f]


@njit(cache=CACHE_FV, inline="always")
def _set_face_kind(faces, f, kind, u_fluid, fluid_right):
    """A face not between two fluid cells: wall (mirrored ghost), open end (copied ghost) or no
    fluid on either side; its jump is zero and the fluid cell's slope sees the ghost."""
    faces[FV_KIND, f] = kind
    faces[FV_JUMP, f] = 0.0
    faces[FV_DETA, f] = 0.0
    faces[FV_DV, f] = 0.0
    faces[FV_OK, f] = 1.0 if kind != FACE_NONE else 0.0
    du = 0.0
    if kind == FACE_WALL:
        du = 2.0 * u_fluid if fluid_right else -2.0 * u_fluid
    faces[FV_DU, f] = du


@njit(cache=CACHE_FV, error_model="numpy")
def _candidates(count, second_order, s, ok_l, ok_r, candidate_out):
    """1.0 where a cell may be second order: wet (s = 0 in a solid cell, ``_cell_values``) and
    both its faces lend a slope (views: the faces left and right of the cells)."""
    for k in range(count):
        candidate_out[k] = 1.0 if second_order & (s[k] > 0.0) & (ok_l[k] > 0.0) \
            & (ok_r[k] > 0.0) else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _ground_slopes(count, jump_l, jump_r, kind_l, kind_r, beta_out):
    """The ground slope beta of ``count`` cells, one value for both edges, so that the edge
    depths s -+ (sigma - beta)/2 average to the cell's own s (the reconstruction holds the
    cell's water, the condition of positivity); a face that is not interior (wall, open end:
    jump 0) lends the other face's jump."""
    for k in range(count):
        a = jump_l[k] if kind_l[k] == FACE_INTERIOR else jump_r[k]
        b = jump_r[k] if kind_r[k] == FACE_INTERIOR else jump_l[k]
        m = min(abs(a), abs(b))
        m = m if a > 0.0 else -m
        beta_out[k] = m if a * b > 0.0 else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _limited_slopes(count, deta_l, deta_r, du_l, du_r, sigma_out, sigma_u_out):
    """Step 1: the limited slopes of eta and u of ``count`` cells."""
    for k in range(count):
        sigma_out[k] = _mc(deta_l[k], deta_r[k])
        sigma_u_out[k] = _mc(du_l[k], du_r[k])


@njit(cache=CACHE_FV, error_model="numpy")
def _tangential_slopes(count, dv_l, dv_r, sigma_v_out):
    """Step 1: the limited slopes of v of ``count`` cells."""
    for k in range(count):
        sigma_v_out[k] = _mc(dv_l[k], dv_r[k])


@njit(cache=CACHE_FV, inline="always")
def _hancock(half, sk, inverse, uk, sigma, sigma_u, jump_l, jump_r):
    """Steps 1 and 2 of one cell: edge depths s_-, s_+ before and h_-, h_+ after the predictor,
    the edge velocities u_-, u_+ before it, and the predictor's momentum change."""
    sm = sk - 0.5 * sigma + 0.5 * jump_l
    sp = sk + 0.5 * sigma - 0.5 * jump_r
    hm = sm * inverse
    hp = sp * inverse
    um = uk - 0.5 * sigma_u
    up = uk + 0.5 * sigma_u
    qm = hm * um
    qp = hp * up
    dh = -half * (qp - qm)
    dmom = -half * ((qp * up - qm * um) + 0.5 * (sp + sm) * sigma)
    return sm, sp, hm + dh, hp + dh, qm, qp, dmom


@njit(cache=CACHE_FV, error_model="numpy")
def _predicted_depths(count, half, h, s, inverse, u, sigma, sigma_u, candidate, jump_l,
                      jump_r, hm_out, hp_out, good_out):
    """Step 2's edge depths of ``count`` cells, and 1.0 where the cell is second order; a cell
    that is not keeps its own depth at both edges."""
    for k in range(count):
        sm, sp, hm, hp, _, _, _ = _hancock(half, s[k], inverse[k], u[k], sigma[k], sigma_u[k],
                                           jump_l[k], jump_r[k])
        good = (candidate[k] > 0.0) & (sm > 0.0) & (sp > 0.0) & (hm > 0.0) & (hp > 0.0)
        hm_out[k] = hm if good else h[k]
        hp_out[k] = hp if good else h[k]
        good_out[k] = 1.0 if good else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _predicted_velocities(count, half, s, inverse, u, sigma, sigma_u, jump_l, jump_r, good,
                          um_out, up_out):
    """Step 2's edge velocities of ``count`` cells (a first-order cell keeps its own)."""
    for k in range(count):
        _, _, hm, hp, qm, qp, dmom = _hancock(half, s[k], inverse[k], u[k], sigma[k],
                                              sigma_u[k], jump_l[k], jump_r[k])
        second = good[k] > 0.0
        reciprocal = 1.0 / (hm * hp if second else 1.0)
        um_out[k] = (qm + dmom) * hp * reciprocal if second else u[k]
        up_out[k] = (qp + dmom) * hm * reciprocal if second else u[k]


@njit(cache=CACHE_FV, error_model="numpy")
def _predicted_tangential(count, half, u, v, sigma_v, good, vm_out, vp_out):
    """Step 2's edge tangential velocities of ``count`` cells, carried by u."""
    for k in range(count):
        second = good[k] > 0.0
        dv = -half * u[k] * sigma_v[k]
        vm_out[k] = v[k] - 0.5 * sigma_v[k] + dv if second else v[k]
        vp_out[k] = v[k] + 0.5 * sigma_v[k] + dv if second else v[k]


@njit(cache=CACHE_FV, error_model="numpy")
def _edge_potentials(count, s, root, sigma, hm, hp, good, sm_out, sp_out, source_out):
    """s at the two edges after the predictor and the centred source of ``count`` cells."""
    for k in range(count):
        second = good[k] > 0.0
        sm = hm[k] * root[k]
        sp = hp[k] * root[k]
        sm_out[k] = sm if second else s[k]
        sp_out[k] = sp if second else s[k]
        source_out[k] = -0.5 * (sp + sm) * sigma[k] if second else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _edge_grounds(count, jump_l, jump_r, good, bm_out, bp_out):
    """The edges' ground offsets from the cell's own ground: half the face jumps in a
    second-order cell, none in a first-order one."""
    for k in range(count):
        second = good[k] > 0.0
        bm_out[k] = -0.5 * jump_l[k] if second else 0.0
        bp_out[k] = 0.5 * jump_r[k] if second else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _reconstruct_cells(count, second_order, tangential, half, h, u, v, faces, cells):
    """Steps 1 and 2 of the scheme for the ``count`` cells of a line (its face and cell
    records, whose values and differences are filled): edge states after the Hancock
    predictor, edge-ground offsets and the centred source; a cell that cannot be second order
    keeps its own state at both edges. The tangential velocity only if ``tangential`` (else
    its rows keep the zeros they hold)."""
    s = cells[CV_S]
    root = cells[CV_ROOT]
    inverse = cells[CV_INV]
    left = slice(0, count)
    right = slice(1, count + 1)
    _candidates(count, second_order, s, faces[FV_OK, left], faces[FV_OK, right],
                cells[CV_CANDIDATE])
    _limited_slopes(count, faces[FV_DETA, left], faces[FV_DETA, right], faces[FV_DU, left],
                    faces[FV_DU, right], cells[CV_SIGMA], cells[CV_SIGMA_U])
    if tangential:
        _tangential_slopes(count, faces[FV_DV, left], faces[FV_DV, right], cells[CV_SIGMA_V])
    _ground_slopes(count, faces[FV_JUMP, left], faces[FV_JUMP, right], faces[FV_KIND, left],
                   faces[FV_KIND, right], cells[CV_BETA])
    jump_l = cells[CV_BETA]
    jump_r = cells[CV_BETA]
    _predicted_depths(count, half, h, s, inverse, u, cells[CV_SIGMA], cells[CV_SIGMA_U],
                      cells[CV_CANDIDATE], jump_l, jump_r, cells[CV_HM], cells[CV_HP],
                      cells[CV_GOOD])
    _predicted_velocities(count, half, s, inverse, u, cells[CV_SIGMA], cells[CV_SIGMA_U],
                          jump_l, jump_r, cells[CV_GOOD], cells[CV_UM], cells[CV_UP])
    if tangential:
        _predicted_tangential(count, half, u, v, cells[CV_SIGMA_V], cells[CV_GOOD],
                              cells[CV_VM], cells[CV_VP])
    _edge_potentials(count, s, root, cells[CV_SIGMA], cells[CV_HM], cells[CV_HP],
                     cells[CV_GOOD], cells[CV_SM], cells[CV_SP], cells[CV_SOURCE])
    _edge_grounds(count, jump_l, jump_r, cells[CV_GOOD], cells[CV_BM], cells[CV_BP])


@njit(cache=CACHE_FV, inline="always")
def _lifted(sp_l, bp_l, sm_r, bm_r, jump):
    """Step 3 at one face: the face ground's lift of either edge (0 for the higher one) and
    the two face depths s^f."""
    ground_r = jump + bm_r
    ground_f = max(bp_l, ground_r)
    lift_l = ground_f - bp_l
    lift_r = ground_f - ground_r
    return lift_l, lift_r, max(sp_l - lift_l, 0.0), max(sm_r - lift_r, 0.0)


@njit(cache=CACHE_FV, error_model="numpy")
def _face_potentials(count, sp_l, bp_l, sm_r, bm_r, jump, sfp_l_out, sfm_r_out):
    """Step 3's face depths s^f of ``count`` faces between two fluid cells (views: the cells
    left of the faces, the cells right of them, the faces' rows)."""
    for f in range(count):
        _, _, sl, sr = _lifted(sp_l[f], bp_l[f], sm_r[f], bm_r[f], jump[f])
        sfp_l_out[f] = sl
        sfm_r_out[f] = sr


@njit(cache=CACHE_FV, error_model="numpy")
def _face_depths(count, hp_l, sp_l, bp_l, root_l, inverse_l, hm_r, sm_r, bm_r, root_r, jump,
                 hl_out, hr_out, g_out):
    """Step 3's face depths h and gravity G_f of ``count`` faces between two fluid cells."""
    for f in range(count):
        lift_l, lift_r, sl, sr = _lifted(sp_l[f], bp_l[f], sm_r[f], bm_r[f], jump[f])
        same = root_l[f] == root_r[f]
        root_f = 0.5 * (root_l[f] + root_r[f])
        inverse_f = inverse_l[f] if same else 1.0 / root_f
        # One gravity and no lift: the side keeps its edge depth exactly.
        hl = hp_l[f] if same & (lift_l == 0.0) else sl * inverse_f
        hr = hm_r[f] if same & (lift_r == 0.0) else sr * inverse_f
        hl_out[f] = hl if hl > 0.0 else 0.0
        hr_out[f] = hr if hr > 0.0 else 0.0
        g_out[f] = root_l[f] * root_l[f] if same else root_f * root_f


@njit(cache=CACHE_FV, error_model="numpy")
def _face_velocities(count, hl, up_l, hr, um_r, ul_out, ur_out):
    """The face states' normal velocities of ``count`` faces between two fluid cells: the
    edges', none on a dry side (and the tangential ones likewise, ``_face_tangential``)."""
    for f in range(count):
        ul_out[f] = up_l[f] if hl[f] > 0.0 else 0.0
        ur_out[f] = um_r[f] if hr[f] > 0.0 else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _face_tangential(count, hl, vp_l, hr, vm_r, vl_out, vr_out):
    """The face states' tangential velocities of ``count`` faces between two fluid cells."""
    for f in range(count):
        vl_out[f] = vp_l[f] if hl[f] > 0.0 else 0.0
        vr_out[f] = vm_r[f] if hr[f] > 0.0 else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _interior_faces(count, first_cell, first_face, tangential, cells, faces):
    """Step 3 of the scheme for ``count`` faces between two fluid cells, from face
    ``first_face`` whose left cell is ``first_cell`` and right cell the next one (modulo the
    line: the seam of a periodic line): the hydrostatic reconstruction of the two edge states
    onto the higher edge ground."""
    n = cells.shape[1]
    lo = slice(first_cell, first_cell + count)
    right = (first_cell + 1) % n
    hi = slice(right, right + count)
    at = slice(first_face, first_face + count)
    _face_potentials(count, cells[CV_SP, lo], cells[CV_BP, lo], cells[CV_SM, hi],
                     cells[CV_BM, hi], faces[FV_JUMP, at], cells[CV_SFP, lo],
                     cells[CV_SFM, hi])
    _face_depths(count, cells[CV_HP, lo], cells[CV_SP, lo], cells[CV_BP, lo],
                 cells[CV_ROOT, lo], cells[CV_INV, lo], cells[CV_HM, hi], cells[CV_SM, hi],
                 cells[CV_BM, hi], cells[CV_ROOT, hi], faces[FV_JUMP, at], faces[FACE_HL, at],
                 faces[FACE_HR, at], faces[FACE_G, at])
    _face_velocities(count, faces[FACE_HL, at], cells[CV_UP, lo], faces[FACE_HR, at],
                     cells[CV_UM, hi], faces[FACE_UL, at], faces[FACE_UR, at])
    if tangential:
        _face_tangential(count, faces[FACE_HL, at], cells[CV_VP, lo], faces[FACE_HR, at],
                         cells[CV_VM, hi], faces[FV_VL, at], faces[FV_VR, at])


@njit(cache=CACHE_FV, inline="always")
def _ghost_face(faces, cells, normal, f, kind, cell, fluid_right):
    """The data of a wall or open face from its fluid cell's edge state against the mirrored
    (wall) or copied (open) ghost; its face depth is the edge's own."""
    sign = -1.0 if kind == FACE_WALL else 1.0
    if fluid_right:
        hk = cells[CV_HM, cell]
        uk = cells[CV_UM, cell] if hk > 0.0 else 0.0
        vk = cells[CV_VM, cell] if hk > 0.0 else 0.0
        cells[CV_SFM, cell] = cells[CV_SM, cell]
        faces[FACE_HL, f] = hk
        faces[FACE_UL, f] = sign * uk
        faces[FV_VL, f] = vk
        faces[FACE_HR, f] = hk
        faces[FACE_UR, f] = uk
        faces[FV_VR, f] = vk
    else:
        hk = cells[CV_HP, cell]
        uk = cells[CV_UP, cell] if hk > 0.0 else 0.0
        vk = cells[CV_VP, cell] if hk > 0.0 else 0.0
        cells[CV_SFP, cell] = cells[CV_SP, cell]
        faces[FACE_HL, f] = hk
        faces[FACE_UL, f] = uk
        faces[FV_VL, f] = vk
        faces[FACE_HR, f] = hk
        faces[FACE_UR, f] = sign * uk
        faces[FV_VR, f] = vk
    faces[FACE_G, f] = normal[cell]


@njit(cache=CACHE_FV, error_model="numpy")
def _face_fluxes(count, hl, ul, vl, hr, ur, vr, gravity, h_star, u_star, al, ar, left_lo,
                 left_hi, right_lo, right_hi, kind, flux_h, flux_hu, flux_hv):
    """Step 4: the fluxes of ``count`` solved faces from the exact solution at x/t = 0; a wall
    passes no water and no tangential momentum, a face with no fluid nothing."""
    for f in range(count):
        h0, u0, v0 = _sample_record(hl[f], ul[f], vl[f], hr[f], ur[f], vr[f], gravity[f],
                                    h_star[f], u_star[f], al[f], ar[f], left_lo[f],
                                    left_hi[f], right_lo[f], right_hi[f], 0.0)
        through = kind[f] == FACE_INTERIOR or kind[f] == FACE_OPEN
        mass = h0 * u0
        pressure = 0.5 * gravity[f] * h0 * h0
        flux_h[f] = mass if through else 0.0
        flux_hu[f] = mass * u0 + pressure if through else (
            pressure if kind[f] == FACE_WALL else 0.0)
        flux_hv[f] = mass * v0 if through else 0.0


# Columns of the per-line sums of ``line_update`` (and of a deck sweep).
LINE_CLIPPED, LINE_DEPTH, LINE_WET, LINE_FINITE, LINE_SPEED, LINE_FLUX, LINE_POSITIVE = range(7)
N_LINE_SUMS = 7


@njit(cache=CACHE_FV, inline="always")
def _end_face(faces, cells, normal, f, cell, fluid_right):
    """Step 3 at a face that is not interior: dry if no fluid touches it, else the wall or open
    face of its fluid cell ``cell``."""
    kind = faces[FV_KIND, f]
    if kind == FACE_NONE:
        _store_dry_face(faces, f)
    else:
        _ghost_face(faces, cells, normal, f, kind, cell, fluid_right)


@njit(cache=CACHE_FV, error_model="numpy")
def line_faces(h, un, ut, normal, along, floor, solid, spacing, dt, boundary_lo, boundary_hi,
               second_order, tangential, line_cells, cells, faces):
    """Steps 1-4 of the scheme on a batch of lines of ``line_cells`` cells each, laid end to
    end with one solid cell between two lines (one line: ``line_cells`` = its length), so that
    every pass runs once over the batch whatever the lines' length: the cell record
    (``cells``, N_FV_CELL_FIELDS x at least n) and the face record with its fluxes (``faces``,
    N_FV_FACE_FIELDS x at least n + 1; face f lies before cell f) of the batch's n cells. A
    line's first and last faces are its ends, ``boundary_lo`` and ``boundary_hi``; the solid
    cell between two lines only keeps them apart. ``normal`` and ``along`` are G and f of each
    cell (G > 0 in every fluid cell, which the caller checks), ``floor`` the floor elevation b,
    ``solid`` nonzero where a cell holds no water. ``tangential`` False: ``ut`` is zero and
    the records' tangential rows hold zeros (a tank section), so its work is left out. Returns
    the fastest exact wave speed."""
    n = h.shape[0]
    stride = line_cells + 1
    periodic = boundary_lo == BOUNDARY_PERIODIC
    n_solid = _cell_values(n, h, normal, along, solid, cells[CV_ROOT], cells[CV_INV],
                           cells[CV_Q], cells[CV_S])
    s = cells[CV_S]
    q = cells[CV_Q]
    root = cells[CV_ROOT]
    _interior_jumps(n - 1, spacing, s[:n - 1], q[:n - 1], root[:n - 1], floor[:n - 1], s[1:],
                    q[1:], root[1:], floor[1:], faces[FV_JUMP, 1:n], faces[FV_DETA, 1:n])
    _interior_differences(n - 1, h[:n - 1], un[:n - 1], h[1:], un[1:], faces[FV_DU, 1:n],
                          faces[FV_OK, 1:n], faces[FV_KIND, 1:n])
    if tangential:
        _tangential_differences(n - 1, ut[:n - 1], ut[1:], faces[FV_DV, 1:n])
    # The faces the bulk pass does not know: the lines' ends, the seam of a periodic line,
    # solid cells.
    if periodic:
        last = n - 1
        jump = -0.5 * spacing * (q[last] + q[0]) + 0.5 * (root[last] + root[0]) \
            * (floor[0] - floor[last])
        for f in (0, n):
            faces[FV_KIND, f] = FACE_INTERIOR
            faces[FV_JUMP, f] = jump
            faces[FV_DETA, f] = s[0] - s[last] + jump
            faces[FV_DU, f] = un[0] - un[last]
            faces[FV_DV, f] = ut[0] - ut[last]
            faces[FV_OK, f] = 1.0 if (h[0] > 0.0) & (h[last] > 0.0) else 0.0
    else:
        end_lo = FACE_OPEN if boundary_lo == BOUNDARY_OPEN else FACE_WALL
        end_hi = FACE_OPEN if boundary_hi == BOUNDARY_OPEN else FACE_WALL
        for lo in range(0, n, stride):
            hi = lo + line_cells
            _set_face_kind(faces, lo, FACE_NONE if solid[lo] != 0 else end_lo, un[lo], True)
            _set_face_kind(faces, hi, FACE_NONE if solid[hi - 1] != 0 else end_hi, un[hi - 1],
                           False)
    # Solid cells inside the lines (beyond the ones that separate them).
    inner_solid = n_solid > (n + 1) // stride - 1
    if inner_solid:
        for lo in range(0, n, stride):
            for f in range(lo + 1, lo + line_cells):
                left_fluid = solid[f - 1] == 0
                right_fluid = solid[f] == 0
                if not (left_fluid and right_fluid):
                    kind = FACE_WALL if left_fluid or right_fluid else FACE_NONE
                    _set_face_kind(faces, f, kind, un[f] if right_fluid else un[f - 1],
                                   right_fluid)
    _reconstruct_cells(n, second_order, tangential, 0.5 * dt / spacing, h, un, ut, faces, cells)
    _interior_faces(n - 1, 0, 1, tangential, cells, faces)
    if periodic:
        _interior_faces(1, n - 1, 0, tangential, cells, faces)
        for row in range(N_FV_FACE_FIELDS):
            faces[row, n] = faces[row, 0]
    else:
        for lo in range(0, n, stride):
            hi = lo + line_cells
            _end_face(faces, cells, normal, lo, lo, True)
            _end_face(faces, cells, normal, hi, hi - 1, False)
    if inner_solid:
        for lo in range(0, n, stride):
            for f in range(lo + 1, lo + line_cells):
                kind = faces[FV_KIND, f]
                if kind == FACE_NONE:
                    _store_dry_face(faces, f)
                elif kind == FACE_WALL:
                    right_fluid = solid[f] == 0
                    _ghost_face(faces, cells, normal, f, kind, f if right_fluid else f - 1,
                                right_fluid)
    fastest = _solve_face_record(0, n + 1, faces)
    _face_fluxes(n + 1, faces[FACE_HL], faces[FACE_UL], faces[FV_VL], faces[FACE_HR],
                 faces[FACE_UR], faces[FV_VR], faces[FACE_G], faces[FACE_HS], faces[FACE_US],
                 faces[FACE_AL], faces[FACE_AR], faces[FACE_LEFT_LO], faces[FACE_LEFT_HI],
                 faces[FACE_RIGHT_LO], faces[FACE_RIGHT_HI], faces[FV_KIND], faces[FV_FLUX_H],
                 faces[FV_FLUX_HU], faces[FV_FLUX_HV])
    return fastest


@njit(cache=CACHE_FV, inline="always")
def _store_dry_face(faces, f):
    faces[FACE_HL, f] = 0.0
    faces[FACE_UL, f] = 0.0
    faces[FV_VL, f] = 0.0
    faces[FACE_HR, f] = 0.0
    faces[FACE_UR, f] = 0.0
    faces[FV_VR, f] = 0.0
    faces[FACE_G, f] = 1.0


@njit(cache=CACHE_FV, error_model="numpy")
def _updated_cells(count, dt_over_d, dry_depth, h, un, flux_h_l, flux_h_r, flux_hu_l,
                   flux_hu_r, sfp, sfm, source, depth_out, velocity_out):
    """Step 5's new depth and normal velocity of ``count`` cells (views: the faces left and
    right of the cells; a cell the update leaves below ``dry_depth`` gets velocity 0). Returns
    whether all are finite."""
    finite = True
    for k in range(count):
        hk = h[k]
        depth = hk - dt_over_d * (flux_h_r[k] - flux_h_l[k])
        momentum = hk * un[k] - dt_over_d * (flux_hu_r[k] - flux_hu_l[k]) \
            + dt_over_d * (0.5 * (sfp[k] * sfp[k] - sfm[k] * sfm[k]) + source[k])
        wet = (depth >= dry_depth) & (depth > 0.0)
        depth_out[k] = depth
        velocity_out[k] = momentum / (depth if wet else 1.0) if wet else 0.0
        finite = finite & math.isfinite(depth) & math.isfinite(momentum)
    return finite


@njit(cache=CACHE_FV, error_model="numpy")
def _updated_tangential(count, dt_over_d, dry_depth, h, ut, flux_hv_l, flux_hv_r, depth,
                        velocity_out):
    """Step 5's new tangential velocity of ``count`` cells of new depth ``depth``."""
    for k in range(count):
        wet = (depth[k] >= dry_depth) & (depth[k] > 0.0)
        momentum = h[k] * ut[k] - dt_over_d * (flux_hv_r[k] - flux_hv_l[k])
        velocity_out[k] = momentum / (depth[k] if wet else 1.0) if wet else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def line_update(h, un, ut, solid, dt_over_d, dry_depth, tangential, line_cells, cells, faces,
                out_h, out_un, out_ut, out_first, out_line_stride, out_cell_stride, sums,
                first_line):
    """Step 5 of the scheme on the batch of lines ``line_faces`` left its records for: the new
    state of cell k of the batch's line l into out_h[out_first + l out_line_stride + k
    out_cell_stride] (and out_un, out_ut; flat), which may be the input itself (one line,
    strides 1) or a line or a column of another array. A depth below ``dry_depth`` is set dry.
    Row ``first_line`` + l of ``sums`` (LINE_*) gets line l's clipped depth sum (+ where
    clipping added water), depth sum, wet cells, whether all is finite and h u at x/t = 0
    through its first face if open minus that through its last face if open (m^2/s).
    ``tangential`` False: the tangential velocity is zero (``line_faces``). The new state is
    formed in the cell record's edge rows (no longer needed), four cells at a time, then
    copied out line by line."""
    n = h.shape[0]
    stride = line_cells + 1
    flux_h = faces[FV_FLUX_H]
    new_h = cells[CV_HM]
    new_un = cells[CV_HP]
    new_ut = cells[CV_UM]
    finite = _updated_cells(n, dt_over_d, dry_depth, h, un, flux_h[:n], flux_h[1:n + 1],
                            faces[FV_FLUX_HU, :n], faces[FV_FLUX_HU, 1:n + 1], cells[CV_SFP],
                            cells[CV_SFM], cells[CV_SOURCE], new_h, new_un)
    if tangential:
        _updated_tangential(n, dt_over_d, dry_depth, h, ut, faces[FV_FLUX_HV, :n],
                            faces[FV_FLUX_HV, 1:n + 1], new_h, new_ut)
    for line in range((n + 1) // stride):
        base = line * stride
        m = out_first + line * out_line_stride
        clipped = 0.0
        total = 0.0
        n_wet = 0
        for k in range(base, base + line_cells):
            depth = new_h[k]
            if solid[k] != 0:
                out_h[m] = h[k]
                out_un[m] = 0.0
                out_ut[m] = 0.0
            elif depth >= dry_depth and depth > 0.0:
                out_h[m] = depth
                out_un[m] = new_un[k]
                out_ut[m] = new_ut[k] if tangential else 0.0
                total += depth
                n_wet += 1
            else:
                clipped -= depth
                out_h[m] = 0.0
                out_un[m] = 0.0
                out_ut[m] = 0.0
            m += out_cell_stride
        flux = 0.0
        if faces[FV_KIND, base] == FACE_OPEN:
            flux += flux_h[base]
        if faces[FV_KIND, base + line_cells] == FACE_OPEN:
            flux -= flux_h[base + line_cells]
        row = sums[first_line + line]
        row[LINE_CLIPPED] = clipped
        row[LINE_DEPTH] = total
        row[LINE_WET] = n_wet
        row[LINE_FINITE] = 1.0 if finite else 0.0
        row[LINE_FLUX] = flux


@njit(cache=CACHE_FV, error_model="numpy")
def _forcing_pass(count, depth, velocity, cell_y, floor_z, coefficients, along_out, normal_out):
    """f and G of ``count`` cells of a section (``_column_forcing``). Returns False if G <= 0 in
    one of them."""
    positive = True
    for i in range(count):
        f_along, g_normal = _column_forcing(depth[i], velocity[i], cell_y[i], floor_z,
                                            coefficients)
        along_out[i] = f_along
        normal_out[i] = g_normal
        positive = positive & (g_normal > 0.0)
    return positive


# --------------------------------------------------------------------------------------------
# 1-D: one tank section
# --------------------------------------------------------------------------------------------
@njit(cache=CACHE_FV, error_model="numpy")
def advance_fv1d(depth, velocity, cell_y, cell_width, floor_z, t_start, t_end, cfl, gravity,
                 weights, motion_table, boundary_left, boundary_right, dry_depth, target_volume,
                 volume_correction, manning, laminar_viscosity, second_order, max_steps,
                 diagnostics, source_cells, source_weights, source_offsets, source_rates,
                 source_velocities, source_passed):
    """Advance the tank from t_start to t_end in place with the conservative scheme (module
    note); the arguments are ``advance_glimm1d``'s without the sampling ones (``second_order``
    False gives the first-order scheme, for comparison). ``boundary_left`` BOUNDARY_PERIODIC
    closes the line on itself (both codes must say so). ``diagnostics`` has
    N_DIAGNOSTICS_FV entries. Returns the status."""
    n = depth.shape[0]
    cells = np.zeros((N_FV_CELL_FIELDS, n))
    faces = np.zeros((N_FV_FACE_FIELDS, n + 1))
    sums = np.zeros((1, N_LINE_SUMS))
    tangential = np.zeros(n)
    floor = np.zeros(n)
    solid = np.zeros(n, dtype=np.uint8)
    normal = np.empty(n)
    along = np.empty(n)
    manning2 = manning * manning
    laminar = 3.0 * laminar_viscosity
    status = STATUS_OK
    t = t_start
    row = 0
    steps = 0
    retries = 0
    added_volume = 0.0
    clipped_volume = 0.0
    inflow = 0.0
    opening_volume = 0.0
    has_openings = any_rate(source_rates)
    max_courant = diagnostics[DIAG_MAX_COURANT]
    speed = diagnostics[DIAG_FV_LAST_SPEED] * (1.0 + STEP_SPEED_MARGIN)
    if not speed > 0.0:
        for i in range(n):
            if depth[i] > 0.0:
                speed = max(speed, abs(velocity[i]) + 2.0 * math.sqrt(gravity * depth[i]))
    dt = diagnostics[DIAG_LAST_DT]
    while t < t_end:
        if steps >= max_steps:
            status = STATUS_STEP_LIMIT
            break
        remaining = t_end - t
        dt_cap = remaining if not speed > 0.0 else min(remaining, cfl * cell_width / speed)
        t_mid = t + 0.5 * min(_steps_to(remaining, dt_cap), remaining)
        roll, rate, acc, sway_acc, heave_acc, row = interpolate_motion(motion_table, t_mid, row)
        coefficients = forcing_coefficients(roll, rate, acc, sway_acc, heave_acc, gravity,
                                            weights)
        if not _forcing_pass(n, depth, velocity, cell_y, floor_z, coefficients, along, normal):
            status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
            break
        accepted = False
        fastest = 0.0
        for attempt in range(MAX_STEP_ATTEMPTS):
            dt = _steps_to(remaining, dt_cap)
            fastest = line_faces(depth, velocity, tangential, normal, along, floor, solid,
                                 cell_width, dt, boundary_left, boundary_right, second_order,
                                 False, n, cells, faces)
            if fastest * dt <= cfl * cell_width * (1.0 + 1e-12):
                accepted = True
                break
            retries += 1
            dt_cap = min(dt_cap, cfl * cell_width / (fastest * (1.0 + STEP_SPEED_MARGIN)))
            if attempt >= 3:
                dt_cap *= 0.5
        if not accepted:
            status = STATUS_NONFINITE_STATE
            break
        courant = fastest * dt / cell_width
        if courant > max_courant:
            max_courant = courant
        speed = fastest * (1.0 + STEP_SPEED_MARGIN)
        line_update(depth, velocity, tangential, solid, dt / cell_width, dry_depth, False, n,
                    cells, faces, depth, velocity, tangential, 0, 0, 1, sums, 0)
        inflow += dt * sums[0, LINE_FLUX]
        clipped = sums[0, LINE_CLIPPED]
        total_depth = sums[0, LINE_DEPTH]
        n_wet = int(sums[0, LINE_WET])
        if sums[0, LINE_FINITE] == 0.0:
            status = STATUS_NONFINITE_STATE
            break
        clipped_volume += clipped * cell_width
        if manning2 > 0.0 or laminar > 0.0:
            for i in range(n):
                if depth[i] > 0.0:
                    velocity[i] = _friction(depth[i], velocity[i], normal[i], dt, manning2,
                                            laminar)
        opening_volume, added = sources_and_correction(
            depth, velocity, cell_width, dt, has_openings, source_cells, source_weights,
            source_offsets, source_rates, source_velocities, source_passed, volume_correction,
            target_volume + inflow, opening_volume, total_depth, n_wet)
        added_volume += added
        steps += 1
        t = t_end if dt == remaining else t + dt
    store_diagnostics(diagnostics, steps, added_volume, max_courant, t, dt, status, inflow,
                      clipped_volume, opening_volume)
    diagnostics[DIAG_FV_LAST_SPEED] = speed / (1.0 + STEP_SPEED_MARGIN)
    diagnostics[DIAG_FV_RETRIES] += retries
    return status


# --------------------------------------------------------------------------------------------
# 2-D: the deck plane, dimensionally split
# --------------------------------------------------------------------------------------------
# A sweep runs its lines in batches of about this many cells (separators included): every
# pass of ``line_faces`` runs once per batch, so a short line costs no more per cell than a
# long one (called once per line, a pass's some 170 array arguments cost about 5 us per line),
# and a batch's records (some 60 rows, about 1 MB) stay in one core's cache between the passes.
# 512 to 4096 measured within the timing noise of each other on 32 x 24 to 256 x 256 decks.
# Read by Glimm2D at every call and passed to ``advance_fv2d``: the batches do not change the
# result (every line is computed as alone, the sums are per line), which
# tests/test_conservative.py checks.
BATCH_CELLS = 2048

# Rows of a batch's gathered state: depth, normal and tangential velocity, floor elevation, G
# and f_n.
BATCH_H, BATCH_UN, BATCH_UT, BATCH_FLOOR, BATCH_NORMAL, BATCH_ALONG = range(6)
N_BATCH_ROWS = 6


@njit(cache=CACHE_FV, error_model="numpy")
def _gather_lines(first_line, count, c, along, across, level, h, un, ut, floor, solid, batch,
                  batch_solid, sums):
    """Lines ``first_line`` ... + ``count`` - 1 of a sweep with coefficients ``c`` laid end to
    end into the batch rows (``line_faces``' layout), with their G and f_n; each line's
    LINE_POSITIVE in ``sums``. Returns False if G <= 0 in a fluid cell."""
    n = h.shape[1]
    stride = n + 1
    positive = True
    for line in range(count):
        source = first_line + line
        base = line * stride
        position_t = across[source]
        line_positive = True
        for k in range(n):
            cell = base + k
            hk = h[source, k]
            f_n, g_normal = _sweep_forcing2d(c, along[k], position_t,
                                             level[source, k] + 0.5 * hk, un[source, k],
                                             ut[source, k])
            batch[BATCH_H, cell] = hk
            batch[BATCH_UN, cell] = un[source, k]
            batch[BATCH_UT, cell] = ut[source, k]
            batch[BATCH_FLOOR, cell] = floor[source, k]
            batch[BATCH_NORMAL, cell] = g_normal
            batch[BATCH_ALONG, cell] = f_n
            batch_solid[cell] = solid[source, k]
            line_positive = line_positive & ((solid[source, k] != 0) | (g_normal > 0.0))
        sums[source, LINE_POSITIVE] = 1.0 if line_positive else 0.0
        positive = positive and line_positive
        if line + 1 < count:
            separator = base + n
            batch[BATCH_H, separator] = 0.0
            batch[BATCH_UN, separator] = 0.0
            batch[BATCH_UT, separator] = 0.0
            batch[BATCH_FLOOR, separator] = 0.0
            batch[BATCH_NORMAL, separator] = 1.0
            batch[BATCH_ALONG, separator] = 0.0
            batch_solid[separator] = 1
    return positive


@njit(cache=CACHE_FV, error_model="numpy")
def _sweep_batch(first_line, count, c, along, across, level, h, un, ut, floor, solid, spacing,
                 dt, cfl, lo, hi, second_order, dry_depth, transposed, batch, batch_solid,
                 cells, faces, out_h, out_un, out_ut, sums):
    """Lines ``first_line`` ... + ``count`` - 1 of a sweep, faces and update together (their
    records stay in the cache): the new state into the same lines of the out arrays (same
    layout) or into their columns (``transposed``: the other layout), never into the input, so
    that a step can be redone. A batch with a fastest wave beyond ``cfl`` is not updated (the
    step is redone)."""
    n_lines, n = h.shape
    size = count * (n + 1) - 1
    if not _gather_lines(first_line, count, c, along, across, level, h, un, ut, floor, solid,
                         batch, batch_solid, sums):
        return
    speed = line_faces(batch[BATCH_H, :size], batch[BATCH_UN, :size], batch[BATCH_UT, :size],
                       batch[BATCH_NORMAL, :size], batch[BATCH_ALONG, :size],
                       batch[BATCH_FLOOR, :size], batch_solid[:size], spacing, dt, lo, hi,
                       second_order, True, n, cells, faces)
    # The sweep takes the largest over its lines.
    sums[first_line, LINE_SPEED] = speed
    if speed * dt > cfl * spacing * (1.0 + 1e-12):
        return
    if transposed:
        # Line l of this layout is column l of the other: (n, n_lines).
        out_first, line_stride, cell_stride = first_line, 1, n_lines
    else:
        out_first, line_stride, cell_stride = first_line * n, n, 1
    line_update(batch[BATCH_H, :size], batch[BATCH_UN, :size], batch[BATCH_UT, :size],
                batch_solid[:size], dt / spacing, dry_depth, True, n, cells, faces,
                out_h.reshape(out_h.size), out_un.reshape(out_un.size),
                out_ut.reshape(out_ut.size), out_first, line_stride, cell_stride, sums,
                first_line)


@njit(cache=CACHE_FV, error_model="numpy")
def _sweep_chunk(chunk, c, along, across, level, h, un, ut, floor, solid, spacing, dt, cfl, lo,
                 hi, second_order, dry_depth, transposed, scratch, out_h, out_un, out_ut):
    """The batches of chunk ``chunk`` (one per block of the scratch) of a sweep, in order."""
    batch, batch_solid, cells, faces, sums = scratch
    n_chunks = batch.shape[0]
    n_lines, n = h.shape
    per_batch = (batch.shape[2] + 1) // (n + 1)
    n_batches = (n_lines + per_batch - 1) // per_batch
    for index in range(chunk * n_batches // n_chunks, (chunk + 1) * n_batches // n_chunks):
        first_line = index * per_batch
        _sweep_batch(first_line, min(per_batch, n_lines - first_line), c, along, across, level,
                     h, un, ut, floor, solid, spacing, dt, cfl, lo, hi, second_order,
                     dry_depth, transposed, batch[chunk], batch_solid[chunk], cells[chunk],
                     faces[chunk], out_h, out_un, out_ut, sums)


@njit(cache=CACHE_FV, error_model="numpy", parallel=True)
def _sweep_lines_parallel(c, along, across, level, h, un, ut, floor, solid, spacing, dt, cfl,
                          lo, hi, second_order, dry_depth, transposed, scratch, out_h, out_un,
                          out_ut):
    for chunk in prange(scratch[0].shape[0]):
        _sweep_chunk(chunk, c, along, across, level, h, un, ut, floor, solid, spacing, dt, cfl,
                     lo, hi, second_order, dry_depth, transposed, scratch, out_h, out_un, out_ut)


@njit(cache=CACHE_FV, error_model="numpy")
def _sweep_lines_serial(c, along, across, level, h, un, ut, floor, solid, spacing, dt, cfl,
                        lo, hi, second_order, dry_depth, transposed, scratch, out_h, out_un,
                        out_ut):
    for chunk in range(scratch[0].shape[0]):
        _sweep_chunk(chunk, c, along, across, level, h, un, ut, floor, solid, spacing, dt, cfl,
                     lo, hi, second_order, dry_depth, transposed, scratch, out_h, out_un, out_ut)


@njit(cache=CACHE_FV, error_model="numpy")
def _sweep(parallel, c, along, across, level, h, un, ut, floor, solid, spacing, dt, cfl, lo,
           hi, second_order, dry_depth, transposed, scratch, out_h, out_un, out_ut):
    """One sweep over all lines (``_sweep_batch``). Returns (G > 0 in every fluid cell, fastest
    wave speed, open-end flux, clipped depth, depth sum, wet cells, all finite), the sums taken
    over the lines in line order whatever the threads, so that a run is bit-identical with and
    without ``parallel``."""
    sums = scratch[4]
    sums[:, :] = 0.0
    if parallel:
        _sweep_lines_parallel(c, along, across, level, h, un, ut, floor, solid, spacing, dt,
                              cfl, lo, hi, second_order, dry_depth, transposed, scratch, out_h,
                              out_un, out_ut)
    else:
        _sweep_lines_serial(c, along, across, level, h, un, ut, floor, solid, spacing, dt, cfl,
                            lo, hi, second_order, dry_depth, transposed, scratch, out_h, out_un,
                            out_ut)
    positive = True
    fastest = 0.0
    flux = 0.0
    clipped = 0.0
    total = 0.0
    n_wet = 0
    finite = True
    for line in range(h.shape[0]):
        positive = positive and sums[line, LINE_POSITIVE] != 0.0
        fastest = max(fastest, sums[line, LINE_SPEED])
        flux += sums[line, LINE_FLUX]
        clipped += sums[line, LINE_CLIPPED]
        total += sums[line, LINE_DEPTH]
        n_wet += int(sums[line, LINE_WET])
        finite = finite and sums[line, LINE_FINITE] != 0.0
    return positive, fastest, flux, clipped, total, n_wet, finite


@njit(cache=CACHE_FV)
def _lines_per_batch(n_lines, n, batch_cells=BATCH_CELLS):
    """Lines of n cells in a batch of a sweep of about ``batch_cells`` cells."""
    return max(1, min(n_lines, batch_cells // (n + 1)))


@njit(cache=CACHE_FV)
def _fv_scratch2d(n_chunks, n_lines, n, batch_cells):
    """Per layout: per chunk of batches (one per thread; no more chunks than batches) a batch's
    gathered state, cell and face records; per line its sums. The batches, and so the result,
    do not depend on the number of chunks."""
    per_batch = _lines_per_batch(n_lines, n, batch_cells)
    n_chunks = max(1, min(n_chunks, (n_lines + per_batch - 1) // per_batch))
    size = per_batch * (n + 1) - 1
    return (np.zeros((n_chunks, N_BATCH_ROWS, size)), np.zeros((n_chunks, size), dtype=np.uint8),
            np.zeros((n_chunks, N_FV_CELL_FIELDS, size)),
            np.zeros((n_chunks, N_FV_FACE_FIELDS, size + 1)), np.zeros((n_lines, N_LINE_SUMS)))


@njit(cache=CACHE_FV, error_model="numpy")
def advance_fv2d(depth, velocity_x, velocity_y, floor_elevation, floor_level, solid, cell_x,
                 cell_y, dx, dy, t_start, t_end, cfl, gravity, weights, motion_table,
                 boundaries, dry_depth, target_volume, volume_correction, manning, parallel,
                 n_blocks, second_order, max_steps, diagnostics, source_cells, source_weights,
                 source_offsets, source_rates, source_velocities, source_passed, sequence_index,
                 batch_cells):
    """Advance the deck from t_start to t_end in place with the conservative scheme (module
    note); the arguments are ``advance_glimm2d``'s without the sampling numbers, and
    ``n_blocks``, the number of blocks of lines a sweep runs concurrently with ``parallel`` (the
    thread count; it does not change the result). As there, step n sweeps X then Y for even
    ``sequence_index`` n and Y then X for odd n; ``batch_cells``: the cells of a batch of lines
    (BATCH_CELLS; it does not change the result either). Returns (status, next sequence
    index)."""
    nx, ny = depth.shape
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
    h_y = depth.copy()
    un_y = velocity_y.copy()
    ut_y = velocity_x.copy()
    # The second sweep writes the same layout, out of place (a step can be redone): the spare
    # arrays of each layout, swapped with the state once the step is accepted.
    spare_hx = np.empty((ny, nx))
    spare_unx = np.empty((ny, nx))
    spare_utx = np.empty((ny, nx))
    spare_hy = np.empty((nx, ny))
    spare_uny = np.empty((nx, ny))
    spare_uty = np.empty((nx, ny))
    n_blocks = max(1, n_blocks) if parallel else 1
    scratch_x = _fv_scratch2d(n_blocks, ny, nx, batch_cells)
    scratch_y = _fv_scratch2d(n_blocks, nx, ny, batch_cells)
    coefficients = np.zeros((3, 6))
    sweep_rows = np.zeros((2, N_SWEEP2D_COEFFICIENTS))
    spacing = np.array([dx, dy])
    cell_area = dx * dy
    manning2 = manning * manning
    status = STATUS_OK
    t = t_start
    row = 0
    speed = np.array([diagnostics[DIAG2D_SPEED_X], diagnostics[DIAG2D_SPEED_Y]])
    if not (speed[0] > 0.0 and speed[1] > 0.0):
        fastest = 0.0
        for i in range(nx):
            for j in range(ny):
                if depth[i, j] > 0.0 and solid[i, j] == 0:
                    fastest = max(fastest, math.sqrt(velocity_x[i, j] ** 2
                                                     + velocity_y[i, j] ** 2)
                                  + 2.0 * math.sqrt(gravity * depth[i, j]))
        speed[0] = fastest
        speed[1] = fastest
    dt = diagnostics[DIAG2D_LAST_DT]
    layout = SWEEP2D_Y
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
        dt_cap = remaining
        if speed[0] > 0.0:
            dt_cap = min(dt_cap, cfl * dx / (speed[0] * (1.0 + STEP_SPEED_MARGIN)))
        if speed[1] > 0.0:
            dt_cap = min(dt_cap, cfl * dy / (speed[1] * (1.0 + STEP_SPEED_MARGIN)))
        t_mid = t + 0.5 * _steps_to(remaining, dt_cap)
        roll, rate, acc, pitch, prate, pacc, surge, sway, heave, row = \
            interpolate_deck_motion2d(motion_table, t_mid, row)
        deck_forcing_coefficients2d(roll, rate, acc, pitch, prate, pacc, surge, sway, heave,
                                    gravity, weights, coefficients)
        sweep_coefficients2d(coefficients, sweep_rows)
        first = SWEEP2D_X if sequence_index % 2 == 0 else SWEEP2D_Y
        second = 1 - first
        if layout != first:
            _transpose_into2d(h_y, h_x)
            _transpose_into2d(ut_y, un_x)
            _transpose_into2d(un_y, ut_x)
            layout = first
        if first == SWEEP2D_X:
            h1, un1, ut1, b1, lev1, sol1 = h_x, un_x, ut_x, b_x, level_x, solid_x
            h2, un2, ut2, b2, lev2, sol2 = h_y, un_y, ut_y, floor_elevation, floor_level, solid
            new_h2, new_un2, new_ut2 = spare_hy, spare_uny, spare_uty
            scratch1, scratch2 = scratch_x, scratch_y
            along1, across1, along2, across2 = cell_x, cell_y, cell_y, cell_x
            lo1, hi1 = boundaries[SIDE2D_X_MIN], boundaries[SIDE2D_X_MAX]
            lo2, hi2 = boundaries[SIDE2D_Y_MIN], boundaries[SIDE2D_Y_MAX]
        else:
            h1, un1, ut1, b1, lev1, sol1 = h_y, un_y, ut_y, floor_elevation, floor_level, solid
            h2, un2, ut2, b2, lev2, sol2 = h_x, un_x, ut_x, b_x, level_x, solid_x
            new_h2, new_un2, new_ut2 = spare_hx, spare_unx, spare_utx
            scratch1, scratch2 = scratch_y, scratch_x
            along1, across1, along2, across2 = cell_y, cell_x, cell_x, cell_y
            lo1, hi1 = boundaries[SIDE2D_Y_MIN], boundaries[SIDE2D_Y_MAX]
            lo2, hi2 = boundaries[SIDE2D_X_MIN], boundaries[SIDE2D_X_MAX]
        d1 = spacing[first]
        d2 = spacing[second]
        accepted = False
        bad = False
        fastest1 = 0.0
        fastest2 = 0.0
        flux1 = 0.0
        flux2 = 0.0
        clipped1 = 0.0
        clipped2 = 0.0
        total_depth = 0.0
        n_wet = 0
        finite2 = True
        for attempt in range(MAX_STEP_ATTEMPTS):
            dt = _steps_to(remaining, dt_cap)
            # Layout 2's normal velocity is layout 1's tangential one, and the other way round.
            positive1, fastest1, flux1, clipped1, _, _, finite1 = _sweep(
                parallel, sweep_rows[first], along1, across1, lev1, h1, un1, ut1, b1, sol1, d1,
                dt, cfl, lo1, hi1, second_order, dry_depth, True, scratch1, h2, ut2, un2)
            if not positive1:
                status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
                bad = True
                break
            if fastest1 * dt > cfl * d1 * (1.0 + 1e-12):
                retries += 1
                dt_cap = min(dt_cap, cfl * d1 / (fastest1 * (1.0 + STEP_SPEED_MARGIN)))
                if attempt >= 3:
                    dt_cap *= 0.5
                continue
            if not finite1:
                bad = True
                break
            # The second sweep's forcing from the state after the first (same instant).
            positive2, fastest2, flux2, clipped2, total_depth, n_wet, finite2 = _sweep(
                parallel, sweep_rows[second], along2, across2, lev2, h2, un2, ut2, b2, sol2, d2,
                dt, cfl, lo2, hi2, second_order, dry_depth, False, scratch2, new_h2, new_un2,
                new_ut2)
            if not positive2:
                status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
                bad = True
                break
            if fastest2 * dt <= cfl * d2 * (1.0 + 1e-12):
                accepted = True
                break
            retries += 1
            dt_cap = min(dt_cap, cfl * d2 / (fastest2 * (1.0 + STEP_SPEED_MARGIN)))
            if attempt >= 3:
                dt_cap *= 0.5
        if bad:
            if status == STATUS_OK:
                status = STATUS_NONFINITE_STATE
            break
        if not accepted:
            status = STATUS_NONFINITE_STATE
            break
        # The step's result becomes layout 2's state; its old state the spare.
        if second == SWEEP2D_Y:
            h_y, spare_hy = spare_hy, h_y
            un_y, spare_uny = spare_uny, un_y
            ut_y, spare_uty = spare_uty, ut_y
            h2, un2, ut2 = h_y, un_y, ut_y
        else:
            h_x, spare_hx = spare_hx, h_x
            un_x, spare_unx = spare_unx, un_x
            ut_x, spare_utx = spare_utx, ut_x
            h2, un2, ut2 = h_x, un_x, ut_x
        courant1 = fastest1 * dt / d1
        courant2 = fastest2 * dt / d2
        max_courant = max(max_courant, max(courant1, courant2))
        speed[first] = fastest1
        speed[second] = fastest2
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
    else:
        depth[:, :] = h_y
        velocity_y[:, :] = un_y
        velocity_x[:, :] = ut_y
    store_diagnostics2d(diagnostics, steps, added_volume, max_courant, t, dt, status, inflow,
                        clipped_volume, speed[SWEEP2D_X], speed[SWEEP2D_Y], retries,
                        opening_volume)
    return status, sequence_index
