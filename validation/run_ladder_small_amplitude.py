"""How far shallow water (swe1d) departs from linear potential flow (multimodal) in the de Kat
compartment at 1, 4 and 16 m, at small amplitude and as the amplitude grows: coupled roll decays
from 2, 5 and 10 deg, and roll RAOs in regular beam waves of 0.5 m and 2 m height.

Reference: the linear multimodal model (docs/model-ladder.md: 8 antisymmetric modes, exact
finite-depth dispersion, potential-flow loads) is the small-amplitude reference at every fill;
shallow water is exact only as h/b -> 0 and keeps its bores. The de Kat tanker of the built-in
cases (310.2 m equivalent hull, radiation memory), the water added to the 202,600 t.
Cost: 18 decays of 150 s and 12 RAO sweeps of 9 periods (8-12 s, no refinement, each period
run to a steady state), about 10 minutes on two cores once the BEM tables are cached.
Run:  python validation/run_ladder_small_amplitude.py [-o validation/output/ladder] [--workers N]
It prints the two tables and writes ladder.json in the output folder.
"""
import argparse
import json
import logging
import math
from pathlib import Path

import numpy as np

from coupling.case import load_case, with_overrides
from coupling.run.rao import SWEEP_VARIABLES, rao_point_function
from coupling.run.analysis import amplitude_after_cycles
from coupling.run.scenario import run_decay
from coupling.run.sweep import run_sweep

FILLS = ("dekat-1m", "dekat-4m", "dekat-16m")
MODELS = ("multimodal", "swe1d")
HEELS_DEG = (2.0, 5.0, 10.0)
HEIGHTS_M = (0.5, 2.0)
PERIODS_S = tuple(np.arange(8.0, 12.01, 0.5))


def decays(duration):
    rows = []
    for name in FILLS:
        for heel in HEELS_DEG:
            for model in MODELS:
                case = with_overrides(load_case(name), fluid__model=model,
                                      decay__roll0_deg=heel, decay__duration_s=duration)
                decay = run_decay(case).decay
                rows.append({"case": name, "model": model, "roll0_deg": heel,
                             "first_period_s": decay.first_period,
                             "after_two_cycles_ratio": amplitude_after_cycles(decay)
                             / math.radians(heel)})
    return rows


def raos(folder, workers):
    rows = []
    for name in FILLS:
        for height in HEIGHTS_M:
            for model in MODELS:
                case = with_overrides(load_case(name), fluid__model=model,
                                      waves__height_m=height)
                output = folder / f"{name}-{model}-H{height:g}-rao.h5"
                sweep = run_sweep(rao_point_function(case, height), list(PERIODS_S), output,
                                  variables=SWEEP_VARIABLES, case=case.to_toml(),
                                  fluid_model=model, sequence_start=case.fluid.sequence_start,
                                  attributes={"scenario": "rao", "wave_height_m": height},
                                  workers=workers, refine_variable=None)
                for r in sweep:
                    rows.append({"case": name, "model": model, "wave_height_m": height,
                                 "period_s": float(r["period"]), "status": str(r["status"]),
                                 "roll_rao_deg_per_m": float(r["roll_rao_deg_per_m"])})
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="validation/output/ladder")
    parser.add_argument("--workers", type=int, default=None, help="default: all cores")
    parser.add_argument("--duration", type=float, default=150.0, help="decays, s")
    args = parser.parse_args()
    logging.basicConfig(level=logging.ERROR, format="%(levelname)s: %(message)s")
    folder = Path(args.output)
    folder.mkdir(parents=True, exist_ok=True)
    decay_rows = decays(args.duration)
    print("decays: first period (s) and roll after two cycles / initial heel")
    print(f"{'case':10s} {'heel':>5s} {'multimodal s':>13s} {'swe1d s':>8s} {'diff %':>7s} "
          f"{'multimodal':>11s} {'swe1d':>6s}")
    for name in FILLS:
        for heel in HEELS_DEG:
            m, s = (next(r for r in decay_rows if r["case"] == name and r["model"] == model
                         and r["roll0_deg"] == heel) for model in MODELS)
            print(f"{name:10s} {heel:5.1f} {m['first_period_s']:13.3f} {s['first_period_s']:8.3f} "
                  f"{100 * (s['first_period_s'] / m['first_period_s'] - 1):7.2f} "
                  f"{m['after_two_cycles_ratio']:11.3f} {s['after_two_cycles_ratio']:6.3f}")
    rao_rows = raos(folder, args.workers)
    print("RAOs: roll RAO (deg/m) against period, multimodal / swe1d")
    for name in FILLS:
        for height in HEIGHTS_M:
            pairs = []
            for period in PERIODS_S:
                m, s = (next(r for r in rao_rows if r["case"] == name and r["model"] == model
                             and r["wave_height_m"] == height
                             and abs(r["period_s"] - period) < 1e-9) for model in MODELS)
                pairs.append(f"{period:g}: {m['roll_rao_deg_per_m']:.2f}/"
                             f"{s['roll_rao_deg_per_m']:.2f}")
            print(f"{name:10s} H {height:g} m  " + "  ".join(pairs))
    (folder / "ladder.json").write_text(json.dumps({"decays": decay_rows, "raos": rao_rows},
                                                   indent=1))
    print(f"ladder.json in {folder}")


if __name__ == "__main__":
    main()
