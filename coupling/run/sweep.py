"""Sweeps: independent runs, one per point, executed in parallel and archived as each finishes,
resumable; period sweeps (RAOs) have their grid refined around the roll peak.

A sweep is a picklable ``point(p) -> dict`` (the values of one archive row, ``status``
included), a list of points ``p`` and a :class:`SweepLayout` saying how points become archive
rows. It runs

* in this process (``workers=1``),
* on a local process pool (``workers=N``, default all cores; each worker is spawned with one
  numba/BLAS thread so the cores are not oversubscribed), or
* on a dask.distributed cluster (``scheduler="tcp://host:8786"``, or a ``distributed.Client``):
  the engine a user with many machines already runs; nothing here needs it otherwise.

A worker is a long-lived process: the pool's are all started at once when the sweep starts and
run point after point until it ends, a dask cluster's outlive the sweep. Whatever a point
function builds that does not change during a run is kept by the process that built it, so
each worker imports, loads its numba kernels and builds its ship once (``coupling.run.build``
keeps the immutable parts of the models, ``ship.strip`` the ship and its BEM tables; the
survival points parse their case once), and a point's row does not depend on what ran before
it in the same process. The finished archive records how well the workers were used
(:class:`SweepTiming`: wall time, the point times, speed-up and parallel efficiency; logged
in one line at the INFO level).

Every finished point is appended to the archive at once (``NAME.h5.partial``, flushed per
row), so a killed sweep loses no finished point; rerunning with the same output reads what is
there (finished or partial archive), skips the points already done and computes the rest. At
the end the rows are written sorted by the layout's key into the final archive (atomic rename),
so a resumed sweep and an uninterrupted one give the same archive.

Layouts (:class:`SweepLayout`). A layout names the archive dimension, the row values that
identify a point (``fields``, written into its row) and the ``key`` that identifies a finished
row when resuming and orders the final archive. Its coordinate is either

* the point itself: :data:`PERIOD_LAYOUT` (the default), points are wave periods in s, the
  dimension is ``period`` (``PERIOD_DIMENSION``), rows are keyed by the period rounded to
  1e-9 s; the only layout with refinement (``refine_variable``); or
* a running index (``indexed=True``): :data:`SURVIVAL_LAYOUT`, points are (significant wave
  height Hs in m, seed) pairs, the dimension is ``realisation`` and the identifying fields
  ``significant_height_m`` and ``seed`` are data variables (the caller declares them among
  ``variables``, e.g. ``{**SURVIVAL_POINT_VARIABLES, ...}``). The finished archive numbers its
  rows 0..n-1 in key order (Hs, then seed); the partial one numbers them in the order they
  finished (resuming reads the fields, never the index). :data:`KG_SURVIVAL_LAYOUT` is the
  same with the ship's KG in front: points (KG m, Hs m, seed), the field ``kg_m`` as well
  (``KG_SURVIVAL_POINT_VARIABLES``), rows in (KG, Hs, seed) order.

Resuming needs the archive at ``output`` to hold the same case and the same layout (the
dimension's long_name names the order of its key): a survival archive without the KG axis and
one with it cannot be resumed into each other, since their rows are keyed differently. Within
a layout the points may differ: the finished rows of the archive are kept whatever the grid
(another height, seed or KG is run and added).
"""
import logging
import math
import numbers
import os
import signal
import time
import tomllib
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from functools import partial
from multiprocessing import get_context
from pathlib import Path
from types import MappingProxyType
from typing import Any, Callable, Hashable, Iterable, Optional

import numpy as np

from coupling.results.archive import (PARTIAL_SUFFIX, PERIOD_DIMENSION, RESERVED_ATTRIBUTES,
                                      ArchiveError, ArchiveWriter, Variable, abandon_status,
                                      read_archive)

logger = logging.getLogger(__name__)

THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                    "MKL_NUM_THREADS")


class SweepError(ValueError):
    """A sweep that cannot run as asked (message names the problem)."""


