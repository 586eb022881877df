"""Roll moment of the Glimm solver against an independent second-order finite-volume solver.

Reference: a finite-volume solver written here, sharing no code with ``sloshing`` except the
load evaluation (``Glimm1D.loads``, applied to its state so that both solvers are judged with the
same load definition and the comparison tests the dynamics only). Same equations as the solver,
ship-fixed frame, 1-D across the tank:
    h_t + (h v)_y = 0,   (h v)_t + (h v^2 + G h^2 / 2)_y = h f_y,
    G   =  g cos(phi) + phi_dd y - phi_d^2 z_m,   f_y = -g sin(phi) + phi_dd z_m + phi_d^2 y,
with z_m = z_f + h/2 the column mid-depth. Scheme: MUSCL reconstruction (MC limiter; minmod as a
check) of the surface-type variable eta = s + B, of s = h sqrt(G) and of v, with B the apparent
potential of the forcing in units of s (dB/dy = -f_y / sqrt(G), trapezoidal between cell
centres); the second-order hydrostatic reconstruction of Audusse et al. (2004, SIAM J. Sci.
Comput. 25) written in (s, B): face ground max(B-, B+), pressure corrections on both face sides
and a centred source inside each cell, so a tank at a steady heel stays at rest, plane or wedge;
first order (zero slopes) in cells next to a dry cell; HLLE fluxes (dry-front speeds at a dry
side) with the face gravity G at the face position; reflecting walls by mirrored face states;
SSP-RK2 (Heun) at Courant number 0.4.
Verified first (printed): steady 3 deg heel at rest for 200 s (1 m plane, 0.3 m wedge), the
free first-mode period against 2 b / sqrt(g h) at 256 and 128 cells, its damping per period.

Comparison: de Kat compartment (b = 31.76 m, floor 4.8 m below G), fills 0.3, 1 and 4 m, roll
3 deg at T = T1 = 2 b / sqrt(g h0) and at 1.6 T1, ramped in over two periods, 14 periods from
rest; first harmonic of the roll moment by least squares over the last 8 periods (64 samples per
period). Glimm1D(128) (defaults: sequence start 1, volume correction on) against FV at 512 cells.
Printed: (1) the table amplitude / phase; (2) Glimm in detail: phase of M1 against the roll, the
component in phase with the roll rate (the part that does work on the roll), the complex
difference, the spread over five more sequence starts, Glimm1D(512), and Glimm1D(128) without
the volume correction; (3) the FV reference against itself: FV128, FV512 with minmod, FV1024.
Cost: about 2.5 minutes on one core (one process; numba, nothing cached on disk); the FV1024
runs take half of it (``--fine`` with no value drops them).
Run:  python validation/run_fv_comparison.py [--fine 1024] [--starts 2 3 5 8 13]
      [--glimm-fine 512] [--periods 14] [--skip-verify]
"""
import argparse
import logging
import math
import time

import numpy as np
from numba import njit

from sloshing import Glimm1D, HarmonicRoll, TankMotion

BREADTH = 31.76
FLOOR_Z = -4.80
GRAVITY = 9.81
AMPLITUDE = math.radians(3.0)
FILLS = (0.3, 1.0, 4.0)
PERIOD_RATIOS = (1.0, 1.6)
SAMPLES_PER_PERIOD = 64

CFL = 0.4
H_DRY = 1e-10      # m: below this a side of a face is dry (no wave speed)
H_VELOCITY = 1e-6  # m: below this a cell has no velocity (its momentum is zeroed)
LIMITER_MC, LIMITER_MINMOD = 0, 1


