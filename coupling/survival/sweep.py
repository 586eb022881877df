"""The survivability sweep: for each significant wave height, N independent seeded realisations of
a damaged run of fixed duration; the fraction that capsize and the water they carry on deck.

Each realisation is the case's own run scenario (``coupling.app.scenario.run_scenario``) with
the sea's significant height set, the sea's seed set to the case's seed + k (k = 0..N-1, so a
realisation is the same whichever height grid it is part of) and the run's duration the sweep's;
it is reduced to one row (``survival_variables``: the outcomes of ``coupling.survival.outcomes``
and the run's status). A realisation that ends neither "done" nor "capsized" (a solver failure,
the hull sunk out of its hydrostatic range, a compartment pressed full) is a failed row, left
out of the capsize fraction and counted apart. The rows go through the sweep engine
(``coupling.app.sweep.run_sweep`` with ``SURVIVAL_LAYOUT``): local process pool or
dask.distributed, every finished realisation appended at once, resumable, the final archive
sorted by (height, seed).

Per height (``summarise``): the capsize fraction k / n with its exact (Clopper-Pearson) binomial
confidence interval (``scipy.stats.binomtest``), the mean asymptotic height of water on deck
over all realisations (a capsized realisation's window ends at its capsize) and over the
survivors, and the mean time to capsize of those that capsized.
"""
import math
from dataclasses import dataclass
from functools import partial

import numpy as np

from ship.roll import weather_criterion_roll_period
from sloshing import SloshingError

from coupling.case import CaseError, case_hull, own_mass_and_kg, parse_case, with_overrides
from coupling.results.archive import Variable

from .outcomes import OUTCOME_ATTRIBUTES

CONFIDENCE = 0.95
DEFAULT_DURATION_S = 3600.0

# The outcomes a row keeps (coupling.survival.outcomes) and their units.
_ROW_OUTCOMES = {"capsized": "1", "capsize_time_s": "s", "time_to_capsize_s": "s",
                 "deck_water_height_asymptotic_m": "m",
                 "deck_water_height_before_capsize_m": "m", "deck_water_volume_max_m3": "m3",
                 "hold_water_volume_final_m3": "m3", "mean_heel_deg": "deg",
                 "roll_max_deg": "deg"}


def survival_variables():
    """The archive variables of a survival sweep row (with the engine's point fields)."""
    from coupling.app.sweep import SURVIVAL_POINT_VARIABLES
    variables = dict(SURVIVAL_POINT_VARIABLES)
    for name, units in _ROW_OUTCOMES.items():
        variables[name] = Variable(units, OUTCOME_ATTRIBUTES[name],
                                   kind="int" if name == "capsized" else "float")
    variables["measured_significant_height_m"] = Variable(
        "m", "4 sqrt(m0) of the incident wave record at G (nan: record too short)")
    variables["volume_correction"] = Variable("1", "fraction of the deck water volume handed "
                                                   "back by the solver's volume correction "
                                                   "(glimm scheme; 0 for the conservative "
                                                   "one, whose correction is held to its "
                                                   "dry-depth clipping: the status says when "
                                                   "it was not)")
    variables["status"] = Variable("", "the run's status: done, capsized at ..., or failed: "
                                       "reason", kind="str")
    return variables


def case_at_kg(case, kg):
    """``case`` with the ship's KG set to ``kg`` (m) and its roll period (and the period of its
    coefficients) re-estimated for the new GM by the IMO weather criterion's formula
    (``ship.roll.weather_criterion_roll_period``, as the built-in Ro-Ro cases take it): the same
    formula keeps the radius of gyration in proportion to the breadth, where the case's own
    period held fixed would give the stiffer ship a larger roll inertia."""
    case = with_overrides(case, ship__vcg_m=float(kg))
    hull = case_hull(case)
    mass, vcg = own_mass_and_kg(case)
    upright = hull.upright(mass, vcg, 1025.0)
    period = weather_criterion_roll_period(case.ship.length_m, case.ship.breadth_m,
                                           upright["draft"], upright["GM"])
    return with_overrides(case, ship__roll_period_s=period, ship__coefficient_period_s=period)


def realisation_case(case, significant_height, seed, duration):
    """The case of one realisation: the sea's height and seed, the run's duration set."""
    return with_overrides(case, waves__significant_height_m=float(significant_height),
                          waves__seed=int(seed), run__duration_s=float(duration))


def survival_point(case_toml, duration, point):
    """One realisation, ``point`` = (Hs m, seed): its row (``survival_variables``)."""
    from coupling.app.scenario import run_scenario
    significant_height, seed = point
    case = realisation_case(parse_case(case_toml, "survival case"), significant_height, seed,
                            duration)
    row = {"significant_height_m": float(significant_height), "seed": int(seed)}
    try:
        result = run_scenario(case, output=None)
    except (CaseError, ValueError, ArithmeticError, SloshingError) as error:
        # one realisation that cannot be run is a failed row, not the end of the sweep
        row.update({name: math.nan for name in _ROW_OUTCOMES})
        row.update(capsized=0, measured_significant_height_m=math.nan, volume_correction=math.nan,
                   status=f"failed: {error}")
        return row
    outcomes = result.outcomes
    if outcomes is None:
        raise ValueError(f"case {case.name!r} has no flooding: a survival sweep needs "
                         "compartments and openings")
    row.update({name: outcomes[name] for name in _ROW_OUTCOMES})
    statistics = result.statistics
    row["measured_significant_height_m"] = (statistics["wave"].significant_height
                                            if statistics is not None else math.nan)
    row["volume_correction"] = float(result.trust.volume_correction)
    row["status"] = result.status
    if not result.status.startswith(("done", "capsized")):
        # Ended otherwise (non-finite state, the hull sunk out of its hydrostatic range, a
        # compartment pressed full): neither a survivor nor a capsize by the criterion.
        row.update(capsized=0, status=f"failed: {result.status}")
    return row


