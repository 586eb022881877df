"""Figures of archives: time series (roll, heave, water moment) or RAO sweeps, units on every
axis, the case and fluid model in the title; with deck depth snapshots (swe2d), a top view of
the deck water at a few times below the time series; for flooding runs (``compartment_volume``)
the water level of every compartment, the flow through every opening, the air pressures and the
heel; for runs in waves (``wave_elevation``), below the time series, the wave elevation trace and
the spectra of the wave, the roll and the heave against frequency (``ship.statistics``, the
archive's analysis window and segments when it has them); with tank free-surface snapshots
(``surface``, swe1d decays and runs), the water surface across the tank in the ship-fixed frame
at a few instants, each labelled with its time and roll angle."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

from ship import DecayError, analyse_decay  # noqa: E402
from ship.constants import RHO_SEA  # noqa: E402
from ship.statistics import record_statistics  # noqa: E402

from coupling.case import CaseError, parse_case  # noqa: E402
from coupling.survival.statistics import (capsize_probability, critical_height,  # noqa: E402
                                          limiting_kg, stored_curves)
from coupling.survival.summary import (CONFIDENCE, archive_rows, has_kg_axis,  # noqa: E402
                                       per_kg, summarise)
from coupling.results.archive import ArchiveError, read_archive  # noqa: E402
from coupling.views.labels import archive_models  # noqa: E402
from coupling.views.snapshots import (COMPARTMENT_DEPTH, COMPARTMENT_SURFACE,  # noqa: E402
                                      TANK_DEPTH, TANK_SURFACE, cell_edges)


def _title(data):
    attributes = data["attributes"]
    case = attributes.get("case", "")
    name = next((line.split("=", 1)[1].strip().strip('"') for line in case.splitlines()
                 if line.startswith("name")), "case")
    status = attributes.get("status", "complete" if data["complete"] else "incomplete")
    failed, unreliable = failed_points(data["variables"])
    if failed:
        status += f", {failed} failed point{'s' if failed > 1 else ''}"
    if unreliable:
        status += f", {unreliable} unreliable"
    waves = _rao_waves(data["variables"], attributes) if "period" in data["variables"] else ""
    return f"{name}{waves}, {archive_models(attributes)} ({status})"


def _rao_waves(variables, attributes):
    """", regular beam waves H = 2 m" of an RAO sweep: the archive's ``wave_height_m``, else its
    per-period ``wave_height`` (a range when they differ); "" when it holds neither."""
    if "wave_height_m" in attributes:
        return f", regular beam waves H = {float(attributes['wave_height_m']):g} m"
    if "wave_height" not in variables:
        return ""
    heights = _values(variables, "wave_height")
    heights = heights[np.isfinite(heights)]
    if heights.size == 0:
        return ""
    low, high = float(heights.min()), float(heights.max())
    return f", regular beam waves H = {low:g} m" if np.isclose(low, high, rtol=1e-9, atol=0) \
        else f", regular beam waves H = {low:g} to {high:g} m"


def plot_archive(path, output, times=None):
    """Write a figure of the archive at ``path`` to ``output`` (format from its suffix).
    ``times`` (s): the instants of the deck depth maps (swe2d) or of the tank surface curves
    (swe1d), each shown at the nearest snapshot (default: DEFAULT_MAPS evenly spaced
    snapshots); only for archives with such snapshots."""
    figure = archive_figure(path, times)
    try:
        figure.savefig(output, dpi=110)
    finally:
        plt.close(figure)
    return output


def archive_figure(path, times=None):
    """The figure ``plot_archive`` writes, as a matplotlib Figure (the caller closes it)."""
    data = read_archive(path)
    variables = data["variables"]
    kind, needed = (("time", TIME_SERIES_NEEDS) if "time" in variables else
                    ("period", RAO_NEEDS) if "period" in variables else
                    ("realisation", SURVIVAL_NEEDS) if "realisation" in variables else
                    (None, ()))
    if kind is None:
        raise ArchiveError(f"archive {path}: neither a time series (time), an RAO sweep "
                           "(period) nor a survival sweep (realisation)")
    missing = [name for name in needed if name not in variables]
    if missing:
        raise ArchiveError(f"archive {path}: no {missing[0]} variable, which the {kind} plot "
                           "needs")
    attributes = data["attributes"]
    flooding = kind == "time" and FLOODING in variables
    decks = _snapshot_spaces(variables, attributes, 2) if kind == "time" else []
    lines = _snapshot_spaces(variables, attributes, 1) if flooding else []
    has_surface = kind == "time" and not flooding and _has_snapshots(variables, TANK_SURFACE) \
        and "cell" in variables
    if times is not None and not (decks or lines or has_surface):
        raise ArchiveError(f"archive {path}: --times needs depth snapshots (the deck maps of "
                           "swe2d tanks and compartments, the surface curves of swe1d ones); "
                           "this archive has none: set decay.snapshot_every_s or "
                           "run.snapshot_every_s > 0 in the case of a run with shallow water")
    has_waves = kind == "time" and WAVE_ELEVATION in variables and not flooding
    has_extinction = kind == "time" and not flooding and attributes.get("scenario") == "decay"
    if decks or has_waves or has_surface or has_extinction or (flooding and lines):
        snapshots = _snapshot_indices(variables, times, path) \
            if decks or lines or has_surface else None
        # Rows of subfigures: the time series' 7 inches (a flooding run's FLOOD_PANEL per
        # panel), the waves' 5 inches (trace and spectra), per deck about 2.3 inches per row of
        # maps (a deck about 2.6 times as long as it is wide, two maps abreast), the tank
        # surface's SURFACE_HEIGHT.
        top = FLOOD_PANEL * (_flooding_panels(variables, attributes) + bool(lines)) \
            if flooding else 7.0
        heights = [top] + ([EXTINCTION_HEIGHT] if has_extinction else []) \
            + ([WAVE_HEIGHT] if has_waves else []) \
            + [MAP_ROW * _map_rows(len(snapshots)) + 0.4 for _ in decks] \
            + ([SURFACE_HEIGHT] if has_surface else [])
        figure = plt.figure(figsize=(9, sum(heights) + 0.5), layout="constrained")
        parts = list(np.atleast_1d(figure.subfigures(len(heights), 1, height_ratios=heights)))
        if flooding:
            _flooding(variables, attributes, parts.pop(0), lines, snapshots)
        else:
            _time_series(variables, parts.pop(0))
        if has_extinction:
            _extinction(variables, parts.pop(0))
        if has_waves:
            _waves(variables, attributes, parts.pop(0))
        for space, name in decks:
            _deck_maps(variables, name, space, snapshots, parts.pop(0))
        if has_surface:
            _tank_surface(variables, attributes, snapshots, parts.pop(0))
        layout = "constrained"
    elif flooding:
        figure = _flooding(variables, attributes)
        layout = "tight"
    elif kind == "realisation":
        figure = _survival(variables, attributes)
        layout = "tight"
    else:
        figure = _time_series(variables) if kind == "time" else _rao(variables)
        layout = "tight"
    figure.suptitle(_title(data), fontsize=10)
    if layout == "tight":                   # the constrained layout places subfigures
        figure.tight_layout()
    return figure


def _has_snapshots(variables, name):
    return name in variables and np.asarray(variables[name]["values"]).shape[0] > 0


SURFACE_HEIGHT = 4.5           # inches of the tank surface panel
SURFACE_PANEL_TITLE = "tank water surface, ship-fixed frame"


def _archive_tanks(attributes):
    """The tanks of the archive's case (``TankCase``), or () when its case cannot be read."""
    try:
        return parse_case(attributes.get("case", ""), "archive case", run_limits=False).tanks
    except CaseError:
        return ()


