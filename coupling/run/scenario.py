"""From a case to a run: the ship with its water, the scenario, the archive.

``prepare(case)`` builds the strip-theory ship floating at the draft of ship plus water, one fluid
model per tank, and the sea; ``run_decay`` and ``run_scenario`` integrate it with the coupled
loop and write the archive as they go (``coupling.results.archive``).

A case with compartments floods (``coupling.flooding``): its graph is built on G (``flooding_of``)
and coupled with the ship (``FloodWater``), or, with ``flooding.ship_motion = "fixed"``, run
alone with the ship held upright at rest and the sea at ``sea_level_above_keel_m``
(``_run_fixed``; the reference point is then on the keel at the centre line).

A run in waves records the incident elevation at G's calm position (``wave_elevation``); in a
JONSWAP sea the run also gives the statistics of roll (deg) and heave (m) against that record
(``ship.statistics``: significant amplitude 2 sqrt(m0), maximum, RAO estimate), stored as root
attributes of the archive (``STATISTICS_ATTRIBUTES``) and in ``RunResult.statistics``.
"""
import logging
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ship import Sea, ShipState, WaveForcing, analyse_decay
from ship.statistics import (SIGNIFICANT_FRACTION, TRANSIENT_FRACTION, TRANSIENT_PERIODS,
                             response_statistics)
from ship.strip import strip_theory_ship
from ship.dekat import assumption_lines
from ship.integrate import step_count
from sloshing import Glimm1D, Glimm2D

from coupling.results.archive import (TIME_DIMENSION, TIME_VARIABLES, ArchiveWriter, Axis, Labels,
                                      Snapshots, Variable, abandon_status)
from coupling.case import SEA_NAME, CaseError, case_hull, own_mass_and_kg, with_overrides
from coupling.dynamics.coupled import CoupledHistory, CoupledShip, simulate_coupled, tank_motion
from coupling.dynamics.trust import LidWatch, Trust, water_bodies
from coupling.dynamics.fluids import Tank
from coupling.dynamics.ladder import make_fluid
from coupling.survival import CapsizeCriterion, FloodRecord, flooding_outcomes
from coupling.flooding import (SEA, BoxCompartment, DeckCompartment, FloodingGraph, FloodWater,
                               Opening, Shape, SweCompartment)

logger = logging.getLogger(__name__)

GRAVITY = 9.81
RHO_SEA = 1025.0

EXTRA_VARIABLES = {
    "sway_velocity": Variable("m/s", "sway velocity of G, earth Y"),
    "heave_velocity": Variable("m/s", "heave velocity of G, earth Z"),
    "fluid_force_y": Variable("N", "force of the tank water on the ship, earth Y"),
    "fluid_force_z": Variable("N", "force of the tank water on the ship, earth Z (its weight "
                                   "included)"),
    "ship_energy": Variable("J", "ship mechanical energy: 1/2 v (M + A) v + hydrostatic "
                                 "potential, zero at calm equilibrium"),
    "system_energy": Variable("J", "ship plus tank water mechanical energy (earth frame), "
                                   "zero at calm rest"),
    "fluid_sloshing_energy": Variable("J", "kinetic energy of the tank water relative to the "
                                           "tanks"),
    "ship_damping_dissipation": Variable("J", "energy taken out by the ship's damping (linear, "
                                              "quadratic roll, radiation memory) since the "
                                              "start"),
    "wave_work": Variable("J", "work done on the ship by the wave excitation since the start"),
    "water_dissipation": Variable("J", "energy the water has dissipated since the start (bores, "
                                       "volume correction, the scheme's own): wave_work - "
                                       "ship_damping_dissipation - change of system_energy"),
}
# swe2d resolves the tank's length too: the loads the sway-heave-roll ship does not take,
# recorded (not fed back) so a run shows what a pitch or surge model would be given.
LONGITUDINAL_VARIABLES = {
    "fluid_force_x": Variable("N", "force of the tank water on the ship, earth X = ship x "
                                   "(+ forward); not fed back (no surge)"),
    "fluid_pitch_moment": Variable("N m", "pitch moment of the tank water on the ship about G, "
                                          "earth Y axis, + puts the bow down; not fed back (no "
                                          "pitch)"),
    "fluid_yaw_moment": Variable("N m", "yaw moment of the tank water on the ship about G, "
                                        "earth Z axis, + turns the bow to port; not fed back "
                                        "(no yaw)"),
}
# Runs with waves (regular or JONSWAP; not calm runs, not decays).
WAVE_VARIABLES = {
    "wave_elevation": Variable("m", "incident wave elevation at G's calm position (earth Y = 0), "
                                    "undisturbed"),
}
# Root attributes of a JONSWAP run's archive (``irregular_attributes``), from the records after
# the start-up transient; every one a float in the unit its name ends with.
STATISTICS_ATTRIBUTES = {
    "wave_significant_height_m": "4 sqrt(m0) of the wave_elevation record (double amplitude)",
    "wave_max_m": "largest |wave_elevation| in the analysed record",
    "roll_significant_amplitude_deg": "2 sqrt(m0) of the roll record (single amplitude; the "
                                      "significant double amplitude is twice it)",
    "roll_max_deg": "largest |roll| in the analysed record",
    "roll_rao_peak_deg_per_m": "largest sqrt(S_roll / S_wave) where the wave spectrum is "
                               "significant",
    "roll_rao_peak_omega_rad_s": "frequency of that largest roll RAO estimate",
    "heave_significant_amplitude_m": "2 sqrt(m0) of the heave record (single amplitude)",
    "heave_max_m": "largest |heave| in the analysed record",
    "statistics_start_s": "first time analysed (the start-up transient before it is dropped)",
    "statistics_segment_s": "Welch segment length of the spectra",
}