@dataclass(frozen=True)
class SweepLayout:
    """How the points of a sweep become archive rows (see the module docstring).

    dimension: (name, units, long_name) of the archive dimension.
    fields: point -> {name: value}, the row values that identify the point, set in its row
        over what the point function returns. Not indexed: they hold the coordinate (under the
        dimension name); indexed: they must be among the sweep's ``variables`` (archived).
    key: row -> a hashable, orderable key (of a fresh row and of one read back from the
        archive alike: round floats, ``int()`` integers); identifies a finished row when
        resuming and orders the final archive.
    indexed: False: the coordinate is the point itself; True: a running index, 0..n-1 in key
        order in the finished archive.
    prepare: the caller's points -> the points to run (checked, raising :class:`SweepError`,
        and normalised, e.g. periods rounded); None: as given. Points with one key run once,
        in key order.
    finished: the row statuses (prefixes) of a point that is done and is kept when resuming;
        any other row (failed, interrupted) is computed again.
    describe: point -> how messages name it ("Hs 2.5 m, seed 3"), e.g. before a warning
        logged while it ran.
    """
    dimension: tuple
    fields: Callable[[Any], dict]
    key: Callable[[dict], Hashable]
    indexed: bool = False
    prepare: Optional[Callable[[Iterable], list]] = None
    finished: tuple = ("done",)
    describe: Callable[[Any], str] = str


def _key(period):
    return round(float(period), 9)


def _period_points(periods):
    periods = sorted({_key(p) for p in periods})
    if not periods or not all(p > 0 and math.isfinite(p) for p in periods):
        raise SweepError(f"periods = {periods!r}: need at least one finite period > 0 s")
    return periods


def _period_fields(period):
    return {PERIOD_DIMENSION[0]: float(period)}


def _period_key(row):
    return _key(row[PERIOD_DIMENSION[0]])


def _describe_period(period):
    return f"period {float(period):g} s"


PERIOD_LAYOUT = SweepLayout(PERIOD_DIMENSION, fields=_period_fields, key=_period_key,
                            prepare=_period_points, describe=_describe_period)

REALISATION_DIMENSION = ("realisation", "1",
                         "realisation number, in the order of (significant height, seed)")
SURVIVAL_POINT_VARIABLES = MappingProxyType({
    "significant_height_m": Variable("m", "significant wave height Hs of the irregular sea"),
    "seed": Variable("1", "seed of the random phases of the sea realisation", kind="int"),
})


def _checked_survival_points(points, lengths):
    """The survival points (one value per name in ``lengths``, each a finite length > 0 m,
    then the seed, an integer), rounded as keys are."""
    shape = f"({', '.join(f'{name} in m' for name in lengths)}, seed)"
    kind = {1: "pair", 2: "triple"}[len(lengths)]
    checked = []
    for point in points:
        try:
            *values, seed = point
            if len(values) != len(lengths):
                raise ValueError
        except (TypeError, ValueError):
            raise SweepError(f"survival point {point!r}: must be a {kind} {shape}") from None
        for name, value in zip(lengths, values):
            if not (isinstance(value, numbers.Real) and not isinstance(value, bool)
                    and math.isfinite(value) and value > 0):
                raise SweepError(f"survival point {point!r}: {name} must be a finite height "
                                 "> 0 m")
        if not isinstance(seed, numbers.Integral) or isinstance(seed, bool):
            raise SweepError(f"survival point {point!r}: the seed must be an integer")
        checked.append((*(_key(value) for value in values), int(seed)))
    if not checked:
        raise SweepError(f"survival sweep: need at least one ({', '.join(lengths)}, seed) "
                         "point")
    return checked


def _survival_points(points):
    return _checked_survival_points(points, ("Hs",))


def _survival_fields(point):
    height, seed = point
    return {"significant_height_m": float(height), "seed": int(seed)}


def _survival_key(row):
    return _key(row["significant_height_m"]), int(row["seed"])


def _describe_survival(point):
    height, seed = point
    return f"Hs {float(height):g} m, seed {int(seed)}"


