"""Period sweeps: the linear 1-DOF RAO against the frequency domain, resume after a kill, the
process pool and a dask cluster giving the same archive, refinement around the peak."""
import math
from functools import partial

import h5py
import pytest

from coupling.results.archive import read_archive
from coupling.app.rao import LINEAR_ROLL_VARIABLES, linear_roll_point
from coupling.app.sweep import run_sweep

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
    from coupling.app.cases import load_case
    from coupling.app.rao import SWEEP_VARIABLES, rao_point_function
    case = load_case("dekat-1m")
    point = rao_point_function(case, case.waves.height_m, min_periods=10, max_periods=10)
    outputs = []
    for workers in (1, 2):
        output = tmp_path / f"w{workers}.h5"
        run_sweep(point, [9.0], output, variables=SWEEP_VARIABLES, case=case.to_toml(),
                  fluid_model=case.fluid.model, workers=workers)
        outputs.append(output)
    assert_same_archive_data(*outputs)
