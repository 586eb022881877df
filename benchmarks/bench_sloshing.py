"""Speed of the sloshing solver: exact Riemann throughput, Glimm1D scaling, real-time factor of the
de Kat compartment, and where the time of a Glimm step goes.

Run by hand (never from the test suite):

    python benchmarks/bench_sloshing.py            # full run, about 1-2 minutes
    python benchmarks/bench_sloshing.py --quick    # reduced sizes and repeats, well under 30 s

All timings are wall-clock (time.perf_counter), single thread, best of several repeats after a
warm-up call (numba compilation and first-touch of the arrays are never timed). Column meanings are
in benchmarks/README.md.
"""
import argparse
import hashlib
import logging
import math
import os
import platform
import sys
import time

import numba
import numpy as np
from numba import njit

from sloshing import Glimm1D, HarmonicRoll, TankMotion
from sloshing import _kernels as k

# The solver's warnings (volume correction, fill ratio) are not what a benchmark measures.
logging.getLogger("sloshing").setLevel(logging.ERROR)

GRAVITY = 9.81

# The de Kat (1996) compartment, DESIGN.md section 6: 31.76 m wide, floor 5.20 m above the keel;
# with KG = 10.0 m the floor lies 4.8 m below G.
TANK_WIDTH = 31.76
FLOOR_Z = -4.8
ROLL_AMPLITUDE = math.radians(3.0)
ROLL_PERIOD = 10.1          # near the SWE first-mode period 2b/sqrt(g h) = 10.14 s at 4 m fill
RAMP_TIME = 20.0


# --------------------------------------------------------------------------------------------
# Small compiled loops around the kernels (they only call sloshing._kernels)
# --------------------------------------------------------------------------------------------
@njit
def _star_loop(hl, ul, hr, ur, gravity, h_out, u_out):
    for i in range(hl.shape[0]):
        h, u = k.star_state_kernel(hl[i], ul[i], hr[i], ur[i], gravity)
        h_out[i] = h
        u_out[i] = u


@njit
def _sample_from_star_loop(hl, ul, hr, ur, hs, us, xi, gravity, h_out, u_out):
    for i in range(hl.shape[0]):
        h, u, _ = k.sample_star_kernel(hl[i], ul[i], 0.0, hr[i], ur[i], 0.0, hs[i], us[i], xi[i],
                                       gravity)
        h_out[i] = h
        u_out[i] = u


@njit
def _glimm_like_loop(hl, ul, hr, ur, xi, gravity, h_out, u_out):
    """The per-problem work of one Glimm step: star state, exact largest wave speed, sample."""
    fastest = 0.0
    for i in range(hl.shape[0]):
        hs, us = k.star_state_kernel(hl[i], ul[i], hr[i], ur[i], gravity)
        s = k.max_wave_speed_kernel(hl[i], ul[i], hr[i], ur[i], hs, us, gravity)
        if s > fastest:
            fastest = s
        h, u, _ = k.sample_star_kernel(hl[i], ul[i], 0.0, hr[i], ur[i], 0.0, hs, us, xi[i],
                                       gravity)
        h_out[i] = h
        u_out[i] = u
    return fastest


# ---- replay of the phases of advance_glimm1d on recorded states (section 4) -----------------
# These loops follow the structure of advance_glimm1d: per step, forcing fields; for every cell the
# Riemann problems of BOTH its faces in its own frame (_face_problem), their star states and exact
# wave speeds (the time step uses all of them, whichever face theta picks); then one sample per
# cell on the face theta picks; then the volume correction. Keep them in step with the kernel.
FACES_SOLVED_PER_CELL = 2


@njit
def _subcritical(depth, velocity, root_g):
    """The kernel's per-cell flag: Froude number at most 1 (dry cells count as subcritical)."""
    out = np.empty(depth.shape[0], dtype=np.bool_)
    for i in range(depth.shape[0]):
        out[i] = velocity[i] * velocity[i] <= root_g[i] * root_g[i] * depth[i]
    return out


