"""Shared fixtures. Kernels compile once per session (numba's on-disk cache keeps them between
sessions); the tanks here are small so the suite stays fast."""
import os
import shutil
import tempfile

import pytest

from sloshing import periods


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
