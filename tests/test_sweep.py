"""Period sweeps: the linear 1-DOF RAO against the frequency domain, resume after a kill, the
process pool and a dask cluster giving the same archive, refinement around the peak. Index
layouts (survival sweeps over (Hs, seed)): one or two workers, resume after Ctrl-C, the period
layout's archive unchanged."""
import logging
import math
import os
import tempfile
import time
from functools import partial
from pathlib import Path

import h5py
import numpy as np
import pytest

from coupling.results.archive import PERIOD_DIMENSION, Variable, read_archive
from coupling.run.rao import LINEAR_ROLL_VARIABLES, linear_roll_point
from coupling.run.sweep import (PERIOD_LAYOUT, SURVIVAL_LAYOUT, SURVIVAL_POINT_VARIABLES,
                                SweepError, run_sweep)

INERTIA, STIFFNESS, ZETA, MOMENT = 1e6, 2e6, 0.05, 2e3
DAMPING = 2 * ZETA * math.sqrt(STIFFNESS * INERTIA)
POINT = partial(linear_roll_point, inertia=INERTIA, damping=DAMPING, stiffness=STIFFNESS,
                moment=MOMENT)
PERIODS = [3.0, 3.8, 4.4, 5.0, 6.0]
CASE = "name = 'linear-roll'\n"


def assert_same_archive_data(path_a, path_b):
    """Every dataset bit for bit (text variables by value: their bytes are pointers)."""
    with h5py.File(path_a) as a, h5py.File(path_b) as b:
        assert set(a) == set(b)
        for name in a:
            if h5py.check_string_dtype(a[name].dtype) is not None:
                assert list(a[name].asstr()[...]) == list(b[name].asstr()[...]), name
            else:
                assert a[name][...].tobytes() == b[name][...].tobytes(), name


def sweep(output, point=POINT, periods=PERIODS, **options):
    return run_sweep(point, periods, output, variables=LINEAR_ROLL_VARIABLES, case=CASE,
                     fluid_model="none", **options)


def test_linear_roll_rao_from_the_sweep_equals_the_frequency_domain(tmp_path):
    # Reference: phi_a = (M / C) / sqrt((1 - r^2)^2 + (2 zeta r)^2), lag atan2(2 zeta r, 1 - r^2)
    # (r = omega / omega_n). The 1 %; RK4 at omega dt = 0.03 and a steady fit do far better.
    rows = sweep(tmp_path / "linear.h5", workers=1)
    omega_n = math.sqrt(STIFFNESS / INERTIA)
    for row in rows:
        r = 2 * math.pi / row["period"] / omega_n
        expected = (MOMENT / STIFFNESS) / math.hypot(1 - r * r, 2 * ZETA * r)
        assert row["status"] == "done"
        assert row["roll_amplitude"] == pytest.approx(expected, rel=0.01)
        assert row["roll_phase"] == pytest.approx(-math.atan2(2 * ZETA * r, 1 - r * r), abs=0.01)
    data = read_archive(tmp_path / "linear.h5")
    assert data["complete"] and list(data["variables"]["period"]["values"]) == PERIODS


class Interrupted(Exception):
    pass


def _failing_at(period, stop_at, calls):
    calls.append(period)
    if period == stop_at:
        raise Interrupted
    return POINT(period)


def test_interrupted_sweep_resumes_and_equals_an_uninterrupted_one(tmp_path):
    output = tmp_path / "resumed.h5"
    calls = []
    with pytest.raises(Interrupted):
        sweep(output, point=lambda p: _failing_at(p, 5.0, calls), workers=1)
    partial_rows = read_archive(tmp_path / "resumed.h5.partial")
    assert not partial_rows["complete"]
    assert list(partial_rows["variables"]["period"]["values"]) == [3.0, 3.8, 4.4]
    calls.clear()
    sweep(output, point=lambda p: _failing_at(p, None, calls), workers=1)
    assert calls == [5.0, 6.0]                       # only the missing periods ran
    sweep(tmp_path / "whole.h5", workers=1)
    assert_same_archive_data(output, tmp_path / "whole.h5")


def test_process_pool_and_dask_cluster_give_the_same_archive(tmp_path):
    distributed = pytest.importorskip("distributed")
    sweep(tmp_path / "pool.h5", workers=2)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        sweep(tmp_path / "dask.h5", scheduler=client)
    assert_same_archive_data(tmp_path / "pool.h5", tmp_path / "dask.h5")