def survival_point_function(case, duration):
    """The picklable point function of a survival sweep of ``case`` (s per realisation)."""
    return partial(survival_point, case.to_toml(), float(duration))


def run_survival(case, heights, seeds, duration, output, *, workers=None, scheduler=None,
                 progress=None):
    """The survivability sweep of ``case`` (module docstring): ``seeds`` realisations of
    ``duration`` s per significant height in ``heights`` (m), seeds from the case's own,
    archived to ``output`` (resumable); returns the rows sorted by (height, seed)."""
    from coupling.app.sweep import SURVIVAL_LAYOUT, run_sweep
    case = with_overrides(case, run__duration_s=float(duration))
    return run_sweep(survival_point_function(case, duration),
                     survival_points(heights, seeds, case.waves.seed), output,
                     variables=survival_variables(), case=case.to_toml(),
                     fluid_model=case.fluid.model, sequence_start=case.fluid.sequence_start,
                     attributes={"scenario": "survival", "duration_s": float(duration),
                                 "seeds_per_height": int(seeds)},
                     workers=workers, scheduler=scheduler, layout=SURVIVAL_LAYOUT,
                     progress=progress)


def survival_points(heights, seeds, first_seed=0):
    """(Hs, seed) of every realisation: ``seeds`` seeds from ``first_seed`` per height."""
    return [(float(h), int(first_seed) + k) for h in heights for k in range(int(seeds))]


@dataclass(frozen=True)
class HeightSummary:
    significant_height: float        # m
    runs: int
    capsized: int
    failed: int                      # realisations that could not be run (left out)
    fraction: float                  # capsized / runs
    low: float                       # the fraction's confidence interval (CONFIDENCE)
    high: float
    deck_height: float               # m, mean asymptotic height of water on deck, all runs
    deck_height_survivors: float     # m, over the survivors (nan: none)
    time_to_capsize: float           # s after the damage, mean over the capsized (nan: none)


def finite_mean(values):
    """Mean of the finite ``values`` (nan where a value does not apply), nan if none."""
    values = [float(v) for v in values if math.isfinite(v)]
    return float(np.mean(values)) if values else math.nan


def archive_rows(variables):
    """The rows of a survival archive's ``variables`` (``read_archive(...)["variables"]``), as
    the sweep returned them: text status, numbers as float."""
    names = [n for n in variables if variables[n]["dims"] == ("realisation",)]
    count = np.asarray(variables["realisation"]["values"]).size
    return [{n: (str(variables[n]["values"][i]) if n == "status"
                 else float(variables[n]["values"][i])) for n in names} for i in range(count)]


def summarise(rows, confidence=CONFIDENCE):
    """Per significant height (increasing), a HeightSummary of the sweep's rows."""
    from scipy.stats import binomtest
    heights = sorted({round(float(r["significant_height_m"]), 9) for r in rows})
    out = []
    for h in heights:
        group = [r for r in rows if round(float(r["significant_height_m"]), 9) == h]
        ran = [r for r in group if not str(r["status"]).startswith("failed")]
        n, k = len(ran), sum(int(r["capsized"]) for r in ran)
        if n:
            interval = binomtest(k, n).proportion_ci(confidence_level=confidence,
                                                     method="exact")
            low, high = float(interval.low), float(interval.high)
        else:
            low = high = math.nan

        mean = finite_mean
        out.append(HeightSummary(
            h, n, k, len(group) - n, k / n if n else math.nan, low, high,
            mean([float(r["deck_water_height_asymptotic_m"]) for r in ran]),
            mean([float(r["deck_water_height_asymptotic_m"]) for r in ran
                  if not int(r["capsized"])]),
            mean([float(r["time_to_capsize_s"]) for r in ran if int(r["capsized"])])))
    return out


def summary_table(summaries, confidence=CONFIDENCE):
    """The per-height table as text lines (units in the header)."""
    lines = [f"  {'Hs m':>5s} {'runs':>4s} {'capsized':>8s} {'P(capsize)':>10s} "
             f"{f'{100 * confidence:.0f} % interval':>15s} {'deck water m':>12s} "
             f"{'(survivors)':>11s} {'t capsize s':>11s}"]
    for s in summaries:
        lines.append(f"  {s.significant_height:5.2f} {s.runs:4d} {s.capsized:8d} "
                     f"{s.fraction:10.2f}   {s.low:5.2f} - {s.high:5.2f} {s.deck_height:12.3f} "
                     f"{s.deck_height_survivors:11.3f} {s.time_to_capsize:11.0f}"
                     + (f"  ({s.failed} failed)" if s.failed else ""))
    return lines
