"""de Kat (1996) roll and heave RAOs in regular beam waves, 8-12 s at 2 m and 3 m wave height:
intact, and the compartment filled 1 m, 4 m (quasi-static and shallow water) and 16 m
(quasi-static and the first-mode oscillator), coupled sway-heave-roll.

Reference: de Kat (1996), MARIN tanker tests (validation README): roll RAO at 4 m - the water
acts as a well-tuned anti-roll tank over the whole range; heave RAO predicted well for all
fills, heave falling as the fluid mass grows. Every period is run from rest until the roll
amplitude of the last two five-period windows agrees within 1 % (at most 80 periods); the grid
(0.25 s) is bisected around each roll peak.
Cost: about 250 coupled runs, 10 minutes on two cores (measured), plus about 20 s per loaded
draft the first time, to solve and cache the hull's BEM tables.
Run:  python validation/run_dekat_raos.py [-o validation/output/dekat_raos] [--workers N]
      [--radiation single-period]   (memory, the cases' default, otherwise)
      [--loading water-included]    (water-added, the cases' default, otherwise)
      [--scheme conservative]       (the tanks' shallow-water scheme; glimm otherwise)
      [--models swe1d]              (only these fluid models of the table)
Then: python validation/plot_dekat_raos.py [-i validation/output/dekat_raos]
Rerunning resumes: finished periods are kept.
"""
import argparse
import logging
from pathlib import Path

from coupling.validation.suite import RAO_RUNS, add_model_options, rao_checks, run_raos, selected_runs


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="validation/output/dekat_raos")
    parser.add_argument("--workers", type=int, default=None, help="default: all cores")
    add_model_options(parser)
    args = parser.parse_args()
    logging.basicConfig(level=logging.ERROR, format="%(levelname)s: %(message)s")
    results = run_raos(Path(args.output), selected_runs(RAO_RUNS, args.models),
                       workers=args.workers, radiation=args.radiation, loading=args.loading,
                       scheme=args.scheme)
    print(f"{'case':13s} {'model':13s} {'H m':>4s} {'peak roll deg/m':>15s} {'at s':>6s} "
          f"{'mean heave 8-12 s':>17s} {'failed':>6s}")
    for (name, model, height), rows in results.items():
        done = [r for r in rows if str(r["status"]).startswith("done")]
        peak = max(done, key=lambda r: r["roll_rao_deg_per_m"])
        inside = [r["heave_rao"] for r in done if 8.0 <= r["period"] <= 12.0]
        print(f"{name:13s} {model:13s} {height:4.1f} {peak['roll_rao_deg_per_m']:15.3f} "
              f"{peak['period']:6.2f} {sum(inside) / len(inside):17.3f} "
              f"{len(rows) - len(done):6d}")
    for check in rao_checks(results):
        print(f"{check.verdict:5s} {check.observation}: {check.measured}")
    print(f"archives and rao_summary.json in {args.output}")


if __name__ == "__main__":
    main()
