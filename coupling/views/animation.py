"""Animation of an archive's depth snapshots: the ship's section (its midship section when the
hull comes from offsets) rolled at every snapshot, the water of every snapshotted tank or
flooding compartment (swe1d across it, swe2d as its mean along x) and the level plane of the
other flooding compartments drawn in earth axes; beside it the depth map of every swe2d deck
seen from above; below, the roll trace with a moving time cursor.

Axes: ship y to port, z up from the keel, G at vcg_m above the keel; roll positive lifts port.
A ship point (y, z) is drawn in earth axes at Y = y cos(roll) - (z - vcg) sin(roll),
Z = vcg + y sin(roll) + (z - vcg) cos(roll) (relative to the keel at rest; sway and heave are
not drawn). The tank water's surface at cell y lies at z = floor + depth (depth normal to the
floor). Writers: .gif (Pillow, always there) and .mp4 (ffmpeg, when installed)."""
import math
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.animation as manimation  # noqa: E402  (the backend must be chosen first)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.artist import Artist  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from ship.constants import RHO_SEA  # noqa: E402

from coupling.case import case_hull, parse_case  # noqa: E402
from coupling.results.archive import read_archive  # noqa: E402
from coupling.views.labels import archive_models  # noqa: E402
from coupling.views.snapshots import (COMPARTMENT_DEPTH, COMPARTMENT_SURFACE,  # noqa: E402
                                      TANK_DEPTH, TANK_SURFACE, cell_edges)

SUFFIXES = (".gif", ".mp4")
DPI = 80                      # 640 x 640 pixel frames


class AnimationError(ValueError):
    """An animation that cannot be made: the message says why and what works instead."""


def _writer(output, fps):
    suffix = Path(output).suffix.lower()
    if suffix == ".gif":
        return manimation.PillowWriter(fps=fps)
    if suffix == ".mp4":
        if not manimation.writers.is_available("ffmpeg"):
            raise AnimationError(f"{output}: .mp4 needs ffmpeg, which is not installed; "
                                 "write a .gif instead (Pillow, always available)")
        return manimation.FFMpegWriter(fps=fps)
    raise AnimationError(f"{output}: cannot write {suffix or 'a file without a suffix'!r} "
                         f"animations; the allowed suffixes are {', '.join(SUFFIXES)}")


def _draft(attributes, case):
    """The loaded draft (m): the archive's ``loaded_draft_m``, else (an archive written before
    it was kept) the box estimate (ship plus tank water) / (rho L B)."""
    if "loaded_draft_m" in attributes:
        return float(attributes["loaded_draft_m"])
    if case.ship_fixed:
        return case.flooding.sea_level_above_keel_m
    ship = case.ship
    water = sum(t.mass_kg for t in case.tanks)
    return (ship.mass_kg + water) / (RHO_SEA * ship.length_m * ship.breadth_m)


def _to_earth(points, roll, vcg):
    """Ship-axes points (n, 2) as (y, z above keel) -> earth (Y, Z above the keel at rest)."""
    c, s = math.cos(roll), math.sin(roll)
    y, dz = points[:, 0], points[:, 1] - vcg
    return np.column_stack((y * c - dz * s, vcg + y * s + dz * c))


def _water(cell, depth, y_left, y_right, floor, lid):
    """The water polygon in ship axes: along the floor from wall to wall, back along the
    surface (the end cells' depths carried to the walls; held below the lid)."""
    z = floor + np.clip(np.nan_to_num(depth), 0.0, lid - floor)
    ys = np.concatenate(([y_left, y_right, y_right], cell[::-1], [y_left]))
    zs = np.concatenate(([floor, floor, z[-1]], z[::-1], [z[0]]))
    return np.column_stack((ys, zs))


def _freeze_background(figure, axes, moving):
    """Render everything that does not move (axes, ticks, labels, legend, the roll trace) once
    into a figure image and hide it, so each frame draws that image and the moving artists only
    (the text of the tick labels is most of a full draw's cost; saving redraws whole frames)."""
    for artist in moving:
        artist.set_visible(False)
    figure.canvas.draw()
    background = np.asarray(figure.canvas.buffer_rgba()).copy()
    for ax in axes:
        for child in ax.get_children():
            if child not in moving:
                child.set_visible(False)
    for artist in moving:
        artist.set_visible(True)
    figure.add_artist(_Background(background))


