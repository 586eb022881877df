"""Result archives: one HDF5 file per run or sweep, written as the run goes (docs/archives.md).

Layout (netCDF4-compatible, so ``h5py`` alone and ``xarray.open_dataset(path, engine="h5netcdf")``
both read it)::

    /                      root attributes: format_version (int), creator, created (UTC ISO 8601),
                           case (TOML text), fluid_model, sequence_start (int), complete (0/1),
                           and any extra attributes the caller passes
    /time        (time)    the dimension coordinate (``period`` for RAO sweeps), a dimension scale
    /roll        (time)    1-D data variables, the ``time`` scale attached
    ...
    /cell        (cell)                  optional: cell-centre positions (a dimension scale)
    /time_snapshot (time_snapshot)       optional: times of the snapshots (a dimension scale)
    /surface     (time_snapshot, cell)   optional 2-D snapshot variables
    /x, /y       (x), (y)                or, for a grid: its axes (dimension scales) ...
    /depth       (time_snapshot, x, y)   ... and snapshot variables on it (Snapshots(axes=...))
    /compartment (compartment)           optional label coordinates: names (text, a dimension
                                         scale), e.g. of the compartments of a flooding run ...
    /compartment_volume (time, compartment)   ... and variables along the dimension with one
                                         value per label (Variable(..., axis="compartment"))

Every dataset carries the string attributes ``units`` and ``long_name``. Float variables are
float64 (fill value NaN), ``kind="int"`` variables int64, ``kind="str"`` variables
variable-length UTF-8 strings (the per-period ``status`` of an RAO sweep: "done" or
"failed: reason"). Datasets are chunked (1024 rows) and resizable along the dimension, without
compression, and created with ``track_times=False``.

Use::

    with ArchiveWriter("out.h5", dimension=TIME_DIMENSION, variables=TIME_VARIABLES,
                       case=toml_text, fluid_model="swe1d", sequence_start=1,
                       snapshots=Snapshots(cell=y_centres,
                                           variables={"surface": Variable("m", "water depth")})
                       ) as archive:
        archive.append(time=t, roll=phi, roll_rate=..., ...)   # scalars (a row) or 1-D arrays
        archive.append_snapshot(time_snapshot=t, surface=depth)   # one value per cell
    data = read_archive("out.h5")        # attributes and numpy arrays with units
    # a grid instead: Snapshots(variables={"depth": ...}, axes={"x": Axis(x, "m", "..."), ...})
    # and append_snapshot(time_snapshot=t, depth=h) with h of shape (len(x), len(y))

``TIME_DIMENSION``/``TIME_VARIABLES`` and ``PERIOD_DIMENSION``/``RAO_VARIABLES`` are the layouts of
docs/archives.md; any other name -> :class:`Variable` mapping works the same way.

Lifecycle. The constructor checks the output path and raises :class:`ArchiveError` (naming the
path and the problem) before any computation starts; it creates ``out.h5.partial`` in the same
directory, takes an exclusive ``flock`` on it (a second writer to the same path is refused; HDF5's
own lock is dropped in SWMR mode), writes the root attributes with ``complete = 0``, creates every
dataset and switches the file to HDF5 SWMR mode. :meth:`ArchiveWriter.finish` writes what is
buffered, closes the file, reopens it to set ``complete = 1``, fsyncs it and renames it to
``out.h5`` with ``os.replace`` (atomic within a directory), then fsyncs the directory. Until that
rename the final path holds nothing (or the previous archive of that name); after it, a finished
archive. Leaving the ``with`` block normally calls ``finish()``. Leaving it with an exception
(KeyboardInterrupt included) calls :meth:`ArchiveWriter.abandon`: it writes what is buffered,
closes the file and leaves ``out.h5.partial`` with ``complete = 0`` (a warning is logged); the
exception propagates and the final path is not touched.

Flush policy. Rows are buffered in memory and written, then flushed to the operating system
(``H5Fflush``), when ``flush_interval`` seconds (default 1 s) have passed since the last write, when
``buffer_rows`` rows (default 4096) are waiting, and on ``flush()``, ``finish()`` and ``abandon()``.
The check runs in ``append``, so a slow stream (an RAO sweep, a row a minute) is written at every
append and a fast one (a time-domain run) about once a second; a killed run loses the rows
appended since the last write (call ``flush()`` before a long pause). ``flush_interval=0`` writes
every append, ``math.inf`` only every ``buffer_rows`` rows. The cost is in writing row by row, not
in flushing (docs/costs.md has the measured figures).

Killed runs (SIGKILL of the writer, tested). SWMR keeps the file on disk consistent between
flushes: what remains is ``out.h5.partial`` with ``complete = 0`` holding every row of the last
completed write, the same number of rows in every variable of the dimension (in every trial so
far); nothing is at ``out.h5``. HDF5 leaves the file marked "open for SWMR writing", so a plain
``h5py.File(path, "r")`` or ``xarray.open_dataset`` refuses it; open it with
``h5py.File(path, "r", swmr=True)`` (add ``locking=False`` for a run that is still going), or
``xarray.open_dataset(h5py.File(path, "r", swmr=True), engine="h5netcdf")``, or
:func:`read_archive`, which falls back to that; ``h5clear -s`` (HDF5 tools) removes the mark. Each
write extends the data variables first, flushes the file, and only then extends the dimension
coordinate; should a kill land inside a write, variables could differ in length, so readers of a
partial archive take the length of the shortest (read_archive does, with a warning): the
coordinate's rows then all have their data on disk. Without SWMR, a killed file in this format
cannot be opened at all ("file is already open for write"). A kill inside ``finish()`` leaves the
partial file (the final path is renamed last).

Files are written with ``libver=("v110", "v110")``, the oldest format with SWMR: readable by HDF5
1.10 and later.

Determinism. The same data give bit-identical datasets however they are split into appends and
whenever they are written. Whole files are byte-identical apart from the ``created`` (and, across
revisions, ``creator``) values when the writes fall at the same rows, e.g. with
``flush_interval=0`` or ``math.inf``; with a time-based interval the layout of the file (not its
values) depends on the clock.
"""
from __future__ import annotations

