"""The validation suite: de Kat's (1996) figure set and the published observations as checks.

Three groups of runs, each writing archives, a figure and numbers:

* roll decays from 10 deg (intact, 1 m, 4 m, 16 m) under the applicable fluid models;
* roll and heave RAOs in regular beam waves over 8-12 s at 2 m and 3 m wave height;
* the first sloshing period of the tank against fill ratio h/b: linear theory, plain shallow
  water 2b/sqrt(gh), and the period the Glimm solver itself rings at.

``validate(folder, quick)`` runs them and returns the checks: the observation, the number the
runs give, pass or fail. ``quick`` shortens every run and thins the grids so the whole suite runs
inside the test suite; its checks are the same observations on coarser data.
"""
import json
import logging
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ship.constants import GRAVITY
from sloshing import Glimm1D
from sloshing.periods import linear_first_mode_period, swe_first_mode_period

from coupling.case import load_case, with_overrides
from coupling.dynamics.forced_tank import DEKAT_COMPARTMENT
from coupling.run.rao import SWEEP_VARIABLES, rao_point_function
from coupling.run.analysis import amplitude_after_cycles
from coupling.run.scenario import run_decay
from coupling.run.sweep import run_sweep
from coupling.validation.figures import decay_figure, rao_figure, ship_description, sloshing_figure

logger = logging.getLogger(__name__)

DECAY_RUNS = {
    "dekat-intact": ["frozen"],
    "dekat-1m": ["quasi-static", "oscillator", "multimodal", "swe1d", "frozen"],
    "dekat-4m": ["quasi-static", "oscillator", "multimodal", "swe1d", "frozen"],
    "dekat-16m": ["quasi-static", "oscillator", "multimodal", "swe1d", "frozen"],
}
QUICK_DECAY_RUNS = {
    "dekat-intact": ["frozen"],
    "dekat-1m": ["quasi-static", "swe1d"],
    "dekat-4m": ["quasi-static", "swe1d"],
    "dekat-16m": ["oscillator"],
}
RAO_RUNS = {"dekat-intact": ["frozen"], "dekat-1m": ["quasi-static", "swe1d"],
            "dekat-4m": ["quasi-static", "swe1d"], "dekat-16m": ["quasi-static", "oscillator"]}
QUICK_RAO_RUNS = {"dekat-intact": ["frozen"], "dekat-4m": ["swe1d"],
                  "dekat-16m": ["oscillator"]}
BREADTH = DEKAT_COMPARTMENT.breadth


@dataclass(frozen=True)
class Check:
    observation: str        # what de Kat (or theory) says
    measured: str           # what the runs give, with numbers
    passed: bool
    known: str = ""         # a failure documented (where) and not yet explained away

    @property
    def verdict(self):
        if self.passed:
            return "pass"
        return "FAIL (known: " + self.known + ")" if self.known else "FAIL"


KNOWN_1M_PERIOD = "validation/README.md, de Kat roll decays"
KNOWN_4M_RAO_EDGES = "validation/README.md, de Kat RAOs"
KNOWN_16M_PERIOD = "validation/README.md, de Kat roll decays"


def add_model_options(parser):
    """The options the de Kat decay and RAO scripts share (argparse): the ship's radiation
    model, what the published loading describes, the tanks' scheme and the fluid models."""
    parser.add_argument("--radiation", choices=("memory", "single-period"), default=None,
                        help="the ship's radiation model (default: the cases', memory)")
    parser.add_argument("--loading", choices=("water-added", "water-included"), default=None,
                        help="what the published 202,600 t and KG 10 m describe (default: the "
                             "cases', water-added: the ship without its tank water)")
    parser.add_argument("--scheme", choices=("glimm", "conservative"), default=None,
                        help="the tanks' shallow-water scheme for swe1d (default: the cases', "
                             "glimm)")
    parser.add_argument("--models", default=None,
                        help="comma-separated fluid models to run (default: all of the table)")


def selected_runs(runs, models=None):
    """``runs`` ({case: models}) kept to the comma-separated ``models`` (None: all); an unknown
    model name is a ValueError naming it."""
    if not models:
        return runs
    wanted = [m.strip() for m in models.split(",") if m.strip()]
    known = {m for ms in runs.values() for m in ms}
    unknown = [m for m in wanted if m not in known]
    if unknown:
        raise ValueError(f"--models {models!r}: {', '.join(unknown)} not among "
                         f"{', '.join(sorted(known))}")
    return {name: [m for m in ms if m in wanted] for name, ms in runs.items()
            if any(m in wanted for m in ms)}