def test_refinement_resolves_the_peak(tmp_path):
    # A lightly damped peak (zeta 0.05 at T_n = 4.44 s) between grid points 4.0 and 5.0 s:
    # bisection around the largest amplitude must bring a point within 0.1 s of T_n, where the
    # amplitude is within 3 % of the true peak 1 / (2 zeta) x static.
    rows = sweep(tmp_path / "refined.h5", periods=[3.0, 4.0, 5.0, 6.0], workers=1,
                 refine_variable="roll_amplitude", refine_spacing=0.05)
    natural = 2 * math.pi / math.sqrt(STIFFNESS / INERTIA)
    best = max(rows, key=lambda r: r["roll_amplitude"])
    assert abs(best["period"] - natural) < 0.1
    assert best["roll_amplitude"] == pytest.approx(MOMENT / STIFFNESS / (2 * ZETA), rel=0.03)
    assert len(rows) > 4


def test_rao_rows_are_bit_identical_whatever_the_worker_count(tmp_path):
    """The coupled RAO point run in this process (1 worker) and in a spawned worker (2): the
    same bits (a multithreaded BLAS in the parent used to change the BEM solve's rounding:
    1.8e-14 deg/m in the roll RAO)."""
    from coupling.case import load_case
    from coupling.run.rao import SWEEP_VARIABLES, rao_point_function
    case = load_case("dekat-1m")
    point = rao_point_function(case, case.waves.height_m, min_periods=10, max_periods=10)
    outputs = []
    for workers in (1, 2):
        output = tmp_path / f"w{workers}.h5"
        run_sweep(point, [9.0], output, variables=SWEEP_VARIABLES, case=case.to_toml(),
                  fluid_model=case.fluid.model, workers=workers)
        outputs.append(output)
    assert_same_archive_data(*outputs)


# -- index layouts: a survival sweep over (significant wave height, seed), no physics needed

SURVIVAL_VARIABLES = {
    **SURVIVAL_POINT_VARIABLES,
    "max_roll": Variable("rad", "largest roll angle of the realisation"),
    "capsized": Variable("1", "1 if the roll passed 0.3 rad, else 0", kind="int"),
    "status": Variable("", "done, or failed: reason", kind="str"),
}
# Given out of order (and once twice): the archive is in (Hs, seed) order all the same.
SURVIVAL_POINTS = [(4.0, 2), (2.5, 1), (4.0, 0), (2.5, 0), (2.5, 2), (4.0, 1), (2.5, 1)]
SURVIVAL_ORDER = [(2.5, 0), (2.5, 1), (2.5, 2), (4.0, 0), (4.0, 1), (4.0, 2)]


def survival_point(point, calls, interrupt_at=None):
    """A cheap stand-in for an irregular-sea run; leaves one file in ``calls`` per call."""
    height, seed = point
    os.close(tempfile.mkstemp(prefix=f"{height:g}_{seed}_", dir=calls)[0])
    if point == interrupt_at:
        raise KeyboardInterrupt
    roll = 0.07 * height * (1.0 + math.sin(1.7 * seed + height))
    return {"max_roll": roll, "capsized": int(roll > 0.3), "status": "done"}


def calls_made(calls):
    """The points run since ``calls`` was created, sorted."""
    points = []
    for name in os.listdir(calls):
        height, seed, _ = name.split("_", 2)
        points.append((float(height), int(seed)))
    return sorted(points)


def survival_sweep(output, calls, points=SURVIVAL_POINTS, interrupt_at=None, **options):
    Path(calls).mkdir(exist_ok=True)
    return run_sweep(partial(survival_point, calls=str(calls), interrupt_at=interrupt_at),
                     points, output, variables=SURVIVAL_VARIABLES, case=CASE,
                     fluid_model="none", layout=SURVIVAL_LAYOUT, **options)


def test_survival_sweep_gives_the_same_archive_with_one_or_two_workers(tmp_path):
    for workers in (1, 2):
        rows = survival_sweep(tmp_path / f"w{workers}.h5", tmp_path / f"calls{workers}",
                              workers=workers)
        assert calls_made(tmp_path / f"calls{workers}") == SURVIVAL_ORDER   # each point once
        assert [(r["significant_height_m"], r["seed"]) for r in rows] == SURVIVAL_ORDER
        assert [r["realisation"] for r in rows] == list(range(6))
    assert_same_archive_data(tmp_path / "w1.h5", tmp_path / "w2.h5")
    data = read_archive(tmp_path / "w1.h5")
    variables = data["variables"]
    assert data["complete"] and data["dimensions"] == {"realisation": 6}
    assert list(variables["realisation"]["values"]) == list(range(6))
    assert variables["realisation"]["long_name"] == SURVIVAL_LAYOUT.dimension[2]
    assert list(variables["significant_height_m"]["values"]) == [h for h, _ in SURVIVAL_ORDER]
    assert variables["seed"]["values"].dtype.kind == "i"
    assert list(variables["seed"]["values"]) == [s for _, s in SURVIVAL_ORDER]
    assert list(variables["max_roll"]["values"]) == \
        [survival_point(p, tmp_path / "calls1")["max_roll"] for p in SURVIVAL_ORDER]


