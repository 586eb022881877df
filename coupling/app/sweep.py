"""Period sweeps: independent runs, one per wave period, executed in parallel and archived as each
finishes, resumable, with the period grid refined around the roll peak.

A sweep is a picklable ``point(period) -> dict`` (the values of one archive row, ``status``
included) and a list of periods. It runs

* in this process (``workers=1``),
* on a local process pool (``workers=N``, default all cores; each worker is spawned with one
  numba/BLAS thread so the cores are not oversubscribed), or
* on a dask.distributed cluster (``scheduler="tcp://host:8786"``, or a ``distributed.Client``):
  the engine a user with many machines already runs; nothing here needs it otherwise.

Every finished period is appended to the archive at once (``NAME.h5.partial``, flushed per
row), so a killed sweep loses no finished period; rerunning with the same output reads what is
there (finished or partial archive), skips the periods already done and computes the rest. At
the end the rows are written sorted by period into the final archive (atomic rename), so a
resumed sweep and an uninterrupted one give the same archive.
"""
import logging
import math
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from coupling.results.archive import (PARTIAL_SUFFIX, PERIOD_DIMENSION, RESERVED_ATTRIBUTES,
                                      ArchiveError, ArchiveWriter, abandon_status, read_archive)

logger = logging.getLogger(__name__)

THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                    "MKL_NUM_THREADS")


class SweepError(ValueError):
    """A sweep that cannot run as asked (message names the problem)."""


def _previous_rows(output, case):
    """Rows already computed for this case: from the finished archive or the partial one."""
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
            raise SweepError(f"{path} holds a sweep of another case: remove it or choose "
                             "another output")
        variables = data["variables"]
        count = data["dimensions"].get(PERIOD_DIMENSION[0], 0)
        rows = []
        for i in range(count):
            rows.append({name: (v["values"][i].item() if hasattr(v["values"][i], "item")
                                else v["values"][i])
                         for name, v in variables.items() if v["dims"] == (PERIOD_DIMENSION[0],)})
        return rows
    return []


def _key(period):
    return round(float(period), 9)


class _Executor:
    """Runs point(period) for many periods and yields (period, row) as they finish."""

    def __init__(self, workers, scheduler):
        self.workers = workers
        self.scheduler = scheduler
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
        elif self.workers > 1:
            saved = {name: os.environ.get(name) for name in THREAD_VARIABLES}
            os.environ.update({name: "1" for name in THREAD_VARIABLES})
            try:
                # Spawned workers read the thread limits at import; fork would inherit a numpy
                # already initialised with all cores.
                self._pool = ProcessPoolExecutor(self.workers, mp_context=get_context("spawn"))
                self._pool.submit(int, 0).result()       # start them under the limits
            finally:
                for name, value in saved.items():
                    if value is None:
                        os.environ.pop(name, None)
                    else:
                        os.environ[name] = value
        return self

    def __exit__(self, *exc):
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
        if self._own_client:
            self._client.close()

    def run(self, point, periods):
        if self._client is not None:
            from distributed import as_completed as dask_completed
            futures = {self._client.submit(point, p, pure=False): p for p in periods}
            for future in dask_completed(futures):
                yield futures[future], future.result()
        elif self._pool is not None:
            futures = {self._pool.submit(point, p): p for p in periods}
            for future in as_completed(futures):
                yield futures[future], future.result()
        else:
            for p in periods:
                yield p, point(p)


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


def run_sweep(point, periods, output, *, variables, case, fluid_model, sequence_start=0,
              attributes=None, workers=None, scheduler=None, refine_variable=None,
              refine_spacing=0.05, refine_rounds=4, progress=None):
    """Run ``point`` at every period (s), archive to ``output`` (see the module docstring);
    returns the rows sorted by period. ``refine_variable``: bisect around its peak until the
    neighbours are within ``2 refine_spacing`` (at most ``refine_rounds`` rounds)."""
    periods = sorted({_key(p) for p in periods})
    if not periods or not all(p > 0 and math.isfinite(p) for p in periods):
        raise SweepError(f"periods = {periods!r}: need at least one finite period > 0 s")
    workers = (os.cpu_count() or 1) if workers is None else int(workers)
    if workers < 1:
        raise SweepError(f"--workers = {workers}: must be >= 1")
    rows = {_key(r["period"]): r for r in _previous_rows(output, case)}
    extra = {name: value for name, value in (attributes or {}).items()
             if name not in RESERVED_ATTRIBUTES}
    writer = ArchiveWriter(output, dimension=PERIOD_DIMENSION, variables=variables, case=case,
                           fluid_model=fluid_model, sequence_start=sequence_start,
                           attributes=extra, flush_interval=0.0)
    try:
        # Reuse finished periods of the same case and layout; anything else is computed again.
        kept = [r for r in rows.values() if str(r.get("status", "")).startswith("done")
                and all(name in r for name in variables)]
        rows = {_key(r["period"]): r for r in kept}
        for row in kept:
            writer.append(**{name: row[name] for name in [PERIOD_DIMENSION[0], *variables]})
        todo = [p for p in periods if p not in rows]
        if rows:
            logger.info("resuming %s: %d periods done, %d to run", output, len(rows), len(todo))
        done_count, total = 0, len(todo)
        with _Executor(workers, scheduler) as executor:
            rounds = 0
            while todo:
                for period, row in executor.run(point, todo):
                    row = dict(row, period=float(period))
                    rows[_key(period)] = row
                    writer.append(**{name: row[name] for name in [PERIOD_DIMENSION[0],
                                                                  *variables]})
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
    except BaseException as error:
        writer.abandon(abandon_status(error))
        raise
    writer.finish()
    ordered = sorted(rows.values(), key=lambda r: r["period"])
    _write_sorted(output, ordered, variables, case, fluid_model, sequence_start, extra)
    return ordered


def _write_sorted(output, rows, variables, case, fluid_model, sequence_start, extra):
    """Rewrite the finished archive with its rows in period order (atomic, like any archive)."""
    with ArchiveWriter(output, dimension=PERIOD_DIMENSION, variables=variables, case=case,
                       fluid_model=fluid_model, sequence_start=sequence_start,
                       attributes=extra, flush_interval=math.inf) as writer:
        for row in rows:
            writer.append(**{name: row[name] for name in [PERIOD_DIMENSION[0], *variables]})