def _tank_of(tanks, cell):
    """(index, tank) of the tank whose breadth spans the cell centres ``cell`` (m, y from the
    centre line), or (None, None)."""
    for index, tank in enumerate(tanks):
        half = 0.5 * tank.breadth_m
        if np.all(np.abs(cell - tank.center_y_m) <= half + 1e-9):
            return index, tank
    return None, None


def _tank_surface(variables, attributes, snapshots, figure):
    """The tank water's free surface across the tank at the chosen snapshots, ship-fixed
    frame: y (m, + to port) against the height above the keel (m) of floor + depth (the depth
    is the solver's, normal to the floor), the tank's floor, walls and lid drawn, each curve
    labelled with its time and the roll angle then (interpolated in the roll record). Without
    the case's tank (an archive whose case cannot be read) the height is above the tank floor
    and the walls are the grid's ends."""
    cell = _values(variables, "cell")
    depth = _values(variables, TANK_SURFACE)[snapshots]
    snapshot_times = _values(variables, "time_snapshot")[snapshots]
    roll = np.degrees(np.interp(snapshot_times, _values(variables, "time"),
                                _values(variables, "roll")))
    tanks = _archive_tanks(attributes)
    index, tank = _tank_of(tanks, cell)
    ax = figure.subplots(1, 1)
    if tank is not None:
        floor, lid = tank.floor_above_keel_m, tank.floor_above_keel_m + tank.height_m
        left = tank.center_y_m - 0.5 * tank.breadth_m
        right = tank.center_y_m + 0.5 * tank.breadth_m
        name = f"tanks[{index}]" if len(tanks) > 1 else "tank"
        label = (f"{name}: {tank.breadth_m:g} m wide, {tank.length_m:g} m long, floor "
                 f"{floor:g} m above the keel, filled {tank.fill_depth_m:g} m at rest")
        ax.set_ylabel("height above the keel (m)")
        ax.axhline(floor + tank.fill_depth_m, color="0.55", lw=0.8, ls="--",
                   label="level at rest upright")
        # the lid only when the water comes near it: else it squashes the surface
        top = max(floor + float(np.nanmax(depth)), floor + tank.fill_depth_m)
        ceiling = lid if top > floor + 0.5 * tank.height_m else None
    else:
        width = cell[1] - cell[0] if cell.size > 1 else 1.0
        floor, left, right = 0.0, cell[0] - 0.5 * width, cell[-1] + 0.5 * width
        label, ceiling = "tank (the archive's case not readable: grid ends as walls)", None
        ax.set_ylabel("height above the tank floor (m)")
    top = floor + float(np.nanmax(depth)) if ceiling is None else ceiling
    wall_top = top + 0.15 * (top - floor)
    ax.plot([left, left, right, right], [wall_top, floor, floor, wall_top], color="#8a4b08",
            lw=2.0, label=label)
    if ceiling is not None:
        ax.plot([left, right], [ceiling, ceiling], color="#8a4b08", lw=2.0)
    for field, t, r in zip(depth, snapshot_times, roll):
        ax.plot(cell, floor + field, lw=1.3, label=f"t = {t:.1f} s, roll {r:+.2f} deg")
    ax.set_xlabel("y across the tank, ship axes (m, + to port)")
    ax.set_ylim(floor - 0.05 * (wall_top - floor), wall_top + 0.05 * (wall_top - floor))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize=7)
    ax.grid(alpha=0.3)
    ax.set_title(SURFACE_PANEL_TITLE, fontsize=9)