def test_interrupted_survival_sweep_resumes_without_recomputing(tmp_path):
    output = tmp_path / "resumed.h5"
    with pytest.raises(KeyboardInterrupt):                    # Ctrl-C during the 4th point
        survival_sweep(output, tmp_path / "first", interrupt_at=(4.0, 0), workers=1)
    assert calls_made(tmp_path / "first") == SURVIVAL_ORDER[:4]
    partial_data = read_archive(tmp_path / "resumed.h5.partial")
    assert not partial_data["complete"] and partial_data["attributes"]["status"] == "interrupted"
    assert list(partial_data["variables"]["seed"]["values"]) == [0, 1, 2]
    assert not output.exists()
    survival_sweep(output, tmp_path / "second", workers=2)
    assert calls_made(tmp_path / "second") == SURVIVAL_ORDER[3:]   # only the missing points
    survival_sweep(tmp_path / "whole.h5", tmp_path / "whole", workers=1)
    assert_same_archive_data(output, tmp_path / "whole.h5")
    # A finished archive: nothing runs again; and further seeds run alone, renumbered in order.
    survival_sweep(output, tmp_path / "third", workers=1)
    assert calls_made(tmp_path / "third") == []
    assert_same_archive_data(output, tmp_path / "whole.h5")
    more = [(2.5, 3), (4.0, 3)]
    rows = survival_sweep(output, tmp_path / "fourth", points=more, workers=1)
    assert calls_made(tmp_path / "fourth") == more
    assert [(r["significant_height_m"], r["seed"]) for r in rows] == sorted(SURVIVAL_ORDER + more)
    survival_sweep(tmp_path / "all.h5", tmp_path / "all", points=SURVIVAL_POINTS + more,
                   workers=1)
    assert_same_archive_data(output, tmp_path / "all.h5")


def _timed_point(point, calls, seconds):
    """``survival_point`` taking at least ``seconds`` s (its run time is then above it)."""
    start = time.perf_counter()
    row = survival_point(point, calls)
    while time.perf_counter() - start < seconds:
        time.sleep(seconds / 4)
    return row


def assert_consistent_timing(attributes, rows, workers, points_run):
    """The sweep's timing attributes (docs/archives.md) as their definitions give them from
    the recorded times. rtol 1e-12: the sums are the same float64 numbers added in another
    order (completion order there, archive order here), a few ulp apart at most."""
    times = np.asarray(attributes["point_times_s"], dtype=float)
    assert times.shape == (rows,)
    assert attributes["workers"] == workers and attributes["points_run"] == points_run
    assert np.count_nonzero(np.isfinite(times)) == points_run
    assert np.all(times[np.isfinite(times)] > 0.0)
    wall, total = attributes["wall_time_s"], attributes["point_time_sum_s"]
    assert total == pytest.approx(np.nansum(times), rel=1e-12)
    assert attributes["speed_up"] == pytest.approx(total / wall, rel=1e-12)
    efficiency = attributes["parallel_efficiency"]
    assert efficiency == pytest.approx(np.nansum(times) / (workers * wall), rel=1e-12)
    # the workers' busy time cannot exceed what they had: 5 % for the clocks of two processes
    assert 0.0 < efficiency <= 1.05
    assert 0.0 < attributes["point_cpu_time_sum_s"] <= 1.05 * total


@pytest.mark.parametrize("workers", [1, 2])
def test_a_finished_sweep_keeps_its_wall_time_point_times_and_efficiency(workers, tmp_path):
    """The finished archive's root attributes: the workers, the wall time, every row's point
    run time (each point sleeps 0.05 s, so its time is known to be at least that), their sum,
    the speed-up and the parallel efficiency, consistent with one another; after a resume the
    rows kept from the interrupted run have no time (nan) and are not counted."""
    output = tmp_path / f"timed{workers}.h5"
    calls = tmp_path / "calls"
    calls.mkdir()
    run_sweep(partial(_timed_point, calls=str(calls), seconds=0.05), SURVIVAL_POINTS, output,
              variables=SURVIVAL_VARIABLES, case=CASE, fluid_model="none",
              layout=SURVIVAL_LAYOUT, workers=workers)
    attributes = read_archive(output)["attributes"]
    assert_consistent_timing(attributes, 6, workers, 6)
    assert np.all(np.asarray(attributes["point_times_s"]) >= 0.05)
    # a resumed sweep: 3 rows kept (no time), 3 run
    resumed = tmp_path / "resumed.h5"
    with pytest.raises(KeyboardInterrupt):
        survival_sweep(resumed, tmp_path / "first", interrupt_at=(4.0, 0), workers=1)
    survival_sweep(resumed, tmp_path / "second", workers=workers)
    attributes = read_archive(resumed)["attributes"]
    assert_consistent_timing(attributes, 6, workers, 3)
    assert np.isnan(attributes["point_times_s"][:3]).all()