# Snapshot variables of the models that resolve the water's depth (one tank only).
SNAPSHOT_VARIABLES = {
    "swe1d": ("surface", Variable("m", "water depth across the tank (cell centres, y from G)")),
    "swe2d": ("depth", Variable("m", "water depth above the tank floor on the deck grid (cell "
                                     "centres x, y from G, ship axes)")),
}


# Flooding runs: per compartment and per opening (label coordinates ``compartment`` and
# ``opening`` hold the names from the case).
FLOODING_VARIABLES = {
    "compartment_volume": Variable("m3", "water volume in the compartment", axis="compartment"),
    "compartment_level": Variable("m", "earth height of the compartment's free surface above "
                                       "the calm waterline (its lowest point when empty; swe1d, "
                                       "swe2d: the mean level, of the plane holding its volume)",
                                  axis="compartment"),
    "air_pressure": Variable("Pa", "gauge pressure of the compartment's air (0 while it vents; "
                                   "isothermal Boyle law while trapped)", axis="compartment"),
    "opening_flow": Variable("m3/s", "flow through the opening, + into the ship (from the sea) "
                                     "or towards the second compartment named; mean over the "
                                     "coupling step ending at the time",
                             axis="opening"),
    "opening_volume": Variable("m3", "volume passed through the opening since the start, + "
                                     "into the ship or towards the second compartment named",
                               axis="opening"),
    "trim": Variable("rad", "quasi-static trim of the ship from the flood water's longitudinal "
                            "moment, + bow down (0 for a ship held fixed)"),
}
FLOODING_LABELS = ("compartment name (from the case)", "opening name (from the case)")
# Snapshots of a case's one shallow-water compartment (when no tank has snapshots of its own).
COMPARTMENT_SNAPSHOTS = {
    "swe1d": ("compartment_surface",
              Variable("m", "water depth above the floor across the swe1d compartment (cell "
                            "centres, y from the centre line)")),
    "swe2d": ("compartment_depth",
              Variable("m", "water depth above the floor of the swe2d compartment on its grid "
                            "(cell centres x, y, ship axes)")),
}


@dataclass
class Prepared:
    case: object
    strip: object              # ship.strip.StripShip
    tanks: list                # coupling.dynamics.fluids.Tank

    @property
    def fluid_model(self):
        return self.case.fluid.model


def ship_description(prepared):
    """The ship model's derived numbers and their sources, as text for the archive: what the
    case's ship keys turned into (added mass, damping, inertia, and the assumptions behind
    them for the built-in de Kat tanker)."""
    if prepared.strip is None:
        return (f"ship held fixed upright at rest, the sea at "
                f"{prepared.case.flooding.sea_level_above_keel_m:g} m above the keel (a "
                "flooding rig: no ship dynamics)")
    hull_lines = list(getattr(prepared.strip.model.hull, "assumptions", ()))
    return "\n".join(hull_lines + assumption_lines(prepared.strip, prepared.case.ship.builtin))


