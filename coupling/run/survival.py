"""The survivability sweep: for each significant wave height, N independent seeded realisations of
a damaged run of fixed duration; the fraction that capsize and the water they carry on deck.

Each realisation is the case's own run scenario (``coupling.run.scenario.run_scenario``) with
the sea's significant height set, the sea's seed set to the case's seed + k (k = 0..N-1, so a
realisation is the same whichever height grid it is part of) and the run's duration the sweep's;
it is reduced to one row (``survival_variables``: the outcomes of ``coupling.survival.outcomes``
and the run's status). A realisation that ends neither "done" nor "capsized" (a solver failure,
the hull sunk out of its hydrostatic range, a shallow-water compartment filled to its ceiling)
is a failed row, left out of the capsize fraction and counted apart. The rows go through the sweep engine
(``coupling.run.sweep.run_sweep`` with ``SURVIVAL_LAYOUT``): local process pool or
dask.distributed, every finished realisation appended at once, resumable, the final archive
sorted by (height, seed).

The summary per height is ``coupling.survival.summary``'s; the finished archive also keeps
Hs_crit and the Kaplan-Meier curves (``coupling.survival.statistics.survival_attributes``), the
survivors censored at their exposure, the run duration less the damage time.

With a KG axis (``run_survival(..., kgs=...)``) the realisations run over every (KG, Hs, seed):
the ship's KG set by ``case_at_kg`` (its roll period re-estimated; the case as it is at its own
KG), each row keeping its ``kg_m``, the rows through ``KG_SURVIVAL_LAYOUT`` in (KG, Hs, seed)
order, and the finished archive keeping Hs_crit and the curves per KG, the limiting-KG curve
(``coupling.survival.statistics.kg_survival_attributes``).
"""
import math
from dataclasses import replace
from functools import lru_cache, partial

import numpy as np

from ship.constants import RHO_SEA
from ship.roll import weather_criterion_roll_period
from ship.waves import jonswap_peak_period
from sloshing import SloshingError

from coupling.case import (CaseError, damage_heel_sign, damage_time, own_mass_and_kg,
                           tank_fluid_model, water_models,
                           parse_case, with_overrides)
from coupling.results.archive import Variable
from coupling.survival.outcomes import MSC141_EXPOSURE_S, OUTCOME_ATTRIBUTES, short_exposure
from coupling.survival.statistics import kg_survival_attributes, survival_attributes
from coupling.run import scenario
from coupling.run.build import excitation_periods, sea_of, shared_hull, warn_panel_resolution
from coupling.run.sweep import (KG_SURVIVAL_LAYOUT, KG_SURVIVAL_POINT_VARIABLES, SURVIVAL_LAYOUT,
                                SURVIVAL_POINT_VARIABLES, run_sweep)

DEFAULT_DURATION_S = 3600.0

# The outcomes a row keeps (coupling.survival.outcomes) and their units.
_ROW_OUTCOMES = {"capsized": "1", "capsize_time_s": "s", "time_to_capsize_s": "s",
                 "deck_water_height_asymptotic_m": "m",
                 "deck_water_height_before_capsize_m": "m", "deck_water_volume_max_m3": "m3",
                 "hold_water_volume_final_m3": "m3", "mean_heel_deg": "deg",
                 "roll_max_deg": "deg", "capsize_heel_sign": "1", "capsize_towards_damage": "1"}


