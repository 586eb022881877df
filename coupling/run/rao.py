"""Regular beam-wave RAOs of a case: one coupled run per wave period, run until steady.

Each period is an independent run (``rao_point``): the ship starts at rest, its added mass and
damping taken at the wave period, held in sway by the case's soft mooring (``mooring``), the
wave ramped up from calm over ``waves.ramp_periods`` periods from t = 0; the run goes on in blocks of
``block_periods`` until the least-squares harmonic fits of roll and of heave over the last two
windows of five periods agree within ``tolerance`` (steady state detected, not assumed), or
fails with that reason after ``max_periods``. Sway's fit includes a mean but not a drift (with
``mooring.use = "never"`` sway has no restoring force), so its amplitude is a by-product, not a
checked result. Amplitudes and phases of roll, heave and sway follow from the fit
over the last window; the RAOs are normalised both ways (phi_a / zeta_a, phi_a / (k zeta_a)).
"""
import logging
import math
from functools import partial

import numpy as np
from threadpoolctl import threadpool_limits

from ship.constants import GRAVITY
from ship import (GZCurve, RollModel, Sea, ShipState, WaveForcing, harmonic_response,
                  rao_point as normalise, simulate_roll)

from coupling.results.archive import RAO_VARIABLES, Variable
from coupling.case import parse_case, with_overrides
from coupling.dynamics.coupled import CoupledShip, simulate_coupled
from coupling.run.build import fluids_for, moored, prepare
from coupling.dynamics.trust import LidWatch, Trust, centre_correction_of, water_bodies

RAO_EXTRA_VARIABLES = {
    "roll_amplitude": Variable("rad", "steady roll amplitude"),
    "roll_phase": Variable("rad", "roll phase against the wave crest at G, roll ~ cos(w t + phase)"),
    "heave_amplitude": Variable("m", "steady heave amplitude of G"),
    "heave_phase": Variable("rad", "heave phase against the wave crest at G"),
    "sway_amplitude": Variable("m", "steady sway amplitude of G"),
    "wavenumber": Variable("rad/m", "wave number k"),
    "periods_run": Variable("1", "wave periods simulated before the state was steady"),
    "window_change": Variable("1", "relative change of the roll amplitude between the last two "
                                   "five-period windows"),
    "volume_correction": Variable("1", "water volume handed back by the shallow-water volume "
                                       "correction over the run, as a fraction of the volume "
                                       "(glimm scheme; 0 for other models and for the "
                                       "conservative scheme, whose correction is held to its "
                                       "dry-depth clipping: the status says when it was not)"),
    "centre_correction": Variable("1", "largest centre-of-mass correction force on the ship's "
                                       "sway against the largest sway load of the dynamic "
                                       "water (nan without dynamic water)"),
}
SWEEP_VARIABLES = {**RAO_VARIABLES, **RAO_EXTRA_VARIABLES}


def rao_point(case_toml, period, wave_height, block_periods=10, min_periods=20,
              max_periods=80, tolerance=0.01):
    """One row of an RAO sweep for the case (TOML text) at ``period`` (s) and ``wave_height``
    (m): a dict of the SWEEP_VARIABLES, ``status`` "done" or "failed: reason"."""
    if min_periods < 10 or max_periods < min_periods:
        raise ValueError(f"min_periods = {min_periods}, max_periods = {max_periods}: the "
                         "steady-state check needs min_periods >= 10 (two five-period windows) "
                         "and max_periods >= min_periods")
    case = parse_case(case_toml)
    if case.ship.radiation == "single-period":
        # Constant coefficients: taken at the wave period of each point. With radiation memory
        # the ship is the same at every period (one build per process serves the sweep).
        case = with_overrides(case, ship__coefficient_period_s=float(period))
    # The solver's one-off warnings (volume correction, fill ratio) would repeat for every
    # period of a sweep; the row records the volume correction instead, and the level is
    # restored afterwards.
    solver_log = logging.getLogger("sloshing")
    level = solver_log.level
    solver_log.setLevel(logging.ERROR)
    try:
        # One BLAS thread in whatever process runs the point (this one, a local worker, a dask
        # worker): a multithreaded LAPACK solve (the BEM's) rounds differently, which made rows
        # differ by ~1e-14 between one worker and several.
        with threadpool_limits(limits=1, user_api="blas"):
            return _rao_point(case, period, wave_height, block_periods, min_periods,
                              max_periods, tolerance)
    finally:
        solver_log.setLevel(level)