def tanks_of(case):
    ship = case.ship
    return [Tank(breadth=t.breadth_m, length=t.length_m, height=t.height_m,
                 floor_z=t.floor_above_keel_m - ship.vcg_m, fill_depth=t.fill_depth_m,
                 center_y=t.center_y_m, density=t.density_kg_m3,
                 name=f"tanks[{i}]" if len(case.tanks) > 1 else "")
            for i, t in enumerate(case.tanks)]


def initial_flood_mass(case):
    """Mass (kg) of the water in the compartments at the start."""
    return RHO_SEA * sum(c.fill_depth_m * (c.x_max_m - c.x_min_m) * (c.y_max_m - c.y_min_m)
                         for c in case.compartments)


def flooding_of(case, reference_z, sea=None):
    """The case's flooding graph on the reference point O, ``reference_z`` m above the keel on
    the centre line (G, or the keel itself for a fixed ship)."""
    index = {c.name: k for k, c in enumerate(case.compartments)}
    compartments = []
    for c in case.compartments:
        box = (c.name, c.x_min_m, c.x_max_m, c.y_min_m, c.y_max_m,
               c.floor_above_keel_m - reference_z, c.ceiling_above_keel_m - reference_z,
               c.air_pipe, c.fill_depth_m * (c.x_max_m - c.x_min_m) * (c.y_max_m - c.y_min_m))
        if c.model == "swe1d":
            compartments.append(SweCompartment(*box, cells=c.cells, jet=c.jet_inflow,
                                               scheme=c.scheme))
        elif c.model == "swe2d":
            compartments.append(DeckCompartment(*box, cells=c.cells, cells_x=c.cells_x,
                                                jet=c.jet_inflow, scheme=c.scheme))
        else:
            compartments.append(BoxCompartment(*box))
    openings = [Opening(o.name, SEA if o.first == SEA_NAME else index[o.first], index[o.second],
                        Shape(o.shape, width=o.width_m, height=o.height_m,
                              diameter=o.diameter_m, side_angle=math.radians(o.side_angle_deg)),
                        o.plane, (o.center_x_m, o.center_y_m,
                                  o.center_z_above_keel_m - reference_z),
                        o.discharge_coefficient, opens_at=o.opens_at_s)
                for o in case.openings]
    f = case.flooding
    return FloodingGraph(compartments, openings, sea, rho=RHO_SEA, g=GRAVITY,
                         p_atm=f.atmospheric_pressure_pa, substeps=f.substeps)


def trim_stiffness(model):
    """Delta g GM_L (N m/rad) of the ship model at its loaded draft: the hydrostatic restoring
    moment per radian of trim (the prismatic hull trims about its mid-length, x = 0)."""
    upright = model.hull.upright(model.displacement, model.vcg, model.rho)
    return model.displacement * model.g * upright["GML"]


CACHE_VARIABLE = "SLOSHROLL_CACHE_DIR"


def bem_cache_dir(environ=None):
    """The folder where the ship's BEM tables are kept between runs (``ship.strip``): the
    environment's SLOSHROLL_CACHE_DIR, else $XDG_CACHE_HOME/sloshroll, else ~/.cache/sloshroll;
    None (nothing kept) when SLOSHROLL_CACHE_DIR is set but empty."""
    environ = os.environ if environ is None else environ
    if CACHE_VARIABLE in environ:
        return Path(environ[CACHE_VARIABLE]) if environ[CACHE_VARIABLE] else None
    base = environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "sloshroll"


def prepare(case):
    """The ship (its own mass, the tank and flood water carried at the loaded draft) and its
    tanks; for a fixed ship (flooding rig) no ship model (``strip`` None)."""
    s = case.ship
    hull = case_hull(case)
    tanks = tanks_of(case)
    if case.ship_fixed:
        return Prepared(case, None, tanks)
    carried = sum(t.mass for t in tanks) + initial_flood_mass(case)
    mass, vcg = own_mass_and_kg(case)
    strip = strip_theory_ship(hull, mass, vcg, s.roll_period_s, s.coefficient_period_s,
                              s.viscous_decrement_per_deg, carried_mass=carried, panels=s.panels,
                              rho=RHO_SEA, g=GRAVITY, radiation=s.radiation,
                              cache_dir=bem_cache_dir())
    return Prepared(case, strip, tanks)