@njit
def _riemann_inputs(depths, velocities, motions, thetas, cell_y, cell_width, floor_z, gravity,
                    weights, cfl, boundary, hl, ul, hr, ur, gs, chosen, xi, root_g_all,
                    ratio_all):
    """For each recorded state (row of depths/velocities) build the Riemann problems that
    advance_glimm1d solves in a step with that state (both faces of every cell: problem 2j is the
    left face of flat cell j, 2j+1 its right face), their gravity, which of them is sampled and
    at which x/t."""
    n_snap, n = depths.shape
    along = np.empty(n)
    normal = np.empty(n)
    for s in range(n_snap):
        m = motions[s]
        k.forcing_fields(depths[s], velocities[s], cell_y, floor_z, m[0], m[1], m[2], m[3], m[4],
                         gravity, weights, along, normal)
        for i in range(n):
            root_g_all[s, i] = math.sqrt(normal[i])
            ratio_all[s, i] = along[i] / root_g_all[s, i]
        left_face = thetas[s] < 0.5
        fastest = 0.0
        sub = _subcritical(depths[s], velocities[s], root_g_all[s])
        for i in range(n):
            j = s * n + i
            for face in range(2):
                p = 2 * j + face
                r = k._face_problem(depths[s], velocities[s], root_g_all[s], ratio_all[s], sub,
                                    i, face == 0, cell_width, boundary)
                hl[p], ul[p], hr[p], ur[p] = r[0], r[1], r[2], r[3]
                gs[p] = normal[i]
                hs, us = k.star_state_kernel(hl[p], ul[p], hr[p], ur[p], gs[p])
                speed = k.max_wave_speed_kernel(hl[p], ul[p], hr[p], ur[p], hs, us, gs[p])
                fastest = max(fastest, speed)
            chosen[j] = 2 * j + (0 if left_face else 1)
        dt = cfl * cell_width / fastest
        for i in range(n):
            xi[s * n + i] = (thetas[s] if left_face else thetas[s] - 1.0) * cell_width / dt


@njit
def _phase_forcing(reps, depths, velocities, motions, cell_y, floor_z, gravity, weights,
                   root_g_all, ratio_all):
    n_snap, n = depths.shape
    along = np.empty(n)
    normal = np.empty(n)
    for _ in range(reps):
        for s in range(n_snap):
            m = motions[s]
            k.forcing_fields(depths[s], velocities[s], cell_y, floor_z, m[0], m[1], m[2], m[3],
                             m[4], gravity, weights, along, normal)
            for i in range(n):
                root_g_all[s, i] = math.sqrt(normal[i])
                ratio_all[s, i] = along[i] / root_g_all[s, i]


@njit
def _phase_faces(reps, depths, velocities, root_g_all, ratio_all, cell_width, boundary,
                 hl, ul, hr, ur):
    """The neighbour-in-frame construction of both faces of every cell."""
    n_snap, n = depths.shape
    for _ in range(reps):
        for s in range(n_snap):
            d = depths[s]           # row views taken once per state, as advance_glimm1d has them
            v = velocities[s]
            rg = root_g_all[s]
            q = ratio_all[s]
            sub = _subcritical(d, v, rg)
            for i in range(n):
                for face in range(2):
                    p = 2 * (s * n + i) + face
                    r = k._face_problem(d, v, rg, q, sub, i, face == 0, cell_width, boundary)
                    hl[p], ul[p], hr[p], ur[p] = r[0], r[1], r[2], r[3]


@njit
def _phase_faces_scalar(reps, depths, velocities, root_g_all, ratio_all, cell_width, boundary,
                        hl, ul, hr, ur):
    """The same states as _phase_faces, built by calling _neighbour_in_frame on scalars (what
    _face_problem does, minus passing four arrays to a separately compiled function). Any extra
    outputs of _face_problem beyond (hl, ul, hr, ur) (e.g. a dry-ground layer) are ignored, so the
    states agree only where no neighbour is dry; the 4 m run has no dry cells."""
    n_snap, n = depths.shape
    for _ in range(reps):
        for s in range(n_snap):
            d = depths[s]
            v = velocities[s]
            rg = root_g_all[s]
            q = ratio_all[s]
            for i in range(n):
                for face in range(2):
                    left = face == 0
                    j = i - 1 if left else i + 1
                    if 0 <= j < n:
                        r = k._neighbour_in_frame(d[j], v[j], rg[j], q[j], d[i], v[i], rg[i], q[i],
                                                  cell_width if left else -cell_width,
                                                  v[i] * v[i] <= rg[i] * rg[i] * d[i])
                        hn, un = r[0], r[1]
                    elif boundary == k.BOUNDARY_WALL:
                        hn, un = d[i], -v[i]
                    else:
                        hn, un = d[i], v[i]
                    p = 2 * (s * n + i) + face
                    if left:
                        hl[p], ul[p], hr[p], ur[p] = hn, un, d[i], v[i]
                    else:
                        hl[p], ul[p], hr[p], ur[p] = d[i], v[i], hn, un


