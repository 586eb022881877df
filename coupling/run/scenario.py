"""From a case to a run: the ship with its water, the scenario, the archive (the model is built
by ``coupling.run.build``, the archive laid out by ``coupling.run.record``, the finished run
reduced by ``coupling.run.analysis``).

``prepare(case)`` builds the strip-theory ship floating at the draft of ship plus water, one fluid
model per tank, and the sea; ``run_decay`` and ``run_scenario`` integrate it with the coupled
loop and write the archive as they go (``coupling.results.archive``).

A case with compartments floods (``coupling.flooding``): its graph is built on G (``flooding_of``)
and coupled with the ship (``FloodWater``), or, with ``flooding.ship_motion = "fixed"``, run
alone with the ship held upright at rest and the sea at ``sea_level_above_keel_m``
(``_run_fixed``; the reference point is then on the keel at the centre line).

A run in waves starts from calm, the sea ramped up over ``waves.ramp_periods`` wave periods
(``sea_of``), and holds the ship with its soft sway mooring (``mooring.use``, ``moored``; a
decay or a calm run is free in sway unless ``mooring.use = "always"``). It records the incident
elevation at G's calm position (``wave_elevation``, the ramp included); in a
JONSWAP sea the run also gives the statistics of roll (deg) and heave (m) against that record
(``ship.statistics``: significant amplitude 2 sqrt(m0), maximum, RAO estimate), stored as root
attributes of the archive (``STATISTICS_ATTRIBUTES``) and in ``RunResult.statistics``.
"""
import logging
import math
from dataclasses import dataclass

import numpy as np

from ship import ShipState, WaveForcing
from ship.integrate import step_count

from coupling.case import CaseError, damage_heel_sign, damage_time, is_deck, with_overrides
from coupling.dynamics.coupled import CoupledHistory, CoupledShip, simulate_coupled, tank_motion
from coupling.dynamics.trust import LidWatch, Trust, centre_correction_of, water_bodies
from coupling.flooding import FloodWater
from coupling.results.archive import abandon_status
from coupling.survival import CapsizeCriterion, flooding_outcomes, FloodRecord
from coupling.survival.outcomes import MSC141_EXPOSURE_S
from coupling.run.build import (excitation_periods, flooding_of, fluids_for, moored,
                                mooring_description, prepare, sea_of, flood_trim, shell_of,
                                ship_description, warn_panel_resolution)
from coupling.run.record import _flooding_record, _open_archive, snapshot_row
from coupling.run.analysis import (_decay_analysis, energy_attributes, energy_booking,
                                   irregular_attributes, irregular_statistics,
                                   outcome_attributes, water_dissipation)

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class RunResult:
    history: object            # coupling.dynamics.coupled.CoupledHistory
    output: object             # path of the archive, or None
    decay: object = None       # ship.DecayAnalysis of a decay, or None if it could not be fitted
    decay_error: str = ""
    trust: object = None       # coupling.dynamics.trust.Trust: the safeguards that carried weight
    # A JONSWAP run: {"wave", "roll", "heave"} -> ship.statistics.RecordStatistics (roll in deg,
    # heave and wave elevation in m; roll and heave with their RAO estimate against the wave),
    # or None (regular waves, calm, decays, or the record too short: see statistics_error).
    statistics: object = None
    statistics_error: str = ""
    # A flooding run with a free ship: coupling.survival.outcomes (OUTCOME_ATTRIBUTES: water on
    # deck and in the hold, heel, capsize), else None.
    outcomes: dict = None
    # A decay: the roll damping its fit implies, {"inertia" kg m2 (I + A44), "B1" N m s/rad,
    # "B2" N m s2/rad2, "Be" N m s/rad at EQUIVALENT_DAMPING_AMPLITUDE_DEG}, or None.
    roll_damping: dict = None
    # A flooding run: when compartments pressed up (full of water) and had a free surface
    # again (``FloodingGraph.press_summary``), "" when none did.
    pressed_up: str = ""
    # The sway mooring of the run, as text (``coupling.run.build.mooring_description``).
    mooring: str = ""

    @property
    def status(self):
        """The run's status, marked unreliable when a safeguard carried weight."""
        return self.trust.status(self.history.status) if self.trust else self.history.status