def fluids_for(prepared):
    f = prepared.case.fluid
    options = {"frozen": {}, "quasi-static": {},
               "oscillator": {"damping_ratio": f.oscillator_damping_ratio},
               "multimodal": {"modes": f.modes, "damping_ratio": f.oscillator_damping_ratio},
               "swe1d": {"n_cells": f.cells, "cfl": f.cfl, "sequence_start": f.sequence_start,
                         "manning": f.manning_s_m13,
                         "laminar_viscosity": f.laminar_viscosity_m2_s, "scheme": f.scheme},
               "swe2d": {"n_cells_x": f.cells_x, "n_cells_y": f.cells_y, "cfl": f.cfl,
                         "sequence_start": f.sequence_start, "manning": f.manning_s_m13,
                         "scheme": f.scheme}}
    return [make_fluid(prepared.fluid_model, tank, GRAVITY, **options[prepared.fluid_model])
            for tank in prepared.tanks]


def sea_of(case):
    w = case.waves
    if w.kind == "regular":
        return Sea.regular(w.height_m, w.period_s, math.radians(w.phase_deg))
    if w.kind == "jonswap":
        return Sea.jonswap(w.significant_height_m, peak_period=w.peak_period_s, gamma=w.gamma,
                           seed=w.seed, components=w.components)
    return None


def excitation_periods(sea, points=40):
    """Periods (s) at which to solve the BEM for a sea: the one period of a regular wave, else
    ``points`` periods spanning the band the components were drawn from (the same for every
    seed, so the realisations of a sweep share one table; else the components' own span); the
    table interpolates between them."""
    periods = 2.0 * math.pi / sea.omegas
    if sea.is_regular:
        return periods
    if sea.band is not None:
        return np.geomspace(2.0 * math.pi / sea.band[1], 2.0 * math.pi / sea.band[0], points)
    return np.geomspace(periods.min(), periods.max(), points)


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

    @property
    def status(self):
        """The run's status, marked unreliable when a safeguard carried weight."""
        return self.trust.status(self.history.status) if self.trust else self.history.status


def _snapshot_layout(case):
    """Snapshots of the depth on the solver's own cell centres (its constructor is cheap; the
    water is built later)."""
    tank = tanks_of(case)[0]
    fluid = case.fluid
    name, variable = SNAPSHOT_VARIABLES[fluid.model]
    if fluid.model == "swe1d":
        cell_y = Glimm1D(fluid.cells, tank.breadth, center_y=tank.center_y,
                         scheme=fluid.scheme).cell_y
        return Snapshots(cell=cell_y, variables={name: variable})
    deck = Glimm2D(fluid.cells_x, fluid.cells_y, tank.length, tank.breadth,
                   center_y=tank.center_y, scheme=fluid.scheme)
    return Snapshots(variables={name: variable}, axes={
        "x": Axis(deck.cell_x, "m", "cell-centre position x, ship axes (+ forward of G)"),
        "y": Axis(deck.cell_y, "m", "cell-centre position y, ship axes (+ to port of G)")})