TIME_SERIES_NEEDS = ("roll", "heave", "sway", "fluid_roll_moment")
FLOODING = "compartment_volume"
FLOOD_PANEL = 2.3              # inches per panel of a flooding run's time series
DRAIN_MARKS = 4                # about this many round heads marked on a draining compartment


def _archive_case(attributes):
    """The archive's case (``coupling.case`` Case), or None when it cannot be read."""
    try:
        return parse_case(attributes.get("case", ""), "archive case", run_limits=False)
    except CaseError:
        return None


def _flooding_panels(variables, attributes):
    """Panels of a flooding run's time series: levels, tonnes, opening flows (with openings),
    air pressure (unless every compartment vents all the time: all zero), heel and trim
    (unless the ship is held fixed: all zero)."""
    panels = 2 + ("opening_flow" in variables)
    panels += bool(np.any(_values(variables, "air_pressure") != 0.0))
    case = _archive_case(attributes)
    panels += not (case is not None and case.ship_fixed)
    return panels


def _drain_times(case, name, t, level):
    """The times a draining compartment's level passes round heads above the centre of its
    lowest opening (``DRAIN_MARKS`` or so steps of 1, 2 or 5 x 10^n m; linear between records):
    [(head m, time s, level m)], [] when the compartment does not drain, has no opening or the
    case cannot be read. ``level``: earth height above the calm water (m), as archived."""
    if case is None or level.size < 2 or not level[-1] < level[0]:
        return []
    heights = [o.center_z_above_keel_m for o in case.openings if name in (o.first, o.second)]
    if not heights:
        return []
    if not case.ship_fixed:
        return []      # a moving ship's opening has no fixed height above the calm water
    sea = case.flooding.sea_level_above_keel_m
    head = level - (min(heights) - sea)
    start = float(head[0])
    if not start > 0.0:
        return []
    raw = start / (DRAIN_MARKS + 1)
    decade = 10.0 ** math.floor(math.log10(raw))
    step = max(m * decade for m in (1.0, 2.0, 5.0) if m * decade <= raw * (1 + 1e-9))
    marks = []
    for k in range(int(start / step + 1e-9), 0, -1):
        target = k * step
        if not target < start - 1e-9 * step or not np.min(head) <= target:
            continue
        j = int(np.argmax(head <= target))
        w = (head[j - 1] - target) / (head[j - 1] - head[j])
        marks.append((target, float(t[j - 1] + w * (t[j] - t[j - 1])),
                      float(level[j - 1] + w * (level[j] - level[j - 1]))))
    return marks