# A realisation that capsized is as finished as one that survived.
SURVIVAL_LAYOUT = SweepLayout(REALISATION_DIMENSION, fields=_survival_fields, key=_survival_key,
                              indexed=True, prepare=_survival_points,
                              finished=("done", "capsized"), describe=_describe_survival)

KG_REALISATION_DIMENSION = ("realisation", "1", "realisation number, in the order of (KG, "
                                                "significant height, seed)")
KG_SURVIVAL_POINT_VARIABLES = MappingProxyType({
    "kg_m": Variable("m", "KG of the ship, its centre of gravity above the keel (the case's "
                          "ship.vcg_m, as its ship.loading reads it)"),
    **SURVIVAL_POINT_VARIABLES,
})


def _kg_survival_points(points):
    return _checked_survival_points(points, ("KG", "Hs"))


def _kg_survival_fields(point):
    kg, height, seed = point
    return {"kg_m": float(kg), **_survival_fields((height, seed))}


def _kg_survival_key(row):
    return (_key(row["kg_m"]), *_survival_key(row))


def _describe_kg_survival(point):
    kg, *realisation = point
    return f"KG {float(kg):g} m, {_describe_survival(realisation)}"


KG_SURVIVAL_LAYOUT = SweepLayout(KG_REALISATION_DIMENSION, fields=_kg_survival_fields,
                                 key=_kg_survival_key, indexed=True,
                                 prepare=_kg_survival_points, finished=("done", "capsized"),
                                 describe=_describe_kg_survival)


def _flat(table, prefix=""):
    """{dotted key: value} of a parsed TOML table (arrays of tables by index)."""
    flat = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(_flat(value, f"{name}."))
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for index, item in enumerate(value):
                flat.update(_flat(item, f"{name}[{index}]."))
        else:
            flat[name] = value
    return flat


def _same(a, b):
    """Whether two case values are the same; nan (a value left out) is the same as nan."""
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a)
                      and math.isnan(b))


def _case_difference(archived, wanted):
    """" (KEY = A there, B here; ...)": the fields in which two cases' TOML texts differ, at
    most three; "" when either cannot be read as TOML."""
    try:
        there, here = _flat(tomllib.loads(str(archived))), _flat(tomllib.loads(str(wanted)))
    except tomllib.TOMLDecodeError:
        return ""
    keys = [k for k in sorted(set(there) | set(here)) if not _same(there.get(k), here.get(k))]
    if not keys:
        return ""
    shown = "; ".join(f"{k} = {there.get(k, '(none)')!r} there, {here.get(k, '(none)')!r} here"
                      for k in keys[:3])
    more = f"; and {len(keys) - 3} more" if len(keys) > 3 else ""
    return f" ({shown}{more})"


def _previous_rows(output, case, dimension=PERIOD_DIMENSION):
    """Rows already computed for this case and layout (``dimension``: the layout's (name,
    units, long_name)): from the finished archive or the partial one."""
    output = Path(output)
    for path in (output.with_name(output.name + PARTIAL_SUFFIX), output):
        if not path.is_file():
            continue
        try:
            data = read_archive(path)
        except (ArchiveError, OSError) as error:
            logger.warning("cannot read %s (%s): starting afresh", path, error)
            continue
        if data["attributes"].get("case") != case:
            raise SweepError(f"{path} holds a sweep of another case"
                             f"{_case_difference(data['attributes'].get('case'), case)}: "
                             "remove it or choose another output")
        variables = data["variables"]
        dimension_name, _, long_name = dimension
        archived = variables.get(dimension_name, {}).get("long_name", long_name)
        if archived != long_name:
            # another key (e.g. a survival sweep with a KG axis and one without): its rows
            # cannot be told apart by this sweep's key
            raise SweepError(f"{path} holds a sweep of another layout ({dimension_name}: "
                             f"{archived!r}; this sweep's: {long_name!r}): remove it or "
                             "choose another output")
        count = data["dimensions"].get(dimension_name, 0)
        rows = []
        for i in range(count):
            rows.append({name: (v["values"][i].item() if hasattr(v["values"][i], "item")
                                else v["values"][i])
                         for name, v in variables.items() if v["dims"] == (dimension_name,)})
        return rows
    return []