def _rao_point(case, period, wave_height, block_periods, min_periods, max_periods, tolerance):
    prepared = prepare(case)
    sea = Sea.regular(wave_height, period).ramped(case.waves.ramp_periods * period)
    waves = WaveForcing(sea, prepared.strip.excitation([period]))
    time_step = case.run.time_step_s
    fluids = fluids_for(prepared)
    coupled = CoupledShip(moored(case, prepared.strip.model, in_waves=True), fluids, time_step,
                          ShipState(), waves)
    pieces, status, fit = [], "", None
    run = 0
    lid = LidWatch()
    while True:
        history = simulate_coupled(coupled, block_periods * period,
                                   on_record=lambda t, *_: lid.check(t, fluids))
        pieces.append(history if not pieces else _drop_first(history))
        run += block_periods
        if history.status != "done":
            status = f"failed: {history.status}"
            break
        if run < min_periods:
            continue
        time = np.concatenate([p.time for p in pieces])
        state = np.concatenate([p.state for p in pieces])
        fit = harmonic_response(time, state[:, 2], period, tolerance=tolerance)
        heave_fit = harmonic_response(time, state[:, 1], period, tolerance=tolerance)
        if fit.steady and heave_fit.steady:
            status = "done"
            break
        if run >= max_periods:
            status = (f"failed: not steady after {run} periods (roll and heave amplitudes "
                      f"changed {100 * fit.window_change:.2f} % and "
                      f"{100 * heave_fit.window_change:.2f} % between the last two windows)")
            break
    time = np.concatenate([p.time for p in pieces])
    state = np.concatenate([p.state for p in pieces])
    trust = Trust.of(water_bodies(fluids), lid.describe(),
                     centre_correction=centre_correction_of(coupled))
    row = {"period": float(period), "wave_height": float(wave_height),
           "wavenumber": float(sea.wavenumbers[0]), "steepness": sea.steepness,
           "periods_run": float(run), "status": trust.status(status),
           "volume_correction": trust.volume_correction,
           "centre_correction": trust.attributes(status)["centre_correction"]}
    if time[-1] - time[0] >= 10.0 * period:
        roll = harmonic_response(time, state[:, 2], period, tolerance=tolerance)
        heave = harmonic_response(time, state[:, 1], period, tolerance=tolerance)
        sway = harmonic_response(time, state[:, 0], period, tolerance=tolerance)
        point = normalise(sea, roll, heave)
        row.update(roll_rao_deg_per_m=point.roll_rao_deg_per_m,
                   roll_rao_per_slope=point.roll_rao_per_slope, heave_rao=point.heave_rao,
                   roll_amplitude=point.roll_amplitude, roll_phase=point.roll_phase,
                   heave_amplitude=point.heave_amplitude, heave_phase=point.heave_phase,
                   sway_amplitude=sway.amplitude, window_change=roll.window_change)
    else:
        for name in ("roll_rao_deg_per_m", "roll_rao_per_slope", "heave_rao", "roll_amplitude",
                     "roll_phase", "heave_amplitude", "heave_phase", "sway_amplitude",
                     "window_change"):
            row[name] = math.nan
    return row


def _drop_first(history):
    """A continued block without its first row (the last row of the previous block)."""
    return type(history)(history.time[1:], history.state[1:], history.fluid_loads[1:],
                         history.fluid_volume[1:], history.energies[1:], history.status)


def rao_point_function(case, wave_height, **options):
    """The picklable point function of a sweep of ``case`` at ``wave_height`` (m)."""
    return partial(rao_point, case.to_toml(), wave_height=float(wave_height), **options)


LINEAR_ROLL_VARIABLES = {
    "roll_amplitude": Variable("rad", "steady roll amplitude"),
    "roll_phase": Variable("rad", "roll phase against the exciting moment"),
    "status": Variable("", "done, or failed: reason", kind="str"),
}


def linear_roll_point(period, inertia, damping, stiffness, moment, time_step=0.02):
    """Reference point function: the linear 1-DOF roll (I + A) phi_dd + B phi_d + C phi =
    M cos(omega t) (SI units) run in the time domain until steady; checks the sweep machinery
    against the frequency-domain solution."""
    heel = np.linspace(0.0, 1.0, 11)
    displacement, g = 1e5, GRAVITY
    # A linear GZ = GM phi with Delta g GM = C.
    model = RollModel(inertia, damping, 0.0, displacement,
                      GZCurve(heel, stiffness / (displacement * g) * heel), g)
    omega = 2.0 * math.pi / period
    zeta = damping / (2.0 * math.sqrt(stiffness * inertia))
    # Until the transient e^(-zeta omega_n t) is below 1.2e-4 of the start, then 12 periods.
    duration = 9.0 / (zeta * math.sqrt(stiffness / inertia)) + 12.0 * period
    history = simulate_roll(model, 0.0, 0.0, time_step, duration,
                            lambda t, roll, rate: moment * math.cos(omega * t))
    fit = harmonic_response(history.time, history.roll, period)
    return {"period": period, "roll_amplitude": fit.amplitude, "roll_phase": fit.phase,
            "status": "done" if fit.steady else "failed: not steady"}