# ---- decays ---------------------------------------------------------------------------------
def run_decays(folder, runs=DECAY_RUNS, duration=300.0, radiation=None,
               loading=None, scheme=None):
    """Decays from 10 deg: one archive per run in ``folder`` and summary.json; returns rows.
    ``radiation``: the ship's radiation model ("memory", "single-period"), ``loading`` its
    loading condition ("water-added", "water-included"), ``scheme`` the tanks' shallow-water
    scheme ("glimm", "conservative"; swe1d and swe2d); None: the case's."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    summary = []
    for name, models in runs.items():
        for model in models:
            case = with_overrides(load_case(name), fluid__model=model,
                                  decay__duration_s=duration, ship__radiation=radiation,
                                  ship__loading=loading, fluid__scheme=scheme)
            output = folder / f"{name}-{model}-decay.h5"
            result = run_decay(case, output)
            row = {"case": name, "model": model, "archive": output.name,
                   "status": result.history.status}
            d = result.decay
            if d is not None:
                row.update(period_s=d.period, periods_s=[float(p) for p in d.periods[:4]],
                           peaks_deg=[math.degrees(p) for p in d.peaks[:8]],
                           amplitude_after_two_cycles_deg=math.degrees(
                               amplitude_after_cycles(d)),
                           a=d.a, b_per_rad=d.b)
            else:
                row["decay_error"] = result.decay_error
            summary.append(row)
            logger.info("decay %s %s: %s", name, model, row.get("period_s"))
    (folder / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary


def _find(rows, case, model):
    return next((r for r in rows if r["case"] == case and r["model"] == model), None)


def decay_checks(rows):
    checks = []
    intact = _find(rows, "dekat-intact", "frozen")
    # The roll inertia is sized for 10 s on the linearised ship: this checks that the nonlinear
    # coupled decay keeps it (a consistency check, not a prediction).
    checks.append(Check("intact: roll period ~10 s (inertia sized for it; nonlinear decay "
                        "keeps it)", f"period {intact['period_s']:.2f} s",
                        abs(intact["period_s"] - 10.0) < 0.1))
    deep = _find(rows, "dekat-16m", "oscillator")
    if deep is not None:
        longer = deep["period_s"] - intact["period_s"]
        checks.append(Check("16 m: natural period ~1 s longer than intact (oscillator)",
                            f"{deep['period_s']:.2f} s, {longer:+.2f} s on intact",
                            0.5 <= longer <= 1.5, known=KNOWN_16M_PERIOD))
    for fill, factor, words in (("1m", 1.0, "more damping than the quasi-static model"),
                                ("4m", 0.5, "very fast decay over the first two cycles "
                                            "(< half the quasi-static roll)")):
        swe, quasi = _find(rows, f"dekat-{fill}", "swe1d"), _find(rows, f"dekat-{fill}",
                                                                    "quasi-static")
        if swe is None or quasi is None:
            continue
        a, b = swe["amplitude_after_two_cycles_deg"], quasi["amplitude_after_two_cycles_deg"]
        checks.append(Check(f"{fill[:-1]} m: {words}",
                            f"after two cycles {a:.2f} deg (swe1d) vs {b:.2f} deg "
                            "(quasi-static)", a < factor * b))
    one = _find(rows, "dekat-1m", "swe1d")
    if one is not None:
        peaks = one["peaks_deg"]
        checks.append(Check("1 m: monotonic decay",
                            "half-cycle peaks " + " ".join(f"{p:.2f}" for p in peaks[:6]),
                            all(x > y for x, y in zip(peaks, peaks[1:]))))
        periods = one["periods_s"]
        checks.append(Check("1 m: period falling from ~11 s toward 10 s",
                            "periods " + " ".join(f"{p:.2f}" for p in periods) + " s",
                            periods[0] > 10.5 and periods[-1] < periods[0],
                            known=KNOWN_1M_PERIOD))
    four = _find(rows, "dekat-4m", "swe1d")
    if four is not None:
        periods = four["periods_s"]
        checks.append(Check("4 m: period growing after the first cycle",
                            f"first {periods[0]:.2f} s, second {periods[1]:.2f} s",
                            periods[1] > periods[0]))
    return checks


# ---- RAOs -----------------------------------------------------------------------------------
def run_raos(folder, runs=RAO_RUNS, periods=tuple(np.arange(8.0, 12.01, 0.25)),
             heights=(2.0, 3.0), workers=None, refine=True, quick_options=None,
             radiation=None, loading=None, scheme=None):
    """RAO sweeps, one archive per case x model x wave height; returns {key: rows}.
    ``radiation``: the ship's radiation model ("memory", "single-period"), ``loading`` its
    loading condition ("water-added", "water-included"), ``scheme`` the tanks' shallow-water
    scheme ("glimm", "conservative"; swe1d and swe2d); None: the case's."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    results = {}
    for name, models in runs.items():
        for model in models:
            for height in heights:
                case = with_overrides(load_case(name), fluid__model=model,
                                      waves__height_m=height, ship__radiation=radiation,
                                      ship__loading=loading, fluid__scheme=scheme)
                output = folder / f"{name}-{model}-H{height:g}-rao.h5"
                rows = run_sweep(rao_point_function(case, height, **(quick_options or {})),
                                 list(periods), output, variables=SWEEP_VARIABLES,
                                 case=case.to_toml(), fluid_model=model,
                                 sequence_start=case.fluid.sequence_start,
                                 attributes={"scenario": "rao", "wave_height_m": height},
                                 workers=workers,
                                 refine_variable="roll_rao_deg_per_m" if refine else None)
                results[(name, model, height)] = rows
                logger.info("RAO %s %s H=%g: %d periods", name, model, height, len(rows))
    table = [{"case": k[0], "model": k[1], "wave_height_m": k[2],
              "rows": [{n: (v if not isinstance(v, np.generic) else v.item())
                        for n, v in r.items()} for r in rows]} for k, rows in results.items()]
    (folder / "rao_summary.json").write_text(json.dumps(table, indent=1, default=float))
    return results


