"""The archive layout of a coupled run: the variables beyond the time history (ship, sea,
statistics, snapshots of the water, the flooding graph per compartment and opening), and the
archive opened for a case."""
import logging
from dataclasses import dataclass

import numpy as np

from sloshing import Glimm1D, Glimm2D

from coupling.results.archive import (ArchiveWriter, Axis, Labels, Snapshots, TIME_DIMENSION,
                                      TIME_VARIABLES, Variable)
from coupling.case import tank_fluid_model, water_models
from coupling.run.build import tanks_of

logger = logging.getLogger(__name__)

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
    "opening_inside_level": Variable("m", "earth height above the calm waterline of the "
                                          "second compartment's water at the opening (the "
                                          "surface over the cells it feeds for shallow water, "
                                          "else the plane; its lowest point when empty): at a "
                                          "damage onto a deck, the elevation of the water on "
                                          "deck above the still sea (the SEM quantity)",
                                     axis="opening"),
    "compartment_pressed_up": Variable("1", "1 while the compartment is full of water (pressed "
                                            "up: no free surface, its volume fixed, its "
                                            "openings' heads setting its pressure), else 0",
                                       axis="compartment"),
    "compartment_top_pressure": Variable("Pa", "gauge pressure of the water at the highest point "
                                               "of a pressed-up compartment, set by the heads "
                                               "at its openings (0 while it has a free "
                                               "surface)", axis="compartment"),
    "trim": Variable("rad", "quasi-static trim of the ship from the flood water's longitudinal "
                            "moment, + bow down (0 for a ship held fixed)"),
}
FLOODING_LABELS = ("compartment name (from the case)", "opening name (from the case)")
# Snapshots of the flooding compartments modelled as shallow water. A compartment that is the
# run's only snapshotted body keeps these names (with the axes ``cell`` or ``x``, ``y``); when
# the run snapshots several bodies (a tank and a compartment, or several compartments) each
# compartment's variable and axes carry its index in the case's compartments instead:
# ``compartment_depth_<k>`` on ``compartment_x_<k>``, ``compartment_y_<k>`` (swe2d) and
# ``compartment_surface_<k>`` on ``compartment_cell_<k>`` (swe1d).
COMPARTMENT_SNAPSHOTS = {
    "swe1d": ("compartment_surface",
              Variable("m", "water depth above the floor across the swe1d compartment (cell "
                            "centres, y from the centre line)")),
    "swe2d": ("compartment_depth",
              Variable("m", "water depth above the floor of the swe2d compartment on its grid "
                            "(cell centres x, y, ship axes)")),
}


@dataclass(frozen=True)
class SnapshotBody:
    """A water body whose depth the archive snapshots: its snapshot variable, and where its
    depth comes from - the fluid model of tank ``tank`` (an index into the run's fluids) or the
    flooding compartment ``compartment`` (an index into the case's compartments)."""
    variable: str
    tank: int = None
    compartment: int = None


def _tank_snapshot_layout(case):
    """Name, variable and axes of the one tank's depth on the solver's own cell centres (its
    constructor is cheap; the water is built later)."""
    tank = tanks_of(case)[0]
    fluid = case.fluid
    name, variable = SNAPSHOT_VARIABLES[fluid.model]
    if fluid.model == "swe1d":
        cell_y = Glimm1D(fluid.cells, tank.breadth, center_y=tank.center_y,
                         scheme=fluid.scheme).cell_y
        return name, variable, {"cell": Axis(cell_y, "m", "cell-centre position y, ship axes")}
    deck = Glimm2D(fluid.cells_x, fluid.cells_y, tank.length, tank.breadth,
                   center_y=tank.center_y, scheme=fluid.scheme)
    return name, variable, {
        "x": Axis(deck.cell_x, "m", "cell-centre position x, ship axes (+ forward of G)"),
        "y": Axis(deck.cell_y, "m", "cell-centre position y, ship axes (+ to port of G)")}


def _compartment_snapshot_layout(c, suffix=""):
    """Name, variable and axes of a shallow-water compartment's depth: one cross-section
    (swe1d, cells across its breadth) or its deck grid (swe2d); ``suffix`` ("" or "_<k>")
    names them (see COMPARTMENT_SNAPSHOTS)."""
    breadth, center_y = c.y_max_m - c.y_min_m, 0.5 * (c.y_min_m + c.y_max_m)
    name, variable = COMPARTMENT_SNAPSHOTS[c.model]
    if suffix:
        variable = Variable(variable.units, f"{variable.long_name}; compartment {c.name!r}")
    prefix = "compartment_" if suffix else ""
    if c.model == "swe1d":
        cell_y = Glimm1D(c.cells, breadth, center_y=center_y, scheme=c.scheme).cell_y
        return name + suffix, variable, {f"{prefix}cell{suffix}": Axis(
            cell_y, "m", f"cell-centre position y across the swe1d compartment {c.name!r}, "
                         "ship axes")}
    deck = Glimm2D(c.cells_x, c.cells, c.x_max_m - c.x_min_m, breadth, center_y=center_y,
                   center_x=0.5 * (c.x_min_m + c.x_max_m), scheme=c.scheme)
    return name + suffix, variable, {
        f"{prefix}x{suffix}": Axis(deck.cell_x, "m", f"cell-centre position x in the swe2d "
                                                     f"compartment {c.name!r}, ship axes (+ "
                                                     "forward of G)"),
        f"{prefix}y{suffix}": Axis(deck.cell_y, "m", f"cell-centre position y in the swe2d "
                                                     f"compartment {c.name!r}, ship axes (+ to "
                                                     "port of G)")}


