"""Strip theory against Capytaine's 3-D panel method for the de Kat tanker in beam seas: sway,
heave and roll added mass and damping and the wave excitation, 16 m draft, roll about KG 10 m.

Reference: strip theory (``ship.strip_stations.hull_hydrodynamics``, 2-D Frank close-fit on each
station) is the slender-body limit of the 3-D problem (Newman 1977, "Marine Hydrodynamics",
sec. 7.9); Capytaine (``ship.bem3d``, 3-D free-surface Green function, irregular frequencies
removed with a waterplane lid) solves the same linear problem without that approximation. For
this hull (L/B = 6.6) they should differ by the 3-D flow round the ends, an effect of order
B/L ~ 15 %, most in heave and at the long periods. The table prints both and the ratio
3-D / strip; ``--convergence`` repeats two periods on coarser and finer meshes.
Needs: pip install -e '.[bem]'.
Cost (measured, one core): 4 min at the default mesh (80 x 48 panels: 3888 hull + 2480 lid,
30 s a period, 8 periods), another 4 min for --convergence (the 100 x 60 mesh, 9960 panels,
takes 90 s a period and ~5 GB of memory).
Run:  OMP_NUM_THREADS=1 python validation/run_strip_vs_3d.py [--convergence]
"""
import argparse
import logging
import math
import time

import numpy as np

from ship import builtin_hull
from ship.bem3d import hull_hydrodynamics_3d, hull_mesh
from ship.strip_stations import hull_hydrodynamics

DRAFT, KG = 16.0, 10.0          # m above the keel
PERIODS = np.array([6.0, 7.0, 8.0, 9.0, 10.0, 12.0, 14.0, 16.0])   # s
CONVERGENCE_PERIODS = np.array([7.0, 12.0])
CONVERGENCE_MESHES = [(40, 32), (60, 40), (80, 48), (100, 60)]
# (label, unit, scale, getter on (added, damping, excitation) at one frequency)
QUANTITIES = [
    ("A22", "t", 1e3, lambda a, b, x: a[0, 0]),
    ("A33", "t", 1e3, lambda a, b, x: a[1, 1]),
    ("A44", "t m2", 1e3, lambda a, b, x: a[2, 2]),
    ("A24", "t m", 1e3, lambda a, b, x: a[0, 2]),
    ("B22", "t/s", 1e3, lambda a, b, x: b[0, 0]),
    ("B33", "t/s", 1e3, lambda a, b, x: b[1, 1]),
    ("B44", "t m2/s", 1e3, lambda a, b, x: b[2, 2]),
    ("|F2|", "kN/m", 1e3, lambda a, b, x: abs(x[0])),
    ("|F3|", "kN/m", 1e3, lambda a, b, x: abs(x[1])),
    ("|F4|", "kN m/m", 1e3, lambda a, b, x: abs(x[2])),
]


def values(coefficients, index):
    added, damping, excitation = coefficients
    return np.array([get(added[index], damping[index], excitation[index]) / scale
                     for _, _, scale, get in QUANTITIES])


def print_comparison(periods, strip, bem):
    print("Strip theory (S) and 3-D panel method (3D); per m of wave amplitude for |F|; "
          "F4 and the roll terms about KG")
    for start in range(0, len(QUANTITIES), 4):
        block = QUANTITIES[start:start + 4]
        print(f"{'T s':>5s} " + " ".join(f"{name + ' S':>11s} {name + ' 3D':>11s}"
                                         for name, *_ in block))
        print(f"{'':>5s} " + " ".join(f"{'[' + unit + ']':>23s}" for _, unit, *_ in block))
        for i, period in enumerate(periods):
            s, b = values(strip, i), values(bem, i)
            print(f"{period:5.1f} " + " ".join(f"{s[k]:11.4g} {b[k]:11.4g}"
                                               for k in range(start, start + len(block))))
        print()
    print("Ratio 3-D / strip")
    print(f"{'T s':>5s} {'omega':>6s} " + " ".join(f"{name:>6s}" for name, *_ in QUANTITIES))
    for i, period in enumerate(periods):
        ratio = values(bem, i) / values(strip, i)
        print(f"{period:5.1f} {2 * math.pi / period:6.3f} "
              + " ".join(f"{r:6.3f}" for r in ratio))
    phase = np.angle(bem[2] / strip[2])
    print("\nExcitation phase 3-D minus strip (rad), F2 F3 F4:")
    for period, p in zip(periods, phase):
        print(f"{period:5.1f} " + " ".join(f"{v:+7.3f}" for v in p))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--length-panels", type=int, default=80)
    parser.add_argument("--girth-panels", type=int, default=48)
    parser.add_argument("--periods", type=float, nargs="+", default=list(PERIODS))
    parser.add_argument("--convergence", action="store_true",
                        help=f"also the meshes {CONVERGENCE_MESHES} at T = "
                             f"{list(CONVERGENCE_PERIODS)} s")
    parser.add_argument("--skip-table", action="store_true", help="only the convergence study")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    hull = builtin_hull("dekat-tanker")
    hydrostatics = hull.hydrostatics(DRAFT)
    print(f"de Kat tanker: L = {hull.length:g} m, draft {DRAFT:g} m, KG {KG:g} m, "
          f"displacement volume {hydrostatics.volume:.0f} m3; beam seas from starboard")

    if not args.skip_table:
        periods = np.array(args.periods)
        omega = 2 * math.pi / periods
        strip = hull_hydrodynamics(hull, DRAFT, omega, KG)
        mesh = hull_mesh(hull, DRAFT, args.length_panels, args.girth_panels)
        start = time.perf_counter()
        bem = hull_hydrodynamics_3d(hull, DRAFT, omega, KG, mesh=mesh)
        elapsed = time.perf_counter() - start
        print(f"3-D mesh {args.length_panels} x {args.girth_panels}: {mesh[0].nb_faces} hull + "
              f"{mesh[1].nb_faces} lid panels, {elapsed:.0f} s for {len(periods)} periods\n")
        print_comparison(periods, strip, bem)

    if args.convergence:
        omega = 2 * math.pi / CONVERGENCE_PERIODS
        strip = hull_hydrodynamics(hull, DRAFT, omega, KG)
        print("\nMesh convergence, ratio 3-D / strip (strip theory fixed, 64 panels a section)")
        print(f"{'mesh':>8s} {'panels':>7s} {'s':>5s} {'T s':>5s} "
              + " ".join(f"{name:>6s}" for name, *_ in QUANTITIES))
        for nx, ng in CONVERGENCE_MESHES:
            mesh = hull_mesh(hull, DRAFT, nx, ng)
            start = time.perf_counter()
            bem = hull_hydrodynamics_3d(hull, DRAFT, omega, KG, mesh=mesh)
            elapsed = time.perf_counter() - start
            for i, period in enumerate(CONVERGENCE_PERIODS):
                ratio = values(bem, i) / values(strip, i)
                print(f"{nx:>3d} x {ng:<3d} {mesh[0].nb_faces + mesh[1].nb_faces:7d} "
                      f"{elapsed:5.0f} {period:5.1f} " + " ".join(f"{r:6.3f}" for r in ratio))


if __name__ == "__main__":
    main()