# --------------------------------------------------------------------------------------------
# Finite-volume solver (independent of sloshing/)
# --------------------------------------------------------------------------------------------
@njit(cache=False)
def _motion(t, heel, amp, omega, ramp):
    """phi, phi_d, phi_dd: a constant heel plus amp sin(omega t), ramped in over ``ramp`` s by
    (1 - cos(pi t / ramp)) / 2."""
    if amp == 0.0:
        return heel, 0.0, 0.0
    sn = math.sin(omega * t)
    cs = math.cos(omega * t)
    base = amp * sn
    base_d = amp * omega * cs
    base_dd = -amp * omega * omega * sn
    if ramp > 0.0 and t < ramp:
        nu = math.pi / ramp
        r = 0.5 * (1.0 - math.cos(nu * t))
        r_d = 0.5 * nu * math.sin(nu * t)
        r_dd = 0.5 * nu * nu * math.cos(nu * t)
    else:
        r, r_d, r_dd = 1.0, 0.0, 0.0
    return (heel + r * base, r_d * base + r * base_d,
            r_dd * base + 2.0 * r_d * base_d + r * base_dd)


@njit(cache=False, inline="always")
def _limit(a, b, kind):
    if a * b <= 0.0:
        return 0.0
    if kind == LIMITER_MINMOD:
        return a if abs(a) < abs(b) else b
    c = 0.5 * (a + b)
    m = min(2.0 * abs(a), 2.0 * abs(b), abs(c))
    return m if c > 0.0 else -m


@njit(cache=False, inline="always")
def _hlle(hl, vl, hr, vr, grav):
    """HLLE flux of (h, h v) with momentum flux h v^2 + grav h^2 / 2; returns (F_h, F_q, speed)."""
    if hl <= H_DRY and hr <= H_DRY:
        return 0.0, 0.0, 0.0
    cl = math.sqrt(grav * hl) if hl > H_DRY else 0.0
    cr = math.sqrt(grav * hr) if hr > H_DRY else 0.0
    if hl <= H_DRY:
        sl = vr - 2.0 * cr
        sr = vr + cr
    elif hr <= H_DRY:
        sl = vl - cl
        sr = vl + 2.0 * cl
    else:
        rl = math.sqrt(hl)
        rr = math.sqrt(hr)
        u_roe = (rl * vl + rr * vr) / (rl + rr)
        c_roe = math.sqrt(0.5 * grav * (hl + hr))
        sl = min(vl - cl, u_roe - c_roe)
        sr = max(vr + cr, u_roe + c_roe)
    fhl = hl * vl
    fql = hl * vl * vl + 0.5 * grav * hl * hl
    fhr = hr * vr
    fqr = hr * vr * vr + 0.5 * grav * hr * hr
    speed = max(abs(sl), abs(sr))
    if sl >= 0.0:
        return fhl, fql, speed
    if sr <= 0.0:
        return fhr, fqr, speed
    inv = 1.0 / (sr - sl)
    fh = (sr * fhl - sl * fhr + sl * sr * (hr - hl)) * inv
    fq = (sr * fql - sl * fqr + sl * sr * (hr * vr - hl * vl)) * inv
    return fh, fq, speed