def _flooding(variables, attributes, figure=None, lines=(), snapshots=None):
    """Flooding run: compartment levels (and the sea's calm level), the water in each
    compartment in tonnes (sea water), opening flows, air pressure and heel and trim against
    time, on ``figure`` (a figure or subfigure; a new one if None). A panel that would only
    show zeros is left out: the air pressure when every compartment vents, the heel and trim
    of a ship held fixed. A fixed rig's draining compartment gets the times its level passes
    round heads above its opening (``_drain_times``), marked and listed. ``lines``: the
    (name, variable) of swe1d depth snapshots, drawn across the compartment at ``snapshots``
    under the time series."""
    t = _values(variables, "time")
    names = [str(n) for n in variables["compartment"]["values"]]
    case = _archive_case(attributes)
    panels = _flooding_panels(variables, attributes)
    if figure is None:
        figure = plt.figure(figsize=(8, FLOOD_PANEL * (panels + bool(lines)) + 0.5))
    grid = figure.add_gridspec(panels + bool(lines), 1)
    axes = [figure.add_subplot(grid[0])]
    axes += [figure.add_subplot(grid[i], sharex=axes[0]) for i in range(1, panels)]
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    if lines:
        _surfaces(variables, lines, snapshots, figure.add_subplot(grid[panels]))
    levels = _values(variables, "compartment_level")
    volumes = _values(variables, "compartment_volume")
    drains = []
    for k, name in enumerate(names):
        (line,) = axes[0].plot(t, levels[:, k], lw=1.2,
                               label=f"{name} (largest {np.max(volumes[:, k]):.4g} m3, at the "
                                     f"end {volumes[-1, k]:.4g} m3)")
        marks = _drain_times(case, name, t, levels[:, k])
        if marks:
            axes[0].plot([m[1] for m in marks], [m[2] for m in marks], "o", ms=4,
                         color=line.get_color(), label=f"{name}: drain times (listed)")
            drains.append(f"{name}, head above its opening:\n" + "\n".join(
                f"{head:.3g} m at {time:.2f} s" for head, time, _ in marks))
    axes[0].axhline(0.0, color="0.5", lw=0.8, ls="--", label="calm sea")
    axes[0].set_ylabel("water level above\ncalm water (m)")
    axes[0].legend(loc="best", fontsize=8)
    for text in drains:
        axes[0].text(0.99, 0.97, text, transform=axes[0].transAxes, ha="right", va="top",
                     fontsize=7, bbox=dict(boxstyle="round", facecolor="white", alpha=0.85))
    for k, name in enumerate(names):
        axes[1].plot(t, volumes[:, k] * RHO_SEA * 1e-3, lw=1.2, label=name)
    axes[1].set_ylabel(f"water in the\ncompartment (t,\nrho {RHO_SEA:g} kg/m3)")
    axes[1].legend(loc="best", fontsize=8)
    row = 2
    if "opening_flow" in variables:
        flows = _values(variables, "opening_flow")
        for j, name in enumerate(str(n) for n in variables["opening"]["values"]):
            axes[row].plot(t, flows[:, j], lw=1.2, label=name)
        axes[row].axhline(0.0, color="0.5", lw=0.6)
        axes[row].set_ylabel("opening flow (m3/s)\n+ into ship / to 2nd")
        axes[row].legend(loc="best", fontsize=8)
        row += 1
    pressure = _values(variables, "air_pressure") * 1e-3
    if np.any(pressure != 0.0):
        for k, name in enumerate(names):
            axes[row].plot(t, pressure[:, k], lw=1.2, label=name)
        axes[row].set_ylabel("air gauge\npressure (kPa)")
        axes[row].legend(loc="best", fontsize=8)
        row += 1
    if row < panels:
        axes[row].plot(t, np.degrees(_values(variables, "roll")), lw=1.0,
                       label="heel, + starboard down")
        if "trim" in variables:
            axes[row].plot(t, np.degrees(_values(variables, "trim")), lw=1.0,
                           label="trim, + bow down (quasi-static)")
            axes[row].legend(loc="best", fontsize=8)
        axes[row].set_ylabel("heel, trim (deg)")
    axes[-1].set_xlabel("time (s)")
    axes[-1].tick_params(labelbottom=True)
    for ax in axes:
        ax.grid(alpha=0.3)
    return figure


RAO_NEEDS = ("roll_rao_deg_per_m", "heave_rao")
SNAPSHOT_DIMENSION = "time_snapshot"


def _snapshot_spaces(variables, attributes, grid_axes):
    """[(the space's name, snapshot variable)] of the archive's depth snapshots on grids of
    ``grid_axes`` axes (1: swe1d cross-sections, 2: swe2d decks), with at least one snapshot:
    a tank's (``surface``, ``depth``), the one shallow-water compartment's
    (``compartment_surface``, ``compartment_depth``) or each compartment's
    (``compartment_surface_<k>``, ``compartment_depth_<k>``, k its index in the case)."""
    case = _archive_case(attributes)
    spaces = []
    for name, variable in variables.items():
        dims = variable["dims"]
        if len(dims) != grid_axes + 1 or dims[0] != SNAPSHOT_DIMENSION \
                or not _has_snapshots(variables, name) or variable["units"] != "m":
            continue
        spaces.append((_space_name(name, case), name))
    return spaces


def _space_name(variable, case):
    """The water body a snapshot variable belongs to: "tank", a compartment's name from the
    case, or the variable's own name when the case does not say."""
    if variable in (TANK_SURFACE, TANK_DEPTH):
        return "tank"
    base, _, index = variable.rpartition("_")
    if case is None:
        return variable
    if base in (COMPARTMENT_SURFACE, COMPARTMENT_DEPTH) and index.isdigit() \
            and int(index) < len(case.compartments):
        return case.compartments[int(index)].name
    model = {COMPARTMENT_SURFACE: "swe1d", COMPARTMENT_DEPTH: "swe2d"}.get(variable)
    named = [c.name for c in case.compartments if c.model == model]
    return named[0] if len(named) == 1 else variable


