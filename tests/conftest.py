"""Shared fixtures. Kernels compile once per session (numba's on-disk cache keeps them between
sessions); the tanks here are small so the suite stays fast."""
import os
import shutil
import tempfile

import numpy as np
import pytest

from sloshing import Glimm2D, periods


def pytest_configure(config):
    """BEM tables of the radiation memory kept for this session only (a temporary folder,
    inherited by sweep workers, removed at the end), never in the user's cache folder."""
    if "SLOSHROLL_CACHE_DIR" not in os.environ:
        folder = tempfile.mkdtemp(prefix="sloshroll-bem-")
        os.environ["SLOSHROLL_CACHE_DIR"] = folder
        config.add_cleanup(lambda: shutil.rmtree(folder, ignore_errors=True))


GRAVITY = 9.81
DEKAT_BREADTH = 31.76      # m, de Kat (1996) compartment width
DEKAT_FLOOR_Z = -4.80      # m, floor 5.20 m above keel with KG 10.0 m


@pytest.fixture
def dekat_breadth():
    return DEKAT_BREADTH


def on_each_thread_count(run):
    """``run(parallel)`` serially, then on one numba thread and on all of them (parallel=True);
    the three results, the thread count restored. Reference for the thread tests: the serial
    run, to the bit (``assert_bit_identical``)."""
    numba = pytest.importorskip("numba")
    threads = numba.get_num_threads()
    results = []
    try:
        for parallel, n_threads in ((False, threads), (True, 1), (True, threads)):
            numba.set_num_threads(n_threads)
            results.append(run(parallel))
    finally:
        numba.set_num_threads(threads)
    return results


def assert_bit_identical(results):
    """Every result (a tuple of arrays and numbers) equal to the first, item by item, exactly."""
    for result in results[1:]:
        assert len(result) == len(results[0])
        for item, reference in zip(result, results[0]):
            assert np.array_equal(item, reference)


def cambered_deck(**options):
    """A ``Glimm2D`` deck of 20 m x 10 m (40 x 20 cells), floor 3 m below G, with camber (0.15 m
    crown), sheer (1 % along x), a solid casing off centre and a solid corner cell (the rest
    tests of both schemes)."""
    nx, ny, length_x, length_y = 40, 20, 20.0, 10.0
    x, y = np.meshgrid(-0.5 * length_x + (np.arange(nx) + 0.5) * length_x / nx,
                       -0.5 * length_y + (np.arange(ny) + 0.5) * length_y / ny, indexing="ij")
    camber = 0.15 * (1.0 - (2.0 * y / length_y) ** 2) + 0.01 * x
    solid = (np.abs(x - 2.0) < 1.6) & (np.abs(y) < 1.1)
    solid[0, 0] = True
    return Glimm2D(nx, ny, length_x, length_y, floor_z=-3.0, floor_elevation=camber,
                   solid=solid, **{"g": GRAVITY, **options})


def swe_first_mode_period(breadth, depth):
    """Linear long-wave (shallow-water) first-mode period 2 b / sqrt(g h) at GRAVITY."""
    return periods.swe_first_mode_period(breadth, depth, GRAVITY)


# A case with the de Kat compartment filled 4 m, as TOML text (tests edit it to make bad cases).
DEKAT_4M_CASE = """
[ship]
builtin = "dekat-tanker"

[[tanks]]
breadth_m = 31.76
length_m = 82.5
height_m = 20.87
floor_above_keel_m = 5.2
fill_depth_m = 4.0
"""


@pytest.fixture(scope="session")
def decay_archive(tmp_path_factory):
    """A 6 s swe1d decay of dekat-4m through the CLI, snapshots every 0.5 s (13 of them); shared
    read-only by the plot and animation tests."""
    from coupling.app.cli import main
    path = tmp_path_factory.mktemp("decay") / "decay.h5"
    assert main(["decay", "dekat-4m", "--duration", "6", "-o", str(path)]) == 0
    return path