# The packages whose warnings a point collects (``_point_with_warnings``).
_PACKAGES = ("sloshing", "ship", "coupling")


class _WarningCollector(logging.Handler):
    """Keeps (level, message) of WARNING and above; hands anything lower on to the root
    logger's handlers, as the record would have gone without it."""

    def __init__(self):
        super().__init__()
        self.messages = []

    def emit(self, record):
        if record.levelno >= logging.WARNING:
            self.messages.append((record.levelno, record.getMessage()))
        else:
            logging.getLogger().handle(record)


def _point_with_warnings(point, p):
    """(``point(p)``, (level, message) of the warnings and errors logged while it ran, (its run
    time, the CPU time of its process) in s). A worker process has no log handler of its own
    (its warnings would reach stderr bare, across the progress bar, naming no point); the
    sweep's process logs them instead, each after the point's name. Done alike in this
    process, so that a warning is reported once, the same way, whatever runs the points. The
    run time is the wall time of ``point(p)`` where it ran (``time.perf_counter``;
    ``time.process_time`` for the CPU time), for :class:`SweepTiming`."""
    collector = _WarningCollector()
    loggers = [logging.getLogger(name) for name in _PACKAGES]
    propagates = [each.propagate for each in loggers]
    for each in loggers:
        each.addHandler(collector)
        each.propagate = False
    start, cpu = time.perf_counter(), time.process_time()
    try:
        row = point(p)
    finally:
        seconds = (time.perf_counter() - start, time.process_time() - cpu)
        for each, propagate in zip(loggers, propagates):
            each.removeHandler(collector)
            each.propagate = propagate
    return row, collector.messages, seconds


def _ignore_ctrl_c():
    """Worker initializer: Ctrl-C at a terminal reaches every process of its group; the
    sweep's own process stops the workers, which would otherwise each print a traceback.
    The worker started with SIGINT blocked (``_ctrl_c_blocked``): ignoring it discards one
    that arrived while the worker was importing, and the block is lifted."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


@contextmanager
def _ctrl_c_blocked():
    """SIGINT blocked in this thread while it starts worker processes, which inherit the mask
    (as multiprocessing starts its resource tracker): a worker spends seconds importing before
    its initializer ignores SIGINT, and a Ctrl-C at a terminal in that time would print its
    KeyboardInterrupt traceback. This process still gets such a Ctrl-C: another thread takes
    it, or this one once the block is lifted."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _cluster_threads(client):
    """The worker threads of a dask cluster (at least 1: a cluster whose workers have yet to
    join runs its points once they do)."""
    try:
        workers = client.scheduler_info()["workers"].values()
        return max(sum(int(w.get("nthreads", 1)) for w in workers), 1)
    except (KeyError, TypeError, AttributeError, OSError):
        return 1


def _terminate_workers(pool):
    """SIGTERM to every worker process of ``pool`` (a ProcessPoolExecutor), waiting for each to
    end; its manager thread then finds them gone and fails their futures."""
    if hasattr(pool, "terminate_workers"):          # Python 3.14 and later
        pool.terminate_workers()
        return
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for process in processes:
        process.terminate()
    for process in processes:
        process.join(timeout=10.0)


