"""Free-surface animation of an archive: the ship's section rolled at every surface snapshot of a
swe1d decay or run (one tank), the tank and its water drawn in earth axes, and the roll trace
below with a moving time cursor.

Axes: ship y to port, z up from the keel, G at vcg_m above the keel; roll positive lifts port.
A ship point (y, z) is drawn in earth axes at Y = y cos(roll) - (z - vcg) sin(roll),
Z = vcg + y sin(roll) + (z - vcg) cos(roll) (relative to the keel at rest; sway and heave are
not drawn). The tank water's surface at cell y lies at z = floor + depth (depth normal to the
floor). Writers: .gif (Pillow, always there) and .mp4 (ffmpeg, when installed)."""
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.animation as manimation  # noqa: E402  (the backend must be chosen first)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.artist import Artist  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from ship.constants import RHO_SEA  # noqa: E402

from coupling.results.archive import read_archive  # noqa: E402
from coupling.case import parse_case  # noqa: E402
from coupling.views.labels import archive_models  # noqa: E402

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


def animate_archive(path, output, fps=10, every=1, max_frames=None):
    """Animate the surface snapshots of the archive at ``path`` into ``output`` (.gif, or .mp4
    with ffmpeg): every ``every``-th snapshot, at most ``max_frames`` frames, ``fps`` frames a
    second. Returns the number of frames written. AnimationError (a ValueError) for a suffix
    that cannot be written or an archive without surface snapshots."""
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

    data = read_archive(path)
    variables, attributes = data["variables"], data["attributes"]
    surface = variables.get("surface")
    if surface is None or np.asarray(surface["values"]).shape[0] == 0 \
            or "time_snapshot" not in variables or "cell" not in variables:
        raise AnimationError(
            f"archive {path}: no free-surface snapshots (surface) to animate; only swe1d "
            "decays and runs of one tank with snapshots can be animated - set "
            "decay.snapshot_every_s (default 0.5 s) or run.snapshot_every_s > 0 in the case")
    if "time" not in variables or "roll" not in variables:
        raise AnimationError(f"archive {path}: no roll time series (time, roll) to animate")
    case = parse_case(attributes.get("case", ""), f"archive {path}, case")
    if len(case.tanks) != 1:
        raise AnimationError(f"archive {path}: the case has {len(case.tanks)} tanks; the "
                             "animation draws one swe1d tank")
    depths = np.asarray(surface["values"], dtype=float)
    cell = np.asarray(variables["cell"]["values"], dtype=float)
    snapshot_time = np.asarray(variables["time_snapshot"]["values"], dtype=float)
    time = np.asarray(variables["time"]["values"], dtype=float)
    roll = np.asarray(variables["roll"]["values"], dtype=float)
    if depths.ndim != 2 or depths.shape[1] != cell.size:
        raise AnimationError(f"archive {path}: surface has shape {depths.shape}, not "
                             f"(snapshots, {cell.size} cells)")

    indices = list(range(0, depths.shape[0], every))
    if max_frames is not None:
        indices = indices[:max_frames]
    frame_roll = np.interp(snapshot_time[indices], time, roll)

    ship, tank = case.ship, case.tanks[0]
    vcg, half_b = ship.vcg_m, 0.5 * ship.breadth_m
    hull = np.array([(-half_b, 0.0), (half_b, 0.0), (half_b, ship.depth_m),
                     (-half_b, ship.depth_m)])
    floor, lid = tank.floor_above_keel_m, tank.floor_above_keel_m + tank.height_m
    y_left = tank.center_y_m - 0.5 * tank.breadth_m
    y_right = tank.center_y_m + 0.5 * tank.breadth_m
    tank_box = np.array([(y_left, floor), (y_right, floor), (y_right, lid), (y_left, lid)])
    draft = _draft(attributes, case)
    name = case.name or "case"

    # Fixed limits covering the hull at every frame's roll.
    corners = np.vstack([_to_earth(hull, r, vcg) for r in (*frame_roll, 0.0)])
    margin = 0.06 * ship.breadth_m
    x_lim = (corners[:, 0].min() - margin, corners[:, 0].max() + margin)
    z_lim = (min(corners[:, 1].min(), 0.0) - margin, corners[:, 1].max() + margin)

    figure, (section, trace) = plt.subplots(
        2, 1, figsize=(8, 8), dpi=DPI, gridspec_kw={"height_ratios": (2.6, 1.0)},
        layout="constrained")
    try:
        section.set_xlim(*x_lim)
        section.set_ylim(*z_lim)
        section.set_aspect("equal")
        section.set_xlabel("Y, earth axes (m, + to port)")
        section.set_ylabel("Z above the keel at rest (m)")
        section.axhspan(z_lim[0] - 1.0, draft, color="#cfe3f3", zorder=0)
        section.axhline(draft, color="#3a78b0", linewidth=1.0, zorder=1,
                        label=f"calm waterline (draft {draft:.2f} m)")
        (g_mark,) = section.plot([0.0], [vcg], "k+", markersize=8, zorder=6, label="G")
        hull_patch = section.add_patch(Polygon(hull, closed=True, facecolor="#e6e6e6",
                                               edgecolor="k", linewidth=1.5, zorder=2))
        water_patch = section.add_patch(Polygon(_water(cell, depths[0], y_left, y_right, floor,
                                                       lid), closed=True, facecolor="#2f7fc1",
                                                edgecolor="#1b4f7a", linewidth=0.8, zorder=3,
                                                label="tank water"))
        tank_patch = section.add_patch(Polygon(tank_box, closed=True, fill=False,
                                               edgecolor="#8a4b08", linewidth=1.3, zorder=4,
                                               label="tank"))
        legend = section.legend(loc="upper right", fontsize="small")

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
            tank_patch.set_xy(_to_earth(tank_box, r, vcg))
            water_patch.set_xy(_to_earth(_water(cell, depths[i], y_left, y_right, floor, lid),
                                         r, vcg))
            cursor.set_xdata([t, t])
            dot.set_data([t], [math.degrees(r)])
            title.set_text(f"{name} ({scenario}, {fluid}): t = {t:6.2f} s, "
                           f"roll {math.degrees(r):+6.2f} deg")
            return hull_patch, tank_patch, water_patch, g_mark, cursor, dot, title

        # Lay the figure out once (for the widest title), then freeze it: constrained layout at
        # every draw would cost most of the frame time and make the axes jitter with the title.
        # (the legend redrawn with them: the rolling hull passes under its corner)
        moving = (*update(int(np.argmax(np.abs(frame_roll)))), legend)
        figure.canvas.draw()
        figure.set_layout_engine("none")
        _freeze_background(figure, (section, trace), moving)
        animation = manimation.FuncAnimation(figure, update, frames=len(indices),
                                             init_func=lambda: update(0), blit=False,
                                             repeat=False, cache_frame_data=False)
        animation.save(str(output), writer=writer, dpi=DPI)
    finally:
        plt.close(figure)
    return len(indices)
