"""What a finished run is reduced to: the energy budget, the statistics of an irregular sea,
the flooding outcomes as archive attributes and the decay analysis."""
import math

import numpy as np

from ship import analyse_decay
from ship.statistics import (response_statistics, SIGNIFICANT_FRACTION, TRANSIENT_FRACTION,
                             TRANSIENT_PERIODS)

from coupling.case import SEA_NAME


def outcome_attributes(outcomes, criterion):
    """A flooding run's outcomes as archive attributes, with the capsize criterion and the
    analysed window said in words."""
    return {**outcomes,
            "capsize_criterion": criterion.describe() if criterion is not None else
            "not watched (a decay: the run ends only at the intact ship's angle of vanishing "
            "stability)",
            "outcomes": "coupling.survival.outcomes: water on deck = the compartments whose "
                        "role is deck (left out: the shallow-water ones; mean height = volume "
                        "/ plan area), hold = the others; asymptotic values averaged over the "
                        "second half of the record after the damage (to the end or the "
                        "capsize)"}


def water_dissipation(energy, start_total):
    """The water's dissipation since the start (J) from a row of ``CoupledShip.energies``: what
    closes the budget, wave work - ship damping dissipation - change of the total energy."""
    return energy[4] - energy[3] - (energy[1] - start_total)


def energy_budget(history, booking="water"):
    """The run's energy budget (J) from its record: the total energy of ship and water at the
    start and the end, the work of the waves, and what the ship's damping and the water took
    out; a dict, or None without a record. With ``booking`` "inflow" (``energy_booking``: flood
    water from a calm sea) also ``inflow``, the energy the flood water released falling in from
    the sea surface, and ``initial`` and ``final`` are then the ship's own energy at the start
    and the end, so that initial + wave_work + inflow = ship_damping + water + final."""
    energies = np.asarray(history.energies, dtype=float)
    if energies.ndim != 2 or energies.shape[0] < 1 or energies.shape[1] < 5:
        return None
    first, last = energies[0], energies[-1]
    budget = {"initial": float(first[1]), "final": float(last[1]),
              "wave_work": float(last[4]), "ship_damping": float(last[3]),
              "water": float(water_dissipation(last, first[1]))}
    if booking == "inflow":
        # The flood water came in from a calm sea at zero head (p / rho + g Z = 0 on the sea's
        # side of every opening, Z from the calm surface): all the energy it holds at the end
        # (its potential energy below the sea surface, < 0) is energy it released on the way
        # in, not energy of the start. The system's energy less the ship's is the flood water's
        # (a case without tanks, energy_booking); the start and the end are the ship's own.
        budget["inflow"] = float((first[1] - first[0]) - (last[1] - last[0]))
        budget["initial"], budget["final"] = float(first[0]), float(last[0])
    return budget


# Why a run's energy budget is not given (energy_booking): flood water from the sea in waves.
BUDGET_NOT_CLOSED_IN_WAVES = (
    "not given: flood water enters from the sea, and in waves the head it brings through an "
    "opening (the wave's pressure and elevation there) is not booked, so the shares would not "
    "close")
BUDGET_NOT_CLOSED_WITH_TANKS = (
    "not given: flood water enters from the sea into a ship that also carries tank water; the "
    "energy the flood water releases falling in is booked only for a ship without tanks")


def energy_booking(case, calm):
    """How the energy budget of a run of ``case`` is booked (``calm``: no waves - every decay,
    and a run whose waves.kind is "none"): "water" (tank water, or compartments no sea opening
    feeds), "dry" (no water on board: the water's share is the integration's own residual),
    "inflow" (flood water from a calm sea: the energy it releases falling in is booked,
    ``energy_budget``), or the reason the budget is not given (it would not close)."""
    from_sea = any(o.first == SEA_NAME for o in case.openings)
    if from_sea and not calm:
        return BUDGET_NOT_CLOSED_IN_WAVES
    if from_sea and case.tanks:
        return BUDGET_NOT_CLOSED_WITH_TANKS
    if from_sea:
        return "inflow"
    if not case.tanks and not case.compartments:
        return "dry"
    return "water"