@njit
def _phase_star(reps, hl, ul, hr, ur, gs, h_out, u_out):
    for _ in range(reps):
        for i in range(hl.shape[0]):
            h, u = k.star_state_kernel(hl[i], ul[i], hr[i], ur[i], gs[i])
            h_out[i] = h
            u_out[i] = u


@njit
def _phase_speed(reps, hl, ul, hr, ur, gs, hs, us):
    fastest = 0.0
    for _ in range(reps):
        for i in range(hl.shape[0]):
            fastest = max(fastest, k.max_wave_speed_kernel(hl[i], ul[i], hr[i], ur[i], hs[i],
                                                           us[i], gs[i]))
    return fastest


@njit
def _phase_sample(reps, chosen, hl, ul, hr, ur, gs, hs, us, xi, dry_depth, h_out, u_out):
    finite = True
    for _ in range(reps):
        for i in range(chosen.shape[0]):
            p = chosen[i]
            h, u, _ = k.sample_star_kernel(hl[p], ul[p], 0.0, hr[p], ur[p], 0.0, hs[p], us[p],
                                           xi[i], gs[p])
            if h < dry_depth:
                h = 0.0
                u = 0.0
            if not (math.isfinite(h) and math.isfinite(u)):
                finite = False
            h_out[i] = h
            u_out[i] = u
    return finite


@njit
def _phase_volume(reps, sampled_h, sampled_u, targets, cell_width, correct):
    """Copy each sampled state into a scratch row and (if ``correct``) restore its volume: the
    difference between correct=True and False is the cost of correct_volume alone."""
    n_snap, n = sampled_h.shape
    h = np.empty(n)
    u = np.empty(n)
    added = 0.0
    for _ in range(reps):
        for s in range(n_snap):
            for i in range(n):
                h[i] = sampled_h[s, i]
                u[i] = sampled_u[s, i]
            if correct:
                added += k.correct_volume(h, u, cell_width, targets[s])
            else:
                added += h[0]
    return added


# --------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------
def best_time(fn, repeats):
    """Smallest wall time of ``repeats`` calls of fn() (the caller has already warmed it up)."""
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "?"


def source_digest():
    """Short hashes of the solver sources, so a table can be matched to the code it timed."""
    parts = []
    for module in (k, sys.modules[Glimm1D.__module__]):
        with open(module.__file__, "rb") as f:
            parts.append(f"{os.path.basename(module.__file__)} "
                         f"{hashlib.sha1(f.read()).hexdigest()[:10]}")
    return ", ".join(parts)


def print_table(title, header, rows, note=None):
    widths = [max(len(str(h)), *(len(str(r[c])) for r in rows)) for c, h in enumerate(header)]
    line = "  ".join(f"{h:>{w}}" for h, w in zip(header, widths))
    print()
    print(title)
    print("-" * len(line))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join(f"{str(x):>{w}}" for x, w in zip(r, widths)))
    print("-" * len(line))
    if note:
        for text in note if isinstance(note, (list, tuple)) else [note]:
            print(text)
    sys.stdout.flush()


def classify_paths(hl, ul, hr, ur, gravity):
    """Which branch of star_state_kernel each problem takes (same tests, same order)."""
    both_dry = (hl <= 0) & (hr <= 0)
    one_dry = ~both_dry & ((hl <= 0) | (hr <= 0))
    wet = ~(both_dry | one_dry)
    trivial = wet & (hl == hr) & (ul == ur)
    rest = wet & ~trivial
    with np.errstate(invalid="ignore"):
        al = np.sqrt(gravity * np.where(wet, hl, 1.0))
        ar = np.sqrt(gravity * np.where(wet, hr, 1.0))
    du = ur - ul
    dry_middle = rest & (du >= 2.0 * (al + ar))
    rest &= ~dry_middle
    a_tr = 0.5 * (al + ar) - 0.25 * du
    h_tr = a_tr * a_tr / gravity
    two_rarefaction = rest & (h_tr <= np.minimum(hl, hr))
    newton = rest & ~two_rarefaction
    return {"dry": both_dry | one_dry, "dry middle": dry_middle, "trivial": trivial,
            "2-rarefaction": two_rarefaction, "Newton": newton}