@dataclass(frozen=True)
class _Finished:
    """What a run loop hands back to ``run_decay`` / ``run_scenario``."""
    history: CoupledHistory
    trust: Trust
    statistics: object = None      # a JONSWAP run's statistics (RunResult.statistics), or None
    statistics_error: str = ""
    analysis: object = None        # what ``analyse`` returned, or None
    outcomes: dict = None          # a free ship's flooding outcomes, or None
    pressed_up: str = ""           # ``FloodingGraph.press_summary`` of a flooding run
    mooring: str = ""              # the run's sway mooring, as text


def _archive_row(t, state, loads, volume, energy, start_energy):
    """One row of the archive's time series, the same for the free ship's loop and the fixed
    ship's: the ship's state (sway, heave, roll and their rates), the water's force and roll
    moment on it and its volume, and the energy budget (a row of ``CoupledShip.energies``) with
    the water's dissipation since the start, whose total energy was ``start_energy``."""
    return dict(time=t, roll=state[2], roll_rate=state[5], sway=state[0], heave=state[1],
                fluid_roll_moment=loads[2], fluid_volume=volume, sway_velocity=state[3],
                heave_velocity=state[4], fluid_force_y=loads[0], fluid_force_z=loads[1],
                ship_energy=energy[0], system_energy=energy[1], fluid_sloshing_energy=energy[2],
                ship_damping_dissipation=energy[3], wave_work=energy[4],
                water_dissipation=water_dissipation(energy, start_energy))


