"""The seed's three damage scenarios of the numerical Ro-Ro side by side: roro-s1 (vehicle-deck
damage, the hold intact with its 4,041 t of water), roro-s2 (damage above and below the
bulkhead deck), roro-s3 (as s2 with the penetration notch between deck and hold), each in
seeded realisations of the seed's sea (JONSWAP Hs 2.45 m, Tz 6.0 s, beam) at the seed's KG
(9.86 m) and at a lower one (8.5 m, where the flooded ship keeps upright stability).

Reference (Vassalos & Letizia): with the notch (s3) water hardly builds up on deck; s2
accumulates more than s3; in s1 the trapped hold water makes the ship more stable, so it
carries more water on deck before it capsizes; in s2 the hold water flows out as the ship
heels before capsizing. The table gives, per scenario and KG: how many realisations capsized,
their mean time to capsize after the damage, the water on deck (asymptotic mean height; the
mean height over the last minute before a capsize; the largest volume).
Cost (measured on 2 cores, 2 workers): about 7 minutes (the capsized realisations stop early;
a 30-minute survivor takes about 80 s).
Run:  python validation/run_roro_scenarios.py [--seeds 5] [--duration 1800] [--workers 2]
"""
import argparse
import time
from pathlib import Path

from coupling.case import load_case
from coupling.run.survival import case_at_kg, run_survival
from coupling.survival.summary import finite_mean as mean

OUTPUT = Path(__file__).parent / "output"
SCENARIOS = ("roro-s1", "roro-s2", "roro-s3")
KGS = (9.86, 8.5)
SEED_HS = 2.45

def flagged_for_volume(row):
    """Whether a realisation's status flags its water volume (``coupling.dynamics.trust``)."""
    status = str(row["status"])
    return "unreliable" in status and ("volume correction" in status or "regression" in status)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--duration", type=float, default=1800.0, help="s per realisation")
    parser.add_argument("--workers", type=int, default=None)
    args = parser.parse_args()
    OUTPUT.mkdir(exist_ok=True)
    lines = [f"{'case':8s} {'KG m':>5s} {'capsized':>8s} {'t capsize s':>11s} "
             f"{'deck asympt. m':>14s} {'deck before capsize m':>21s} {'deck max m3':>11s} "
             f"{'hold end m3':>11s} {'mean heel deg':>13s} {'vol. corr.':>10s} "
             f"{'unreliable':>10s} {'for volume':>10s}"]
    for kg in KGS:
        for name in SCENARIOS:
            case = load_case(name)
            if kg != case.ship.vcg_m:
                case = case_at_kg(case, kg)      # and its roll period re-estimated
            start = time.perf_counter()
            rows = run_survival(case, [SEED_HS], args.seeds, args.duration,
                                OUTPUT / f"{name}-kg{kg:.2f}-scenario.h5", workers=args.workers)
            print(f"{name} KG {kg:g}: {len(rows)} realisations in "
                  f"{time.perf_counter() - start:.0f} s", flush=True)
            capsized = [r for r in rows if r["capsized"]]
            lines.append(
                f"{name:8s} {kg:5.2f} {len(capsized):4d}/{len(rows):<3d} "
                f"{mean([r['time_to_capsize_s'] for r in capsized]):11.0f} "
                f"{mean([r['deck_water_height_asymptotic_m'] for r in rows]):14.3f} "
                f"{mean([r['deck_water_height_before_capsize_m'] for r in capsized]):21.3f} "
                f"{mean([r['deck_water_volume_max_m3'] for r in rows]):11.0f} "
                f"{mean([r['hold_water_volume_final_m3'] for r in rows]):11.0f} "
                f"{mean([r['mean_heel_deg'] for r in rows]):13.2f} "
                f"{max(r['volume_correction'] for r in rows):10.3f} "
                f"{sum('unreliable' in str(r['status']) for r in rows):10d} "
                f"{sum(flagged_for_volume(r) for r in rows):10d}")
    print(f"Hs {SEED_HS} m, Tz 6.0 s, {args.seeds} seeds from 1, {args.duration:g} s each; "
          "means over the realisations (deck before capsize and t capsize: over the capsized); "
          "vol. corr.: the largest fraction of the deck's Glimm water the volume correction "
          "handed back (0 for the conservative deck); unreliable: realisations whose status is "
          "flagged, for any reason, and for the volume (a Glimm correction above 5 %, or a "
          "conservative correction beyond the dry-depth clipping)")
    print("\n".join(lines))

if __name__ == "__main__":
    main()
