"""The seed's three damage scenarios of the numerical Ro-Ro side by side, at the seed's KG
(9.86 m), on the hull with a side flare F above the design waterline (0.3, the built-in cases,
and 0.2), under both readings of the seed's wave period, in seeded realisations of 30 minutes
after the damage: roro-s1 (vehicle-deck damage, the hold intact with the flooded ship's water),
roro-s2 (damage above and below the bulkhead deck), roro-s3 (as s2 with the penetration notch
between deck and hold).

Reference (Vassalos & Letizia): at Hs 2.45 m, "To" 6.0 s, KG 9.86 m the ship is on its
survivability boundary; it survives scenarios 1 and 3 to 1,000 s and capsizes in scenario 2
after several hundred seconds; with the notch (s3) water hardly builds up on deck; in s1 the
trapped hold water lets the ship carry more water on deck before it capsizes.

Both readings of "To = 6.0 s" run under the IMO MSC.141(76) protocol otherwise (the ship
heeled 1 deg towards the damage at the start, the damage after three intact roll periods,
42.3 s, then 30 minutes): `tz` - To read as the zero-crossing period, the cases' JONSWAP Tz
6.0 s (Tp 7.72 s); `msc141` - To read as a peak period, MSC.141(76)'s Tp = 4 sqrt(Hs) =
6.26 s at 2.45 m. F 0.2 is derived from the
built-in case: the same spaces with the vehicle deck placed again for 0.70 m freeboard at the
damage on that hull (8.064 m instead of 8.036 m), the openings cut at the new deck, scenario 1's
hold water the flooded ship's on that hull.

Per (flare, reading, scenario) the table gives the capsized fraction with its exact binomial
95 % interval, the time to capsize after the damage (median and range over the capsized), how
they capsized (the rule that fired, and how many towards the damage), the largest deck water
and the hold water at the end (median and range over all realisations).
Cost (measured on 2 cores, 2 workers, the machine shared with the test suite): the 12 rows of
10 seeds in 34 minutes; the capsized realisations stop within two minutes of simulated time, a
30-minute survivor takes about 4 minutes. The table of the last run: validation/README.md.
Run:  python validation/run_roro_scenarios.py [--seeds 10] [--flares 0.3,0.2]
          [--readings tz,msc141] [--kg 9.86] [--workers 2]
      the README's hold probe (3 seeds, 360 s after the damage, s2, F 0.3, msc141):
      python validation/run_roro_scenarios.py --scenarios roro-s2 --flares 0.3 \
          --readings msc141 --seeds 3 --after-damage 360 --hold-model swe2d [--no-clip]
      (and --no-clip alone: the quasi-static hold in a box)
"""
import argparse
import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.optimize import brentq
from scipy.stats import binomtest

from ship.seed_hulls import roro_damaged_position, roro_lower_hold, roro_vehicle_deck
from ship.catalogue import builtin_hull
from coupling.case import damage_time, load_case, with_overrides
from coupling.run.survival import case_at_kg, msc141_case, run_survival
from coupling.survival.outcomes import MSC141_EXPOSURE_S

OUTPUT = Path(__file__).parent / "output"
SCENARIOS = ("roro-s1", "roro-s2", "roro-s3")
SEED_HS = 2.45
AFTER_DAMAGE_S = 1800.0
BUILT_IN_FLARE = 0.3


def _moved(low, high, old, new):
    """(low, high) with every end at the old deck height ``old`` moved to ``new``."""
    return tuple(new if math.isclose(v, old, abs_tol=1e-9) else v for v in (low, high))


def case_at_flare(case, flare):
    """The built-in Ro-Ro ``case`` on the hull with side flare ``flare``: the vehicle deck (every
    floor and ceiling at its height) placed again for the damaged freeboard on that hull
    (``ship.seed_hulls.roro_vehicle_deck``), the side openings ending at the deck cut there
    (their bottom width, at the double bottom, kept; a trapezoid's width at a moved bottom grows
    with its sides' slope), the deck's openings at its new height with the damage's new width
    there, and an intact hold's water the flooded ship's on that hull, at rest upright."""
    if flare == case.ship.hull_flare:
        return case
    hull = builtin_hull(case.ship.hull, flare=flare)
    old = next(c.floor_above_keel_m for c in case.compartments if c.role == "deck")
    new = roro_vehicle_deck(hull)
    flooded = roro_damaged_position(hull).flood_volume
    hold = roro_lower_hold(hull)
    compartments = []
    for c in case.compartments:
        floor, ceiling = _moved(c.floor_above_keel_m, c.ceiling_above_keel_m, old, new)
        c = replace(c, floor_above_keel_m=floor, ceiling_above_keel_m=ceiling)
        if c.role == "hold" and c.fill_depth_m > 0.0:
            level = brentq(lambda z: hold.submerged(z, 0.0, 0.0)[0] - flooded,
                           floor + 1e-6, ceiling)
            c = replace(c, fill_depth_m=level - floor)
        compartments.append(c)
    side = [o for o in case.openings if o.plane == "side"]
    slope = 2.0 * math.tan(math.radians(side[0].side_angle_deg))
    deck_width = None
    openings = []
    for o in side:
        low, high = _moved(o.center_z_above_keel_m - 0.5 * o.height_m,
                           o.center_z_above_keel_m + 0.5 * o.height_m, old, new)
        width = o.width_m
        if not math.isclose(low, o.center_z_above_keel_m - 0.5 * o.height_m):
            width += slope * (new - old)              # its bottom edge is at the deck
            deck_width = width
        openings.append(replace(o, center_z_above_keel_m=0.5 * (low + high),
                                height_m=high - low, width_m=width))
    for o in case.openings:
        if o.plane != "side":                         # the notch, in the deck
            openings.append(replace(o, center_z_above_keel_m=new, width_m=deck_width))
    order = {o.name: k for k, o in enumerate(case.openings)}
    openings.sort(key=lambda o: order[o.name])
    case = replace(case, name=f"{case.name}-flare{flare:g}", compartments=tuple(compartments),
                   openings=tuple(openings))
    return with_overrides(case, ship__hull_flare=float(flare))      # and validated