class _Background(Artist):
    """An RGBA image of the whole figure, copied onto the canvas as it is (a figimage would
    resample and mask it at every draw)."""

    def __init__(self, rgba):
        super().__init__()
        self._rgba = np.ascontiguousarray(rgba[::-1])     # draw_image takes the bottom row first
        self.set_zorder(-1)

    def draw(self, renderer):
        if not self.get_visible():
            return
        gc = renderer.new_gc()
        renderer.draw_image(gc, 0, 0, self._rgba)
        gc.restore()


SNAPSHOT_DIMENSION = "time_snapshot"


@dataclass(frozen=True)
class _Body:
    """A shallow-water body as the animation draws it: ``name``; ``variable``, its snapshot
    variable; in ship axes (m, z above the keel) its walls ``y_left``, ``y_right``, its
    ``floor`` and ``lid``; ``cell`` the y of the depths across it; ``deck``: (x, y) cell
    centres of a swe2d grid (its depth is drawn across as the mean along x), else None."""
    name: str
    variable: str
    y_left: float
    y_right: float
    floor: float
    lid: float
    cell: np.ndarray
    deck: tuple = None

    def across(self, depth):
        """Depth across the body (m) at the cells ``cell`` from one snapshot."""
        return depth.mean(axis=0) if self.deck is not None else depth


def _snapshot_bodies(variables, case):
    """The archive's snapshotted water bodies (``_Body``), tank first."""
    bodies = []
    for name, variable in variables.items():
        dims = variable["dims"]
        if not dims or dims[0] != SNAPSHOT_DIMENSION or len(dims) not in (2, 3) \
                or np.asarray(variable["values"]).shape[0] == 0:
            continue
        axes = [np.asarray(variables[d]["values"], dtype=float) for d in dims[1:]]
        deck = tuple(axes) if len(axes) == 2 else None
        cell = axes[-1]
        if name in (TANK_SURFACE, TANK_DEPTH) and len(case.tanks) == 1:
            tank = case.tanks[0]
            bodies.insert(0, _Body("tank", name, tank.center_y_m - 0.5 * tank.breadth_m,
                                   tank.center_y_m + 0.5 * tank.breadth_m,
                                   tank.floor_above_keel_m,
                                   tank.floor_above_keel_m + tank.height_m, cell, deck))
            continue
        base, _, index = name.rpartition("_")
        if base in (COMPARTMENT_SURFACE, COMPARTMENT_DEPTH) and index.isdigit() \
                and int(index) < len(case.compartments):
            c = case.compartments[int(index)]
        elif name in (COMPARTMENT_SURFACE, COMPARTMENT_DEPTH):
            model = "swe1d" if name == COMPARTMENT_SURFACE else "swe2d"
            found = [c for c in case.compartments if c.model == model]
            if len(found) != 1:
                continue
            c = found[0]
        else:
            continue
        bodies.append(_Body(c.name, name, c.y_min_m, c.y_max_m, c.floor_above_keel_m,
                            c.ceiling_above_keel_m, cell, deck))
    return bodies


def _refusal(path, case, attributes):
    """Why an archive without depth snapshots cannot be animated, and what would give some."""
    shallow = ([f"its tank ({case.fluid.model})"] if case.tanks and
               case.fluid.model in ("swe1d", "swe2d") and len(case.tanks) == 1 else []) + \
        [f"compartment {c.name!r} ({c.model})" for c in case.compartments
         if c.model in ("swe1d", "swe2d")]
    scenario = attributes.get("scenario", "")
    section = "decay" if scenario == "decay" else "run"
    interval = getattr(case, section).snapshot_every_s
    head = f"archive {path}: no depth snapshots to animate"
    if not shallow:
        models = sorted({case.fluid.model} if case.tanks else set()) + \
            sorted({c.model for c in case.compartments})
        return (f"{head}: its water is modelled as {', '.join(models) or 'nothing'}, and only "
                "swe1d and swe2d water (one tank, or flooding compartments) has snapshots; "
                "run it with --fluid swe1d or swe2d (a tank) or a compartment model swe1d or "
                "swe2d")
    if interval <= 0:
        return (f"{head}: {section}.snapshot_every_s = {interval:g} s in its case; set it "
                f"> 0 (s) to keep the depth of {', '.join(shallow)}")
    return (f"{head}, although {section}.snapshot_every_s = {interval:g} s for "
            f"{', '.join(shallow)}: the archive was written without them (by an earlier "
            "version, or a case with several tanks); run the case again")