def _surfaces(variables, lines, snapshots, ax):
    """Depth across each swe1d compartment (``lines``: (name, variable)) at the snapshots
    ``snapshots``."""
    times = _values(variables, SNAPSHOT_DIMENSION)
    for space, name in lines:
        depth = _values(variables, name)
        y = _values(variables, variables[name]["dims"][1])
        for i in snapshots:
            ax.plot(y, depth[i], lw=1.2, label=f"{space}, t = {times[i]:.1f} s")
    ax.set_xlabel("y across the compartment, ship axes (m, + to port)")
    ax.set_ylabel("depth above\nits floor (m)")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)


def _values(variables, name):
    return np.asarray(variables[name]["values"], dtype=float)


def _time_series(variables, figure=None):
    """Roll, motion of G and the water's roll moment against time, on ``figure`` (a figure or
    subfigure; a new one if None)."""
    t = _values(variables, "time")
    if figure is None:
        figure = plt.figure(figsize=(8, 7))
    axes = figure.subplots(3, 1, sharex=True)
    axes[0].plot(t, np.degrees(_values(variables, "roll")), lw=1.0)
    axes[0].set_ylabel("roll (deg)")
    axes[1].plot(t, _values(variables, "heave"), lw=1.0, label="heave")
    axes[1].plot(t, _values(variables, "sway"), lw=1.0, label="sway")
    axes[1].set_ylabel("motion of G (m)")
    axes[1].legend(loc="upper right", fontsize=8)
    axes[2].plot(t, _values(variables, "fluid_roll_moment") * 1e-6, lw=1.0)
    axes[2].set_ylabel("water roll moment (MN m)")
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(alpha=0.3)
    return figure


WAVE_ELEVATION = "wave_elevation"
WAVE_HEIGHT = 5.0              # inches of the waves' rows
EXTINCTION_HEIGHT = 3.6        # inches of a decay's roll extinction panel
EXTINCTION_TITLE = "roll extinction (half cycles)"


def _extinction(variables, figure):
    """A decay's roll extinction curve: the half-cycle decrement dphi = |phi_k| - |phi_k+1|
    against the mean amplitude phi_m of the two peaks (deg), from ``ship.analyse_decay`` of
    the roll record (about its final mean heel), and its fit dphi = a phi_m + b phi_m^2 with
    the damping ratio a / pi; a record too short for the analysis says so in the panel."""
    ax = figure.subplots(1, 1)
    ax.set_xlabel("mean roll amplitude phi_m of a half cycle (deg)")
    ax.set_ylabel("decrement dphi per\nhalf cycle (deg)")
    ax.set_title(EXTINCTION_TITLE, fontsize=9)
    ax.grid(alpha=0.3)
    try:
        decay = analyse_decay(_values(variables, "time"), _values(variables, "roll"))
    except DecayError as error:
        ax.text(0.5, 0.5, f"no extinction curve: {error}", ha="center", va="center",
                fontsize=8, transform=ax.transAxes)
        return
    peaks = np.degrees(decay.peaks)
    mean_amplitude = 0.5 * (peaks[:-1] + peaks[1:])
    ax.plot(mean_amplitude, peaks[:-1] - peaks[1:], "o", ms=4, label="the record's half cycles")
    fine = np.linspace(0.0, float(mean_amplitude.max()) * 1.05, 100)
    ax.plot(fine, decay.a * fine + decay.b * np.radians(1.0) * fine ** 2, "-", color="k", lw=1.0,
            label=f"fit a phi_m + b phi_m^2: a = {decay.a:.4g}, b = {decay.b:.4g} 1/rad "
                  f"(damping ratio a/pi = {decay.damping_ratio:.4g})")
    ax.set_xlim(left=0.0)
    ax.legend(loc="best", fontsize=8)