# Per fluid model: what the water's share of the energy budget is, and what the model leaves
# out of the water's energy (so cannot dissipate or hold).
WATER_ENERGY = {
    "frozen": ("nothing in the model: what shows is the budget's own quadrature",
               "all motion of the water relative to the tank"),
    "quasi-static": ("nothing in the model: what shows is the budget's own quadrature",
                     "the flow inside the tank that keeps the surface level (only its "
                     "centroid's motion is counted), sloshing, any dissipation"),
    "oscillator": ("its linear modal damping",
                   "the sloshing modes above the first, viscous dissipation beyond the "
                   "damping ratio, breaking"),
    "multimodal": ("its linear modal damping",
                   "the modes above N, nonlinear sloshing and breaking, viscous dissipation "
                   "beyond the damping ratio; the heave modulation's work on the modes is not "
                   "handed back to the ship (an error of order phi^2)"),
    "swe1d": ("bores, volume correction, the scheme's own",
              "vertical accelerations (no dispersion: fast sloshing at deep fills), viscosity "
              "unless bed friction is set"),
    "swe2d": ("bores, volume correction, the scheme's own",
              "vertical accelerations (no dispersion), viscosity unless bed friction is set"),
}
# The water's share of a flooding run: its flow through the openings and in the spaces.
FLOOD_WATER_SHARE = ("head lost through the openings, bores and the scheme's own on a "
                     "shallow-water space, work stored in trapped air")


def energy_attributes(history, fluid_model="", booking="water"):
    """``energy_budget`` as archive attributes (J), and ``energy_budget`` a sentence saying
    how it is booked, what the water's share is and what the fluid model leaves out; for a
    budget that is not given (``energy_booking``) only that sentence."""
    if booking not in ("water", "dry", "inflow"):
        return {"energy_budget": booking}
    budget = energy_budget(history, booking)
    if budget is None:
        return {}
    attributes = {f"energy_{name}_J": value for name, value in budget.items()}
    if booking == "dry":
        attributes["energy_budget"] = (
            "energy_initial_J + energy_wave_work_J = energy_ship_damping_J + energy_water_J + "
            "energy_final_J; no water on board: energy_water_J is the integration's own "
            "residual")
    elif booking == "inflow":
        attributes["energy_budget"] = (
            "energy_initial_J + energy_wave_work_J + energy_inflow_J = energy_ship_damping_J + "
            "energy_water_J + energy_final_J; energy_inflow_J: what the flood water released "
            "falling in from the calm sea's surface (zero head there), energy_final_J the "
            f"ship's own energy at the end; the water's share: {FLOOD_WATER_SHARE}")
    elif fluid_model in WATER_ENERGY:
        share, missing = WATER_ENERGY[fluid_model]
        attributes["energy_budget"] = (
            "energy_initial_J + energy_wave_work_J = energy_ship_damping_J + energy_water_J + "
            f"energy_final_J; the water's share ({fluid_model}): {share}; left out of the "
            f"model's water energy: {missing}")
    return attributes


def irregular_statistics(history, sea, peak_period):
    """Statistics of roll (deg) and heave (m) of a run against the incident wave elevation at
    G's calm position (``ship.statistics``, its default transient and segments): ({"wave",
    "roll", "heave"} -> RecordStatistics, "") or (None, the reason they cannot be computed)."""
    time = np.asarray(history.time, dtype=float)
    if time.size > 2:
        # The last row falls at the end of the run, off the record grid when the duration is
        # not a whole number of records: the spectra need uniform samples.
        interval = time[1] - time[0]
        time = time[:int(np.sum(np.abs(time - time[0] - interval * np.round(
            (time - time[0]) / interval)) <= 1e-6 * interval))]
    rows = time.size
    wave = sea.elevation(0.0, time)
    try:
        roll, wave_statistics = response_statistics(
            time, np.degrees(history.state[:rows, 2]), wave, "roll", "deg",
            peak_period=peak_period)
        heave, _ = response_statistics(time, history.state[:rows, 1], wave, "heave", "m",
                                       peak_period=peak_period)
    except ValueError as error:
        return None, f"not computed: {error}"
    return {"wave": wave_statistics, "roll": roll, "heave": heave}, ""