def riemann_mix(name, n, rng):
    """Arrays (hl, ul, hr, ur, xi) of n Riemann problems of one state mix."""
    if name == "smooth":
        hl = 4.0 * (1.0 + 0.01 * rng.uniform(-1, 1, n))
        hr = 4.0 * (1.0 + 0.01 * rng.uniform(-1, 1, n))
        ul = rng.uniform(-0.05, 0.05, n)
        ur = rng.uniform(-0.05, 0.05, n)
    elif name == "strong":
        hl = 4.0 * 10.0 ** rng.uniform(-1, 0, n)          # 0.4..4 m: depth ratios up to 10
        hr = 4.0 * 10.0 ** rng.uniform(-1, 0, n)
        ul = rng.uniform(-3, 3, n)
        ur = rng.uniform(-3, 3, n)
    elif name == "dry mix":
        hl = rng.uniform(0, 6, n)
        hr = rng.uniform(0, 6, n)
        hl[rng.random(n) < 0.25] = 0.0                     # 25 % dry on each side
        hr[rng.random(n) < 0.25] = 0.0
        small = rng.random(n) < 0.10                       # 10 % shallow, separating: dry middle
        hl[small] = rng.uniform(0.0, 0.2, small.sum())
        hr[small] = rng.uniform(0.0, 0.2, small.sum())
        ul = rng.uniform(-4, 4, n)
        ur = rng.uniform(-4, 4, n)
        ul[small] = -np.abs(ul[small])
        ur[small] = np.abs(ur[small])
        ul[hl <= 0] = 0.0
        ur[hr <= 0] = 0.0
    else:
        raise ValueError(name)
    speed = np.maximum(np.abs(ul), np.abs(ur)) + 2.0 * np.sqrt(GRAVITY * np.maximum(hl, hr))
    xi = rng.uniform(-1, 1, n) * speed                     # |xi| up to the fastest wave
    return [np.ascontiguousarray(a) for a in (hl, ul, hr, ur, xi)]


def de_kat_motion():
    return HarmonicRoll(ROLL_AMPLITUDE, ROLL_PERIOD, ramp_time=RAMP_TIME)


def de_kat_solver(n_cells):
    return Glimm1D(n_cells, TANK_WIDTH, g=GRAVITY, floor_z=FLOOR_Z)