def with_hold(case, model, clip):
    """``case`` with its hold on fluid model ``model`` (a shallow-water hold on the deck's grid
    across, 12 cells along) and its spaces cut to the shell or not (``clip``)."""
    if model != "quasi-static":
        case = replace(case, compartments=tuple(
            replace(c, model=model, cells=24, cells_x=12) if c.role == "hold" else c
            for c in case.compartments))
    if not clip:
        case = with_overrides(case, flooding__clip_to_hull=False)
    if model != "quasi-static" or not clip:
        case = replace(case, name=f"{case.name}-hold-{model}{'' if clip else '-box'}")
    return case


def scenario_case(name, flare, reading, kg, hold_model="quasi-static", clip=True):
    """A scenario's case at ``flare`` under ``reading`` ("tz" or "msc141") and KG ``kg`` (m),
    its hold on ``hold_model``, its spaces cut to the shell if ``clip``."""
    case = with_hold(case_at_flare(load_case(name), flare), hold_model, clip)
    if kg != case.ship.vcg_m:
        case = case_at_kg(case, kg)
    case = msc141_case(case)
    return case if reading == "msc141" else with_overrides(case, waves__period_rule="fixed")


def spread(values, digits=0):
    """'median (min-max)' of finite values, '-' if none."""
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return "-"
    return (f"{np.median(values):.{digits}f} ({min(values):.{digits}f}-"
            f"{max(values):.{digits}f})")


def capsize_rule(status):
    """The rule that ended a capsized run, from its status text."""
    for key, label in (("mean", "mean heel"), ("vanishing", "vanishing angle"),
                       ("30", "roll 30 deg")):
        if key in status:
            return label
    return "other"


def table_row(label, rows):
    capsized = [r for r in rows if int(r["capsized"])]
    n, k = len(rows), len(capsized)
    ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="exact")
    rules = {}
    for r in capsized:
        rule = capsize_rule(str(r["status"]))
        rules[rule] = rules.get(rule, 0) + 1
    towards = sum(int(r["capsize_towards_damage"] == 1) for r in capsized)
    mode = ", ".join(f"{v} {key}" for key, v in sorted(rules.items())) or "-"
    return (f"| {label} | {k}/{n} ({ci.low:.2f}-{ci.high:.2f}) | "
            f"{spread([float(r['time_to_capsize_s']) for r in capsized])} | "
            f"{mode}; {towards} towards the damage | "
            f"{spread([float(r['deck_water_volume_max_m3']) for r in rows])} | "
            f"{spread([float(r['hold_water_volume_final_m3']) for r in rows])} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--flares", default="0.3,0.2")
    parser.add_argument("--readings", default="tz,msc141")
    parser.add_argument("--kg", type=float, default=9.86, help="m above the keel")
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--scenarios", default=",".join(SCENARIOS))
    parser.add_argument("--after-damage", type=float, default=AFTER_DAMAGE_S,
                        help="s simulated after the damage (default 1800)")
    parser.add_argument("--hold-model", default="quasi-static",
                        choices=("quasi-static", "swe1d", "swe2d"),
                        help="the hold's fluid model (a probe; the cases' is quasi-static)")
    parser.add_argument("--no-clip", action="store_true",
                        help="the spaces as plain boxes, not cut to the shell (a probe)")
    args = parser.parse_args()
    OUTPUT.mkdir(exist_ok=True)
    lines = ["| F, reading, case | capsized (95 % interval) | t capsize after damage s, median "
             "(range) | capsize rule; side | largest deck water m3 | hold water at end m3 |",
             "| --- | --- | --- | --- | --- | --- |"]
    for flare in (float(f) for f in args.flares.split(",")):
        for reading in args.readings.split(","):
            for name in args.scenarios.split(","):
                case = scenario_case(name, flare, reading, args.kg, args.hold_model,
                                     not args.no_clip)
                duration = math.ceil(damage_time(case) + args.after_damage)
                start = time.perf_counter()
                rows = run_survival(case, [SEED_HS], args.seeds, duration,
                                    OUTPUT / f"{case.name}-kg{args.kg:.2f}-{reading}.h5",
                                    workers=args.workers,
                                    minimum_exposure=min(args.after_damage, MSC141_EXPOSURE_S))
                print(f"{case.name} {reading}: {len(rows)} realisations in "
                      f"{time.perf_counter() - start:.0f} s", flush=True)
                lines.append(table_row(f"{flare:g}, {reading}, {name}", rows))
    print(f"Hs {SEED_HS} m, KG {args.kg:g} m, {args.seeds} seeds from 1, "
          f"{args.after_damage:g} s after the damage; medians and ranges over the realisations "
          "(time to capsize: over the capsized)")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