class _Executor:
    """Runs point(p) for many points and yields (p, row) as they finish; ``slots`` is how many
    points it runs at once (the pool's workers, the dask cluster's worker threads when it
    started, or 1 in this process)."""

    def __init__(self, workers, scheduler):
        self.workers = workers
        self.scheduler = scheduler
        self.slots = 1
        self._pool = None
        self._client = None
        self._own_client = False

    def __enter__(self):
        if self.scheduler is not None:
            try:
                from distributed import Client
            except ImportError:
                raise SweepError("--scheduler needs dask.distributed: pip install "
                                 "'distributed'") from None
            if isinstance(self.scheduler, Client):
                self._client = self.scheduler
            else:
                try:
                    self._client = Client(self.scheduler, timeout=10)
                except (OSError, TimeoutError, ValueError) as error:
                    # ValueError: not an address (e.g. no port)
                    raise SweepError(f"--scheduler {self.scheduler}: cannot connect "
                                     f"({error}); give the scheduler's address as "
                                     "tcp://host:port") from None
                self._own_client = True
            self.slots = _cluster_threads(self._client)
        elif self.workers > 1:
            saved = {name: os.environ.get(name) for name in THREAD_VARIABLES}
            os.environ.update({name: "1" for name in THREAD_VARIABLES})
            try:
                # Spawned workers read the thread limits at import; fork would inherit a numpy
                # already initialised with all cores.
                self._pool = ProcessPoolExecutor(self.workers, mp_context=get_context("spawn"),
                                                 initializer=_ignore_ctrl_c)
                self._start_all()
            except BaseException as error:
                # stopped while the workers start (Ctrl-C, SIGTERM): no ``with`` body to leave
                if self._pool is not None:
                    self.__exit__(type(error), error, error.__traceback__)
                raise
            finally:
                for name, value in saved.items():
                    if value is None:
                        os.environ.pop(name, None)
                    else:
                        os.environ[name] = value
            self.slots = self.workers
        return self

    def _start_all(self):
        """Start every worker of the pool now, all at once, under the thread limits. The pool
        starts a worker at a submit that finds none idle; one submit per worker before any
        has started starts them all (a single one, waited for, left the others to start at
        the first points, after the limits were lifted: one numba and BLAS thread per core in
        each, and their imports one after the other)."""
        pids = set()
        for _ in range(3):                # a worker idle before the last submit: submit again
            with _ctrl_c_blocked():
                started = [self._pool.submit(os.getpid) for _ in range(self.workers - len(pids))]
            pids.update(future.result() for future in started)
            if len(pids) >= self.workers or \
                    len(getattr(self._pool, "_processes", None) or ()) >= self.workers:
                break

    def __exit__(self, exc_type, exc, traceback):
        if self._pool is not None:
            if exc_type is not None:
                # Interrupted or failed: stop the workers now rather than wait for the points
                # they are running (minutes each), so that nothing runs or prints after the
                # stop and the pool's queues and semaphores are released before the exit.
                _terminate_workers(self._pool)
            self._pool.shutdown(cancel_futures=True)
        if self._own_client:
            self._client.close()

    def run(self, point, points):
        if self._client is not None:
            from distributed import as_completed as dask_completed
            futures = {self._client.submit(point, p, pure=False): p for p in points}
            for future in dask_completed(futures):
                yield futures[future], future.result()
        elif self._pool is not None:
            with _ctrl_c_blocked():
                futures = {self._pool.submit(point, p): p for p in points}
            for future in as_completed(futures):
                yield futures[future], future.result()
        else:
            for p in points:
                yield p, point(p)