def _waves(variables, attributes, figure):
    """The incident wave elevation at G's calm position against time, and the one-sided
    spectra of the wave elevation, the roll and the heave against frequency, each on its own
    axis (their units differ), over the archive's analysis window (``statistics_start_s``,
    ``statistics_segment_s`` of a JONSWAP run) or the default of ``ship.statistics``."""
    t = _values(variables, "time")
    wave = _values(variables, WAVE_ELEVATION)
    grid = figure.add_gridspec(2, 3, height_ratios=(1.0, 1.5))
    trace = figure.add_subplot(grid[0, :])
    trace.plot(t, wave, lw=0.8)
    trace.set_ylabel("wave elevation\nat G (m)")
    trace.set_xlabel("time (s)")
    trace.grid(alpha=0.3)
    options = {}
    if "statistics_start_s" in attributes:
        options = dict(transient=float(attributes["statistics_start_s"]) - float(t[0]),
                       segment_duration=float(attributes["statistics_segment_s"]))
    keep = _uniform(t)
    records = ((WAVE_ELEVATION, wave, "wave elevation", "m"),
               ("roll", np.degrees(_values(variables, "roll")), "roll", "deg"),
               ("heave", _values(variables, "heave"), "heave", "m"))
    for column, (name, values, label, units) in enumerate(records):
        ax = figure.add_subplot(grid[1, column])
        ax.set_xlabel("frequency (rad/s)")
        ax.set_ylabel(f"{label} spectrum ({units}² s/rad)")
        ax.grid(alpha=0.3)
        try:
            stats = record_statistics(t[:keep], values[:keep], label, units, **options)
        except ValueError as error:
            ax.text(0.5, 0.5, f"no spectrum:\n{error}", ha="center", va="center", fontsize=7,
                    wrap=True, transform=ax.transAxes)
            continue
        ax.plot(stats.omega, stats.spectrum, lw=1.0)
        ax.set_xlim(0.0, min(float(stats.omega[-1]), 3.0))
        ax.set_title(f"{label}\nsignificant height 4 sqrt(m0) = {stats.significant_height:.3g} "
                     f"{units}" if column == 0 else
                     f"{label}\nsignificant amplitude 2 sqrt(m0) = "
                     f"{stats.significant_amplitude:.3g} {units}", fontsize=7)
        if column == 0:
            trace.axvspan(stats.start, stats.start + stats.duration, color="0.9", zorder=0,
                          label="analysed")
            trace.legend(loc="upper right", fontsize=8)
    figure.suptitle("incident wave and response spectra (one-sided, Welch)", fontsize=9)


def _uniform(t):
    """Rows of ``t`` on its first sampling interval's grid (the last row of a run whose
    duration is not a whole number of records falls between)."""
    if t.size < 3:
        return t.size
    interval = t[1] - t[0]
    on_grid = np.abs(t - t[0] - interval * np.round((t - t[0]) / interval)) <= 1e-6 * interval
    return int(np.sum(on_grid))


DEFAULT_MAPS = 4
MAX_MAPS = 8
MAP_ROW = 2.3                  # inches per row of deck maps


def _snapshot_indices(variables, times, path, what="depth"):
    """Indices of the snapshots to show: the nearest to each of ``times`` (s, within the span of
    the snapshots), or DEFAULT_MAPS evenly spaced ones from the first to the last; ``what``
    names the snapshots in the message."""
    snapshot_times = _values(variables, "time_snapshot")
    count = snapshot_times.size
    if times is None:
        return np.unique(np.round(np.linspace(0, count - 1, min(DEFAULT_MAPS, count)))
                         .astype(int))
    first, last = snapshot_times[0], snapshot_times[-1]
    outside = [t for t in times if not first - 1e-9 <= t <= last + 1e-9]
    if outside:
        raise ArchiveError(f"--times {outside[0]:g} s: the {what} snapshots of {path} span "
                           f"{first:g} to {last:g} s")
    return np.array([int(np.argmin(np.abs(snapshot_times - t))) for t in times])