import datetime
import logging
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, Mapping

import h5py
import numpy as np

from coupling.results import provenance

# The archive's creator attribute, also `sloshroll --version` (from the light provenance module)
SOURCE_ROOT, creator, git_revision = (provenance.SOURCE_ROOT, provenance.creator,
                                      provenance.git_revision)

try:
    import fcntl
except ImportError:                            # Windows: no guard against a second writer
    fcntl = None

logger = logging.getLogger(__name__)

FORMAT_VERSION = 1
PARTIAL_SUFFIX = ".partial"
LIBVER = ("v110", "v110")
CHUNK_ROWS = 1024
RESERVED_ATTRIBUTES = ("format_version", "creator", "created", "case", "fluid_model",
                       "sequence_start", "complete")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_KINDS = ("float", "int", "str")


class ArchiveError(ValueError):
    """The archive cannot be written or read where asked (bad path, no permission, disk full)."""


@dataclass(frozen=True)
class Variable:
    """What a dataset holds: ``units`` (e.g. "rad", "1", "" for text), ``long_name`` (a phrase
    saying what it is, sign conventions included) and ``kind``: "float" (float64), "int" (int64)
    or "str" (variable-length UTF-8 text). ``axis``: the name of a label coordinate
    (``ArchiveWriter(labels=...)``) when the variable has one value per label each row."""
    units: str
    long_name: str
    kind: str = "float"
    axis: str = ""

    def __post_init__(self):
        if not isinstance(self.units, str):
            raise ValueError(f"Variable units = {self.units!r}: must be a string")
        if not isinstance(self.long_name, str) or not self.long_name:
            raise ValueError(f"Variable long_name = {self.long_name!r}: must be a non-empty string")
        if self.kind not in _KINDS:
            raise ValueError(f"Variable kind = {self.kind!r}: must be one of {', '.join(_KINDS)}")


@dataclass(frozen=True)
class Axis:
    """A fixed coordinate of snapshot grids: ``values`` (1-D, finite), ``units``, ``long_name``."""
    values: Any
    units: str
    long_name: str


@dataclass(frozen=True)
class Labels:
    """A label coordinate: ``names`` (text, one per entry, e.g. the compartments of a case)
    and its ``long_name``; stored as a text dimension scale (units "")."""
    names: tuple
    long_name: str

    def __post_init__(self):
        names = tuple(self.names)
        if not names or not all(isinstance(n, str) and n for n in names) \
                or len(set(names)) != len(names):
            raise ValueError(f"Labels names = {self.names!r}: must be distinct non-empty strings")
        if not isinstance(self.long_name, str) or not self.long_name:
            raise ValueError(f"Labels long_name = {self.long_name!r}: must be a non-empty string")
        object.__setattr__(self, "names", names)