def _section(case):
    """The ship's section as drawn (n, 2) of (y, z above the keel), m: the largest section of a
    hull from offsets (its midship section), else the case's prism (box)."""
    hull = case_hull(case)
    if hasattr(hull, "section"):
        return np.asarray(hull.section, dtype=float)
    sections = [np.asarray(s, dtype=float) for s in hull.sections]
    areas = [0.5 * abs(np.dot(s[:, 0], np.roll(s[:, 1], -1)) - np.dot(s[:, 1], np.roll(s[:, 0], -1)))
             for s in sections]
    return sections[int(np.argmax(areas))]


def _below(polygon, level):
    """The part of the polygon (n, 2) below Z = ``level`` (Sutherland-Hodgman, one edge)."""
    out = []
    for k in range(len(polygon)):
        a, b = polygon[k - 1], polygon[k]
        inside_a, inside_b = a[1] <= level, b[1] <= level
        if inside_b:
            if not inside_a:
                out.append(a + (b - a) * (level - a[1]) / (b[1] - a[1]))
            out.append(b)
        elif inside_a:
            out.append(a + (b - a) * (level - a[1]) / (b[1] - a[1]))
    return np.array(out) if len(out) >= 3 else np.zeros((0, 2))


@dataclass
class Scene:
    """An animation laid out: its ``figure``, ``update(frame)`` drawing frame ``frame`` and
    returning the artists that move, the number of ``frames``, and by name the artists the
    tests look at (``hull``, ``section`` and ``trace`` axes, ``maps``: body name -> (axes,
    mesh))."""
    figure: object
    update: object
    frames: int
    artists: dict