# --------------------------------------------------------------------------------------------
# 1. Exact Riemann solver throughput
# --------------------------------------------------------------------------------------------
def bench_riemann(quick):
    n = 500_000 if quick else 2_000_000
    repeats = 3 if quick else 5
    rng = np.random.default_rng(20240611)
    rows = []
    path_rows = []
    for name in ("smooth", "strong", "dry mix"):
        hl, ul, hr, ur, xi = riemann_mix(name, n, rng)
        h_out = np.empty(n)
        u_out = np.empty(n)
        hs = np.empty(n)
        us = np.empty(n)

        def star():
            _star_loop(hl, ul, hr, ur, GRAVITY, hs, us)

        def sample_only():
            _sample_from_star_loop(hl, ul, hr, ur, hs, us, xi, GRAVITY, h_out, u_out)

        def many():
            k.sample_many_kernel(hl, ul, hr, ur, xi, GRAVITY, h_out, u_out)

        def glimm_like():
            _glimm_like_loop(hl, ul, hr, ur, xi, GRAVITY, h_out, u_out)

        times = {}
        for label, fn in (("star", star), ("sample", sample_only), ("many", many),
                          ("glimm", glimm_like)):
            fn()                                            # compile / warm up
            times[label] = best_time(fn, repeats)
        # Cross-check: the star+sample loop of sample_many_kernel gives what star then sample gives.
        star()
        sample_only()
        h_check = h_out.copy()
        many()
        assert np.array_equal(h_check, h_out, equal_nan=True)
        rows.append([name, f"{n:,}",
                     f"{n / times['star'] / 1e6:.1f}",
                     f"{n / times['sample'] / 1e6:.1f}",
                     f"{n / times['many'] / 1e6:.1f}",
                     f"{n / times['glimm'] / 1e6:.1f}",
                     f"{times['star'] / n * 1e9:.1f}",
                     f"{times['many'] / n * 1e9:.1f}",
                     f"{100 * times['star'] / times['many']:.0f} %"])

        paths = classify_paths(hl, ul, hr, ur, GRAVITY)
        # Cost of the star state on each branch alone (problems of one branch, tiled to n).
        branch_ns = {}
        for branch in ("2-rarefaction", "Newton"):
            idx = np.flatnonzero(paths[branch])
            if idx.size < 1000:
                branch_ns[branch] = "-"
                continue
            sel = np.resize(idx, n)
            a, b, c, d = (np.ascontiguousarray(x[sel]) for x in (hl, ul, hr, ur))
            _star_loop(a, b, c, d, GRAVITY, hs, us)
            t = best_time(lambda: _star_loop(a, b, c, d, GRAVITY, hs, us), repeats)
            branch_ns[branch] = f"{t / n * 1e9:.1f}"
        path_rows.append([name] + [f"{100 * paths[p].mean():.1f}" for p in
                                   ("dry", "dry middle", "trivial", "2-rarefaction", "Newton")]
                         + [branch_ns["2-rarefaction"], branch_ns["Newton"]])

    print_table(
        "1a. Exact Riemann solver, one core: Msamples/s (best of %d, after warm-up)" % repeats,
        ["mix", "problems", "star", "sample|star", "star+sample", "star+speed+sample",
         "ns star", "ns star+sample", "star share"],
        rows,
        ["star = star_state_kernel only; sample|star = sample_star_kernel from stored star "
         "states;",
         "star+sample = sample_many_kernel; star+speed+sample = the per-problem work of a Glimm "
         "step",
         "(adds max_wave_speed_kernel). Mixes: smooth = 4 m +-1 %, +-0.05 m/s; strong = 0.4..4 m "
         "(ratio <= 10),",
         "+-3 m/s; dry mix = 0..6 m, 25 % dry per side, 10 % shallow separating pairs, +-4 m/s. "
         "Random order."])
    print_table(
        "1b. Branch taken by star_state_kernel (% of problems) and star-state cost per branch",
        ["mix", "dry %", "dry middle %", "trivial %", "2-rarefaction %", "Newton %",
         "ns 2-raref.", "ns Newton"],
        path_rows,
        ["2-rarefaction = closed form h_TR = (0.5(aL+aR) - 0.25(uR-uL))^2/g <= min(hL, hR); "
         "ns columns: star_state_kernel",
         "on problems of that branch only (tiled to the same count, so no branch mispredictions "
         "between branches)."])


# --------------------------------------------------------------------------------------------
# 2. Glimm1D scaling with the number of cells
# --------------------------------------------------------------------------------------------
def developed_state(t_spinup):
    """A sloshing state of the 4 m de Kat compartment (128 cells, run to t_spinup under the
    forced roll), so the timed runs see bores and waves rather than water at rest."""
    solver = de_kat_solver(128)
    h, u = solver.hydrostatic_state(fill_depth=4.0, motion=TankMotion())
    return solver.run(h, u, t_spinup, motion=de_kat_motion())


def on_grid(h, u, n_cells):
    """Nearest-cell transfer of a state to n_cells (keeps the bores sharp); rescaled to the volume
    of the coarse state."""
    idx = ((np.arange(n_cells) + 0.5) * h.size / n_cells).astype(int)
    h_new = h[idx] * (h.mean() / h[idx].mean())
    return h_new, u[idx].copy()