def survival_variables(kg_axis=False):
    """The archive variables of a survival sweep row (with the engine's point fields; with
    ``kg_axis`` the ship's KG, ``kg_m``, first)."""
    variables = dict(KG_SURVIVAL_POINT_VARIABLES if kg_axis else SURVIVAL_POINT_VARIABLES)
    for name, units in _ROW_OUTCOMES.items():
        variables[name] = Variable(units, OUTCOME_ATTRIBUTES[name],
                                   kind="int" if name in ("capsized", "capsize_heel_sign")
                                   else "float")
    variables["peak_period_s"] = Variable("s", "peak period of the realisation's JONSWAP sea "
                                               "(by the case's waves.period_rule)")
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
    period held fixed would give the stiffer ship a larger roll inertia. At the case's own KG,
    the case as it is (its roll period may be given, or rounded, rather than estimated).
    CaseError (naming ship.vcg_m) for a KG at which the intact ship has no positive GM."""
    if float(kg) == case.ship.vcg_m:
        return case
    case = with_overrides(case, ship__vcg_m=float(kg))
    hull = shared_hull(case)
    mass, vcg = own_mass_and_kg(case)
    upright = hull.upright(mass, vcg, RHO_SEA)
    if not upright["GM"] > 0.0:
        metacentre = upright["GM"] + vcg
        raise CaseError(f"ship.vcg_m = {float(kg):g} m: the intact ship's GM would be "
                        f"{upright['GM']:.3f} m; a KG must lie below its KM, "
                        f"{metacentre:.2f} m above the keel")
    period = weather_criterion_roll_period(case.ship.length_m, case.ship.breadth_m,
                                           upright["draft"], upright["GM"])
    return with_overrides(case, ship__roll_period_s=period, ship__coefficient_period_s=period)


# The intact ship settles in the sea for this many of its natural roll periods before the damage
# opens under the MSC.141(76) protocol (the protocol asks for the transient to be over and
# names no number: three periods, an assumption; de Kat's and the seed's decays lose most of
# their start-up swing within them).
MSC141_SETTLE_ROLL_PERIODS = 3.0


def msc141_case(case, roll_period=None):
    """``case`` under the MSC.141(76) model-test protocol: Tp = 4 sqrt(Hs) at every height
    (``waves.period_rule``), 1 deg of heel towards the damage at the start (the built-in ships
    float upright before it), and every opening time moved later, all by one shift, so that
    the first opens no sooner than ``MSC141_SETTLE_ROLL_PERIODS`` intact roll periods after the
    start (a case without ``ship.roll_period_s`` keeps its times). Its 30 minutes after the
    damage are the sweep's duration. ``roll_period`` (s): the intact roll period to settle
    for, default the case's; a KG sweep gives the longest of its ships' (``case_at_kg``), so
    that every ship settles for three of its own periods and all share one damage time."""
    roll_period = case.ship.roll_period_s if roll_period is None else float(roll_period)
    settle = MSC141_SETTLE_ROLL_PERIODS * roll_period
    shift = max(settle - damage_time(case), 0.0) if math.isfinite(settle) else 0.0
    if shift > 0.0:
        case = replace(case, openings=tuple(replace(o, opens_at_s=o.opens_at_s + shift)
                                            for o in case.openings))
    return with_overrides(case, waves__period_rule="msc141",
                          run__initial_roll_deg=float(damage_heel_sign(case)))


def peak_period(waves, significant_height):
    """The peak period (s) of a realisation at ``significant_height`` (m) by the case's
    ``waves.period_rule``: its own peak period ("fixed"), Tp = 4 sqrt(Hs) ("msc141", IMO
    MSC.141(76)), or Tz = 3.13 sqrt(Hs) ("stockholm", the Stockholm Agreement's steepness; Tp
    from Tz with the case's gamma, DNV-RP-C205)."""
    if waves.period_rule == "msc141":
        return 4.0 * math.sqrt(significant_height)
    if waves.period_rule == "stockholm":
        return jonswap_peak_period(3.13 * math.sqrt(significant_height), waves.gamma)
    return waves.peak_period_s


def realisation_case(case, significant_height, seed, duration):
    """The case of one realisation: the sea's height, period (``peak_period``) and seed, the
    run's duration set."""
    overrides = dict(waves__significant_height_m=float(significant_height),
                     waves__seed=int(seed), run__duration_s=float(duration))
    if case.waves.period_rule != "fixed":
        overrides["waves__peak_period_s"] = peak_period(case.waves, float(significant_height))
    return with_overrides(case, **overrides)


@lru_cache(maxsize=4)
def _sweep_case(case_toml):
    """The sweep's case from its TOML text, parsed once per process (a worker runs many of its
    realisations; a Case is frozen)."""
    return parse_case(case_toml, "survival case")


@lru_cache(maxsize=16)
def _case_at_kg(case_toml, kg):
    return case_at_kg(_sweep_case(case_toml), kg)


def survival_point(case_toml, duration, point):
    """One realisation, ``point`` = (Hs m, seed): its row (``survival_variables``)."""
    significant_height, seed = point
    return realisation_row(_sweep_case(case_toml), significant_height, seed, duration)


def kg_survival_point(case_toml, duration, point):
    """One realisation of a sweep with a KG axis, ``point`` = (KG m, Hs m, seed): its row
    (``survival_variables(kg_axis=True)``), the ship at that KG by ``case_at_kg``."""
    kg, significant_height, seed = point
    case = _case_at_kg(case_toml, float(kg))
    return {"kg_m": float(kg), **realisation_row(case, significant_height, seed, duration)}


def realisation_row(case, significant_height, seed, duration):
    """The row of one realisation of ``case`` at ``significant_height`` (m) and ``seed``
    (``realisation_case``): its outcomes, or a failed row when it cannot be run."""
    case = realisation_case(case, significant_height, seed, duration)
    row = {"significant_height_m": float(significant_height), "seed": int(seed),
           "peak_period_s": float(case.waves.peak_period_s)}
    try:
        # through the module, so that a test can stand in for the run
        result = scenario.run_scenario(case, output=None, check_panels=False)
    except (CaseError, ValueError, ArithmeticError, SloshingError) as error:
        # one realisation that cannot be run is a failed row, not the end of the sweep
        row.update({name: math.nan for name in _ROW_OUTCOMES})
        row.update(capsized=0, capsize_heel_sign=0, measured_significant_height_m=math.nan,
                   volume_correction=math.nan,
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
        # shallow-water compartment filled to its ceiling): neither a survivor nor a capsize
        # by the criterion.
        failed = result.status if result.status.startswith("failed") else \
            f"failed: {result.status}"
        row.update(capsized=0, capsize_heel_sign=0, status=failed)
    return row


def survival_point_function(case, duration, kg_axis=False):
    """The picklable point function of a survival sweep of ``case`` (s per realisation); with
    ``kg_axis`` its points are (KG, Hs, seed)."""
    return partial(kg_survival_point if kg_axis else survival_point, case.to_toml(),
                   float(duration))


def run_survival(case, heights, seeds, duration, output, *, kgs=None, workers=None,
                 scheduler=None, progress=None, minimum_exposure=MSC141_EXPOSURE_S):
    """The survivability sweep of ``case`` (module docstring): ``seeds`` realisations of
    ``duration`` s per significant height in ``heights`` (m), seeds from the case's own,
    archived to ``output`` (resumable); returns the rows sorted by (height, seed). ``kgs``
    (m above the keel): the same at every KG (``case_at_kg``), rows sorted by (KG, height,
    seed); None: the case's own KG and no KG axis in the archive. A sweep whose exposure after
    the damage falls short of ``minimum_exposure`` (s; default MSC.141(76)'s 30 min) is refused
    (ValueError); one below MSC.141(76)'s, to a lower minimum, says so in the archive
    (``short_exposure``)."""
    case = with_overrides(case, run__duration_s=float(duration))
    exposure = float(duration) - damage_time(case)
    if not exposure >= minimum_exposure:
        raise ValueError(f"duration = {float(duration):g} s: {exposure:g} s after the damage, "
                         f"under the minimum exposure of {minimum_exposure:g} s")
    # once for the sweep, over the seas of all its heights (the realisations do not warn)
    warn_panel_resolution(case, np.concatenate([
        excitation_periods(sea_of(realisation_case(case, h, case.waves.seed, duration)))
        for h in heights]))
    kg_axis = kgs is not None
    statistics = kg_survival_attributes if kg_axis else survival_attributes
    return run_sweep(survival_point_function(case, duration, kg_axis),
                     survival_points(heights, seeds, case.waves.seed, kgs), output,
                     variables=survival_variables(kg_axis), case=case.to_toml(),
                     fluid_model=tank_fluid_model(case),
                     sequence_start=case.fluid.sequence_start,
                     attributes={"scenario": "survival", "duration_s": float(duration),
                                 "seeds_per_height": int(seeds),
                                 "minimum_exposure_s": float(minimum_exposure),
                                 "short_exposure": short_exposure(exposure) or "none",
                                 "water_models": water_models(case)},
                     workers=workers, scheduler=scheduler,
                     layout=KG_SURVIVAL_LAYOUT if kg_axis else SURVIVAL_LAYOUT,
                     progress=progress, summary=partial(statistics, exposure=exposure))


def survival_points(heights, seeds, first_seed=0, kgs=None):
    """(Hs, seed) of every realisation: ``seeds`` seeds from ``first_seed`` per height; with
    ``kgs``, (KG, Hs, seed) at every KG."""
    points = [(float(h), int(first_seed) + k) for h in heights for k in range(int(seeds))]
    if kgs is None:
        return points
    return [(float(kg), *point) for kg in kgs for point in points]
