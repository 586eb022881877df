"""What the plots and the animation read of an archive's depth snapshots: the variable names
the runs write (coupling.run.record; docs/archives.md, "Snapshots") and the grid edges of a
map of them."""
import numpy as np

TANK_SURFACE = "surface"                    # (time_snapshot, cell) of a swe1d tank
TANK_DEPTH = "depth"                        # (time_snapshot, x, y) of a swe2d tank
COMPARTMENT_SURFACE = "compartment_surface"  # ... of a swe1d compartment's depth
COMPARTMENT_DEPTH = "compartment_depth"      # ... of a swe2d compartment's (x, y) depth


def cell_edges(centres):
    """Cell edges of a uniform grid from its cell centres (for pcolormesh)."""
    if centres.size == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    half = 0.5 * (centres[1] - centres[0])
    return np.concatenate([centres - half, [centres[-1] + half]])