def _open_archive(case, output, attributes, snapshot_interval, waves=False):
    """The archive writer (None without ``output``), opened before any computation so a bad path
    fails at once; depth snapshots when one swe1d or swe2d tank is modelled; the flooding
    variables when the case has compartments; the wave elevation with ``waves``."""
    if output is None:
        return None, False
    snapshots = None
    with_snapshots = (snapshot_interval > 0 and len(case.tanks) == 1
                      and case.fluid.model in SNAPSHOT_VARIABLES)
    if snapshot_interval > 0 and len(case.tanks) > 1 and case.fluid.model in SNAPSHOT_VARIABLES:
        logger.warning("depth snapshots are written for a case with one tank only; this one "
                       "has %d, so none are kept (the loads and volumes of all are)",
                       len(case.tanks))
    if with_snapshots:
        snapshots = _snapshot_layout(case)
    elif snapshot_interval > 0 and len(_swe_compartments(case)) == 1:
        snapshots = _compartment_snapshot_layout(_swe_compartments(case)[0])
        with_snapshots = True
    variables = {**TIME_VARIABLES, **EXTRA_VARIABLES}
    if waves:
        variables.update(WAVE_VARIABLES)
    if case.fluid.model == "swe2d" and case.tanks:
        variables.update(LONGITUDINAL_VARIABLES)
    labels = None
    if case.floods:
        variables.update(FLOODING_VARIABLES)
        labels = {"compartment": Labels(tuple(c.name for c in case.compartments),
                                        FLOODING_LABELS[0])}
        if case.openings:
            labels["opening"] = Labels(tuple(o.name for o in case.openings), FLOODING_LABELS[1])
        else:
            variables = {k: v for k, v in variables.items() if v.axis != "opening"}
    writer = ArchiveWriter(output, dimension=TIME_DIMENSION, variables=variables,
                           case=case.to_toml(), fluid_model=case.fluid.model,
                           sequence_start=case.fluid.sequence_start, attributes=attributes,
                           snapshots=snapshots, labels=labels)
    return writer, with_snapshots


def _swe_compartments(case):
    return [c for c in case.compartments if c.model in COMPARTMENT_SNAPSHOTS]


def _compartment_snapshot_layout(c):
    """Snapshots of the one shallow-water compartment's depth: one cross-section (swe1d, cells
    across its breadth) or its deck grid (swe2d)."""
    breadth, center_y = c.y_max_m - c.y_min_m, 0.5 * (c.y_min_m + c.y_max_m)
    variables = dict([COMPARTMENT_SNAPSHOTS[c.model]])
    if c.model == "swe1d":
        cell_y = Glimm1D(c.cells, breadth, center_y=center_y, scheme=c.scheme).cell_y
        return Snapshots(cell=cell_y, cell_long_name="cell-centre position y across the "
                         f"swe1d compartment {c.name!r}, ship axes", variables=variables)
    deck = Glimm2D(c.cells_x, c.cells, c.x_max_m - c.x_min_m, breadth, center_y=center_y,
                   center_x=0.5 * (c.x_min_m + c.x_max_m), scheme=c.scheme)
    return Snapshots(variables=variables, axes={
        "x": Axis(deck.cell_x, "m", f"cell-centre position x in the swe2d compartment "
                                    f"{c.name!r}, ship axes (+ forward of G)"),
        "y": Axis(deck.cell_y, "m", f"cell-centre position y in the swe2d compartment "
                                    f"{c.name!r}, ship axes (+ to port of G)")})


def _flooding_record(graph, t, pose):
    """The flooding variables of one archive row (earth heights above the calm waterline)."""
    levels = graph.levels(graph.volume, pose.roll, pose.trim) + pose.height
    row = dict(compartment_volume=graph.volume.copy(), compartment_level=levels,
               air_pressure=graph.air_pressure(), trim=pose.trim)
    if graph.openings:
        # The flow as integrated over the last step (the instantaneous one at the start): near
        # equal heads a fixed step leaves the square-root law chattering about its root, the
        # step's mean flow does not.
        flow = graph.mean_flow if graph.mean_flow is not None else graph.flows(t, graph.volume,
                                                                              pose)
        row.update(opening_flow=flow, opening_volume=graph.passed.copy())
    return row


