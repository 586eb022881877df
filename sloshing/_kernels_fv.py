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
   of the differences across the two faces (eta_R - eta_L = s_R - s_L + D). The ground is
   continuous at interior faces: the cell's edge ground lies D/2 above its own at its right face
   and D/2 below at its left one, so that
       s_+ = s + sigma/2 - D_right/2,   s_- = s - sigma/2 + D_left/2.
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
   second-order cells the edge grounds coincide and nothing is lifted; against a first-order
   (shoreline) cell the upper ground keeps a dry cell from lending water. A wall or a solid cell
   poses the mirrored edge state, an open end the copied one.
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
into the other layout, so its input stays intact and a step can be redone.
"""
import hashlib
import math
from pathlib import Path

import numpy as np
from numba import njit, prange

from ._kernels import (BOUNDARY_OPEN, BOUNDARY_WALL, DIAG_BOUNDARY_INFLOW, DIAG_CLIPPED_VOLUME,
                       DIAG_LAST_DT, DIAG_MAX_COURANT, DIAG_OPENING_VOLUME, DIAG_STATUS,
                       DIAG_STEPS, DIAG_TIME, DIAG_VOLUME_ADDED, FACE_AL, FACE_AR, FACE_G,
                       FACE_HL, FACE_HR, FACE_HS, FACE_LEFT_HI, FACE_LEFT_LO, FACE_RIGHT_HI,
                       FACE_RIGHT_LO, FACE_SPEED, FACE_UL, FACE_UR, FACE_US, N_DIAGNOSTICS,
                       N_FACE_FIELDS, STATUS_NONFINITE_STATE, STATUS_NONPOSITIVE_NORMAL_GRAVITY,
                       STATUS_OK, STATUS_STEP_LIMIT, _column_forcing, _friction, _sample_record,
                       _solve_face_record, _steps_to, apply_sources, correct_volume,
                       forcing_coefficients, interpolate_motion)
from ._kernels2d import (DIAG2D_BOUNDARY_INFLOW, DIAG2D_CLIPPED_VOLUME, DIAG2D_LAST_DT,
                         DIAG2D_MAX_COURANT, DIAG2D_OPENING_VOLUME, DIAG2D_RETRIES,
                         DIAG2D_SPEED_X, DIAG2D_SPEED_Y, DIAG2D_STATUS, DIAG2D_STEPS,
                         DIAG2D_TIME, DIAG2D_VOLUME_ADDED, N_SWEEP2D_COEFFICIENTS, SIDE2D_X_MAX,
                         SIDE2D_X_MIN, SIDE2D_Y_MAX, SIDE2D_Y_MIN, SWEEP2D_X, SWEEP2D_Y,
                         _apply_sources2d, _friction_line2d, _sweep_forcing2d,
                         _transpose_into2d, _zero_dry_velocity2d, deck_forcing_coefficients2d,
                         interpolate_deck_motion2d, sweep_coefficients2d)

# See "Cache" above; tests/test_conservative.py prints the new value when a dependency changed.
DEPENDENCY_DIGEST = "b8cb60eda14c6abc"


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
# of each side, the ground jump D, the face kind, and the three fluxes.
FV_VL = N_FACE_FIELDS
FV_VR = N_FACE_FIELDS + 1
FV_JUMP = N_FACE_FIELDS + 2
FV_KIND = N_FACE_FIELDS + 3
FV_FLUX_H = N_FACE_FIELDS + 4
FV_FLUX_HU = N_FACE_FIELDS + 5
FV_FLUX_HV = N_FACE_FIELDS + 6
N_FV_FACE_FIELDS = N_FACE_FIELDS + 7

# Rows of a line's cell record: sqrt(G), q, s; the two edges' (h, u, v, s, ground offset); the
# face depths s^f of the hydrostatic reconstruction at the left and right faces; the centred
# source -(s_+ + s_-)/2 (eta_+ - eta_-).
(CV_ROOT, CV_Q, CV_S, CV_HM, CV_UM, CV_VM, CV_SM, CV_BM, CV_HP, CV_UP, CV_VP, CV_SP, CV_BP,
 CV_SFM, CV_SFP, CV_SOURCE) = range(16)
N_FV_CELL_FIELDS = 16


@njit(cache=CACHE_FV, inline="always")
def _mc(a, b):
    """Monotonised-central limited slope of the two one-sided differences a and b."""
    if a * b <= 0.0:
        return 0.0
    m = min(2.0 * abs(a), 2.0 * abs(b), 0.5 * abs(a + b))
    return m if a > 0.0 else -m


@njit(cache=CACHE_FV, inline="always")
def _neighbour_difference(kind, own_s, own_u, own_v, other_s, other_u, other_v, jump,
                          other_wet, right):
    """(d eta, d u, d v, usable) across one face of a cell, taken outward-minus-inward as
    (right - left): ``right`` says whether the face is the cell's right one. A wall mirrors the
    cell (u changes sign), an open end copies it, and a dry neighbour makes the cell first
    order (usable False)."""
    if kind == FACE_INTERIOR:
        if not other_wet:
            return 0.0, 0.0, 0.0, False
        if right:
            return other_s - own_s + jump, other_u - own_u, other_v - own_v, True
        return own_s - other_s + jump, own_u - other_u, own_v - other_v, True
    if kind == FACE_WALL:
        return 0.0, (-2.0 * own_u if right else 2.0 * own_u), 0.0, True
    return 0.0, 0.0, 0.0, True


@njit(cache=CACHE_FV, error_model="numpy")
def line_faces(h, un, ut, normal, along, floor, solid, spacing, dt, boundary_lo, boundary_hi,
               second_order, cells, faces):
    """Steps 1-4 of the scheme (module note) on one line of n cells: the cell record
    (``cells``, N_FV_CELL_FIELDS x n) and the face record with its fluxes (``faces``,
    N_FV_FACE_FIELDS x (n + 1); face f lies before cell f). ``normal`` and ``along`` are G and f
    of each cell (G > 0 in every fluid cell, which the caller checks), ``floor`` the floor
    elevation b, ``solid`` nonzero where a cell holds no water. Returns (fastest exact wave
    speed, h u at x/t = 0 through the first face if open minus that through the last face if
    open, m^2/s)."""
    n = h.shape[0]
    periodic = boundary_lo == BOUNDARY_PERIODIC
    root = cells[CV_ROOT]
    q = cells[CV_Q]
    s = cells[CV_S]
    for k in range(n):
        fluid = solid[k] == 0
        r = math.sqrt(normal[k]) if fluid else 1.0
        root[k] = r
        q[k] = along[k] / r if fluid else 0.0
        s[k] = h[k] * r if fluid else 0.0
    kind_row = faces[FV_KIND]
    jump_row = faces[FV_JUMP]
    for f in range(n + 1):
        left = f - 1
        right = f
        if periodic:
            left = (f - 1) % n
            right = f % n
        left_fluid = left >= 0 and solid[left] == 0
        right_fluid = right < n and solid[right] == 0
        if f == 0 and not periodic:
            kind = FACE_NONE if not right_fluid else (
                FACE_OPEN if boundary_lo == BOUNDARY_OPEN else FACE_WALL)
        elif f == n and not periodic:
            kind = FACE_NONE if not left_fluid else (
                FACE_OPEN if boundary_hi == BOUNDARY_OPEN else FACE_WALL)
        elif left_fluid and right_fluid:
            kind = FACE_INTERIOR
        elif left_fluid or right_fluid:
            kind = FACE_WALL
        else:
            kind = FACE_NONE
        kind_row[f] = kind
        jump = 0.0
        if kind == FACE_INTERIOR:
            jump = -0.5 * spacing * (q[left] + q[right]) \
                + 0.5 * (root[left] + root[right]) * (floor[right] - floor[left])
        jump_row[f] = jump
    half = 0.5 * dt / spacing
    for k in range(n):
        hk = h[k]
        uk = un[k]
        vk = ut[k]
        sk = s[k]
        order2 = second_order and solid[k] == 0 and hk > 0.0
        sigma = 0.0
        off_m = 0.0
        off_p = 0.0
        hm = hk
        hp = hk
        um = uk
        up = uk
        vm = vk
        vp = vk
        sm = sk
        sp = sk
        if order2:
            fl = k
            fr = k + 1
            jl = (k - 1) % n if periodic else k - 1
            jr = (k + 1) % n if periodic else k + 1
            kl = kind_row[fl]
            kr = kind_row[fr]
            wet_l = jl >= 0 and jl < n and h[jl] > 0.0
            wet_r = jr >= 0 and jr < n and h[jr] > 0.0
            other_l_s = s[jl] if wet_l else 0.0
            other_l_u = un[jl] if wet_l else 0.0
            other_l_v = ut[jl] if wet_l else 0.0
            other_r_s = s[jr] if wet_r else 0.0
            other_r_u = un[jr] if wet_r else 0.0
            other_r_v = ut[jr] if wet_r else 0.0
            de_l, du_l, dv_l, ok_l = _neighbour_difference(
                kl, sk, uk, vk, other_l_s, other_l_u, other_l_v, jump_row[fl], wet_l, False)
            de_r, du_r, dv_r, ok_r = _neighbour_difference(
                kr, sk, uk, vk, other_r_s, other_r_u, other_r_v, jump_row[fr], wet_r, True)
            order2 = ok_l and ok_r
            if order2:
                sigma = _mc(de_l, de_r)
                sigma_u = _mc(du_l, du_r)
                sigma_v = _mc(dv_l, dv_r)
                off_m = -0.5 * jump_row[fl] if kl == FACE_INTERIOR else 0.0
                off_p = 0.5 * jump_row[fr] if kr == FACE_INTERIOR else 0.0
                sm2 = sk - 0.5 * sigma - off_m
                sp2 = sk + 0.5 * sigma - off_p
                rk = root[k]
                if sm2 > 0.0 and sp2 > 0.0:
                    hm2 = sm2 / rk
                    hp2 = sp2 / rk
                    um2 = uk - 0.5 * sigma_u
                    up2 = uk + 0.5 * sigma_u
                    qm = hm2 * um2
                    qp = hp2 * up2
                    dh = -half * (qp - qm)
                    dmom = -half * ((qp * up2 - qm * um2) + 0.5 * (sp2 + sm2) * sigma)
                    hm3 = hm2 + dh
                    hp3 = hp2 + dh
                    if hm3 > 0.0 and hp3 > 0.0:
                        dv = -half * uk * sigma_v
                        hm = hm3
                        hp = hp3
                        um = (qm + dmom) / hm3
                        up = (qp + dmom) / hp3
                        vm = vk - 0.5 * sigma_v + dv
                        vp = vk + 0.5 * sigma_v + dv
                        sm = hm3 * rk
                        sp = hp3 * rk
                    else:
                        order2 = False
                else:
                    order2 = False
        if not order2:
            sigma = 0.0
            off_m = 0.0
            off_p = 0.0
            hm = hk
            hp = hk
            um = uk
            up = uk
            vm = vk
            vp = vk
            sm = sk
            sp = sk
        cells[CV_HM, k] = hm
        cells[CV_UM, k] = um
        cells[CV_VM, k] = vm
        cells[CV_SM, k] = sm
        cells[CV_BM, k] = off_m
        cells[CV_HP, k] = hp
        cells[CV_UP, k] = up
        cells[CV_VP, k] = vp
        cells[CV_SP, k] = sp
        cells[CV_BP, k] = off_p
        cells[CV_SOURCE, k] = -0.5 * (sp + sm) * sigma
        # Overwritten below for fluid cells; a solid cell keeps zeros.
        cells[CV_SFM, k] = sm
        cells[CV_SFP, k] = sp
    for f in range(n + 1):
        kind = kind_row[f]
        left = (f - 1) % n if periodic else f - 1
        right = f % n if periodic else f
        if kind == FACE_INTERIOR:
            jump = jump_row[f]
            ground_l = cells[CV_BP, left]
            ground_r = jump + cells[CV_BM, right]
            ground_f = max(ground_l, ground_r)
            sl = cells[CV_SP, left] - (ground_f - ground_l)
            sr = cells[CV_SM, right] - (ground_f - ground_r)
            sl = sl if sl > 0.0 else 0.0
            sr = sr if sr > 0.0 else 0.0
            cells[CV_SFP, left] = sl
            cells[CV_SFM, right] = sr
            root_l = root[left]
            root_r = root[right]
            if root_l == root_r:
                # One gravity: a side not lifted keeps its edge depth exactly.
                g_face = root_l * root_l
                hl = cells[CV_HP, left] if ground_f == ground_l else sl / root_l
                hr = cells[CV_HM, right] if ground_f == ground_r else sr / root_l
            else:
                root_f = 0.5 * (root_l + root_r)
                g_face = root_f * root_f
                hl = sl / root_f
                hr = sr / root_f
            wl = hl > 0.0
            wr = hr > 0.0
            faces[FACE_HL, f] = hl
            faces[FACE_UL, f] = cells[CV_UP, left] if wl else 0.0
            faces[FV_VL, f] = cells[CV_VP, left] if wl else 0.0
            faces[FACE_HR, f] = hr
            faces[FACE_UR, f] = cells[CV_UM, right] if wr else 0.0
            faces[FV_VR, f] = cells[CV_VM, right] if wr else 0.0
            faces[FACE_G, f] = g_face
        elif kind == FACE_WALL or kind == FACE_OPEN:
            sign = -1.0 if kind == FACE_WALL else 1.0
            if right >= 0 and right < n and solid[right] == 0:
                hk = cells[CV_HM, right]
                uk = cells[CV_UM, right] if hk > 0.0 else 0.0
                vk = cells[CV_VM, right] if hk > 0.0 else 0.0
                faces[FACE_HL, f] = hk
                faces[FACE_UL, f] = sign * uk
                faces[FV_VL, f] = vk
                faces[FACE_HR, f] = hk
                faces[FACE_UR, f] = uk
                faces[FV_VR, f] = vk
                faces[FACE_G, f] = normal[right]
            else:
                hk = cells[CV_HP, left]
                uk = cells[CV_UP, left] if hk > 0.0 else 0.0
                vk = cells[CV_VP, left] if hk > 0.0 else 0.0
                faces[FACE_HL, f] = hk
                faces[FACE_UL, f] = uk
                faces[FV_VL, f] = vk
                faces[FACE_HR, f] = hk
                faces[FACE_UR, f] = sign * uk
                faces[FV_VR, f] = vk
                faces[FACE_G, f] = normal[left]
        else:
            faces[FACE_HL, f] = 0.0
            faces[FACE_UL, f] = 0.0
            faces[FV_VL, f] = 0.0
            faces[FACE_HR, f] = 0.0
            faces[FACE_UR, f] = 0.0
            faces[FV_VR, f] = 0.0
            faces[FACE_G, f] = 1.0
    fastest = _solve_face_record(0, n + 1, faces)
    for f in range(n + 1):
        kind = kind_row[f]
        g_face = faces[FACE_G, f]
        h0, u0, v0 = _sample_record(faces[FACE_HL, f], faces[FACE_UL, f], faces[FV_VL, f],
                                    faces[FACE_HR, f], faces[FACE_UR, f], faces[FV_VR, f],
                                    g_face, faces[FACE_HS, f], faces[FACE_US, f],
                                    faces[FACE_AL, f], faces[FACE_AR, f],
                                    faces[FACE_LEFT_LO, f], faces[FACE_LEFT_HI, f],
                                    faces[FACE_RIGHT_LO, f], faces[FACE_RIGHT_HI, f], 0.0)
        if kind == FACE_WALL:
            # No water and no tangential momentum through a wall (u = 0 there exactly).
            faces[FV_FLUX_H, f] = 0.0
            faces[FV_FLUX_HU, f] = 0.5 * g_face * h0 * h0
            faces[FV_FLUX_HV, f] = 0.0
        elif kind == FACE_NONE:
            faces[FV_FLUX_H, f] = 0.0
            faces[FV_FLUX_HU, f] = 0.0
            faces[FV_FLUX_HV, f] = 0.0
        else:
            mass = h0 * u0
            faces[FV_FLUX_H, f] = mass
            faces[FV_FLUX_HU, f] = mass * u0 + 0.5 * g_face * h0 * h0
            faces[FV_FLUX_HV, f] = mass * v0
    flux = 0.0
    if kind_row[0] == FACE_OPEN:
        flux += faces[FV_FLUX_H, 0]
    if kind_row[n] == FACE_OPEN:
        flux -= faces[FV_FLUX_H, n]
    return fastest, flux


@njit(cache=CACHE_FV, error_model="numpy")
def line_update(h, un, ut, solid, dt_over_d, dry_depth, cells, faces, out_h, out_un, out_ut,
                out_stride):
    """Step 5 of the scheme on one line from the records ``line_faces`` left: the new state of
    every fluid cell into out_h[k * out_stride] (and out_un, out_ut), which may be the input
    itself (stride 1) or a column of the other layout. A depth below ``dry_depth`` is set dry.
    Returns (clipped depth sum: + where water was added by clipping, depth sum, wet cells,
    all finite)."""
    n = h.shape[0]
    clipped = 0.0
    total = 0.0
    n_wet = 0
    finite = True
    flux_h = faces[FV_FLUX_H]
    flux_hu = faces[FV_FLUX_HU]
    flux_hv = faces[FV_FLUX_HV]
    for k in range(n):
        m = k * out_stride
        if solid[k] != 0:
            out_h[m] = h[k]
            out_un[m] = 0.0
            out_ut[m] = 0.0
            continue
        hk = h[k]
        depth = hk - dt_over_d * (flux_h[k + 1] - flux_h[k])
        sfp = cells[CV_SFP, k]
        sfm = cells[CV_SFM, k]
        momentum = hk * un[k] - dt_over_d * (flux_hu[k + 1] - flux_hu[k]) \
            + dt_over_d * (0.5 * (sfp * sfp - sfm * sfm) + cells[CV_SOURCE, k])
        tangential = hk * ut[k] - dt_over_d * (flux_hv[k + 1] - flux_hv[k])
        if depth >= dry_depth and depth > 0.0:
            out_h[m] = depth
            out_un[m] = momentum / depth
            out_ut[m] = tangential / depth
            total += depth
            n_wet += 1
        else:
            clipped -= depth
            out_h[m] = 0.0
            out_un[m] = 0.0
            out_ut[m] = 0.0
        finite = finite and math.isfinite(depth) and math.isfinite(momentum)
    return clipped, total, n_wet, finite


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
    has_openings = False
    for group in range(source_rates.shape[0]):
        if source_rates[group] != 0.0:
            has_openings = True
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
        positive = True
        for i in range(n):
            f_along, g_normal = _column_forcing(depth[i], velocity[i], cell_y[i], floor_z,
                                                coefficients)
            along[i] = f_along
            normal[i] = g_normal
            positive = positive and g_normal > 0.0
        if not positive:
            status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
            break
        accepted = False
        fastest = 0.0
        flux = 0.0
        for attempt in range(MAX_STEP_ATTEMPTS):
            dt = _steps_to(remaining, dt_cap)
            fastest, flux = line_faces(depth, velocity, tangential, normal, along, floor, solid,
                                       cell_width, dt, boundary_left, boundary_right,
                                       second_order, cells, faces)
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
        inflow += dt * flux
        clipped, total_depth, n_wet, finite = line_update(
            depth, velocity, tangential, solid, dt / cell_width, dry_depth, cells, faces, depth,
            velocity, tangential, 1)
        if not finite:
            status = STATUS_NONFINITE_STATE
            break
        clipped_volume += clipped * cell_width
        if manning2 > 0.0 or laminar > 0.0:
            for i in range(n):
                if depth[i] > 0.0:
                    velocity[i] = _friction(depth[i], velocity[i], normal[i], dt, manning2,
                                            laminar)
        if has_openings:
            opening_volume += apply_sources(depth, velocity, source_cells, source_weights,
                                            source_offsets, source_rates, source_velocities, dt,
                                            cell_width, source_passed)
            total_depth = -1.0
            n_wet = -1
        if volume_correction:
            added_volume += correct_volume(depth, velocity, cell_width,
                                           target_volume + inflow + opening_volume,
                                           total_depth, n_wet)
        steps += 1
        t = t_end if dt == remaining else t + dt
    diagnostics[DIAG_STEPS] += steps
    diagnostics[DIAG_VOLUME_ADDED] += added_volume
    diagnostics[DIAG_MAX_COURANT] = max_courant
    diagnostics[DIAG_TIME] = t
    diagnostics[DIAG_LAST_DT] = dt
    diagnostics[DIAG_STATUS] = status
    diagnostics[DIAG_BOUNDARY_INFLOW] += inflow
    diagnostics[DIAG_CLIPPED_VOLUME] += clipped_volume
    diagnostics[DIAG_OPENING_VOLUME] += opening_volume
    diagnostics[DIAG_FV_LAST_SPEED] = speed / (1.0 + STEP_SPEED_MARGIN)
    diagnostics[DIAG_FV_RETRIES] += retries
    return status


# --------------------------------------------------------------------------------------------
# 2-D: the deck plane, dimensionally split
# --------------------------------------------------------------------------------------------
@njit(cache=CACHE_FV, error_model="numpy")
def _sweep_forcing_lines(c, along, across, level, depth, un, ut, solid, normal_out, along_out):
    """G and f_n of every cell of a layout (lines, n) for a sweep with coefficients ``c``;
    returns False if G <= 0 in a fluid cell."""
    positive = True
    for line in range(depth.shape[0]):
        position_t = across[line]
        for k in range(depth.shape[1]):
            f_n, g_normal = _sweep_forcing2d(c, along[k], position_t,
                                             level[line, k] + 0.5 * depth[line, k],
                                             un[line, k], ut[line, k])
            normal_out[line, k] = g_normal
            along_out[line, k] = f_n
            if solid[line, k] == 0 and not g_normal > 0.0:
                positive = False
    return positive


@njit(cache=CACHE_FV, error_model="numpy", parallel=True)
def _sweep_faces_parallel(depth, un, ut, normal, along, floor, solid, spacing, dt, lo, hi,
                          second_order, cells, faces, line_speed, line_flux):
    for line in prange(depth.shape[0]):
        line_speed[line], line_flux[line] = line_faces(
            depth[line], un[line], ut[line], normal[line], along[line], floor[line],
            solid[line], spacing, dt, lo, hi, second_order, cells[line], faces[line])


@njit(cache=CACHE_FV, error_model="numpy")
def _sweep_faces_serial(depth, un, ut, normal, along, floor, solid, spacing, dt, lo, hi,
                        second_order, cells, faces, line_speed, line_flux):
    for line in range(depth.shape[0]):
        line_speed[line], line_flux[line] = line_faces(
            depth[line], un[line], ut[line], normal[line], along[line], floor[line],
            solid[line], spacing, dt, lo, hi, second_order, cells[line], faces[line])


@njit(cache=CACHE_FV, error_model="numpy")
def _sweep_faces(parallel, depth, un, ut, normal, along, floor, solid, spacing, dt, lo, hi,
                 second_order, scratch):
    """All lines' faces of one sweep; returns (fastest speed, sum over the lines in line order
    of the open-end flux, m^2/s)."""
    cells, faces, line_speed, line_flux, _ = scratch
    if parallel:
        _sweep_faces_parallel(depth, un, ut, normal, along, floor, solid, spacing, dt, lo, hi,
                              second_order, cells, faces, line_speed, line_flux)
    else:
        _sweep_faces_serial(depth, un, ut, normal, along, floor, solid, spacing, dt, lo, hi,
                            second_order, cells, faces, line_speed, line_flux)
    fastest = 0.0
    flux = 0.0
    for line in range(depth.shape[0]):
        fastest = max(fastest, line_speed[line])
        flux += line_flux[line]
    return fastest, flux


@njit(cache=CACHE_FV, error_model="numpy", parallel=True)
def _sweep_update_parallel(transposed, depth, un, ut, solid, dt_over_d, dry_depth, cells, faces,
                           out_h, out_un, out_ut, sums):
    n_lines, n = depth.shape
    for line in prange(n_lines):
        if transposed:
            # Line ``line`` of this layout is column ``line`` of the other: (n, n_lines).
            c, t, w, ok = line_update(depth[line], un[line], ut[line], solid[line], dt_over_d,
                                      dry_depth, cells[line], faces[line],
                                      out_h.reshape(out_h.size)[line:],
                                      out_un.reshape(out_un.size)[line:],
                                      out_ut.reshape(out_ut.size)[line:], n_lines)
        else:
            c, t, w, ok = line_update(depth[line], un[line], ut[line], solid[line], dt_over_d,
                                      dry_depth, cells[line], faces[line], out_h[line],
                                      out_un[line], out_ut[line], 1)
        sums[line, 0] = c
        sums[line, 1] = t
        sums[line, 2] = w
        sums[line, 3] = 1.0 if ok else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _sweep_update_serial(transposed, depth, un, ut, solid, dt_over_d, dry_depth, cells, faces,
                         out_h, out_un, out_ut, sums):
    n_lines, n = depth.shape
    for line in range(n_lines):
        if transposed:
            c, t, w, ok = line_update(depth[line], un[line], ut[line], solid[line], dt_over_d,
                                      dry_depth, cells[line], faces[line],
                                      out_h.reshape(out_h.size)[line:],
                                      out_un.reshape(out_un.size)[line:],
                                      out_ut.reshape(out_ut.size)[line:], n_lines)
        else:
            c, t, w, ok = line_update(depth[line], un[line], ut[line], solid[line], dt_over_d,
                                      dry_depth, cells[line], faces[line], out_h[line],
                                      out_un[line], out_ut[line], 1)
        sums[line, 0] = c
        sums[line, 1] = t
        sums[line, 2] = w
        sums[line, 3] = 1.0 if ok else 0.0


@njit(cache=CACHE_FV, error_model="numpy")
def _sweep_update(parallel, transposed, depth, un, ut, solid, dt_over_d, dry_depth, scratch,
                  out_h, out_un, out_ut):
    """All lines' cells of one sweep, in place or transposed into the other layout; returns
    (clipped depth, depth sum, wet cells, all finite), summed over the lines in line order."""
    cells, faces, _, _, sums = scratch
    if parallel:
        _sweep_update_parallel(transposed, depth, un, ut, solid, dt_over_d, dry_depth, cells,
                               faces, out_h, out_un, out_ut, sums)
    else:
        _sweep_update_serial(transposed, depth, un, ut, solid, dt_over_d, dry_depth, cells,
                             faces, out_h, out_un, out_ut, sums)
    clipped = 0.0
    total = 0.0
    n_wet = 0
    finite = True
    for line in range(depth.shape[0]):
        clipped += sums[line, 0]
        total += sums[line, 1]
        n_wet += int(sums[line, 2])
        finite = finite and sums[line, 3] != 0.0
    return clipped, total, n_wet, finite


@njit(cache=CACHE_FV)
def _fv_scratch2d(n_lines, n):
    """Per layout: cell records, face records, per-line speed and flux, per-line sums."""
    return (np.zeros((n_lines, N_FV_CELL_FIELDS, n)),
            np.zeros((n_lines, N_FV_FACE_FIELDS, n + 1)), np.zeros(n_lines), np.zeros(n_lines),
            np.zeros((n_lines, 4)))


@njit(cache=CACHE_FV, error_model="numpy")
def advance_fv2d(depth, velocity_x, velocity_y, floor_elevation, floor_level, solid, cell_x,
                 cell_y, dx, dy, t_start, t_end, cfl, gravity, weights, motion_table,
                 boundaries, dry_depth, target_volume, volume_correction, manning, parallel,
                 second_order, max_steps, diagnostics, source_cells, source_weights,
                 source_offsets, source_rates, source_velocities, source_passed, sequence_index):
    """Advance the deck from t_start to t_end in place with the conservative scheme (module
    note); the arguments are ``advance_glimm2d``'s without the sampling numbers. As there, step n
    sweeps X then Y for even ``sequence_index`` n and Y then X for odd n; returns (status, next
    sequence index)."""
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
    h_y = depth
    un_y = velocity_y
    ut_y = velocity_x
    normal_x = np.empty((ny, nx))
    along_x = np.empty((ny, nx))
    normal_y = np.empty((nx, ny))
    along_y = np.empty((nx, ny))
    scratch_x = _fv_scratch2d(ny, nx)
    scratch_y = _fv_scratch2d(nx, ny)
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
    has_sources = False
    for group in range(source_rates.shape[0]):
        if source_rates[group] != 0.0:
            has_sources = True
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
            h1, un1, ut1, b1, lev1, sol1, nor1, alo1 = (h_x, un_x, ut_x, b_x, level_x, solid_x,
                                                        normal_x, along_x)
            h2, un2, ut2, b2, lev2, sol2, nor2, alo2 = (h_y, un_y, ut_y, floor_elevation,
                                                        floor_level, solid, normal_y, along_y)
            scratch1, scratch2 = scratch_x, scratch_y
            along1, across1, along2, across2 = cell_x, cell_y, cell_y, cell_x
            lo1, hi1 = boundaries[SIDE2D_X_MIN], boundaries[SIDE2D_X_MAX]
            lo2, hi2 = boundaries[SIDE2D_Y_MIN], boundaries[SIDE2D_Y_MAX]
        else:
            h1, un1, ut1, b1, lev1, sol1, nor1, alo1 = (h_y, un_y, ut_y, floor_elevation,
                                                        floor_level, solid, normal_y, along_y)
            h2, un2, ut2, b2, lev2, sol2, nor2, alo2 = (h_x, un_x, ut_x, b_x, level_x, solid_x,
                                                        normal_x, along_x)
            scratch1, scratch2 = scratch_y, scratch_x
            along1, across1, along2, across2 = cell_y, cell_x, cell_x, cell_y
            lo1, hi1 = boundaries[SIDE2D_Y_MIN], boundaries[SIDE2D_Y_MAX]
            lo2, hi2 = boundaries[SIDE2D_X_MIN], boundaries[SIDE2D_X_MAX]
        d1 = spacing[first]
        d2 = spacing[second]
        if not _sweep_forcing_lines(sweep_rows[first], along1, across1, lev1, h1, un1, ut1,
                                    sol1, nor1, alo1):
            status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
            break
        accepted = False
        bad = False
        fastest1 = 0.0
        fastest2 = 0.0
        flux1 = 0.0
        flux2 = 0.0
        clipped1 = 0.0
        for attempt in range(MAX_STEP_ATTEMPTS):
            dt = _steps_to(remaining, dt_cap)
            fastest1, flux1 = _sweep_faces(parallel, h1, un1, ut1, nor1, alo1, b1, sol1, d1, dt,
                                           lo1, hi1, second_order, scratch1)
            if fastest1 * dt > cfl * d1 * (1.0 + 1e-12):
                retries += 1
                dt_cap = min(dt_cap, cfl * d1 / (fastest1 * (1.0 + STEP_SPEED_MARGIN)))
                if attempt >= 3:
                    dt_cap *= 0.5
                continue
            # Layout 2's normal velocity is layout 1's tangential one, and the other way round.
            clipped1, _, _, finite1 = _sweep_update(parallel, True, h1, un1, ut1, sol1, dt / d1,
                                                    dry_depth, scratch1, h2, ut2, un2)
            if not finite1:
                bad = True
                break
            # The second sweep's forcing from the state after the first (same instant).
            if not _sweep_forcing_lines(sweep_rows[second], along2, across2, lev2, h2, un2, ut2,
                                        sol2, nor2, alo2):
                status = STATUS_NONPOSITIVE_NORMAL_GRAVITY
                bad = True
                break
            fastest2, flux2 = _sweep_faces(parallel, h2, un2, ut2, nor2, alo2, b2, sol2, d2, dt,
                                           lo2, hi2, second_order, scratch2)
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
        courant1 = fastest1 * dt / d1
        courant2 = fastest2 * dt / d2
        max_courant = max(max_courant, max(courant1, courant2))
        speed[first] = fastest1
        speed[second] = fastest2
        inflow += dt * (flux1 * d2 + flux2 * d1)
        clipped2, total_depth, n_wet, finite2 = _sweep_update(
            parallel, False, h2, un2, ut2, sol2, dt / d2, dry_depth, scratch2, h2, un2, ut2)
        layout = second
        if not finite2:
            status = STATUS_NONFINITE_STATE
            break
        clipped_volume += (clipped1 + clipped2) * cell_area
        if manning2 > 0.0:
            for line in range(h2.shape[0]):
                _friction_line2d(line, dt, manning2, h2, un2, ut2, lev2, sol2, along2, across2,
                                 sweep_rows[second])
        if has_sources:
            opening_volume += _apply_sources2d(h2, un2, ut2, second == SWEEP2D_Y, source_cells,
                                               source_weights, source_offsets, source_rates,
                                               source_velocities, dt, cell_area, source_passed)
            total_depth = -1.0
            n_wet = -1
        if volume_correction:
            added = correct_volume(h2.reshape(h2.size), un2.reshape(un2.size), cell_area,
                                   target_volume + inflow + opening_volume, total_depth, n_wet)
            added_volume += added
            if added < 0.0:
                _zero_dry_velocity2d(h2, ut2)
        sequence_index += 1
        steps += 1
        t = t_end if dt == remaining else t + dt
    if layout == SWEEP2D_X:
        _transpose_into2d(h_x, depth)
        _transpose_into2d(un_x, velocity_x)
        _transpose_into2d(ut_x, velocity_y)
    diagnostics[DIAG2D_STEPS] += steps
    diagnostics[DIAG2D_VOLUME_ADDED] += added_volume
    diagnostics[DIAG2D_MAX_COURANT] = max_courant
    diagnostics[DIAG2D_TIME] = t
    diagnostics[DIAG2D_LAST_DT] = dt
    diagnostics[DIAG2D_STATUS] = status
    diagnostics[DIAG2D_BOUNDARY_INFLOW] += inflow
    diagnostics[DIAG2D_CLIPPED_VOLUME] += clipped_volume
    diagnostics[DIAG2D_SPEED_X] = speed[SWEEP2D_X]
    diagnostics[DIAG2D_SPEED_Y] = speed[SWEEP2D_Y]
    diagnostics[DIAG2D_RETRIES] += retries
    diagnostics[DIAG2D_OPENING_VOLUME] += opening_volume
    return status, sequence_index