@njit(cache=False)
def _rhs(h, q, t, dy, y, y_left, zf, g, heel, amp, omega, ramp, limiter, dh, dq, work):
    """Semi-discrete right-hand side d(h, q)/dt; returns the largest face wave speed."""
    n = h.shape[0]
    phi, pd, pdd = _motion(t, heel, amp, omega, ramp)
    cphi = math.cos(phi)
    sphi = math.sin(phi)
    pd2 = pd * pd
    # extended cell arrays: 0 and n+1 are the mirrored ghosts, 1..n the cells
    s = work[0]
    eta = work[1]
    v = work[2]
    p = work[3]
    b = work[4]
    s_m = work[5]   # values at a cell's left face (-) and right face (+)
    s_p = work[6]
    e_m = work[7]
    e_p = work[8]
    v_m = work[9]
    v_p = work[10]
    f_h = work[11]  # face fluxes, face j between extended cells j and j+1
    f_q = work[12]
    c_l = work[13]  # hydrostatic-reconstruction pressure corrections per face side
    c_r = work[14]
    for i in range(n):
        zm = zf + 0.5 * h[i]
        grav = g * cphi + pdd * y[i] - pd2 * zm
        if not grav > 0.0:
            return -1.0
        along = -g * sphi + pdd * zm + pd2 * y[i]
        root = math.sqrt(grav)
        s[i + 1] = h[i] * root
        p[i + 1] = along / root
        v[i + 1] = q[i] / h[i] if h[i] > H_VELOCITY else 0.0
    b[1] = 0.0
    for i in range(2, n + 1):
        b[i] = b[i - 1] - 0.5 * dy * (p[i - 1] + p[i])
    for i in range(1, n + 1):
        eta[i] = s[i] + b[i]
    # mirrored ghosts: same surface eta, potential continued, velocity reversed
    b[0] = b[1] + dy * p[1]
    eta[0] = eta[1]
    s[0] = max(0.0, eta[0] - b[0])
    v[0] = -v[1]
    b[n + 1] = b[n] - dy * p[n]
    eta[n + 1] = eta[n]
    s[n + 1] = max(0.0, eta[n + 1] - b[n + 1])
    v[n + 1] = -v[n]
    s_dry = H_DRY * math.sqrt(g)
    for i in range(1, n + 1):
        if s[i - 1] > s_dry and s[i] > s_dry and s[i + 1] > s_dry:
            de = _limit(eta[i] - eta[i - 1], eta[i + 1] - eta[i], limiter)
            ds = _limit(s[i] - s[i - 1], s[i + 1] - s[i], limiter)
            dv = _limit(v[i] - v[i - 1], v[i + 1] - v[i], limiter)
        else:
            de = 0.0
            ds = 0.0
            dv = 0.0
        e_m[i] = eta[i] - 0.5 * de
        e_p[i] = eta[i] + 0.5 * de
        s_m[i] = s[i] - 0.5 * ds
        s_p[i] = s[i] + 0.5 * ds
        v_m[i] = v[i] - 0.5 * dv
        v_p[i] = v[i] + 0.5 * dv
    amax = 0.0
    for j in range(n + 1):
        if j == 0:        # starboard wall: mirror of cell 1's left-face state
            sr_ = s_m[1]
            er_ = e_m[1]
            vr_ = v_m[1]
            sl_ = sr_
            el_ = er_
            vl_ = -vr_
            hbar = h[0]
        elif j == n:      # port wall: mirror of cell n's right-face state
            sl_ = s_p[n]
            el_ = e_p[n]
            vl_ = v_p[n]
            sr_ = sl_
            er_ = el_
            vr_ = -vl_
            hbar = h[n - 1]
        else:
            sl_ = s_p[j]
            el_ = e_p[j]
            vl_ = v_p[j]
            sr_ = s_m[j + 1]
            er_ = e_m[j + 1]
            vr_ = v_m[j + 1]
            hbar = 0.5 * (h[j - 1] + h[j])
        b_star = max(el_ - sl_, er_ - sr_)
        ssl = max(0.0, el_ - b_star)
        ssr = max(0.0, er_ - b_star)
        yf = y_left + j * dy
        grav_f = g * cphi + pdd * yf - pd2 * (zf + 0.5 * hbar)
        root_f = math.sqrt(grav_f)
        fh, fq, speed = _hlle(ssl / root_f, vl_, ssr / root_f, vr_, grav_f)
        f_h[j] = fh
        f_q[j] = fq
        c_l[j] = 0.5 * (sl_ * sl_ - ssl * ssl)
        c_r[j] = 0.5 * (sr_ * sr_ - ssr * ssr)
        if speed > amax:
            amax = speed
    inv_dy = 1.0 / dy
    for i in range(1, n + 1):
        dh[i - 1] = -(f_h[i] - f_h[i - 1]) * inv_dy
        # centred source inside the cell: mean s times the drop of B across it
        source = 0.5 * (s_m[i] + s_p[i]) * ((e_m[i] - s_m[i]) - (e_p[i] - s_p[i]))
        dq[i - 1] = (-((f_q[i] + c_l[i]) - (f_q[i - 1] + c_r[i - 1])) + source) * inv_dy
    return amax


@njit(cache=False)
def _clean(h, q):
    clipped = 0.0
    for i in range(h.shape[0]):
        if h[i] < 0.0:
            clipped -= h[i]
            h[i] = 0.0
        if h[i] <= H_VELOCITY:
            q[i] = 0.0
    return clipped