def bench_scaling(quick):
    sizes = [100, 200, 400, 800, 1600, 3200]
    target = 0.15 if quick else 0.5         # wall seconds per timed run
    repeats = 1 if quick else 5
    t_spinup = 60.0
    motion = de_kat_motion()
    h128, u128 = developed_state(t_spinup)
    rows = []
    for n in sizes:
        h0, u0 = on_grid(h128, u128, n)

        def timed(t_sim):
            solver = de_kat_solver(n)
            t0 = time.perf_counter()
            solver.run(h0, u0, t_spinup + t_sim, motion=motion, t_start=t_spinup)
            return time.perf_counter() - t0, solver.steps

        timed(0.5)                                 # warm-up (compiled kernels, caches)
        t_sim = 0.5
        wall, _ = timed(t_sim)
        while wall < 0.03:
            t_sim *= 4.0
            wall, _ = timed(t_sim)
        t_sim *= target / wall
        best = math.inf
        for _ in range(repeats):                   # identical work each time (deterministic)
            wall, steps = timed(t_sim)
            best = min(best, wall)
        cell_steps = n * steps
        rows.append([n, f"{t_sim:.1f}", f"{steps:,}", f"{cell_steps:,}", f"{best:.3f}",
                     f"{cell_steps / best / 1e6:.2f}", f"{best / cell_steps * 1e9:.1f}",
                     f"{best / steps * 1e6:.1f}", f"{t_sim / best:.1f}"])
    print_table(
        "2. Glimm1D scaling: 31.76 m tank, 4 m fill, floor_z -4.8 m, roll 3 deg at 10.1 s "
        f"(best of {repeats})",
        ["cells", "sim s", "steps", "cell*steps", "wall s", "Mcell*steps/s", "ns/cell*step",
         "us/step", "sim s/wall s"],
        rows,
        [f"Each run starts at t = {t_spinup:.0f} s from a developed sloshing state (128-cell "
         "run, nearest-cell transfer) and",
         "goes on long enough for ~%.2f s of wall time; timed = the whole Glimm1D.run call "
         "(checks, motion table, kernel)." % target])


# --------------------------------------------------------------------------------------------
# 3. Real-time factor of the de Kat compartment
# --------------------------------------------------------------------------------------------
def bench_realtime(quick):
    repeats = 2 if quick else 5
    duration = 600.0
    n = 128
    motion = de_kat_motion()
    rows = []
    coupled_rows = []
    for fill in (4.0, 1.0):
        probe = de_kat_solver(n)
        h0, u0 = probe.hydrostatic_state(fill_depth=fill, motion=TankMotion())
        probe.run(h0, u0, 1.0, motion=motion)     # warm-up
        best = math.inf
        for _ in range(repeats):
            solver = de_kat_solver(n)
            t0 = time.perf_counter()
            solver.run(h0, u0, duration, motion=motion)
            best = min(best, time.perf_counter() - t0)
        steps = solver.steps
        per_step = best / steps
        rows.append([f"{fill:g} m", n, f"{duration:.0f}", f"{steps:,}",
                     f"{duration / steps * 1e3:.2f}", f"{best:.3f}", f"{duration / best:,.0f}",
                     f"{n * steps / best / 1e6:.2f}", f"{solver.max_courant:.3f}"])

        # The same run advanced in short calls, as a coupled ship integrator would call it.
        call_dt = 0.1
        n_calls = int(round(duration / call_dt))
        wall = math.inf
        for _ in range(repeats):
            solver = de_kat_solver(n)
            h, u = h0, u0
            t0 = time.perf_counter()
            for c in range(n_calls):
                h, u = solver.run(h, u, (c + 1) * call_dt, motion=motion, t_start=c * call_dt)
            wall = min(wall, time.perf_counter() - t0)
        # Cost of a call beyond its steps: calls of one tiny step each, minus one step's cost.
        n_tiny = 500 if quick else 2000
        tiny = math.inf
        for _ in range(repeats):
            solver_tiny = de_kat_solver(n)
            h, u = h0, u0
            t0 = time.perf_counter()
            for c in range(n_tiny):
                h, u = solver_tiny.run(h, u, (c + 1) * 1e-6, motion=motion, t_start=c * 1e-6)
            tiny = min(tiny, (time.perf_counter() - t0) / n_tiny)
        overhead = tiny - per_step
        coupled_rows.append([f"{fill:g} m", f"{call_dt:g}", f"{n_calls:,}", f"{solver.steps:,}",
                             f"{wall:.3f}", f"{duration / wall:,.0f}", f"{tiny * 1e6:.0f}",
                             f"{overhead * 1e6:.0f}"])
    print_table(
        "3a. de Kat compartment, one Glimm1D.run call for 600 s: real-time factor "
        f"(best of {repeats})",
        ["fill", "cells", "sim s", "steps", "mean dt ms", "wall s", "real-time x",
         "Mcell*steps/s", "max Courant"],
        rows,
        "31.76 m wide, floor_z -4.8 m, roll 3 deg, period 10.1 s, ramp 20 s, from rest upright; "
        "real-time x = simulated s / wall s.")
    print_table(
        "3b. The same 600 s advanced in calls of 0.1 s of Glimm1D.run (as a coupled time loop "
        f"would; best of {repeats})",
        ["fill", "call dt s", "calls", "steps", "wall s", "real-time x", "us/1-step call",
         "overhead us/call"],
        coupled_rows,
        "us/1-step call = wall per call of run() over a 1e-6 s interval (one step); overhead/call "
        "= that minus the wall\nper step of the single 600 s call in 3a: the Python side of run() "
        "(checks, copies, motion table, kernel entry).")