# The quick suite's RAO periods: the intact resonance (10 s) and one period at each end of the
# range, where the 4 m tank's ship-tank modes lift its RAO above the intact one, so that the
# quick verdicts are the full suite's (the known failure included), not a kinder subset's.
QUICK_RAO_PERIODS = (8.5, 10.0, 12.0)


def _on_grid(rows, lower=8.0, upper=12.0):
    return [r for r in rows if lower - 1e-9 <= r["period"] <= upper + 1e-9
            and str(r["status"]).startswith("done")]


def _span(rows):
    """The periods ``rows`` cover, as a label: "8-12 s (17 periods)"."""
    periods = sorted({r["period"] for r in rows})
    return f"{periods[0]:g}-{periods[-1]:g} s ({len(periods)} period{'s' * (len(periods) > 1)})"


def rao_checks(results):
    checks = []
    heights = sorted({k[2] for k in results})
    for height in heights:
        intact = results.get(("dekat-intact", "frozen", height))
        four = results.get(("dekat-4m", "swe1d", height))
        if intact and four:
            base = {round(r["period"], 6): r["roll_rao_deg_per_m"] for r in _on_grid(intact)}
            pairs = [(r["period"], r["roll_rao_deg_per_m"] / base[round(r["period"], 6)])
                     for r in _on_grid(four) if round(r["period"], 6) in base]
            above = [p for p, ratio in pairs if ratio >= 1.0]
            worst = max(ratio for _, ratio in pairs)
            peak_four = max(r["roll_rao_deg_per_m"] for r in _on_grid(four))
            peak_intact = max(r["roll_rao_deg_per_m"] for r in _on_grid(intact))
            span = _span(_on_grid(four))
            checks.append(Check(f"4 m, H = {height:g} m: the water acts as a well-tuned "
                                "anti-roll tank (the roll peak cut to less than half)",
                                f"peak roll RAO {span} {peak_four:.2f} deg/m (swe1d) vs "
                                f"{peak_intact:.2f} deg/m intact",
                                peak_four < 0.5 * peak_intact))
            checks.append(Check(f"4 m, H = {height:g} m: ... over the whole range, below intact at "
                                f"every period (periods run: {span})",
                                f"roll RAO / intact at most {worst:.2f}; at or above intact at "
                                + (", ".join(f"{p:g}" for p in above) + " s" if above
                                   else "no period"),
                                not above, known=KNOWN_4M_RAO_EDGES))
        means, grid = [], []
        for name, model in (("dekat-intact", "frozen"), ("dekat-1m", "swe1d"),
                            ("dekat-4m", "swe1d"), ("dekat-16m", "oscillator")):
            rows = results.get((name, model, height))
            if rows:
                means.append((name, float(np.mean([r["heave_rao"] for r in _on_grid(rows)]))))
                grid += _on_grid(rows)
        if len(means) >= 2:
            checks.append(Check(f"H = {height:g} m: heave falls as the fluid mass grows",
                                f"mean heave RAO {_span(grid)}: " + ", ".join(
                                    f"{n.split('-')[1]} {m:.3f}" for n, m in means),
                                all(a[1] > b[1] for a, b in zip(means, means[1:]))))
    return checks