def animation_scene(path, every=1, max_frames=None):
    """The figure of the animation of the archive at ``path`` and its frame updater (see
    ``animate_archive``); the caller closes ``figure``."""
    data = read_archive(path)
    variables, attributes = data["variables"], data["attributes"]
    if "time" not in variables or "roll" not in variables:
        raise AnimationError(f"archive {path}: no roll time series (time, roll) to animate")
    case = parse_case(attributes.get("case", ""), f"archive {path}, case", run_limits=False)
    bodies = _snapshot_bodies(variables, case) if SNAPSHOT_DIMENSION in variables else []
    if not bodies:
        raise AnimationError(_refusal(path, case, attributes))
    snapshot_time = np.asarray(variables[SNAPSHOT_DIMENSION]["values"], dtype=float)
    time = np.asarray(variables["time"]["values"], dtype=float)
    roll = np.asarray(variables["roll"]["values"], dtype=float)
    heave = np.asarray(variables["heave"]["values"], dtype=float) if "heave" in variables \
        else np.zeros_like(time)
    depths = {b.name: np.asarray(variables[b.variable]["values"], dtype=float) for b in bodies}

    indices = list(range(0, snapshot_time.size, every))
    if max_frames is not None:
        indices = indices[:max_frames]
    frame_roll = np.interp(snapshot_time[indices], time, roll)
    frame_heave = np.interp(snapshot_time[indices], time, heave)

    ship = case.ship
    vcg = 0.0 if case.ship_fixed else ship.vcg_m
    hull = _section(case)
    draft = _draft(attributes, case)
    name = case.name or "case"
    # the flooding compartments not resolved as shallow water: outlined, their water the
    # horizontal plane at their archived level
    resolved = {b.name for b in bodies}
    planes = []
    if "compartment_level" in variables:
        levels = np.asarray(variables["compartment_level"]["values"], dtype=float)
        for k, c in enumerate(case.compartments):
            if c.name not in resolved:
                box = np.array([(c.y_min_m, c.floor_above_keel_m), (c.y_max_m, c.floor_above_keel_m),
                                (c.y_max_m, c.ceiling_above_keel_m),
                                (c.y_min_m, c.ceiling_above_keel_m)])
                planes.append((c.name, box, np.interp(snapshot_time[indices], time, levels[:, k])))

    # Fixed limits covering the hull at every frame's roll.
    corners = np.vstack([_to_earth(hull, r, vcg) for r in (*frame_roll, 0.0)])
    margin = 0.06 * np.ptp(hull[:, 0])
    x_lim = (corners[:, 0].min() - margin, corners[:, 0].max() + margin)
    z_lim = (min(corners[:, 1].min(), 0.0) - margin, corners[:, 1].max() + margin)

    decks = [b for b in bodies if b.deck is not None]
    figure = plt.figure(figsize=(13 if decks else 8, 8), dpi=DPI, layout="constrained")
    grid = figure.add_gridspec(2 * max(1, len(decks)), 2 if decks else 1,
                               height_ratios=[2.6] * max(1, len(decks)) + [1.0] *
                               max(1, len(decks)), width_ratios=(1.0, 1.2) if decks else None)
    rows = max(1, len(decks))
    section = figure.add_subplot(grid[:rows, 0])
    trace = figure.add_subplot(grid[rows:, :])
    artists = {"section": section, "trace": trace, "maps": {}}
    moving = []
    section.set_xlim(*x_lim)
    section.set_ylim(*z_lim)
    section.set_aspect("equal")
    section.set_xlabel("Y, earth axes (m, + to port)")
    section.set_ylabel("Z above the keel at rest (m)")
    section.axhspan(z_lim[0] - 1.0, draft, color="#cfe3f3", zorder=0)
    section.axhline(draft, color="#3a78b0", linewidth=1.0, zorder=1,
                    label=f"calm waterline (draft {draft:.2f} m)")
    (g_mark,) = section.plot([0.0], [vcg], "k+", markersize=8, zorder=6,
                             label="keel point" if case.ship_fixed else "G")
    outline = "midship section from offsets" if not hasattr(case_hull(case), "section") \
        else "section"
    hull_patch = section.add_patch(Polygon(hull, closed=True, facecolor="#e6e6e6",
                                           edgecolor="k", linewidth=1.5, zorder=2,
                                           label=f"hull {outline}"))
    artists["hull"] = hull_patch
    water_patches, box_patches = [], []
    for k, body in enumerate(bodies):
        box = np.array([(body.y_left, body.floor), (body.y_right, body.floor),
                        (body.y_right, body.lid), (body.y_left, body.lid)])
        label = body.name + (" (mean along x)" if body.deck is not None else "")
        water = section.add_patch(Polygon(
            _water(body.cell, body.across(depths[body.name][indices[0]]), body.y_left,
                   body.y_right, body.floor, body.lid), closed=True, facecolor="#2f7fc1",
            edgecolor="#1b4f7a", linewidth=0.8, zorder=3,
            label="water" if k == 0 else None))
        outline_patch = section.add_patch(Polygon(box, closed=True, fill=False,
                                                  edgecolor="#8a4b08", linewidth=1.3, zorder=4,
                                                  label=label))
        water_patches.append((body, water))
        box_patches.append((box, outline_patch))
    plane_patches = []
    for plane_name, box, _ in planes:
        water = section.add_patch(Polygon(np.zeros((3, 2)), closed=True, facecolor="#6fa8d6",
                                          edgecolor="none", zorder=3))
        outline_patch = section.add_patch(Polygon(box, closed=True, fill=False,
                                                  edgecolor="#8a4b08", linewidth=1.0, ls="--",
                                                  zorder=4, label=f"{plane_name} "
                                                                  "(level plane)"))
        plane_patches.append((water, outline_patch))
    # above the section, clear of the rolling hull
    legend = section.legend(loc="lower center", bbox_to_anchor=(0.5, 1.01), ncol=2,
                            fontsize="small")

    meshes = []
    for row, body in enumerate(decks):
        ax = figure.add_subplot(grid[row, 1])
        x, y = body.deck
        field = depths[body.name][indices]
        high = float(np.nanmax(field)) if np.isfinite(np.nanmax(field)) else 1.0
        mesh = ax.pcolormesh(cell_edges(x), cell_edges(y), field[0].T, vmin=0.0,
                             vmax=max(high, 1e-6), cmap="viridis", shading="flat")
        ax.set_aspect("equal")
        ax.set_xlabel("x, forward of G (m)")
        ax.set_ylabel("y, to port of G (m)")
        ax.set_title(f"{body.name}: water seen from above (ship axes)", fontsize=9)
        bar = figure.colorbar(mesh, ax=ax, shrink=0.9)
        bar.set_label("water depth above the floor (m)")
        meshes.append((body, mesh))
        artists["maps"][body.name] = (ax, mesh)

    roll_deg = np.degrees(roll)
    trace.plot(time, roll_deg, color="k", linewidth=1.0)
    trace.axhline(0.0, color="0.6", linewidth=0.6)
    trace.set_xlim(time[0], time[-1] if time[-1] > time[0] else time[0] + 1.0)
    trace.set_xlabel("time (s)")
    trace.set_ylabel("roll (deg, + lifts port)")
    trace.grid(True, linewidth=0.4)
    cursor = trace.axvline(snapshot_time[indices[0]], color="#c0392b", linewidth=1.2)
    (dot,) = trace.plot([snapshot_time[indices[0]]], [np.degrees(frame_roll[0])], "o",
                        color="#c0392b", markersize=5)
    title = figure.suptitle("")
    fluid = archive_models(attributes)
    scenario = attributes.get("scenario", "")

    def update(frame):
        i, r = indices[frame], frame_roll[frame]
        t = snapshot_time[i]
        hull_patch.set_xy(_to_earth(hull, r, vcg))
        for (body, water), (box, outline_patch) in zip(water_patches, box_patches):
            outline_patch.set_xy(_to_earth(box, r, vcg))
            water.set_xy(_to_earth(_water(body.cell, body.across(depths[body.name][i]),
                                          body.y_left, body.y_right, body.floor, body.lid),
                                   r, vcg))
        for (_, box, level), (water, outline_patch) in zip(planes, plane_patches):
            drawn = _to_earth(box, r, vcg)
            outline_patch.set_xy(drawn)
            # the plane's earth height relative to the ship drawn without its heave
            below = _below(drawn, draft + level[frame] - frame_heave[frame])
            water.set_xy(below if len(below) else np.zeros((3, 2)))
            water.set_visible(len(below) > 0)
        for body, mesh in meshes:
            mesh.set_array(depths[body.name][i].T.ravel())
        cursor.set_xdata([t, t])
        dot.set_data([t], [math.degrees(r)])
        title.set_text(f"{name} ({scenario}, {fluid}): t = {t:6.2f} s, "
                       f"roll {math.degrees(r):+6.2f} deg")
        return (hull_patch, *(w for _, w in water_patches), *(p for _, p in box_patches),
                *(a for pair in plane_patches for a in pair), *(m for _, m in meshes),
                g_mark, cursor, dot, title)

    moving.extend(update(int(np.argmax(np.abs(frame_roll)))))
    moving.append(legend)
    artists["moving"] = tuple(moving)
    return Scene(figure, update, len(indices), artists)