@dataclass(frozen=True)
class SweepTiming:
    """How well a sweep used its workers: ``workers`` points at once (:class:`_Executor`'s
    slots), ``wall_time`` s from starting the workers to stopping them after the last point,
    and the run time (s) of every point run, ``point_times`` {key: s}, measured where the
    point ran (the points kept from an earlier run of a resumed sweep are not among them). A worker's
    start-up (spawning, imports) counts in the wall time only, so on a worker count whose
    start-up is long next to its points the efficiency falls below 1. ``cpu_times`` {key: s}:
    the CPU time of each point's process while it ran; below its run time when the machine
    gave the worker less than a core (other load, more workers than free cores)."""
    workers: int
    wall_time: float
    point_times: dict
    cpu_times: dict

    @property
    def point_time(self):
        """The run time of all points run, s: the one-worker estimate of the wall time."""
        return float(sum(self.point_times.values()))

    @property
    def speed_up(self):
        """The point time over the wall time: the speed-up over one worker (estimated: one
        worker would have run the same points one after another); nan when no point ran."""
        if not self.point_times or not self.wall_time > 0.0:
            return math.nan
        return self.point_time / self.wall_time

    @property
    def cpu_share(self):
        """The points' CPU time over their run time: the share of a core a point had (1 on
        free cores; nan when no point ran)."""
        wall = self.point_time
        return float(sum(self.cpu_times.values())) / wall if wall > 0.0 else math.nan

    @property
    def efficiency(self):
        """The parallel efficiency, point time / (workers x wall time): 1 with every worker
        busy running points from the start of the sweep to its end."""
        return self.speed_up / self.workers

    def attributes(self, keys):
        """The archive's root attributes (docs/archives.md), ``keys`` the rows' keys in archive
        order: ``point_times_s`` per row (nan for a row kept from an earlier run)."""
        return {"workers": int(self.workers), "wall_time_s": float(self.wall_time),
                "points_run": len(self.point_times),
                "point_time_sum_s": self.point_time,
                "point_times_s": np.array([self.point_times.get(key, math.nan)
                                           for key in keys], dtype=float),
                "point_cpu_time_sum_s": float(sum(self.cpu_times.values())),
                "speed_up": float(self.speed_up),
                "parallel_efficiency": float(self.efficiency)}

    def describe(self):
        """One line: the points run, the wall time, the speed-up and the efficiency."""
        count = len(self.point_times)
        return (f"{count} point{'s' if count != 1 else ''} on {self.workers} "
                f"worker{'s' if self.workers != 1 else ''} in {self.wall_time:.1f} s wall, "
                f"{self.point_time:.1f} s of point run time: speed-up {self.speed_up:.2f} over "
                f"one worker (estimated), parallel efficiency {self.efficiency:.2f}; the "
                f"points had {100.0 * self.cpu_share:.0f} % of a core")


def _refinement(rows, peak_variable, min_spacing):
    """Periods to add around the peak of ``peak_variable``: the midpoints to its neighbours,
    where they are further apart than ``min_spacing``."""
    done = sorted((r for r in rows if str(r.get("status", "")).startswith("done")
                   and np.isfinite(r.get(peak_variable, np.nan))), key=lambda r: r["period"])
    if len(done) < 3:
        return []
    values = [r[peak_variable] for r in done]
    k = int(np.argmax(values))
    if k in (0, len(done) - 1):
        return []               # the peak lies at the end of the range: nothing to bisect
    new = []
    for j in (k - 1, k + 1):
        if 0 <= j < len(done):
            a, b = done[min(j, k)]["period"], done[max(j, k)]["period"]
            if b - a > 2.0 * min_spacing:
                new.append(0.5 * (a + b))
    return new


def _points(points, layout, variables):
    """The distinct points to run in key order, as {key: point}; checks their fields."""
    points = layout.prepare(points) if layout.prepare is not None else list(points)
    name = layout.dimension[0]
    allowed = set(variables) if layout.indexed else {name, *variables}
    keyed = {}
    for p in points:
        fields = layout.fields(p)
        if layout.indexed == (name in fields) or not set(fields) <= allowed:
            need = f"its fields among variables, {name} not one of them" if layout.indexed \
                else f"{name} among its fields, the others among variables"
            raise SweepError(f"point {p!r} has fields {sorted(fields)}: the {name} layout "
                             f"needs {need} (variables: {', '.join(variables)})")
        keyed.setdefault(layout.key(fields), p)
    if not keyed:
        raise SweepError(f"no points to run (layout {name})")
    return dict(sorted(keyed.items(), key=lambda item: item[0]))


