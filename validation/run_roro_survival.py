"""Survivability of the damaged numerical Ro-Ro of Vassalos & Letizia in JONSWAP beam seas: for
each significant wave height, seeded one-hour realisations of a damage scenario (roro-s1, -s2,
-s3), the fraction that capsize and the water they carry on deck.

Reference: Vassalos & Letizia's numerical Ro-Ro (Lpp 126.1 m, KG 9.86 m) sits on the
survivability boundary found in model tests at Hs 2.45 m, Tz 6.0 s; with the penetration
notch (s3) water hardly builds up on deck, scenario 2 accumulates more, scenario 1's trapped
hold water lets the ship carry more water
on deck before it capsizes. The capsize criterion is the Stockholm Agreement's (roll beyond
30 deg, or a 3-minute mean heel beyond 20 deg).
Cost (measured on 2 cores, 2 workers): at the seed's KG every realisation capsizes within a
minute of the damage, 9 heights x 10 seeds of one hour in 88 s; at KG 8.5 m a survivor runs
its whole duration at about 25x real time: 9 heights x 4 seeds of 20 minutes in 9 minutes.
Run:  python validation/run_roro_survival.py [--case roro-s2] [--kg 9.86] [--hs 1:5:0.5]
          [--seeds 10] [--duration 3600] [--workers 2]
      (the figure's second sweep: --kg 8.5 --hs 1:5:0.5 --seeds 4 --duration 1200
       --min-exposure 1180, flagged short of MSC.141(76)'s 30 min in its archive)
      then python validation/plot_roro_survival.py
"""
import argparse
import time
from pathlib import Path

from coupling.case import load_case
from coupling.run.survival import case_at_kg, run_survival
from coupling.survival.outcomes import MSC141_EXPOSURE_S
from coupling.survival.summary import summarise, summary_table

OUTPUT = Path(__file__).parent / "output"


def heights_of(text):
    start, stop, step = (float(x) for x in text.split(":"))
    return [round(start + i * step, 9) for i in range(int(round((stop - start) / step)) + 1)]


def archive_name(case_name, kg):
    return OUTPUT / f"{case_name}-kg{kg:.2f}-survival.h5"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", default="roro-s2")
    parser.add_argument("--kg", type=float, default=None, help="KG above the keel, m "
                        "(default: the case's, the seed's 9.86 m)")
    parser.add_argument("--hs", default="1:5:0.5", help="A:B:STEP, m")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--duration", type=float, default=3600.0, help="s per realisation")
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--min-exposure", type=float, default=MSC141_EXPOSURE_S,
                        help="least time after the damage, s (default MSC.141(76)'s 1800; a "
                             "shorter sweep is flagged short in its archive)")
    args = parser.parse_args()
    case = load_case(args.case)
    if args.kg is not None and args.kg != case.ship.vcg_m:
        case = case_at_kg(case, args.kg)         # and its roll period re-estimated
    OUTPUT.mkdir(exist_ok=True)
    output = archive_name(case.name, case.ship.vcg_m)
    start = time.perf_counter()
    rows = run_survival(case, heights_of(args.hs), args.seeds, args.duration, output,
                        workers=args.workers, minimum_exposure=args.min_exposure,
                        progress=lambda done, total: print(f"  {done}/{total} realisations "
                                                           f"({time.perf_counter() - start:.0f} "
                                                           "s)", flush=True))
    print(f"{case.name} at KG {case.ship.vcg_m:g} m: {len(rows)} realisations of "
          f"{args.duration:g} s in {time.perf_counter() - start:.0f} s wall")
    print("\n".join(summary_table(summarise(rows))))
    print(f"archive: {output}")


if __name__ == "__main__":
    main()