def _run(case, state, duration, time_step, record_every, sea, output, attributes,
         snapshot_interval, progress, analyse=None, watch_capsize=False, check_panels=True):
    """The coupled run; ``analyse(history, prepared) -> (result, attributes)``, if given, runs
    before the archive is finished (its attributes join the archive's): returns ``_Finished``
    (its ``analysis`` is that result).
    ``watch_capsize``: a flooding run stops at the capsize criterion (``coupling.survival``;
    not for decays, which may start beyond its 30 deg).
    ``check_panels``: log the panel warning (``warn_panel_resolution``) once for the run (False: a sweep's point, the
    sweep checks once)."""
    if case.ship_fixed:
        return _run_fixed(case, duration, time_step, record_every, sea, output, attributes,
                          snapshot_interval, progress)
    # The ship first (a fraction of a second): bad ship data must fail before any file exists.
    prepared = prepare(case)
    model = moored(case, prepared.strip.model, in_waves=sea is not None)
    mooring = mooring_description(case, model)
    attributes = {**attributes, "ship_model": ship_description(prepared),
                  "loaded_draft_m": float(model.draft), "mooring": mooring}
    writer, snapshot_bodies = _open_archive(case, output, attributes, snapshot_interval,
                                            waves=sea is not None)
    try:
        waves = None
        periods = () if sea is None else excitation_periods(sea)
        if check_panels:
            warn_panel_resolution(case, periods)
        if sea is not None:
            waves = WaveForcing(sea, prepared.strip.excitation(periods))
        fluids = fluids_for(prepared)
        flood = None
        if case.floods:
            graph = flooding_of(case, model.vcg, sea, hull=shell_of(case, model.hull))
            flood = FloodWater(graph, model.vcg, model.draft,
                               trim_stiffness=flood_trim(model))
        coupled = CoupledShip(model, fluids, time_step, state, waves, flooding=flood)
        longitudinal = [f for f in fluids if hasattr(f, "longitudinal_loads")]
        next_snapshot = [0.0]
        lid = LidWatch()

        start_energy = coupled.energies()[1]

        record, criterion = None, None
        if flood is not None:
            graph = flood.graph
            record = FloodRecord(tuple(c.name for c in graph.compartments),
                                 tuple(is_deck(c) for c in case.compartments),
                                 tuple(c.surface_area for c in graph.compartments))
            criterion = CapsizeCriterion() if watch_capsize else None

        def on_record(t, s, loads, volume, energy):
            lid.check(t, fluids)
            if record is not None:
                record.append(t, s[2], flood.graph.volume)
            if writer is None:
                return
            extra = {}
            if longitudinal:
                # The motion the coupled loop gave the water's loads at this instant.
                motion = tank_motion(s, coupled.acceleration)
                force_x, pitch, yaw = sum(f.longitudinal_loads(motion) for f in longitudinal)
                extra = dict(fluid_force_x=force_x, fluid_pitch_moment=pitch,
                             fluid_yaw_moment=yaw)
            if flood is not None:
                extra.update(_flooding_record(flood.graph, t, flood.pose(s)))
            if sea is not None:
                extra["wave_elevation"] = float(sea.elevation(0.0, t))
            writer.append(**_archive_row(t, s, loads, volume, energy, start_energy), **extra)
            if snapshot_bodies and t >= next_snapshot[0] - 1e-9:
                writer.append_snapshot(time_snapshot=t, **snapshot_row(
                    snapshot_bodies, fluids, flood.graph if flood is not None else None))
                next_snapshot[0] += snapshot_interval

        stop = None if criterion is None else (lambda t, s: criterion.check(t, s[2]))
        history = simulate_coupled(coupled, duration, record_every, progress, on_record, stop)
        outcomes, steady = None, ""
        if record is not None:
            # survival is judged in waves only, against MSC.141(76)'s exposure
            outcomes, steady = flooding_outcomes(
                record, history.status, damage_time(case), damage_heel_sign(case),
                MSC141_EXPOSURE_S if criterion is not None and sea is not None else None)
        largest = None
        if record is not None and record.volume:
            largest = dict(enumerate(np.max(np.array(record.volume), axis=0)))
        trust = Trust.of(water_bodies(fluids, flood.graph if flood is not None else None,
                                      largest), lid.describe(), steady,
                         centre_correction_of(coupled))
        statistics, statistics_error = None, ""
        if sea is not None and not sea.is_regular:
            statistics, statistics_error = irregular_statistics(history, sea,
                                                                case.waves.peak_period_s)
    except BaseException as error:
        if writer is not None:
            writer.abandon(abandon_status(error))
        raise
    analysis, analysis_attributes = (None, {}) if analyse is None else \
        analyse(history, prepared)
    if writer is not None:
        final = trust.attributes(history.status)
        if sea is not None and not sea.is_regular:
            final.update(irregular_attributes(statistics, statistics_error))
        final.update(analysis_attributes)
        final.update(energy_attributes(history, case.fluid.model if case.tanks else "",
                                       energy_booking(case, calm=sea is None)))
        if outcomes is not None:
            final.update(outcome_attributes(outcomes, criterion))
        if flood is not None:
            final["pressed_up"] = flood.graph.press_summary() or "none"
        writer.finish(final)
    pressed_up = flood.graph.press_summary() if flood is not None else ""
    return _Finished(history, trust, statistics, statistics_error, analysis, outcomes,
                     pressed_up, mooring)