def test_index_layout_refuses_refinement_and_unarchived_fields(tmp_path):
    with pytest.raises(SweepError, match="refinement is for period sweeps"):
        survival_sweep(tmp_path / "r.h5", tmp_path / "calls", refine_variable="max_roll")
    variables = {k: v for k, v in SURVIVAL_VARIABLES.items() if k != "seed"}
    with pytest.raises(SweepError, match="seed"):
        run_sweep(partial(survival_point, calls=str(tmp_path / "calls")), SURVIVAL_POINTS,
                  tmp_path / "f.h5", variables=variables, case=CASE, fluid_model="none",
                  layout=SURVIVAL_LAYOUT)
    with pytest.raises(SweepError, match="seed must be an integer"):
        survival_sweep(tmp_path / "s.h5", tmp_path / "calls", points=[(2.5, 0.5)])
    assert calls_made(tmp_path / "calls") == []
    assert not list(tmp_path.glob("*.h5*"))


def cheap_period_point(period):
    return {"roll_amplitude": 1.0 / period, "roll_phase": -0.1 * period, "status": "done"}


def test_period_layout_is_the_default_and_its_archive_layout_is_unchanged(tmp_path):
    rows = sweep(tmp_path / "default.h5", point=cheap_period_point, periods=[5.0, 3.0, 4.0],
                 workers=1)
    sweep(tmp_path / "explicit.h5", point=cheap_period_point, periods=[3.0, 4.0, 5.0],
          workers=1, layout=PERIOD_LAYOUT)
    assert_same_archive_data(tmp_path / "default.h5", tmp_path / "explicit.h5")
    assert [r["period"] for r in rows] == [3.0, 4.0, 5.0] and "realisation" not in rows[0]
    data = read_archive(tmp_path / "default.h5")
    assert set(data["variables"]) == {"period", *LINEAR_ROLL_VARIABLES}
    assert data["dimensions"] == {"period": 3}
    period = data["variables"]["period"]
    assert (period["units"], period["long_name"]) == PERIOD_DIMENSION[1:]
    assert period["values"].dtype == "float64" and list(period["values"]) == [3.0, 4.0, 5.0]
    assert list(data["variables"]["roll_amplitude"]["values"]) == [1 / 3.0, 1 / 4.0, 1 / 5.0]


def warning_point(point):
    """A survival point that logs a warning as the water solver does, then succeeds."""
    height, seed = point
    logging.getLogger("sloshing.glimm1d").warning("the water did something at Hs %g", height)
    return {"value": float(height * seed), "status": "done"}


@pytest.mark.parametrize("workers", [1, 2])
def test_a_point_s_warnings_reach_the_sweep_s_log_naming_the_point(workers, tmp_path, caplog):
    """A warning logged inside a sweep's point (in a worker process or not) is logged once by
    the sweep's own process, naming the realisation (Hs and seed), where a command line's
    handler and its progress output see it."""
    caplog.set_level(logging.WARNING)
    run_sweep(warning_point, [(1.5, 0), (3.0, 1)], tmp_path / "w.h5",
              variables={**SURVIVAL_POINT_VARIABLES, "value": Variable("1", "a value"),
                         "status": Variable("", "status", kind="str")},
              case="c", fluid_model="none", layout=SURVIVAL_LAYOUT, workers=workers)
    messages = sorted(r.getMessage() for r in caplog.records
                      if "the water did something" in r.getMessage())
    assert messages == ["Hs 1.5 m, seed 0: the water did something at Hs 1.5",
                        "Hs 3 m, seed 1: the water did something at Hs 3"]


def test_a_sweep_of_another_case_names_only_the_fields_that_differ():
    """nan (a value a case leaves out, as sea_level_above_keel_m) is the same in both cases,
    not a difference to report (it was listed as "nan there, nan here")."""
    from coupling.run.sweep import _case_difference
    there = "[flooding]\nsea_level_above_keel_m = nan\n[run]\nduration_s = 60.0\n"
    here = "[flooding]\nsea_level_above_keel_m = nan\n[run]\nduration_s = 90.0\n"
    assert _case_difference(there, here) == " (run.duration_s = 60.0 there, 90.0 here)"
    assert _case_difference(there, there) == ""