# --------------------------------------------------------------------------------------------
# 4. Where the time of a step goes
# --------------------------------------------------------------------------------------------
def bench_breakdown(quick):
    n = 128
    fill = 4.0
    duration = 300.0 if quick else 600.0
    record_dt = 1.0 if quick else 0.25
    motion = de_kat_motion()
    solver = de_kat_solver(n)
    h0, u0 = solver.hydrostatic_state(fill_depth=fill, motion=TankMotion())

    # Whole step, in situ: one Glimm1D.run call (600 s, so the Python wrapper is negligible), with
    # and without the volume correction.
    def advance(correction):
        solver = Glimm1D(n, TANK_WIDTH, g=GRAVITY, floor_z=FLOOR_Z, volume_correction=correction)
        t0 = time.perf_counter()
        solver.run(h0, u0, duration, motion=motion)
        return time.perf_counter() - t0, solver.steps

    advance(True)
    whole = {}
    for correction in (True, False):
        best = math.inf
        for _ in range(2 if quick else 3):
            wall, steps = advance(correction)
            best = min(best, wall)
        whole[correction] = best / (n * steps) * 1e9     # ns per cell*step

    # Record states along the same run and replay each phase of a step on them.
    times = np.arange(0.0, duration + 0.5 * record_dt, record_dt)
    history = de_kat_solver(n).solve(h0, u0, times, motion=motion)
    depths = np.ascontiguousarray(history.depth[1:])
    velocities = np.ascontiguousarray(history.velocity[1:])
    motions = np.ascontiguousarray(motion.table(times[1:])[:, 1:6])
    n_snap = depths.shape[0]
    thetas = np.array([k.van_der_corput_kernel(i + 1, 5, 3) for i in range(n_snap)])
    m = n_snap * n                                   # cell*steps replayed
    mf = FACES_SOLVED_PER_CELL * m                   # Riemann problems solved
    hl, ul, hr, ur, gs = (np.empty(mf) for _ in range(5))
    xi = np.empty(m)
    chosen = np.empty(m, dtype=np.int64)
    root_g_all = np.empty((n_snap, n))
    ratio_all = np.empty((n_snap, n))
    wall_bc = k.BOUNDARY_WALL
    _riemann_inputs(depths, velocities, motions, thetas, solver.cell_y, solver.cell_width,
                    solver.floor_z, solver.g, solver._weights, solver.cfl, wall_bc, hl, ul, hr,
                    ur, gs, chosen, xi, root_g_all, ratio_all)
    hs, us, h_out, u_out = (np.empty(mf) for _ in range(4))
    _phase_star(1, hl, ul, hr, ur, gs, hs, us)
    _phase_sample(1, chosen, hl, ul, hr, ur, gs, hs, us, xi, solver.dry_depth, h_out, u_out)
    sampled_h = h_out[:m].reshape(n_snap, n).copy()
    sampled_u = u_out[:m].reshape(n_snap, n).copy()
    targets = depths.sum(axis=1) * solver.cell_width
    fh, fu, fh2, fu2 = (np.empty(mf) for _ in range(4))
    reps = max(1, int((0.5e6 if quick else 2e6) / m))
    repeats = 3 if quick else 5
    g_, w_ = solver.g, solver._weights
    phases = [
        ("forcing_fields + sqrt(G), f/sqrt(G)",
         lambda: _phase_forcing(reps, depths, velocities, motions, solver.cell_y, solver.floor_z,
                                g_, w_, root_g_all, ratio_all)),
        (f"_face_problem x{FACES_SOLVED_PER_CELL} (neighbour in frame)",
         lambda: _phase_faces(reps, depths, velocities, root_g_all, ratio_all,
                              solver.cell_width, wall_bc, fh, fu, fh2, fu2)),
        (f"star_state_kernel x{FACES_SOLVED_PER_CELL}",
         lambda: _phase_star(reps, hl, ul, hr, ur, gs, h_out, u_out)),
        (f"max_wave_speed_kernel x{FACES_SOLVED_PER_CELL}",
         lambda: _phase_speed(reps, hl, ul, hr, ur, gs, hs, us)),
        ("sample_star_kernel x1 + dry/finite checks",
         lambda: _phase_sample(reps, chosen, hl, ul, hr, ur, gs, hs, us, xi, solver.dry_depth,
                               h_out, u_out)),
    ]
    timed = []
    for label, fn in phases:
        fn()
        timed.append((label, best_time(fn, repeats) / (reps * m) * 1e9))
    vol = {}
    for correct in (True, False):
        _phase_volume(1, sampled_h, sampled_u, targets, solver.cell_width, correct)
        vol[correct] = best_time(lambda: _phase_volume(reps, sampled_h, sampled_u, targets,
                                                       solver.cell_width, correct),
                                 repeats) / (reps * m) * 1e9
    timed.append(("correct_volume", vol[True] - vol[False]))
    total = sum(ns for _, ns in timed)
    rows = [[label, f"{ns:.1f}", f"{100 * ns / total:.0f} %"] for label, ns in timed]
    rows.append(["sum of the phases (isolated)", f"{total:.1f}", "100 %"])
    sh, su, sh2, su2 = (np.empty(mf) for _ in range(4))

    def fn():
        _phase_faces_scalar(reps, depths, velocities, root_g_all, ratio_all, solver.cell_width,
                            wall_bc, sh, su, sh2, su2)

    fn()
    ns = best_time(fn, repeats) / (reps * m) * 1e9
    same = all(np.array_equal(a, b) for a, b in ((fh, sh), (fu, su), (fh2, sh2), (fu2, su2)))
    rows.append([f"  cf. face states from scalars{'' if same else ' (differ: dry cells?)'}",
                 f"{ns:.1f}",
                 ""])
    rows.append(["whole step, in situ (Glimm1D.run)", f"{whole[True]:.1f}",
                 f"{100 * whole[True] / total:.0f} %"])
    rows.append(["  same, volume_correction=False", f"{whole[False]:.1f}",
                 f"{100 * whole[False] / total:.0f} %"])
    paths = classify_paths(hl, ul, hr, ur, gs)
    shares = ", ".join(f"{p} {100 * paths[p].mean():.1f} %" for p in
                       ("dry", "dry middle", "trivial", "2-rarefaction", "Newton"))
    print_table(
        f"4. Where a step goes: de Kat 4 m, {n} cells, {duration:.0f} s, roll 3 deg at 10.1 s "
        f"(ns per cell*step; phases replayed on {n_snap:,} recorded states)",
        ["phase", "ns/cell*step", "share of sum"],
        rows,
        [f"Riemann problems solved in the run, by star_state branch: {shares}.",
         f"A step solves {FACES_SOLVED_PER_CELL} Riemann problems per cell (both faces, so dt "
         "does not depend on theta) and samples 1.",
         "Phases: each timed alone over all recorded states (best of %d); 'cf. face states from "
         "scalars' builds the" % repeats,
         "same face states as _face_problem by calling _neighbour_in_frame on scalars. The in-situ "
         "rows are one",
         f"Glimm1D.run of {duration:.0f} s / (cells*steps); isolated phases overlap less well than "
         "in the real loop, so the",
         "sum can exceed the in-situ step."])


# --------------------------------------------------------------------------------------------
def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="smaller problems and fewer repeats (under ~30 s)")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:
        affinity = os.cpu_count()
    print("sloshroll sloshing benchmark" + (" (--quick)" if args.quick else ""))
    print(f"machine : processor={platform.processor()!r} cpu={cpu_model()!r} "
          f"({platform.machine()}, {platform.system()} {platform.release()})")
    print(f"nproc   : {os.cpu_count()} (usable {affinity}); all timings single-threaded")
    print(f"python  : {platform.python_version()}  numba {numba.__version__}  "
          f"numpy {np.__version__}")
    print(f"solver  : {source_digest()}")
    sys.stdout.flush()
    bench_riemann(args.quick)
    bench_scaling(args.quick)
    bench_realtime(args.quick)
    bench_breakdown(args.quick)
    print(f"\ntotal benchmark time {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