def _run_fixed(case, duration, time_step, record_every, sea, output, attributes,
               snapshot_interval, progress):
    """Flooding alone, the ship held upright at rest (``flooding.ship_motion = "fixed"``): the
    reference point O on the keel at the centre line, the calm sea at
    ``sea_level_above_keel_m``; the water's loads (about O) are recorded, not applied; the
    shallow-water compartments' depths snapshot every ``snapshot_interval`` s (0: none)."""
    attributes = {**attributes, "ship_model": ship_description(prepare(case))}
    writer, snapshot_bodies = _open_archive(case, output, attributes, snapshot_interval,
                                            waves=sea is not None)
    try:
        flood = FloodWater(flooding_of(case, 0.0, sea), 0.0, case.flooding.sea_level_above_keel_m)
        still = np.zeros(6)
        flood.start(0.0, still)
        n = step_count(time_step, duration)
        rows = []
        status = "done"
        # the largest volume each compartment held at a record, for the trust check (as the
        # free ship's run: a compartment that drains by the end would divide by almost nothing)
        largest = {}
        next_snapshot = [0.0]

        def record(t):
            for k, held in enumerate(flood.graph.volume):
                largest[k] = max(largest.get(k, 0.0), float(held))
            loads = flood.loads(t, still, np.zeros(3))
            volume = flood.volume()
            energy = (0.0, flood.energy(still), 0.0, 0.0, 0.0)
            rows.append((t, loads, volume, energy))
            if writer is not None:
                waves = {} if sea is None else {"wave_elevation": float(sea.elevation(0.0, t))}
                writer.append(**_archive_row(t, still, loads, volume, energy, rows[0][3][1]),
                              **_flooding_record(flood.graph, t, flood.pose(still)), **waves)
                if snapshot_bodies and t >= next_snapshot[0] - 1e-9:
                    writer.append_snapshot(time_snapshot=t, **snapshot_row(snapshot_bodies, [],
                                                                           flood.graph))
                    next_snapshot[0] += snapshot_interval

        record(0.0)
        for k in range(n):
            t = k * time_step
            ok = flood.advance(t, time_step, still, np.zeros(3)) and \
                flood.commit((k + 1) * time_step, still)
            if not ok:
                status = flood.status
                break
            if (k + 1) % record_every == 0 or k + 1 == n:
                record((k + 1) * time_step)
            if progress is not None:
                progress((k + 1) / n)
        history = CoupledHistory(np.array([r[0] for r in rows]), np.zeros((len(rows), 6)),
                                 np.array([r[1] for r in rows]), np.array([r[2] for r in rows]),
                                 np.array([r[3] for r in rows]), status)
        trust = Trust.of(water_bodies([], flood.graph, largest))
    except BaseException as error:
        if writer is not None:
            writer.abandon(abandon_status(error))
        raise
    pressed_up = flood.graph.press_summary()
    if writer is not None:
        writer.finish({**trust.attributes(status), "pressed_up": pressed_up or "none"})
    return _Finished(history, trust, pressed_up=pressed_up)


def run_decay(case, output=None, progress=None):
    """Roll decay from the case's roll0_deg in calm water; returns RunResult with the decay
    analysis (period, decrement fit)."""
    if case.ship_fixed:
        raise CaseError(f"decay of case {case.name!r}: its ship is held fixed "
                        "(flooding.ship_motion = \"fixed\"); use sloshroll run")
    d = case.decay
    state = ShipState(roll=math.radians(d.roll0_deg))
    attributes = {"scenario": "decay", "roll0_deg": float(d.roll0_deg),
                  "time_step_s": float(d.time_step_s)}
    finished = _run(case, state, d.duration_s, d.time_step_s, d.record_every, None, output,
                    attributes, d.snapshot_every_s, progress, analyse=_decay_analysis)
    decay, error, damping = finished.analysis
    return RunResult(finished.history, output, decay, error, finished.trust,
                     roll_damping=damping, pressed_up=finished.pressed_up,
                     mooring=finished.mooring)


def run_scenario(case, output=None, progress=None, check_panels=True):
    """The case's own scenario: its waves (or calm water) from rest for run.duration_s. In a
    regular wave the added mass and damping are taken at the wave period. In a JONSWAP sea the
    result holds the statistics of roll and heave against the wave record (``statistics``).
    ``check_panels`` False: no panel-resolution warning (a sweep's realisation; the sweep
    checks once)."""
    r = case.run
    sea = sea_of(case)
    if sea is not None and sea.is_regular:
        case = with_overrides(case, ship__coefficient_period_s=sea.period)
    attributes = {"scenario": "run", "time_step_s": float(r.time_step_s),
                  "sea": sea.description if sea is not None else "calm"}
    finished = _run(case, ShipState(roll=math.radians(r.initial_roll_deg)), r.duration_s, r.time_step_s, r.record_every, sea, output,
                    attributes, r.snapshot_every_s, progress, watch_capsize=True,
                    check_panels=check_panels)
    return RunResult(finished.history, output, trust=finished.trust,
                     statistics=finished.statistics, statistics_error=finished.statistics_error,
                     outcomes=finished.outcomes, pressed_up=finished.pressed_up,
                     mooring=finished.mooring)