@dataclass(frozen=True)
class Snapshots:
    """Optional snapshot variables, each one value per cell of a grid fixed for the run.

    A 1-D grid is given by ``cell``, the cell-centre positions (coordinate ``cell``, with
    ``cell_units`` and ``cell_long_name``): variables (snapshot x cell), e.g. the free surface
    across a tank. A grid of several axes is given by ``axes``, name -> :class:`Axis` in array
    order, e.g. {"x": ..., "y": ...}: variables (snapshot x x x y), e.g. the depth on a deck.
    Give one of the two. The snapshot dimension is named ``<dimension>_snapshot``
    (``time_snapshot``). Several grids in one archive (the water bodies of a run, each on its
    own cells): ``axes`` holds the axes of all of them and ``grids`` maps each variable to the
    names of the axes it spans, in array order; a variable not in ``grids`` spans every axis."""
    cell: Any = None
    variables: Mapping[str, Variable] = None
    cell_units: str = "m"
    cell_long_name: str = "cell-centre position y, ship axes"
    axes: Mapping[str, Axis] = None
    grids: Mapping[str, tuple] = None
    _axes: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if (self.cell is None) == (self.axes is None):
            raise ValueError("Snapshots: give either cell (a 1-D grid) or axes (name -> Axis)")
        if self.cell is not None:
            axes = {"cell": Axis(self.cell, self.cell_units, self.cell_long_name)}
        else:
            axes = dict(self.axes)
            if not axes or not all(isinstance(axis, Axis) for axis in axes.values()):
                raise ValueError(f"Snapshots axes = {self.axes!r}: must map names to Axis")
        resolved = []
        for name, axis in axes.items():
            values = np.asarray(axis.values, dtype=np.float64)
            if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
                raise ValueError(f"Snapshots {name}: must be a non-empty 1-D array of finite "
                                 f"positions, got shape {values.shape}")
            resolved.append((name, values, Variable(axis.units, axis.long_name)))
        object.__setattr__(self, "_axes", tuple(resolved))
        if not self.variables:
            raise ValueError("Snapshots variables: declare at least one snapshot variable")
        names = [name for name, _, _ in resolved]
        for variable, spanned in dict(self.grids or {}).items():
            if variable not in self.variables:
                raise ValueError(f"Snapshots grids: {variable!r} is not a snapshot variable")
            if not spanned or any(axis not in names for axis in spanned) \
                    or len(set(spanned)) != len(spanned):
                raise ValueError(f"Snapshots grids[{variable!r}] = {spanned!r}: must name "
                                 f"distinct axes among {', '.join(names)}")

    @property
    def shape(self):
        """Cells per snapshot along each axis."""
        return tuple(values.size for _, values, _ in self._axes)

    def axes_of(self, variable):
        """Names of the axes the snapshot variable ``variable`` spans, in array order."""
        grids = dict(self.grids or {})
        return tuple(grids[variable]) if variable in grids else \
            tuple(name for name, _, _ in self._axes)


# The standard layouts (docs/archives.md; read-only; extend with {**TIME_VARIABLES, ...}).
TIME_DIMENSION = ("time", "s", "time")
TIME_VARIABLES = MappingProxyType({
    "roll": Variable("rad", "roll angle, + lifts the port side"),
    "roll_rate": Variable("rad/s", "roll rate"),
    "sway": Variable("m", "sway of G from its calm-water equilibrium, + to port (earth Y)"),
    "heave": Variable("m", "heave of G from its calm-water equilibrium, + up (earth Z)"),
    "fluid_roll_moment": Variable("N m", "roll moment of the tank water on the ship about G, "
                                         "+ in the roll sense"),
    "fluid_volume": Variable("m3", "volume of water in the tanks"),
})
PERIOD_DIMENSION = ("period", "s", "regular wave period")
RAO_VARIABLES = MappingProxyType({
    "roll_rao_deg_per_m": Variable("deg/m", "roll amplitude per wave amplitude"),
    "roll_rao_per_slope": Variable("1", "roll amplitude per maximum wave slope, phi_a/(k zeta_a)"),
    "heave_rao": Variable("m/m", "heave amplitude per wave amplitude"),
    "wave_height": Variable("m", "wave height H = 2 zeta_a"),
    "steepness": Variable("1", "wave steepness H/lambda"),
    "status": Variable("", "done, or failed: reason", kind="str"),
})


def _utc_now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def _check_name(name, what):
    if not isinstance(name, str) or not _NAME.match(name):
        raise ValueError(f"{what} name {name!r}: must be a letter or '_' followed by letters, "
                         f"digits or '_'")


def _attribute_value(name, value):
    """A root attribute value as h5py should store it (netCDF has no bool: stored as int)."""
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if isinstance(value, (str, int, float, np.integer, np.floating)):
        return value
    array = np.asarray(value) if isinstance(value, (list, tuple, np.ndarray)) else None
    if array is not None and array.ndim == 1 and array.dtype.kind in "iuf":
        return array
    raise ValueError(f"attribute {name} = {value!r}: must be a string, a number or a 1-D "
                     f"sequence of numbers")