@njit(cache=False)
def _advance(h, q, t, t_end, dy, y, y_left, zf, g, heel, amp, omega, ramp, limiter, cfl,
             work, stats):
    """SSP-RK2 from t to t_end in place; stats = [steps, clipped volume (m^3/m), status]."""
    n = h.shape[0]
    dh = np.empty(n)
    dq = np.empty(n)
    h1 = np.empty(n)
    q1 = np.empty(n)
    while t < t_end:
        amax = _rhs(h, q, t, dy, y, y_left, zf, g, heel, amp, omega, ramp, limiter, dh, dq,
                    work)
        if amax < 0.0:
            stats[2] = 1.0
            return t
        dt = cfl * dy / max(amax, 1e-6)
        if t + dt >= t_end:
            dt = t_end - t
        for i in range(n):
            h1[i] = h[i] + dt * dh[i]
            q1[i] = q[i] + dt * dq[i]
        stats[1] += _clean(h1, q1) * dy
        amax = _rhs(h1, q1, t + dt, dy, y, y_left, zf, g, heel, amp, omega, ramp, limiter,
                    dh, dq, work)
        if amax < 0.0:
            stats[2] = 1.0
            return t
        for i in range(n):
            h[i] = 0.5 * (h[i] + h1[i] + dt * dh[i])
            q[i] = 0.5 * (q[i] + q1[i] + dt * dq[i])
        stats[1] += _clean(h, q) * dy
        stats[0] += 1.0
        t = t + dt if t + dt < t_end else t_end
    return t


class FiniteVolume:
    """Second-order well-balanced FV solver for the tank (see module docstring)."""

    def __init__(self, n_cells, limiter=LIMITER_MC):
        self.n = n_cells
        self.dy = BREADTH / n_cells
        self.y = (np.arange(n_cells) + 0.5) * self.dy - 0.5 * BREADTH
        self.y_left = -0.5 * BREADTH
        self.limiter = limiter
        self.work = np.zeros((15, n_cells + 2))
        self.stats = np.zeros(3)
        self.loads = Glimm1D(n_cells, BREADTH, g=GRAVITY, floor_z=FLOOR_Z)  # loads only

    def advance(self, h, q, t0, t1, heel=0.0, amp=0.0, omega=0.0, ramp=0.0):
        _advance(h, q, float(t0), float(t1), self.dy, self.y, self.y_left, FLOOR_Z, GRAVITY,
                 heel, amp, omega, ramp, self.limiter, CFL, self.work, self.stats)
        if self.stats[2] != 0.0:
            raise RuntimeError("effective normal gravity <= 0")

    def velocity(self, h, q):
        return np.where(h > H_VELOCITY, q / np.maximum(h, H_VELOCITY), 0.0)

    def heel_equilibrium(self, fill, heel):
        """Discrete rest state at a steady heel: s + B constant on the wet part, volume fill*b."""
        grav = GRAVITY * math.cos(heel)
        p = -GRAVITY * math.sin(heel) / math.sqrt(grav) * np.ones(self.n)
        b = np.concatenate([[0.0], -np.cumsum(0.5 * (p[1:] + p[:-1])) * self.dy])
        lo, hi = -b.max() - 1.0, -b.min() + 10.0 * fill * math.sqrt(grav) + 1.0
        for _ in range(200):
            level = 0.5 * (lo + hi)
            vol = np.sum(np.maximum(level - b, 0.0)) / math.sqrt(grav) * self.dy
            lo, hi = (level, hi) if vol < fill * BREADTH else (lo, level)
        return np.maximum(0.5 * (lo + hi) - b, 0.0) / math.sqrt(grav)

    def roll_run(self, fill, period, n_periods):
        """Harmonic roll from rest; returns (times, roll moment N m/m, dict of checks: clipped
        volume m^3/m, relative volume change, largest dry width m at the output times)."""
        omega = 2.0 * math.pi / period
        ramp = 2.0 * period
        h = np.full(self.n, fill)
        q = np.zeros(self.n)
        times = np.arange(n_periods * SAMPLES_PER_PERIOD + 1) * (period / SAMPLES_PER_PERIOD)
        moment = np.empty(times.size)
        dry = 0.0
        self.stats[:] = 0.0
        for k, t in enumerate(times):
            if k > 0:
                self.advance(h, q, times[k - 1], t, 0.0, AMPLITUDE, omega, ramp)
            phi, pd, pdd = _motion(t, 0.0, AMPLITUDE, omega, ramp)
            motion = TankMotion(roll=phi, roll_rate=pd, roll_acc=pdd)
            moment[k] = self.loads.loads(h, self.velocity(h, q), motion)[2]
            dry = max(dry, np.count_nonzero(h <= H_VELOCITY) * self.dy)
        checks = dict(clipped=self.stats[1], volume=np.sum(h) / (self.n * fill) - 1.0, dry=dry)
        return times, moment, checks


