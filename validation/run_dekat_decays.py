"""de Kat (1996) roll decays from 10 deg: intact and with the compartment filled 1 m, 4 m, 16 m,
under every applicable fluid model, coupled sway-heave-roll.

Reference: de Kat (1996), MARIN tanker model tests (validation README). Observations:
intact decay well predicted, period ~10 s; 16 m: natural period ~1 s longer than intact, no
sloshing; 1 m: monotonic decay, the period falling from ~11 s toward 10 s, more damping than the
quasi-static model gives; 4 m: very fast decay over the first two cycles, then beat-type
behaviour, the period growing after the first cycle. One ship for every fill (the built-in
dekat-tanker: the 310.2 m equivalent hull from offsets, radiation memory), never tuned per case.

Cost: 16 runs of 300 s simulated, about 45 s on one core once the hull's BEM tables for the
four loaded drafts are cached; about 20 s more per draft the first time.
Run:  python validation/run_dekat_decays.py [-o validation/output/dekat_decays]
      [--radiation single-period]   (memory, the cases' default, otherwise)
      [--loading water-included]    (water-added, the cases' default, otherwise)
      [--scheme conservative]       (the tanks' shallow-water scheme; glimm otherwise)
      [--models swe1d,quasi-static,frozen]  (only these fluid models of the table)
Then: python validation/plot_dekat_decays.py [-i validation/output/dekat_decays]
It writes one archive per run (CASE-MODEL-decay.h5) and summary.json, and prints the table.
"""
import argparse
import logging
from pathlib import Path

from coupling.validation.suite import (DECAY_RUNS, add_model_options, decay_checks, run_decays,
                                       selected_runs)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="validation/output/dekat_decays")
    parser.add_argument("--duration", type=float, default=300.0, help="s (default 300)")
    add_model_options(parser)
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s: %(message)s")
    rows = run_decays(Path(args.output), selected_runs(DECAY_RUNS, args.models), args.duration,
                      radiation=args.radiation, loading=args.loading, scheme=args.scheme)
    print(f"{'case':13s} {'model':13s} {'period s':>9s} {'first periods s':>24s} "
          f"{'amp 2 cyc deg':>13s} {'a':>7s} {'b 1/rad':>8s}")
    for row in rows:
        if "period_s" not in row:
            print(f"{row['case']:13s} {row['model']:13s} decay analysis failed: "
                  f"{row['decay_error']}")
            continue
        print(f"{row['case']:13s} {row['model']:13s} {row['period_s']:9.3f} "
              f"{' '.join(f'{p:5.2f}' for p in row['periods_s']):>24s} "
              f"{row['amplitude_after_two_cycles_deg']:13.2f} {row['a']:7.4f} "
              f"{row['b_per_rad']:8.3f}")
    for check in decay_checks(rows):
        print(f"{check.verdict:5s} {check.observation}: {check.measured}")
    print(f"archives and summary.json in {args.output}")


if __name__ == "__main__":
    main()