def _map_rows(count):
    """Rows of the grid of ``count`` depth maps, two abreast."""
    return 1 if count <= 1 else -(-count // 2)


def _deck_maps(variables, name, space, snapshots, figure):
    """Top view of the water of one swe2d tank or compartment (snapshot variable ``name``, the
    space called ``space``): depth maps at the chosen snapshots, x (forward) along, y (to
    port) up, ship axes, equal aspect, one colour scale for all its panels, each panel titled
    with the space and the time."""
    dims = variables[name]["dims"]
    x, y = _values(variables, dims[1]), _values(variables, dims[2])
    depth = _values(variables, name)[snapshots]
    snapshot_times = _values(variables, SNAPSHOT_DIMENSION)[snapshots]
    columns = 1 if len(snapshots) == 1 else 2
    # Shared y (one tick column on the left); every map keeps its own x labels, since a
    # missing last map would otherwise leave its column without them.
    axes = np.atleast_1d(figure.subplots(_map_rows(len(snapshots)), columns,
                                         sharey=True)).ravel()
    low, high = float(np.nanmin(depth)), float(np.nanmax(depth))
    if high <= low:                        # water at rest upright: a flat map still needs a range
        low, high = low - 0.5, high + 0.5
    x_edges, y_edges = cell_edges(x), cell_edges(y)
    for index, (ax, field, t) in enumerate(zip(axes, depth, snapshot_times)):
        # depth is (x, y); pcolormesh wants rows along its vertical axis (y)
        mesh = ax.pcolormesh(x_edges, y_edges, field.T, vmin=low, vmax=high, cmap="viridis",
                             shading="flat")
        ax.set_aspect("equal")
        ax.set_title(f"{space}, t = {t:.1f} s", fontsize=9)
        ax.set_xlabel("x, forward of G (m)")
        if index % columns == 0:
            ax.set_ylabel("y, to port of G (m)")
    for ax in axes[len(snapshots):]:
        ax.set_visible(False)
    bar = figure.colorbar(mesh, ax=list(axes[:len(snapshots)]), shrink=0.9)
    bar.set_label("water depth above the floor (m)")
    figure.suptitle(f"{space}: water seen from above (ship axes)", fontsize=9)


def _rao(variables):
    """Roll and heave RAOs against the period: the points whose status is "done" as values,
    those marked unreliable (volume correction, lid contact) ringed hollow in red; failed points
    (no steady response, capsize, ...) only as marks on the period axis, never as values."""
    period = _values(variables, "period")
    status = [str(x) for x in variables["status"]["values"]] if "status" in variables \
        else ["done"] * period.size
    done = np.array([s.startswith("done") for s in status], dtype=bool)
    unreliable = np.array(["unreliable" in s for s in status], dtype=bool)
    figure, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for ax, name, label in ((axes[0], "roll_rao_deg_per_m", "roll RAO (deg/m)"),
                            (axes[1], "heave_rao", "heave RAO (m/m)")):
        values = _values(variables, name)
        ax.plot(period[done], values[done], "o-", label="steady response")
        if np.any(unreliable):
            ax.plot(period[unreliable], values[unreliable], "o", markerfacecolor="white",
                    markeredgecolor="tab:red",
                    label="unreliable (safeguards carried weight, see status)")
            ax.legend(loc="best", fontsize=8)
        if not np.all(done):
            ax.plot(period[~done], np.zeros(int(np.sum(~done))), "x", color="tab:red",
                    clip_on=False, label="failed (see the archive's status)")
            ax.legend(loc="best", fontsize=8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].set_xlabel("wave period (s)")
    return figure


SURVIVAL_NEEDS = ("significant_height_m", "seed", "capsized", "deck_water_height_asymptotic_m",
                  "status")


def _shown_kg(rows, attributes):
    """The KG (m) whose sweep a survival figure with a KG axis draws in full: the case's own
    when it was run, else the middle of those run."""
    kgs = [kg for kg, _ in per_kg(rows)]
    try:
        stored = parse_case(attributes.get("case", ""), "archive case", run_limits=False)
        own = round(stored.ship.vcg_m, 9)
    except CaseError:
        own = None
    return own if own in kgs else kgs[len(kgs) // 2]


def _survival(variables, attributes):
    """Survival sweep: the asymptotic mean height of water on deck of every realisation (dots:
    survived, crosses: capsized - up to its capsize) and the mean per height, against Hs; the
    capsize fraction per height with its exact binomial confidence band, the logistic fit and
    Hs_crit with its interval; and, when the archive keeps them, the Kaplan-Meier survival
    curves per height against the time after the damage. With a KG axis, all of that for one
    KG (``_shown_kg``) and below it the limiting-KG curve (``_limiting_kg``)."""
    rows = archive_rows(variables)
    kg_axis = has_kg_axis(rows)
    all_rows, shown_kg = rows, None
    if kg_axis:
        shown_kg = _shown_kg(rows, attributes)
        rows = dict(per_kg(rows))[shown_kg]
    summaries = summarise(rows)
    hs = np.array([r["significant_height_m"] for r in rows])
    height = np.array([r["deck_water_height_asymptotic_m"] for r in rows])
    capsized = np.array([r["capsized"] > 0.5 for r in rows])
    failed = np.array([r["status"].startswith("failed") for r in rows])
    curves = stored_curves(attributes, kg=shown_kg)
    panels = 2 + (curves is not None) + kg_axis
    figure = plt.figure(figsize=(7, 0.5 + 3.0 * panels))
    grid = figure.add_gridspec(panels, 1)
    axes = [figure.add_subplot(grid[0])]
    axes.append(figure.add_subplot(grid[1], sharex=axes[0]))
    axes[0].plot(hs[~capsized & ~failed], height[~capsized & ~failed], "o", ms=4,
                 color="tab:blue", alpha=0.6, label="realisation, survived")
    axes[0].plot(hs[capsized & ~failed], height[capsized & ~failed], "x", ms=5,
                 color="tab:red", alpha=0.7, label="realisation, capsized (up to the capsize)")
    flagged = np.array(["unreliable" in r["status"] for r in rows]) & ~failed
    if flagged.any():
        # ringed as the RAO plot rings its unreliable points: the value is drawn, but not to
        # be trusted (a safeguard carried weight; the row's status says which)
        axes[0].plot(hs[flagged], height[flagged], "o", ms=9, mfc="none", mec="tab:red",
                     label=f"unreliable ({int(flagged.sum())}; see the status)")
    axes[0].plot([s.significant_height for s in summaries], [s.deck_height for s in summaries],
                 "-", color="k", lw=1.2, label="mean per Hs")
    axes[0].set_ylabel("asymptotic mean height of\nwater on deck (m)")
    axes[0].legend(loc="best", fontsize=8)
    if kg_axis:
        count = len(list(per_kg(all_rows)))
        axes[0].set_title(f"at KG {shown_kg:.2f} m (one of {count} KGs; Hs_crit against KG "
                          "at the bottom)", fontsize=9)
    x = np.array([s.significant_height for s in summaries])
    axes[1].fill_between(x, [s.low for s in summaries], [s.high for s in summaries],
                         color="tab:red", alpha=0.2,
                         label=f"{100 * CONFIDENCE:.0f} % interval (exact binomial)")
    axes[1].plot(x, [s.fraction for s in summaries], "o-", color="tab:red",
                 label="fraction capsized")
    counts = sorted({s.runs for s in summaries})
    runs = str(counts[0]) if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    fit = critical_height(rows)
    if fit.estimable:
        fine = np.linspace(x.min(), x.max(), 200)
        axes[1].plot(fine, capsize_probability(fine, fit), "--", color="k", lw=1.0,
                     label=f"logistic fit, Hs_crit {fit.height:.2f} m")
        low = fit.low if np.isfinite(fit.low) else x.min()
        high = fit.high if np.isfinite(fit.high) else x.max()
        open_ends = [side for side, end in (("below", fit.low), ("above", fit.high))
                     if not np.isfinite(end)]
        axes[1].axvspan(low, high, color="0.5", alpha=0.15,
                        label=f"Hs_crit {100 * fit.confidence:.0f} % interval (profile"
                              + (f"; open {' and '.join(open_ends)}" if open_ends else "")
                              + ")")
    axes[1].set_ylim(-0.02, 1.02)
    axes[1].set_ylabel("capsize probability (-)")
    axes[1].set_xlabel("significant wave height Hs (m)")
    duration = attributes.get("duration_s")
    axes[1].legend(loc="best", fontsize=8,
                   title=(f"{runs} realisations per Hs" + (f" of {float(duration):.0f} s"
                                                           if duration is not None else "")))
    if curves is not None:
        ax = figure.add_subplot(grid[2])
        curve_heights, time, surviving, _ = curves
        for h, s in zip(curve_heights, surviving):
            ax.step(time, s, where="post", label=f"Hs {h:.2f} m")
        ax.set_xlabel("time after the damage (s)")
        ax.set_ylabel("surviving fraction S(t)\n(Kaplan-Meier, -)")
        ax.set_ylim(-0.02, 1.02)
        ax.legend(loc="best", fontsize=7, ncol=2)
        axes.append(ax)
    if kg_axis:
        ax = figure.add_subplot(grid[panels - 1])
        _limiting_kg(ax, all_rows)
        axes.append(ax)
    figure.tight_layout()
    for ax in axes:
        ax.grid(alpha=0.3)
    return figure


def _limiting_kg(ax, rows):
    """The limiting-KG curve of a sweep with a KG axis: Hs_crit of each KG with its
    profile-likelihood band against KG; an open end of a band drawn to the heights that KG
    sampled; a KG whose Hs_crit is not estimable marked on the KG axis, never as a value."""
    curve = limiting_kg(rows)
    kg = np.array([k for k, _ in curve])
    fits = [fit for _, fit in curve]
    estimable = np.array([fit.estimable for fit in fits], dtype=bool)
    height = np.array([fit.height for fit in fits])
    low = np.array([fit.low if np.isfinite(fit.low) else fit.sampled_low for fit in fits])
    high = np.array([fit.high if np.isfinite(fit.high) else fit.sampled_high for fit in fits])
    opened = any(fit.estimable and not (np.isfinite(fit.low) and np.isfinite(fit.high))
                 for fit in fits)
    confidence = fits[0].confidence
    if np.any(estimable):
        band = f"{100 * confidence:.0f} % interval (profile likelihood" + \
            ("; an open end drawn to the sampled Hs" if opened else "") + ")"
        ax.fill_between(kg, np.where(estimable, low, np.nan), np.where(estimable, high, np.nan),
                        color="tab:purple", alpha=0.2, label=band)
        ax.errorbar(kg[estimable], height[estimable],
                    yerr=[height[estimable] - low[estimable], high[estimable] - height[estimable]],
                    fmt="o-", color="tab:purple", capsize=3, label="Hs_crit (50 % capsize)")
    if not np.all(estimable):
        ax.plot(kg[~estimable], np.zeros(int(np.sum(~estimable))), "x", color="tab:red",
                clip_on=False, label="Hs_crit not estimable (see the summary)")
    ax.set_xlabel("KG, centre of gravity above the keel (m)")
    ax.set_ylabel("critical significant wave\nheight Hs_crit (m)")
    # the heights sampled set the scale, so that a curve without any estimate still reads in m
    sampled = [fit.sampled_high for fit in fits if np.isfinite(fit.sampled_high)]
    ax.set_ylim(0.0, max([ax.get_ylim()[1], *sampled]))
    ax.legend(loc="best", fontsize=8)


def failed_points(variables):
    """Numbers of RAO points (failed, unreliable) by their status ((0, 0) for time series)."""
    if "period" not in variables or "status" not in variables:
        return 0, 0
    status = [str(x) for x in variables["status"]["values"]]
    return (sum(not s.startswith("done") for s in status),
            sum("unreliable" in s for s in status))


__all__ = ["archive_figure", "plot_archive"]