# --------------------------------------------------------------------------------------------
# Analysis
# --------------------------------------------------------------------------------------------
def first_harmonic(times, signal, period, last_periods=8):
    """Complex amplitude Z of the first harmonic, signal ~ c0 + Im(Z exp(i omega t)), least
    squares over the last ``last_periods`` periods (end point excluded)."""
    omega = 2.0 * math.pi / period
    t_end = times[-1]
    sel = (times >= t_end - last_periods * period - 1e-9) & (times < t_end - 1e-9)
    t = times[sel]
    a = np.column_stack([np.ones_like(t), np.sin(omega * t), np.cos(omega * t)])
    coef, *_ = np.linalg.lstsq(a, signal[sel], rcond=None)
    return complex(coef[1], coef[2])


def up_crossings(times, signal):
    s = signal - np.mean(signal)
    idx = np.flatnonzero((s[:-1] < 0.0) & (s[1:] >= 0.0))
    return times[idx] - s[idx] * (times[idx + 1] - times[idx]) / (s[idx + 1] - s[idx])


def verify(n_cells=256):
    print(f"FV verification ({n_cells} cells, MC limiter, CFL {CFL})")
    heel = math.radians(3.0)
    for fill, label in ((1.0, "1.0 m plane"), (0.3, "0.3 m wedge")):
        fv = FiniteVolume(n_cells)
        h0 = fv.heel_equilibrium(fill, heel)
        h = h0.copy()
        q = np.zeros(n_cells)
        fv.advance(h, q, 0.0, 200.0, heel=heel)
        wet = np.count_nonzero(h0 > 0.0) * fv.dy
        print(f"  steady heel 3 deg, {label} (wet width {wet:5.2f} m), 200 s, "
              f"{int(fv.stats[0])} steps: max |v| = {np.max(np.abs(fv.velocity(h, q))):.1e} m/s, "
              f"max |dh| = {np.max(np.abs(h - h0)):.1e} m")
    # free first mode
    h_mean = 1.0
    t1 = 2.0 * BREADTH / math.sqrt(GRAVITY * h_mean)
    for n in (n_cells, 128):
        fv = FiniteVolume(n)
        h = h_mean * (1.0 + 0.001 * np.sin(math.pi * fv.y / BREADTH))
        q = np.zeros(n)
        times = np.linspace(0.0, 6.0 * t1, 6 * 400 + 1)
        diff = np.empty(times.size)
        for k, t in enumerate(times):
            if k > 0:
                fv.advance(h, q, times[k - 1], t)
            diff[k] = h[-1] - h[0]
        crossings = up_crossings(times, diff)
        period = np.mean(np.diff(crossings))
        z_first = first_harmonic(times[:801], diff[:801], t1, 2)
        z_last = first_harmonic(times, diff, t1, 2)
        decay = (abs(z_last) / abs(z_first)) ** (1.0 / 4.0)
        print(f"  free first mode, h = {h_mean} m, amplitude 0.1 %, {n} cells: period "
              f"{period:.4f} s vs 2b/sqrt(gh) = {t1:.4f} s ({100 * (period / t1 - 1):+.3f} %), "
              f"amplitude ratio per period {decay:.4f}")
    # the FV roll matches the one the Glimm solver is given
    hr = HarmonicRoll(amplitude=AMPLITUDE, period=7.3, ramp_time=14.6)
    err = max(max(abs(a - b) for a, b in zip(_motion(t, 0.0, AMPLITUDE, 2 * math.pi / 7.3, 14.6),
                                             hr.table(np.array([t]))[0][1:4]))
              for t in np.linspace(0.0, 40.0, 97))
    print(f"  FV roll motion vs sloshing.HarmonicRoll: max difference {err:.1e}")


