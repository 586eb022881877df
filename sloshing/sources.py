"""Water that enters or leaves the shallow-water layer through openings: cell sources.

An opening in a wall, the floor or the deck head of a shallow-water space feeds (or drains) the
cells next to it. ``CellSources`` holds, for each opening (a "group"), the cells it feeds, the
fraction of its flow that goes to each of them, its flow and the velocity the entering water
brings. The solvers (``Glimm1D.run`` and ``Glimm2D.run``, argument ``sources``) hold the flows
over the call and apply them after every time step, group by group, cell by cell, as a mass
and momentum source:

* inflow (rate > 0) adds depth dh = q w dt / cell size and the momentum dh times the entry
  velocity (so water entering through the floor with zero velocity slows the layer, a jet
  through a side wall pushes it);
* outflow (rate < 0) leaves at the cell's own velocity (no change of velocity) and never takes
  more than the cell holds: what a group passed is what it actually took.

The solver counts what every group passed over the call (``source_passed``, per group, + into
the water) and adds the total to the volume its volume correction restores, so the water's
volume change equals the passed volumes to round-off.

Units: in 1-D (``Glimm1D``, a cross-section per metre of tank length) ``rates`` are m^2/s per
metre of tank length and the cell size is the cell width (m); in 2-D (``Glimm2D``) ``rates``
are m^3/s and the cell size is the cell area (m^2). Cells are flat indices: the cell index in
1-D, i * ny + j for cell (i, j) of an (nx, ny) deck in 2-D. ``velocities`` are (along x,
across y) in ship axes, m/s; the 1-D solver uses the across component only.
"""
import math
from dataclasses import dataclass

import numpy as np

from ._kernels import correct_volume


@dataclass(frozen=True)
class CellSources:
    """Groups of source cells (see module docstring); build with ``CellSources.of``."""
    cells: np.ndarray          # int64[m]: flat cell indices, the groups one after another
    weights: np.ndarray        # float64[m]: fraction of the group's flow into each cell
    offsets: np.ndarray        # int64[n + 1]: group g owns cells[offsets[g]:offsets[g + 1]]
    rates: np.ndarray          # float64[n]: flow of each group, + into the water
    velocities: np.ndarray     # float64[n, 2]: (u along x, v across y) of entering water, m/s

    @classmethod
    def of(cls, groups):
        """From an iterable of (cells, weights, rate, (u, v)): per group the cells it feeds,
        their weights (normalised to sum 1), its rate and the entry velocity."""
        cells, weights, offsets, rates, velocities = [], [], [0], [], []
        for index, group in enumerate(groups):
            try:
                group_cells, group_weights, rate, velocity = group
            except (TypeError, ValueError):
                raise ValueError(f"source group {index}: must be (cells, weights, rate, "
                                 "(u, v))") from None
            group_cells = np.atleast_1d(np.asarray(group_cells, dtype=np.int64))
            group_weights = np.atleast_1d(np.asarray(group_weights, dtype=float))
            if group_cells.ndim != 1 or group_cells.size == 0 \
                    or group_weights.shape != group_cells.shape:
                raise ValueError(f"source group {index}: needs one weight per cell and at "
                                 "least one cell")
            total = float(np.sum(group_weights))
            if not (np.all(np.isfinite(group_weights)) and np.all(group_weights >= 0.0)
                    and total > 0.0):
                raise ValueError(f"source group {index}: weights must be finite, >= 0 and not "
                                 "all 0")
            rate = float(rate)
            velocity = np.asarray(velocity, dtype=float)
            if not math.isfinite(rate) or velocity.shape != (2,) \
                    or not np.all(np.isfinite(velocity)):
                raise ValueError(f"source group {index}: rate {rate!r} and velocity "
                                 f"{velocity.tolist()!r} must be finite, velocity as (u, v) m/s")
            cells.append(group_cells)
            weights.append(group_weights / total)
            offsets.append(offsets[-1] + group_cells.size)
            rates.append(rate)
            velocities.append(velocity)
        empty = not rates
        return cls(cells=np.concatenate(cells) if not empty else np.zeros(0, dtype=np.int64),
                   weights=np.concatenate(weights) if not empty else np.zeros(0),
                   offsets=np.asarray(offsets, dtype=np.int64),
                   rates=np.asarray(rates, dtype=float),
                   velocities=np.asarray(velocities, dtype=float).reshape(len(rates), 2))

    @classmethod
    def none(cls):
        return cls.of([])

    @property
    def n_groups(self):
        return int(self.rates.size)

    def check_cells(self, n_cells):
        """ValueError unless every cell index lies in [0, n_cells)."""
        if self.cells.size and (self.cells.min() < 0 or self.cells.max() >= n_cells):
            bad = int(self.cells[(self.cells < 0) | (self.cells >= n_cells)][0])
            raise ValueError(f"source cell {bad}: must lie in 0..{n_cells - 1}")

    def arrays(self):
        """The kernels' arguments: (cells, weights, offsets, rates, velocities), contiguous."""
        return (np.ascontiguousarray(self.cells, dtype=np.int64),
                np.ascontiguousarray(self.weights, dtype=float),
                np.ascontiguousarray(self.offsets, dtype=np.int64),
                np.ascontiguousarray(self.rates, dtype=float),
                np.ascontiguousarray(self.velocities, dtype=float))


def footprint_weights(low, high, cell_edges):
    """Cells (indices) overlapped by the interval [low, high] on a line of cells with edges
    ``cell_edges`` (n + 1, increasing) and the overlap of each (m); a point interval
    (low == high) gives the one cell that holds it, weight 1."""
    edges = np.asarray(cell_edges, dtype=float)
    n = edges.size - 1
    low, high = max(low, edges[0]), min(high, edges[-1])
    if high <= low:
        cell = int(np.clip(np.searchsorted(edges, low, side="right") - 1, 0, n - 1))
        return np.array([cell]), np.array([1.0])
    overlap = np.clip(np.minimum(edges[1:], high) - np.maximum(edges[:-1], low), 0.0, None)
    cells = np.flatnonzero(overlap > 0.0)
    return cells, overlap[cells]


def lower_level(depth, velocities, cell_size, volume):
    """A layer's state with ``volume`` taken away by a uniform lowering of its level over the
    wet cells (a level change keeps a surface in equilibrium in equilibrium; cells that empty
    lose their velocity): for water an opening delivered that its other side could not give
    after all. ``depth`` and ``velocities`` (a tuple of arrays shaped like it) are not changed;
    ``cell_size`` as for the rates (cell width in 1-D, m, with volumes per metre; cell area in
    2-D). Returns (depth, velocities, volume removed)."""
    flat = np.array(depth, dtype=float).ravel()
    before = float(np.sum(flat)) * cell_size
    scratch = np.zeros_like(flat)
    correct_volume(flat, scratch, float(cell_size), max(before - float(volume), 0.0))
    removed = before - float(np.sum(flat)) * cell_size
    new_depth = flat.reshape(np.shape(depth))
    dry = new_depth <= 0.0
    new_velocities = tuple(np.where(dry, 0.0, v) for v in velocities)
    return new_depth, new_velocities, removed