def run_sweep(point, points, output, *, variables, case, fluid_model, sequence_start=0,
              attributes=None, workers=None, scheduler=None, refine_variable=None,
              refine_spacing=0.05, refine_rounds=4, progress=None, layout=PERIOD_LAYOUT,
              summary=None):
    """Run ``point`` at every point, archive to ``output`` (see the module docstring); returns
    the rows sorted by the layout's key. ``layout``: :class:`SweepLayout` (default
    :data:`PERIOD_LAYOUT`: ``points`` are periods in s). ``refine_variable`` (period layout
    only): bisect around its peak until the neighbours are within ``2 refine_spacing`` (at most
    ``refine_rounds`` rounds). ``summary(rows) -> attributes``, if given: root attributes of
    the finished archive computed from all its rows (a partial archive has none)."""
    if refine_variable is not None and layout != PERIOD_LAYOUT:
        raise SweepError(f"refine_variable = {refine_variable!r}: refinement is for period "
                         f"sweeps, not the {layout.dimension[0]} layout")
    todo = _points(points, layout, variables)
    workers = (os.cpu_count() or 1) if workers is None else int(workers)
    if workers < 1:
        raise SweepError(f"--workers = {workers}: must be >= 1")
    dimension = layout.dimension[0]
    rows = {layout.key(r): r for r in _previous_rows(output, case, layout.dimension)}
    extra = {name: value for name, value in (attributes or {}).items()
             if name not in RESERVED_ATTRIBUTES}
    writer = ArchiveWriter(output, dimension=layout.dimension, variables=variables, case=case,
                           fluid_model=fluid_model, sequence_start=sequence_start,
                           attributes=extra, flush_interval=0.0)

    def append(row):
        if layout.indexed:
            row[dimension] = writer.rows      # the order of completion, until the final rewrite
        writer.append(**{name: row[name] for name in [dimension, *variables]})

    try:
        # Reuse finished points of the same case and layout; anything else is computed again.
        kept = [r for r in rows.values() if str(r.get("status", "")).startswith(layout.finished)
                and all(name in r for name in variables)]
        rows = {layout.key(r): r for r in kept}
        for row in kept:
            append(row)
        todo = [p for key, p in todo.items() if key not in rows]
        if rows:
            logger.info("resuming %s: %d points done, %d to run", output, len(rows), len(todo))
        done_count, total = 0, len(todo)
        point_times, cpu_times = {}, {}
        start = time.perf_counter()
        with _Executor(workers, scheduler) as executor:
            rounds = 0
            while todo:
                for p, (row, warnings, seconds) in executor.run(
                        partial(_point_with_warnings, point), todo):
                    for level, message in warnings:
                        logger.log(level, "%s: %s", layout.describe(p), message)
                    row = dict(row, **layout.fields(p))
                    rows[layout.key(row)] = row
                    point_times[layout.key(row)], cpu_times[layout.key(row)] = seconds
                    append(row)
                    done_count += 1
                    if progress is not None:
                        progress(done_count, total)
                todo = []
                if refine_variable is not None and rounds < refine_rounds:
                    todo = [p for p in (_key(p) for p in _refinement(list(rows.values()),
                                                                    refine_variable,
                                                                    refine_spacing))
                            if p not in rows]
                    total += len(todo)
                    rounds += 1
        timing = SweepTiming(executor.slots, time.perf_counter() - start, point_times,
                             cpu_times)
    except BaseException as error:
        writer.abandon(abandon_status(error))
        raise
    writer.finish()
    keys = sorted(rows)
    ordered = [rows[key] for key in keys]
    if layout.indexed:
        for index, row in enumerate(ordered):
            row[dimension] = index
    if point_times:
        logger.info("%s: %s", Path(output).name, timing.describe())
    final = {**extra, **(summary(ordered) if summary is not None else {}),
             **timing.attributes(keys)}
    _write_sorted(output, ordered, layout.dimension, variables, case, fluid_model,
                  sequence_start, final)
    return ordered


def _write_sorted(output, rows, dimension, variables, case, fluid_model, sequence_start,
                  attributes):
    """Rewrite the finished archive with its rows in key order (atomic, like any archive)."""
    with ArchiveWriter(output, dimension=dimension, variables=variables, case=case,
                       fluid_model=fluid_model, sequence_start=sequence_start,
                       attributes=attributes, flush_interval=math.inf) as writer:
        for row in rows:
            writer.append(**{name: row[name] for name in [dimension[0], *variables]})