def glimm_run(n_cells, fill, period, times, sequence_start=1, volume_correction=True):
    solver = Glimm1D(n_cells, BREADTH, g=GRAVITY, floor_z=FLOOR_Z, sequence_start=sequence_start,
                     volume_correction=volume_correction)
    h, u = solver.hydrostatic_state(fill_depth=fill)
    motion = HarmonicRoll(amplitude=AMPLITUDE, period=period, ramp_time=2.0 * period)
    history = solver.solve(h, u, times, motion)
    return (first_harmonic(history.time, history.roll_moment, period), solver.volume_added,
            history.volume[-1] / history.volume[0] - 1.0)


def rel(a, b):
    """Relative amplitude difference of complex amplitude a against b, %."""
    return 100.0 * (abs(a) / abs(b) - 1.0)


def dphase(a, b):
    """Phase of a minus phase of b, deg (+: a leads)."""
    return math.degrees(np.angle(a / b))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=int, default=14)
    parser.add_argument("--fine", type=int, nargs="*", default=[1024],
                        help="extra FV grids (MC limiter) for the FV solver's own grid dependence")
    parser.add_argument("--starts", type=int, nargs="*", default=[2, 3, 5, 8, 13],
                        help="further sequence starts of Glimm1D(128) for its sampling spread")
    parser.add_argument("--glimm-fine", type=int, nargs="*", default=[512],
                        help="further Glimm1D grids (default sequence)")
    parser.add_argument("--skip-verify", action="store_true")
    args = parser.parse_args()
    # the volume-correction warnings of Glimm1D: its volume bookkeeping is printed at the end
    logging.getLogger("sloshing").setLevel(logging.ERROR)
    started = time.perf_counter()
    if not args.skip_verify:
        verify()
        print(f"  ({time.perf_counter() - started:.0f} s)\n")

    fv_runs = [(128, LIMITER_MC), (512, LIMITER_MC), (512, LIMITER_MINMOD)] + \
        [(n, LIMITER_MC) for n in args.fine]
    rows = []
    for fill in FILLS:
        t1 = 2.0 * BREADTH / math.sqrt(GRAVITY * fill)
        for ratio in PERIOD_RATIOS:
            period = ratio * t1
            fv, checks = {}, {}
            for n, limiter in fv_runs:
                times, moment, checks[n, limiter] = FiniteVolume(n, limiter).roll_run(
                    fill, period, args.periods)
                fv[n, limiter] = first_harmonic(times, moment, period)
            glimm, added, _ = glimm_run(128, fill, period, times)
            spread = [glimm_run(128, fill, period, times, start)[0] for start in args.starts]
            fine = {n: glimm_run(n, fill, period, times)[0] for n in args.glimm_fine}
            raw, _, raw_volume = glimm_run(128, fill, period, times, volume_correction=False)
            rows.append(dict(fill=fill, ratio=ratio, fv=fv, checks=checks, glimm=glimm,
                             added=added, spread=spread, fine=fine, raw=raw,
                             raw_volume=raw_volume))
            print(f"  done fill {fill} m, T/T1 {ratio}: {time.perf_counter() - started:.0f} s",
                  flush=True)

    ref = (512, LIMITER_MC)
    print(f"\nFirst harmonic M1 of the roll moment (N m per m of tank), roll 3 deg, last 8 of "
          f"{args.periods} periods; Glimm1D(128) default sequence against FV 512 cells; "
          "phase + = Glimm leads")
    print(f"{'fill m':>6s} {'T/T1':>5s} {'|M1| FV512':>11s} {'|M1| FV128':>11s} "
          f"{'|M1| Glimm128':>13s} {'Glimm vs FV512 %':>16s} {'phase diff deg':>14s}")
    for r in rows:
        z = r["fv"]
        print(f"{r['fill']:6.1f} {r['ratio']:5.1f} {abs(z[ref]):11.4e} "
              f"{abs(z[128, LIMITER_MC]):11.4e} {abs(r['glimm']):13.4e} "
              f"{rel(r['glimm'], z[ref]):+16.2f} {dphase(r['glimm'], z[ref]):+14.2f}")

    starts = ",".join(str(s) for s in [1] + list(args.starts))
    print("\nGlimm in more detail. psi: phase of M1 against the roll phi = A sin(wt) (FV512); "
          "quad: the M1 component in phase with the roll rate, |M1| sin psi, the part that does "
          "work on the roll: Glimm128 - FV512 in % of |M1| and of the FV512 quad (- where "
          "|sin psi| < 0.1); |dZ|: magnitude of the complex difference in % of |M1|; ranges "
          f"over sequence starts {starts}; G<n>: Glimm1D(n); no corr: Glimm1D(128, "
          "volume_correction=False), with its volume change over the run")
    head = (f"{'fill m':>6s} {'T/T1':>5s} {'psi deg':>8s} {'quad %M1':>8s} {'quad %':>7s} "
            f"{'|dZ| %':>7s} {'amp % range':>15s} {'phase deg range':>15s}")
    head += "".join(f" {f'G{n} amp %':>10s} {f'G{n} deg':>8s}" for n in args.glimm_fine)
    head += f" {'no corr amp %':>13s} {'deg':>6s} {'volume %':>8s}"
    print(head)
    for r in rows:
        zr = r["fv"][ref]
        g = r["glimm"]
        every = [g] + r["spread"]
        amps = [rel(z, zr) for z in every]
        phases = [dphase(z, zr) for z in every]
        quad = (f"{100 * (g.imag / zr.imag - 1):+7.1f}" if abs(zr.imag) > 0.1 * abs(zr)
                else f"{'-':>7s}")
        line = (f"{r['fill']:6.1f} {r['ratio']:5.1f} {math.degrees(np.angle(zr)):+8.2f} "
                f"{100 * (g.imag - zr.imag) / abs(zr):+8.2f} {quad} "
                f"{100 * abs(g - zr) / abs(zr):7.2f} "
                f"{min(amps):+7.2f}{max(amps):+8.2f} {min(phases):+7.2f}{max(phases):+8.2f}")
        line += "".join(f" {rel(z, zr):+10.2f} {dphase(z, zr):+8.2f}" for z in r["fine"].values())
        line += (f" {rel(r['raw'], zr):+13.2f} {dphase(r['raw'], zr):+6.2f} "
                 f"{100 * r['raw_volume']:+8.1f}")
        print(line)

    print("\nFV reference against itself (vs FV512 MC): amplitude % / phase deg")
    others = [key for key in fv_runs if key != ref]
    print(f"{'fill m':>6s} {'T/T1':>5s}" + "".join(
        f" {('FV%d %s' % (n, 'MC' if lim == LIMITER_MC else 'minmod')):>18s}"
        for n, lim in others))
    for r in rows:
        z = r["fv"]
        print(f"{r['fill']:6.1f} {r['ratio']:5.1f}" + "".join(
            f" {rel(z[key], z[ref]):+9.3f} {dphase(z[key], z[ref]):+8.3f}" for key in others))
    every = [c for r in rows for c in r["checks"].values()]
    print(f"\nFV checks over all runs: volume clipped at dry cells <= "
          f"{max(c['clipped'] for c in every):.1e} m^3/m, relative volume change <= "
          f"{max(abs(c['volume']) for c in every):.1e}; largest dry width at the output times "
          "(m, FV512): " + ", ".join(
              f"{r['fill']} m T/T1 {r['ratio']}: {r['checks'][ref]['dry']:.1f}" for r in rows))
    print("Glimm1D(128) volume correction handed back over the run, % of the volume: " + "; ".join(
        f"{r['fill']} m T/T1 {r['ratio']}: {100 * r['added'] / (r['fill'] * BREADTH):+.1f}"
        for r in rows))
    print(f"total {time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