def irregular_attributes(statistics, error=""):
    """The root attributes of a JONSWAP run (``STATISTICS_ATTRIBUTES``), with the text
    attribute ``statistics`` saying how they were found (or why they were not)."""
    if statistics is None:
        return {"statistics": error or "not computed"}
    wave, roll, heave = statistics["wave"], statistics["roll"], statistics["heave"]
    with np.errstate(invalid="ignore"):
        peak = int(np.nanargmax(roll.rao)) if np.any(np.isfinite(roll.rao)) else None
    return {
        "statistics": (f"from t = {wave.start:.6g} s (the longer of the first "
                       f"{100 * TRANSIENT_FRACTION:g} % and {TRANSIENT_PERIODS:g} peak periods "
                       f"dropped as start-up transient) to "
                       f"{wave.start + wave.duration:.6g} s; one-sided Welch spectra per rad/s, Hann segments of "
                       f"{wave.segment_duration:.6g} s half overlapping; significant height "
                       "4 sqrt(m0) (double amplitude), significant amplitude 2 sqrt(m0); "
                       "maximum the largest |x|; RAO estimate sqrt(S_response / S_wave) where "
                       f"S_wave is above {100 * SIGNIFICANT_FRACTION:g} % of its peak"),
        "wave_significant_height_m": wave.significant_height,
        "wave_max_m": wave.maximum,
        "roll_significant_amplitude_deg": roll.significant_amplitude,
        "roll_max_deg": roll.maximum,
        "roll_rao_peak_deg_per_m": float(roll.rao[peak]) if peak is not None else math.nan,
        "roll_rao_peak_omega_rad_s": float(roll.omega[peak]) if peak is not None else math.nan,
        "heave_significant_amplitude_m": heave.significant_amplitude,
        "heave_max_m": heave.maximum,
        "statistics_start_s": wave.start,
        "statistics_segment_s": wave.segment_duration,
    }


# The roll amplitude at which decay summaries give the equivalent linear damping.
EQUIVALENT_DAMPING_AMPLITUDE_DEG = 5.0


def _decay_analysis(history, prepared):
    """((DecayAnalysis or None, why not, roll damping dict or None), archive attributes) of a
    decay record: the fit, and the damping it implies for the ship's roll inertia I + A44."""
    if history.time.size < 5:
        return (None, f"{history.time[-1]:.3g} s recorded in {history.time.size} samples: a "
                      "decay analysis needs at least 4 roll peaks, about two roll periods",
                None), {"decay_analysis": "not possible: record too short"}
    try:
        decay = analyse_decay(history.time, history.state[:, 2])
    except ValueError as error:
        return (None, str(error), None), {"decay_analysis": f"not possible: {error}"}
    model = prepared.strip.model
    inertia = model.roll_inertia + float(model.added_mass[2, 2])
    amplitude = math.radians(EQUIVALENT_DAMPING_AMPLITUDE_DEG)
    damping = {"inertia": inertia, "B1": decay.linear_damping(inertia),
               "B2": decay.quadratic_damping(inertia),
               "Be": decay.equivalent_linear_damping(inertia, amplitude)}
    attributes = {"decay_analysis": "half-cycle decrement fit dphi = a phi_m + b phi_m^2 about "
                                    "the final mean heel; B1 = 2 zeta omega (I + A44), "
                                    "B2 = (3/4) b (I + A44), Be = B1 + 8/(3 pi) omega phi_a B2 "
                                    f"at phi_a = {EQUIVALENT_DAMPING_AMPLITUDE_DEG:g} deg",
                  "decay_period_first_s": decay.first_period, "decay_period_mean_s": decay.period,
                  "decay_a": decay.a, "decay_b_per_rad": decay.b, "decay_p": decay.p,
                  "decay_q_per_deg": decay.q_per_degree,
                  "decay_mean_heel_deg": math.degrees(decay.mean_heel),
                  "roll_inertia_with_added_kg_m2": inertia,
                  "roll_damping_linear_N_m_s": damping["B1"],
                  "roll_damping_quadratic_N_m_s2": damping["B2"],
                  "roll_damping_equivalent_N_m_s": damping["Be"]}
    return (decay, "", damping), attributes


def amplitude_after_cycles(decay, cycles=2):
    """|roll| (rad) at the extremum ``cycles`` full cycles after release, from the decay's
    half-cycle peaks (the first is half a cycle after release); nan if the record is shorter."""
    index = 2 * cycles - 1
    return float(decay.peaks[index]) if decay is not None and decay.peaks.size > index \
        else math.nan