def snapshot_plan(case, snapshot_interval):
    """(Snapshots, bodies): the depth snapshots of a run - of its tank when the case has one
    swe1d or swe2d tank, and of every shallow-water flooding compartment - and the
    ``SnapshotBody`` of each; (None, ()) without any or with ``snapshot_interval`` 0."""
    if snapshot_interval <= 0:
        return None, ()
    with_tank = len(case.tanks) == 1 and case.fluid.model in SNAPSHOT_VARIABLES
    if len(case.tanks) > 1 and case.fluid.model in SNAPSHOT_VARIABLES:
        logger.warning("depth snapshots are written for a case with one tank only; this one "
                       "has %d, so none of theirs are kept (the loads and volumes of all are)",
                       len(case.tanks))
    compartments = [k for k, c in enumerate(case.compartments)
                    if c.model in COMPARTMENT_SNAPSHOTS]
    layouts, bodies = [], []
    if with_tank:
        layouts.append(_tank_snapshot_layout(case))
        bodies.append(SnapshotBody(layouts[-1][0], tank=0))
    indexed = len(compartments) + with_tank > 1
    for k in compartments:
        layouts.append(_compartment_snapshot_layout(case.compartments[k],
                                                    f"_{k}" if indexed else ""))
        bodies.append(SnapshotBody(layouts[-1][0], compartment=k))
    if not layouts:
        return None, ()
    if len(layouts) == 1 and "cell" in layouts[0][2]:
        name, variable, axes = layouts[0]
        return Snapshots(cell=axes["cell"].values, cell_long_name=axes["cell"].long_name,
                         variables={name: variable}), tuple(bodies)
    return Snapshots(variables={name: variable for name, variable, _ in layouts},
                     axes={axis: value for _, _, axes in layouts for axis, value in axes.items()},
                     grids={name: tuple(axes) for name, _, axes in layouts}), tuple(bodies)


def snapshot_row(bodies, fluids, graph):
    """The snapshot variables of one ``append_snapshot``: each body's depth now (``graph``:
    the flooding graph, None without one)."""
    states = graph.swe_states if graph is not None and any(
        body.compartment is not None for body in bodies) else {}
    return {body.variable: fluids[body.tank].surface() if body.tank is not None
            else np.array(states[body.compartment][0], copy=True) for body in bodies}


def _open_archive(case, output, attributes, snapshot_interval, waves=False):
    """The archive writer (None without ``output``), opened before any computation so a bad path
    fails at once; depth snapshots of every shallow-water body (``snapshot_plan``); the flooding
    variables when the case has compartments; the wave elevation with ``waves``. Returns
    (writer, the snapshotted bodies)."""
    if output is None:
        return None, ()
    snapshots, bodies = snapshot_plan(case, snapshot_interval)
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
                           case=case.to_toml(), fluid_model=tank_fluid_model(case),
                           sequence_start=case.fluid.sequence_start,
                           attributes={**attributes, "water_models": water_models(case)},
                           snapshots=snapshots, labels=labels)
    return writer, bodies


def _flooding_record(graph, t, pose):
    """The flooding variables of one archive row (earth heights above the calm waterline)."""
    planes = graph.levels(graph.volume, pose.roll, pose.trim)
    levels = planes + pose.height
    row = dict(compartment_volume=graph.volume.copy(), compartment_level=levels,
               air_pressure=graph.air_pressure(), trim=pose.trim,
               compartment_pressed_up=graph.full.astype(float),
               compartment_top_pressure=graph.top_pressure(t, pose))
    if graph.openings:
        # The flow as integrated over the last step (the instantaneous one at the start): near
        # equal heads a fixed step leaves the square-root law chattering about its root, the
        # step's mean flow does not.
        flow = graph.mean_flow if graph.mean_flow is not None else graph.flows(t, graph.volume,
                                                                              pose)
        row.update(opening_flow=flow, opening_volume=graph.passed.copy(),
                   opening_inside_level=np.array([
                       graph.side_level(j, opening.side_b, planes, pose.roll, None, pose.trim)
                       + pose.height for j, opening in enumerate(graph.openings)]))
    return row