def _run(case, state, duration, time_step, record_every, sea, output, attributes,
         snapshot_interval, progress, analyse=None, watch_capsize=False):
    """The coupled run; ``analyse(history, prepared) -> (result, attributes)``, if given, runs
    before the archive is finished (its attributes join the archive's): returns (history,
    trust, statistics, statistics error, its result, flooding outcomes or None).
    ``watch_capsize``: a flooding run stops at the capsize criterion (``coupling.survival``;
    not for decays, which may start beyond its 30 deg)."""
    if case.ship_fixed:
        return _run_fixed(case, duration, time_step, record_every, sea, output, attributes,
                          progress)
    # The ship first (a fraction of a second): bad ship data must fail before any file exists.
    prepared = prepare(case)
    attributes = {**attributes, "ship_model": ship_description(prepared)}
    writer, with_snapshots = _open_archive(case, output, attributes, snapshot_interval,
                                           waves=sea is not None)
    try:
        waves = None
        if sea is not None:
            waves = WaveForcing(sea, prepared.strip.excitation(excitation_periods(sea)))
        fluids = fluids_for(prepared)
        flood = None
        if case.floods:
            model = prepared.strip.model
            flood = FloodWater(flooding_of(case, model.vcg, sea), model.vcg, model.draft,
                               trim_stiffness=trim_stiffness(model))
        coupled = CoupledShip(prepared.strip.model, fluids, time_step, state, waves,
                              flooding=flood)
        longitudinal = [f for f in fluids if hasattr(f, "longitudinal_loads")]
        snapshot_name = SNAPSHOT_VARIABLES.get(case.fluid.model, ("",))[0]
        next_snapshot = [0.0]
        lid = LidWatch()

        start_energy = coupled.energies()[1]

        record, criterion = None, None
        if flood is not None:
            graph = flood.graph
            record = FloodRecord(tuple(c.name for c in graph.compartments),
                                 tuple(k in graph.swe for k in range(len(graph.compartments))),
                                 tuple(c.plan_area for c in graph.compartments))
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
            writer.append(time=t, roll=s[2], roll_rate=s[5], sway=s[0], heave=s[1],
                          fluid_roll_moment=loads[2], fluid_volume=volume,
                          sway_velocity=s[3], heave_velocity=s[4], fluid_force_y=loads[0],
                          fluid_force_z=loads[1], ship_energy=energy[0],
                          system_energy=energy[1], fluid_sloshing_energy=energy[2],
                          ship_damping_dissipation=energy[3], wave_work=energy[4],
                          water_dissipation=water_dissipation(energy, start_energy), **extra)
            if with_snapshots and t >= next_snapshot[0] - 1e-9:
                if snapshot_name and len(fluids) == 1:
                    writer.append_snapshot(time_snapshot=t,
                                           **{snapshot_name: fluids[0].surface()})
                else:
                    k = flood.graph.swe[0]
                    name = COMPARTMENT_SNAPSHOTS[flood.graph.compartments[k].model][0]
                    writer.append_snapshot(time_snapshot=t, **{
                        name: flood.graph.swe_states[k][0].copy()})
                next_snapshot[0] += snapshot_interval

        stop = None if criterion is None else (lambda t, s: criterion.check(t, s[2]))
        history = simulate_coupled(coupled, duration, record_every, progress, on_record, stop)
        outcomes, steady = None, ""
        if record is not None:
            outcomes, steady = flooding_outcomes(record, history.status,
                                                 damage_time(case))
        largest = None
        if record is not None and record.volume:
            largest = dict(enumerate(np.max(np.array(record.volume), axis=0)))
        trust = Trust.of(water_bodies(fluids, flood.graph if flood is not None else None,
                                      largest), lid.describe(), steady)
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
        final.update(energy_attributes(history, case.fluid.model if case.tanks else ""))
        if outcomes is not None:
            final.update(outcome_attributes(outcomes, criterion))
        writer.finish(final)
    return history, trust, statistics, statistics_error, analysis, outcomes


def damage_time(case):
    """The first opening time of a flooding case (s): when its damage happens."""
    return min((o.opens_at_s for o in case.openings), default=0.0)


def outcome_attributes(outcomes, criterion):
    """A flooding run's outcomes as archive attributes, with the capsize criterion and the
    analysed window said in words."""
    return {**outcomes,
            "capsize_criterion": criterion.describe() if criterion is not None else
            "not watched (a decay: the run ends only at the intact ship's angle of vanishing "
            "stability)",
            "outcomes": "coupling.survival.outcomes: water on deck = the shallow-water "
                        "compartments (mean height = volume / plan area), hold = the "
                        "quasi-static ones; asymptotic values averaged over the second half of "
                        "the record after the damage (to the end or the capsize)"}


def water_dissipation(energy, start_total):
    """The water's dissipation since the start (J) from a row of ``CoupledShip.energies``: what
    closes the budget, wave work - ship damping dissipation - change of the total energy."""
    return energy[4] - energy[3] - (energy[1] - start_total)