# ---- sloshing period against fill -----------------------------------------------------------
def free_sloshing_period(fill_depth, breadth=BREADTH, cells=128, periods=6, amplitude=0.01):
    """The period (s) the Glimm solver rings at: the tank at rest released from a small
    first-mode surface tilt, period from the up-crossings of the wall depth."""
    solver = Glimm1D(cells, breadth, g=GRAVITY)
    depth, velocity = solver.hydrostatic_state(fill_depth=fill_depth)
    y = solver.cell_y
    depth = depth * (1.0 + amplitude * np.sin(math.pi * y / breadth))
    expected = swe_first_mode_period(breadth, fill_depth, GRAVITY)
    times = np.linspace(0.0, periods * expected, periods * 200 + 1)
    history = solver.solve(depth, velocity, times)
    wall = history.depth[:, -1] - fill_depth
    up = np.flatnonzero((wall[:-1] < 0.0) & (wall[1:] >= 0.0))
    crossings = times[up] - wall[up] * (times[up + 1] - times[up]) / (wall[up + 1] - wall[up])
    return float(np.mean(np.diff(crossings)))


def run_sloshing_periods(folder, ratios=(0.02, 0.03, 0.05, 0.08, 0.13, 0.2, 0.3, 0.5),
                         cells=128):
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    rows = []
    for ratio in ratios:
        fill = ratio * BREADTH
        rows.append({"fill_ratio": ratio, "fill_depth_m": fill,
                     "linear_s": linear_first_mode_period(BREADTH, fill, GRAVITY),
                     "shallow_water_s": swe_first_mode_period(BREADTH, fill, GRAVITY),
                     "solver_s": free_sloshing_period(fill, cells=cells)})
    (folder / "sloshing_periods.json").write_text(json.dumps(rows, indent=1))
    return rows


def sloshing_checks(rows):
    worst = max(abs(r["solver_s"] / r["shallow_water_s"] - 1.0) for r in rows)
    deep = max(rows, key=lambda r: r["fill_ratio"])
    return [Check("Glimm solver rings at the shallow-water first-mode period 2b/sqrt(gh)",
                  f"largest difference {100 * worst:.2f} % over h/b "
                  f"{rows[0]['fill_ratio']:g}-{deep['fill_ratio']:g}", worst < 0.02),
            Check("the shallow-water solver rings too fast for deep fills (docs/model-ladder.md): "
                  "the reason for the oscillator model",
                  f"h/b {deep['fill_ratio']:g}: solver {deep['solver_s']:.2f} s, linear theory "
                  f"{deep['linear_s']:.2f} s", deep["solver_s"] < 0.9 * deep["linear_s"])]


# ---- everything -----------------------------------------------------------------------------
def validate(folder, quick=False, workers=None):
    """Run the suite into ``folder``, write the figures, return the list of Checks."""
    folder = Path(folder)
    if quick:
        decays = run_decays(folder / "decays", QUICK_DECAY_RUNS, duration=60.0)
        raos = run_raos(folder / "raos", QUICK_RAO_RUNS, periods=QUICK_RAO_PERIODS,
                        heights=(2.0,), workers=workers, refine=False,
                        quick_options={"block_periods": 10, "min_periods": 20,
                                       "max_periods": 40, "tolerance": 0.05})
        sloshing = run_sloshing_periods(folder / "sloshing", ratios=(0.03, 0.13, 0.5),
                                        cells=64)
    else:
        decays = run_decays(folder / "decays")
        raos = run_raos(folder / "raos", workers=workers)
        sloshing = run_sloshing_periods(folder / "sloshing")
    decay_figure(folder / "decays", folder / "dekat_decays.png")
    archives = sorted((folder / "raos").glob("*-rao.h5"))
    rao_figure(raos, folder / "dekat_raos.png",
               ship=ship_description(archives[0]) if archives else "")
    sloshing_figure(sloshing, folder / "sloshing_period.png")
    return decay_checks(decays) + rao_checks(raos) + sloshing_checks(sloshing)