def _check_output_path(path: Path, partial: Path) -> int:
    """Raise ArchiveError when ``path`` cannot become an archive. Open (create) the partial file
    and lock it (flock, where available) against a second writer; return the descriptor."""
    if path.is_dir():
        raise ArchiveError(f"output path {path} is a directory: give a file name, "
                           f"e.g. {path / 'out.h5'}")
    directory = path.parent
    if not directory.exists():
        raise ArchiveError(f"output path {path}: directory {directory} does not exist")
    if not directory.is_dir():
        raise ArchiveError(f"output path {path}: {directory} is not a directory")
    if partial.is_dir():
        raise ArchiveError(f"output path {path}: the temporary name {partial} is a directory")
    if not os.access(directory, os.W_OK | os.X_OK):
        raise ArchiveError(f"output path {path}: directory {directory} is not writable")
    try:
        descriptor = os.open(partial, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError as error:
        raise ArchiveError(f"output path {path}: cannot create {partial} "
                           f"({error.strerror or error})") from None
    if fcntl is not None:
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(descriptor)
            raise ArchiveError(f"output path {path}: another run is writing {partial}") from None
    return descriptor


def _fsync(path: Path, directory=False):
    try:
        descriptor = os.open(path, os.O_RDONLY | (os.O_DIRECTORY if directory else 0))
    except (OSError, AttributeError):          # no O_DIRECTORY (Windows): nothing to sync
        return
    try:
        os.fsync(descriptor)
    except OSError:
        pass
    finally:
        os.close(descriptor)


class _Column:
    """One dataset that grows along the dimension, with the rows waiting to be written."""

    def __init__(self, name, variable, dataset, cells=()):
        self.name = name
        self.variable = variable
        self.dataset = dataset
        self.cells = cells            # (): one value per row; else the grid's shape per row
        self.pending = []

    def convert(self, value):
        """``value`` as a block of rows: 1-D (or, for snapshots, 2-D) array of the right type."""
        kind = self.variable.kind
        if kind == "str":
            array = np.asarray(value, dtype=object)
            if not all(isinstance(item, str) for item in array.flat):
                raise ValueError(f"{self.name}: values must be strings, got {value!r}")
        else:
            array = np.asarray(value)
            allowed = "biu" if kind == "int" else "biuf"
            if array.dtype.kind not in allowed:
                raise ValueError(f"{self.name}: values must be {kind} numbers, got {value!r}")
            array = array.astype(np.int64 if kind == "int" else np.float64)
        row_ndim = len(self.cells)
        if array.ndim == row_ndim:
            array = array[np.newaxis]
        if array.ndim != row_ndim + 1 or array.shape[1:] != self.cells:
            if not self.cells:
                expected = "a scalar or a 1-D array"
            elif len(self.cells) == 1:
                expected = (f"{self.cells[0]} values per row (one per cell), as (cells,) or "
                            "(rows, cells)")
            else:
                expected = (f"{self.cells} values per row (one per grid cell), as {self.cells} "
                            f"or (rows, {', '.join(str(n) for n in self.cells)})")
            raise ValueError(f"{self.name}: expected {expected}, got shape {array.shape}")
        return array

    def write(self):
        if not self.pending:
            return
        block = np.concatenate(self.pending) if len(self.pending) > 1 else self.pending[0]
        self.pending = []
        start = self.dataset.shape[0]
        self.dataset.resize(start + len(block), axis=0)
        self.dataset[start:] = block


class _Group:
    """A dimension coordinate and the variables along it; rows are appended to all at once."""

    def __init__(self, coordinate, columns):
        self.coordinate = coordinate
        self.columns = columns         # data variables first, the coordinate last
        self.names = {column.name for column in columns}
        self.rows = 0                  # appended (written or pending)
        self.pending_rows = 0

    def add(self, values, what):
        given = set(values)
        missing = sorted(self.names - given)
        unknown = sorted(given - self.names)
        if missing or unknown:
            parts = []
            if missing:
                parts.append(f"missing {', '.join(missing)}")
            if unknown:
                parts.append(f"unknown {', '.join(unknown)}")
            raise ValueError(f"{what}: {'; '.join(parts)} (expected exactly: "
                             f"{', '.join(column.name for column in self.columns)})")
        blocks = [column.convert(values[column.name]) for column in self.columns]
        lengths = {len(block) for block in blocks}
        if len(lengths) != 1:
            shapes = ", ".join(f"{c.name} {len(b)}" for c, b in zip(self.columns, blocks))
            raise ValueError(f"{what}: every variable needs the same number of rows, got {shapes}")
        coordinate = blocks[-1]
        if not np.all(np.isfinite(coordinate)):
            raise ValueError(f"{what}: {self.coordinate} = {coordinate!r}: must be finite")
        rows = lengths.pop()
        if rows == 0:
            return 0
        for column, block in zip(self.columns, blocks):
            column.pending.append(block)
        self.rows += rows
        self.pending_rows += rows
        return rows

    def write(self, flush):
        # Data first, then ``flush`` (the file's), then the coordinate: a reader takes the
        # coordinate's length, so a run killed mid-write never shows a row whose data are not
        # on disk (the data would otherwise sit in HDF5's chunk cache while an extent grew).
        for column in self.columns[:-1]:
            column.write()
        flush()
        self.columns[-1].write()
        self.pending_rows = 0


def abandon_status(error):
    """The ``status`` of an archive left by ``error``: "interrupted" for Ctrl-C, else
    "failed: <the error>"."""
    if isinstance(error, KeyboardInterrupt):
        return "interrupted"
    return f"failed: {type(error).__name__}: {error}"


class ArchiveWriter:
    """Writes one archive append-as-you-go (see the module docstring for layout and policies).

    path: the final file name (e.g. ``out.h5``); the run writes ``out.h5.partial`` beside it.
    dimension: (name, units, long_name) of the dimension coordinate, e.g. ("time", "s", "time")
        or ("period", "s", "wave period").
    variables: name -> Variable for the 1-D data variables along the dimension.
    case, fluid_model, sequence_start: root attributes (docs/archives.md).
    attributes: extra root attributes (strings, numbers, 1-D sequences of numbers).
    snapshots: optional :class:`Snapshots` (variables such as ``surface`` across a tank or
        ``depth`` on a deck grid).
    labels: optional name -> :class:`Labels`, label coordinates for variables declared with
        ``Variable(..., axis=name)`` (one value per label each row).
    flush_interval: seconds between writes of the buffered rows (0: every append; math.inf:
        only when buffer_rows rows wait, on flush() and at the end).
    buffer_rows: write as soon as this many rows are waiting.
    """

    def __init__(self, path, *, dimension, variables: Mapping[str, Variable], case: str,
                 fluid_model: str, sequence_start: int, attributes: Mapping[str, Any] = None,
                 snapshots: Snapshots = None, flush_interval: float = 1.0,
                 buffer_rows: int = 4096, labels: Mapping[str, Labels] = None):
        # Everything about the arguments is checked before the file is touched.
        self.path = Path(os.fspath(path))
        self.partial_path = self.path.with_name(self.path.name + PARTIAL_SUFFIX)
        try:
            dim_name, dim_units, dim_long_name = dimension
        except (TypeError, ValueError):
            raise ValueError(f"dimension = {dimension!r}: must be (name, units, long_name)") \
                from None
        _check_name(dim_name, "dimension")
        dim_variable = Variable(dim_units, dim_long_name)
        if not variables:
            raise ValueError("variables: declare at least one data variable")
        names = [dim_name]
        labels = dict(labels or {})
        for name, label in labels.items():
            _check_name(name, "label coordinate")
            if not isinstance(label, Labels):
                raise ValueError(f"label coordinate {name}: must be a Labels, got {label!r}")
            names.append(name)
        for name, variable in variables.items():
            _check_name(name, "variable")
            if not isinstance(variable, Variable):
                raise ValueError(f"variable {name}: must be a Variable, got {variable!r}")
            if variable.axis and variable.axis not in labels:
                raise ValueError(f"variable {name}: axis {variable.axis!r} is not a declared "
                                 "label coordinate")
            names.append(name)
        snapshot_dim = f"{dim_name}_snapshot"
        if snapshots is not None:
            if not isinstance(snapshots, Snapshots):
                raise ValueError(f"snapshots = {snapshots!r}: must be a Snapshots")
            names.append(snapshot_dim)
            for name, _, _ in snapshots._axes:
                _check_name(name, "snapshot axis")
                names.append(name)
            for name, variable in snapshots.variables.items():
                _check_name(name, "snapshot variable")
                if not isinstance(variable, Variable):
                    raise ValueError(f"snapshot variable {name}: must be a Variable")
                names.append(name)
        duplicates = sorted({name for name in names if names.count(name) > 1})
        if duplicates:
            raise ValueError(f"dataset names used twice: {', '.join(duplicates)}")
        if not isinstance(case, str):
            raise ValueError(f"case = {case!r}: must be the case as TOML text")
        if not isinstance(fluid_model, str) or not fluid_model:
            raise ValueError(f"fluid_model = {fluid_model!r}: must be a non-empty string")
        if not isinstance(sequence_start, (int, np.integer)) or isinstance(sequence_start, bool):
            raise ValueError(f"sequence_start = {sequence_start!r}: must be an integer")
        extra = {}
        for name, value in (attributes or {}).items():
            _check_name(name, "attribute")
            if name in RESERVED_ATTRIBUTES:
                raise ValueError(f"attribute {name}: set by the writer or by its own argument")
            extra[name] = _attribute_value(name, value)
        if not (isinstance(flush_interval, (int, float)) and flush_interval >= 0):
            raise ValueError(f"flush_interval = {flush_interval!r}: must be >= 0 s (or math.inf)")
        if not isinstance(buffer_rows, int) or buffer_rows < 1:
            raise ValueError(f"buffer_rows = {buffer_rows!r}: must be an integer >= 1")
        self.dimension = dim_name
        self.flush_interval = float(flush_interval)
        self.buffer_rows = buffer_rows
        self._file = None
        self._finished = False
        self._lock = None
        self._lock = _check_output_path(self.path, self.partial_path)
        if self.path.exists():
            logger.info("%s exists; finish() will replace it", self.path)
        try:
            # HDF5's own lock is dropped in SWMR mode; ours (self._lock) holds until the end.
            self._file = h5py.File(self.partial_path, "w", libver=LIBVER, track_order=True,
                                   locking=False)
            root = self._file.attrs
            root["format_version"] = FORMAT_VERSION
            root["creator"] = creator()
            root["created"] = _utc_now()
            root["case"] = case
            root["fluid_model"] = fluid_model
            root["sequence_start"] = int(sequence_start)
            root["complete"] = 0
            for name, value in extra.items():
                root[name] = value
            label_scales = {}
            for name, label in labels.items():
                scale = self._create(name, Variable("", label.long_name, kind="str"),
                                     shape=(len(label.names),), data=list(label.names))
                scale.make_scale(name)
                label_scales[name] = scale
            self._series = self._create_group(dim_name, dim_variable, variables,
                                              label_scales=label_scales)
            self._snapshots = None
            if snapshots is not None:
                axes = {}
                for name, values, variable in snapshots._axes:
                    axis = self._create(name, variable, shape=values.shape, data=values)
                    axis.make_scale(name)
                    axes[name] = axis
                self._snapshots = self._create_group(
                    snapshot_dim, Variable(dim_units, f"{dim_long_name} of the snapshot"),
                    snapshots.variables, grid_scales={
                        name: tuple(axes[axis] for axis in snapshots.axes_of(name))
                        for name in snapshots.variables})
            self._file.swmr_mode = True
            self._file.flush()
        except OSError as error:
            self._close_quietly()
            try:
                self.partial_path.unlink()      # ours (we hold the lock), and unusable
            except OSError:
                pass
            self._unlock()
            raise ArchiveError(f"output path {self.path}: cannot write {self.partial_path} "
                               f"({error})") from None
        self._last_write = time.monotonic()
        logger.info("writing archive %s (finished as %s)", self.partial_path, self.path)

    # -- construction helpers
    def _create(self, name, variable, shape, maxshape=None, chunks=None, data=None):
        dtype = {"float": np.float64, "int": np.int64,
                 "str": h5py.string_dtype("utf-8")}[variable.kind]
        fill = {"float": np.nan, "int": 0, "str": None}[variable.kind]
        dataset = self._file.create_dataset(name, shape=shape, maxshape=maxshape, chunks=chunks,
                                            dtype=dtype, data=data, fillvalue=fill,
                                            track_times=False)
        dataset.attrs["units"] = variable.units
        dataset.attrs["long_name"] = variable.long_name
        return dataset

    def _create_group(self, dim_name, dim_variable, variables, grid_scales=None,
                      label_scales=None):
        """The coordinate ``dim_name`` and its variables; ``grid_scales``: snapshot variable ->
        the dimension scales of its grid; ``label_scales``: label name -> its scale."""
        coordinate = self._create(dim_name, dim_variable, (0,), (None,), (CHUNK_ROWS,))
        coordinate.make_scale(dim_name)
        columns = []
        for name, variable in variables.items():
            own_axes = (label_scales[variable.axis],) if variable.axis else \
                (grid_scales or {}).get(name, ())
            cells = tuple(axis.shape[0] for axis in own_axes)
            # Snapshot chunks of about 64 kB (at least one snapshot), rows of a series 1024.
            rows = max(1, min(CHUNK_ROWS, 65536 // (8 * int(np.prod(cells))))) if cells \
                else CHUNK_ROWS
            shape, maxshape, chunks = (0, *cells), (None, *cells), (rows, *cells)
            dataset = self._create(name, variable, shape, maxshape, chunks)
            dataset.dims[0].attach_scale(coordinate)
            for index, axis in enumerate(own_axes, start=1):
                dataset.dims[index].attach_scale(axis)
            columns.append(_Column(name, variable, dataset, cells))
        columns.append(_Column(dim_name, dim_variable, coordinate))
        return _Group(dim_name, columns)

    # -- writing
    @property
    def rows(self):
        """Rows appended along the dimension so far (written or buffered)."""
        return self._series.rows

    def _check_open(self):
        if self._file is None:
            state = "finished" if self._finished else "closed (abandoned)"
            raise ValueError(f"archive {self.path} is {state}: nothing more can be appended")

    def append(self, **values):
        """Append one row (scalars) or a block of rows (1-D arrays of one length): the dimension
        coordinate and every declared variable, by name, nothing else."""
        self._check_open()
        self._series.add(values, "append")
        self._maybe_write()

    def append_snapshot(self, **values):
        """Append one snapshot (each variable an array over the cells) or a block of them
        ((rows, cells) arrays): ``<dimension>_snapshot`` and every snapshot variable."""
        self._check_open()
        if self._snapshots is None:
            raise ValueError("append_snapshot: no snapshots declared (pass snapshots= to "
                             "ArchiveWriter)")
        self._snapshots.add(values, "append_snapshot")
        self._maybe_write()

    def _maybe_write(self):
        pending = self._series.pending_rows
        if self._snapshots is not None:
            pending = max(pending, self._snapshots.pending_rows)
        if pending >= self.buffer_rows or \
                time.monotonic() - self._last_write >= self.flush_interval:
            self.flush()

    def flush(self):
        """Write the buffered rows and flush the file, so finished work is on disk."""
        self._check_open()
        try:
            self._series.write(self._file.flush)
            if self._snapshots is not None:
                self._snapshots.write(self._file.flush)
            self._file.flush()
        except OSError as error:
            raise ArchiveError(f"writing {self.partial_path} failed ({error})") from None
        self._last_write = time.monotonic()

    # -- ending
    def finish(self, attributes=None) -> Path:
        """Write what is buffered, mark the archive complete and move it to its final name.
        ``attributes``: root attributes known only at the end (e.g. the run's status)."""
        final_attributes = {name: _attribute_value(name, value)
                            for name, value in (attributes or {}).items()}
        self._check_open()
        try:
            self.flush()
        except ArchiveError:
            self._close_quietly()
            self._unlock()
            raise
        self._file.close()
        self._file = None
        try:
            # Outside SWMR mode: set the flag in a normally opened file.
            with h5py.File(self.partial_path, "r+", libver=LIBVER, locking=False) as archive:
                for name, value in final_attributes.items():
                    archive.attrs[name] = value
                archive.attrs["complete"] = 1
            _fsync(self.partial_path)
            os.replace(self.partial_path, self.path)
            _fsync(self.path.parent, directory=True)
        except OSError as error:
            raise ArchiveError(f"finishing {self.path} failed ({error}); the data are in "
                               f"{self.partial_path}") from None
        finally:
            self._unlock()
        self._finished = True
        logger.info("archive %s complete: %d rows", self.path, self.rows)
        return self.path

    def abandon(self, status="abandoned"):
        """Write what is buffered and close, leaving the partial file (``complete = 0``) with
        the root attribute ``status`` (e.g. "interrupted" after Ctrl-C, "failed: ...")."""
        if self._file is None:
            return
        try:
            self.flush()
        except ArchiveError as error:
            logger.error("%s", error)
        self._close_quietly()
        if self.rows == 0:
            # Nothing was computed: leave nothing behind rather than an empty archive.
            try:
                self.partial_path.unlink()
            except OSError:
                pass
            self._unlock()
            return
        try:
            # Reopened normally: the status, and the SWMR writer's mark cleared, so plain h5py
            # (and xarray) read the partial file.
            with h5py.File(self.partial_path, "r+", libver=LIBVER, locking=False) as archive:
                archive.attrs["status"] = _attribute_value("status", str(status))
        except OSError as error:
            logger.error("could not mark %s as %s (%s)", self.partial_path, status, error)
        self._unlock()
        # An interruption is the caller's to report (the command line says in one line what
        # was kept); a failure is worth a warning of its own.
        report = logger.info if status == "interrupted" else logger.warning
        report("run %s: incomplete archive left at %s (complete = 0)", status, self.partial_path)

    def _close_quietly(self):
        if self._file is not None:
            try:
                self._file.close()
            except Exception:                  # closing after a failed write: nothing to save
                logger.exception("closing %s failed", self.partial_path)
            self._file = None

    def _unlock(self):
        if self._lock is not None:
            os.close(self._lock)
            self._lock = None

    def __del__(self):                         # a writer dropped without finish/abandon
        try:
            if getattr(self, "_lock", None) is not None:
                self._unlock()
        except Exception:
            pass

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, traceback):
        if exc_type is None:
            self.finish()
        else:
            self.abandon()
        return False


def _open_for_reading(path):
    """(the open file, whether it had to be opened in SWMR mode)."""
    if not h5py.is_hdf5(path):
        # A damaged archive keeps its signature; a file without one never was an archive.
        raise ArchiveError(f"cannot read archive {path}: not an HDF5 file, so not a sloshroll "
                           "archive (those are HDF5 files, written by decay, run, rao, "
                           "survival)")
    try:
        return h5py.File(path, "r"), False
    except OSError as error:
        if not any(mark in str(error) for mark in ("already open for write", "unable to lock file",
                                                   "file locking flag")):
            # not a writer's mark or lock but a damaged file (truncated, not HDF5): opening it
            # in SWMR mode would make HDF5 retry its metadata reads for minutes
            raise ArchiveError(f"cannot read archive {path}: damaged or truncated ({error})") \
                from None
        try:
            # A SWMR writer, running or killed, leaves the file marked "open for SWMR writing";
            # a running one also holds its lock (ArchiveWriter's flock).
            return h5py.File(path, "r", swmr=True, locking=False), True
        except OSError:
            raise ArchiveError(f"cannot read archive {path} ({error})") from None


def archive_scenario(path):
    """What the file at ``path`` holds, read from its root attributes without its data: the
    ``scenario`` of a sloshroll archive ("decay", "run", "rao", "survival", ...; "" for an
    archive that names none), or None for anything else (not HDF5, not sloshroll's, damaged,
    or no file)."""
    path = Path(os.fspath(path))
    if not path.is_file() or not h5py.is_hdf5(path):
        return None
    try:
        archive, _ = _open_for_reading(path)
        with archive:
            if "format_version" not in archive.attrs or \
                    not str(_python_value(archive.attrs.get("creator", ""))).startswith(
                        "sloshroll"):
                return None
            return str(_python_value(archive.attrs.get("scenario", "")))
    except (ArchiveError, OSError, RuntimeError, KeyError, ValueError):
        return None


def _python_value(value):
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.generic):
        return value.item()
    return value


def read_archive(path) -> dict:
    """Read a whole archive (finished or partial) into memory.

    Returns ``{"path": str, "attributes": {...root attributes...}, "complete": bool,
    "dimensions": {name: length}, "variables": {name: {"values": ndarray, "units": str,
    "long_name": str, "dims": tuple of dimension names}}}``; ``variables`` includes the
    coordinates. Text variables come back as numpy str arrays. In a partial archive every
    dimension is cut to its shortest variable (a warning is logged when that drops rows).
    """
    path = Path(os.fspath(path))
    if not path.is_file():
        raise ArchiveError(f"archive {path} does not exist or is not a file")
    try:
        archive, swmr = _open_for_reading(path)
        with archive:
            data = _read_archive(archive)
        if swmr:
            # said only once the file has been read (a damaged one fails the same way)
            logger.warning("%s is marked open by a writer (a running or killed run); read in "
                           "SWMR mode", path)
        data["path"] = str(path)
        return data
    except ArchiveError:
        raise
    except (OSError, RuntimeError, KeyError, ValueError) as error:
        # h5py's errors for a damaged file (a truncated copy, a disk full mid-write)
        raise ArchiveError(f"cannot read archive {path}: damaged or truncated ({error})") \
            from None


def _read_archive(archive):
    """The contents of an open archive (``read_archive``; its "path" is added there)."""
    attributes = {name: _python_value(value) for name, value in archive.attrs.items()}
    datasets = {}
    for name, dataset in archive.items():
        if not isinstance(dataset, h5py.Dataset):
            continue
        if dataset.is_scale:
            dims = (name,)
        else:
            dims = tuple(next(iter(dim.keys()), f"phony_dim_{axis}")
                         for axis, dim in enumerate(dataset.dims))
        datasets[name] = (dataset, dims)
    lengths = {}
    for name, (dataset, dims) in datasets.items():
        if dims:
            lengths.setdefault(dims[0], []).append(dataset.shape[0])
    dimensions = {dim: min(values) for dim, values in lengths.items()}
    for dim, values in lengths.items():
        if max(values) != min(values):
            logger.warning("%s: variables along %s have %d to %d rows; using the first %d",
                           archive.filename, dim, min(values), max(values), min(values))
    variables = {}
    for name, (dataset, dims) in datasets.items():
        selection = (slice(0, dimensions[dims[0]]),) if dims else ()
        if h5py.check_string_dtype(dataset.dtype) is not None:
            values = np.array(dataset.asstr()[selection], dtype=str)
        else:
            values = dataset[selection]
        variables[name] = {"values": values,
                           "units": _python_value(dataset.attrs.get("units", "")),
                           "long_name": _python_value(dataset.attrs.get("long_name", "")),
                           "dims": dims}
    return {"attributes": attributes, "complete": bool(attributes.get("complete", 0)),
            "dimensions": {dim: length for dim, length in dimensions.items()},
            "variables": variables}