def energy_budget(history):
    """The run's energy budget (J) from its record: the total energy of ship and water at the
    start and the end, the work of the waves, and what the ship's damping and the water took
    out; a dict, or None without a record."""
    energies = np.asarray(history.energies, dtype=float)
    if energies.ndim != 2 or energies.shape[0] < 1 or energies.shape[1] < 5:
        return None
    first, last = energies[0], energies[-1]
    return {"initial": float(first[1]), "final": float(last[1]),
            "wave_work": float(last[4]), "ship_damping": float(last[3]),
            "water": float(water_dissipation(last, first[1]))}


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


def energy_attributes(history, fluid_model=""):
    """``energy_budget`` as archive attributes (J), and ``energy_budget`` a sentence saying
    what the water's share is and what the fluid model leaves out."""
    budget = energy_budget(history)
    if budget is None:
        return {}
    attributes = {f"energy_{name}_J": value for name, value in budget.items()}
    if fluid_model in WATER_ENERGY:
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


def _run_fixed(case, duration, time_step, record_every, sea, output, attributes, progress):
    """Flooding alone, the ship held upright at rest (``flooding.ship_motion = "fixed"``): the
    reference point O on the keel at the centre line, the calm sea at
    ``sea_level_above_keel_m``; the water's loads (about O) are recorded, not applied."""
    attributes = {**attributes, "ship_model": ship_description(prepare(case))}
    writer, _ = _open_archive(case, output, attributes, 0.0, waves=sea is not None)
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

        def record(t):
            for k, held in enumerate(flood.graph.volume):
                largest[k] = max(largest.get(k, 0.0), float(held))
            loads = flood.loads(t, still, np.zeros(3))
            volume = flood.volume()
            energy = (0.0, flood.energy(still), 0.0, 0.0, 0.0)
            rows.append((t, loads, volume, energy))
            if writer is not None:
                waves = {} if sea is None else {"wave_elevation": float(sea.elevation(0.0, t))}
                writer.append(time=t, roll=0.0, roll_rate=0.0, sway=0.0, heave=0.0,
                              fluid_roll_moment=loads[2], fluid_volume=volume,
                              sway_velocity=0.0, heave_velocity=0.0, fluid_force_y=loads[0],
                              fluid_force_z=loads[1], ship_energy=0.0, system_energy=energy[1],
                              fluid_sloshing_energy=0.0, ship_damping_dissipation=0.0,
                              wave_work=0.0,
                              water_dissipation=water_dissipation(energy, rows[0][3][1]),
                              **_flooding_record(flood.graph, t, flood.pose(still)), **waves)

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
    if writer is not None:
        writer.finish(trust.attributes(status))
    return history, trust, None, "", None, None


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
    history, trust, _, _, (decay, error, damping), _ = _run(
        case, state, d.duration_s, d.time_step_s, d.record_every, None, output, attributes,
        d.snapshot_every_s, progress, analyse=_decay_analysis)
    return RunResult(history, output, decay, error, trust, roll_damping=damping)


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


def run_scenario(case, output=None, progress=None):
    """The case's own scenario: its waves (or calm water) from rest for run.duration_s. In a
    regular wave the added mass and damping are taken at the wave period. In a JONSWAP sea the
    result holds the statistics of roll and heave against the wave record (``statistics``)."""
    r = case.run
    sea = sea_of(case)
    if sea is not None and sea.is_regular:
        case = with_overrides(case, ship__coefficient_period_s=sea.period)
    attributes = {"scenario": "run", "time_step_s": float(r.time_step_s),
                  "sea": sea.description if sea is not None else "calm"}
    history, trust, statistics, error, _, outcomes = _run(
        case, ShipState(), r.duration_s, r.time_step_s, r.record_every, sea, output,
        attributes, r.snapshot_every_s, progress, watch_capsize=True)
    return RunResult(history, output, trust=trust, statistics=statistics,
                     statistics_error=error, outcomes=outcomes)


def amplitude_after_cycles(decay, cycles=2):
    """|roll| (rad) at the extremum ``cycles`` full cycles after release, from the decay's
    half-cycle peaks (the first is half a cycle after release); nan if the record is shorter."""
    index = 2 * cycles - 1
    return float(decay.peaks[index]) if decay is not None and decay.peaks.size > index \
        else math.nan