def animate_archive(path, output, fps=10, every=1, max_frames=None):
    """Animate the depth snapshots of the archive at ``path`` into ``output`` (.gif, or .mp4
    with ffmpeg): every ``every``-th snapshot, at most ``max_frames`` frames, ``fps`` frames a
    second. The ship's section (from its offsets when it has them) rolls with the water of
    every snapshotted tank or compartment in it (a swe2d deck's depth as its mean along x) and
    the level plane of its other flooding compartments; each swe2d deck's depth map beside it;
    the roll trace below. Returns the number of frames written. AnimationError (a ValueError)
    for a suffix that cannot be written or an archive without depth snapshots (saying why)."""
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
        raise AnimationError(f"fps = {fps!r}: must be a positive number of frames a second")
    if not (isinstance(every, int) and every >= 1):
        raise AnimationError(f"every = {every!r}: must be a whole number >= 1 (every n-th "
                             "snapshot)")
    if max_frames is not None and not (isinstance(max_frames, int) and max_frames >= 1):
        raise AnimationError(f"max_frames = {max_frames!r}: must be a whole number >= 1")
    writer = _writer(output, fps)
    parent = Path(output).resolve().parent
    if not parent.is_dir():
        raise AnimationError(f"{output}: the directory {parent} does not exist")
    scene = animation_scene(path, every, max_frames)
    figure = scene.figure
    try:
        # Lay the figure out once (for the widest title), then freeze it: constrained layout at
        # every draw would cost most of the frame time and make the axes jitter with the title.
        # (the legend redrawn with them: the rolling hull passes under its corner)
        figure.canvas.draw()
        figure.set_layout_engine("none")
        _freeze_background(figure, figure.axes, scene.artists["moving"])
        animation = manimation.FuncAnimation(figure, scene.update, frames=scene.frames,
                                             init_func=lambda: scene.update(0), blit=False,
                                             repeat=False, cache_frame_data=False)
        animation.save(str(output), writer=writer, dpi=DPI)
    finally:
        plt.close(figure)
    return scene.frames
