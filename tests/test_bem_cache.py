"""The BEM tables of the radiation memory kept on disk (ship.strip, ``cache_dir``), the in-process
ship memo, and where the command line keeps them (coupling.run.build.bem_cache_dir).

Reference: a cached table must be the computed one bit for bit (float64 stored as it is), so a
run cannot depend on whether the cache was warm: every comparison here is exact (rtol = atol =
0). The hull is the prism of tests/test_station_ship.py on 16 panels and 12 frequencies, so a
table costs well under a second.
"""
import logging

import numpy as np
import pytest

import ship.strip as strip_module
from coupling.run.build import bem_cache_dir
from ship import PrismaticHull, builtin_hull
from ship.strip import ship_memory, strip_theory_ship
from ship.strip_stations import strip_coefficients

PRISM = PrismaticHull.box(100.0, 20.0, 12.0, bilge_radius=2.0)
DRAFT, VCG = 5.0, 6.0
FREQUENCIES = np.linspace(0.1, 1.8, 12)


@pytest.fixture(autouse=True)
def forget_tables():
    """Each test starts with the in-process tables empty (only the disk can answer)."""
    strip_module._TABLES.clear()
    strip_module._SHIPS.clear()
    yield
    strip_module._TABLES.clear()
    strip_module._SHIPS.clear()


def memory(cache_dir):
    return ship_memory(PRISM, DRAFT, VCG, panels=16, frequencies=FREQUENCIES,
                       cache_dir=cache_dir)


def assert_same_memory(a, b):
    for name in ("infinite_added_mass", "times", "kernel", "added_mass", "damping"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_a_table_read_back_is_the_computed_one_bit_for_bit(tmp_path):
    computed = memory(None)
    strip_module._TABLES.clear()
    written = memory(tmp_path)
    files = list(tmp_path.glob("bem-table-*.npz"))
    assert len(files) == 1
    strip_module._TABLES.clear()
    calls = []
    original = strip_module.hull_hydrodynamics
    strip_module.hull_hydrodynamics = lambda *a, **k: calls.append(1) or original(*a, **k)
    try:
        read = memory(tmp_path)
    finally:
        strip_module.hull_hydrodynamics = original
    assert calls == []                               # answered by the file, no BEM solved
    assert_same_memory(computed, written)
    assert_same_memory(computed, read)


def test_another_draft_or_panel_count_is_another_table(tmp_path):
    memory(tmp_path)
    ship_memory(PRISM, DRAFT + 0.5, VCG, panels=16, frequencies=FREQUENCIES, cache_dir=tmp_path)
    ship_memory(PRISM, DRAFT, VCG, panels=20, frequencies=FREQUENCIES, cache_dir=tmp_path)
    assert len(list(tmp_path.glob("bem-table-*.npz"))) == 3


def test_a_damaged_table_is_computed_again_and_replaced(tmp_path, caplog):
    computed = memory(tmp_path)
    (path,) = tmp_path.glob("bem-table-*.npz")
    path.write_bytes(path.read_bytes()[:100])        # cut short, as by a full disk
    strip_module._TABLES.clear()
    with caplog.at_level(logging.WARNING, logger="ship.strip"):
        again = memory(tmp_path)
    assert "cannot be read" in caplog.text
    assert_same_memory(computed, again)
    strip_module._TABLES.clear()
    assert_same_memory(computed, memory(tmp_path))    # the replacement reads back


def test_an_unwritable_cache_only_warns(tmp_path, caplog):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with caplog.at_level(logging.WARNING, logger="ship.strip"):
        kept = memory(blocker / "cache")
    assert "not kept" in caplog.text
    assert_same_memory(memory(None), kept)


def test_the_same_ship_arguments_give_the_same_ship_object():
    """The in-process memo: a sweep's points build the ship once."""
    first = strip_theory_ship(PRISM, 1.0e7, VCG, 8.0, 9.0, 0.01, panels=16)
    assert strip_theory_ship(PRISM, 1.0e7, VCG, 8.0, 9.0, 0.01, panels=16) is first
    assert strip_theory_ship(PRISM, 1.0e7, VCG, 8.0, 9.5, 0.01, panels=16) is not first


def test_stations_sharing_a_polygon_share_one_solve():
    """Deduplication is exact: the built-in tanker's mirrored end stations and its parallel
    middle body are solved once each (14 solves for its 40 wetted stations) and the sums equal,
    bit for bit, those of one solve per station."""
    hull = builtin_hull("dekat-tanker")
    x = np.asarray(hull.stations)
    assert np.array_equal(x, -x[::-1])               # exactly antisymmetric stations
    sections = [np.asarray(s) for s in hull.sections]
    assert all(np.array_equal(a, b) for a, b in zip(sections, sections[::-1]))
    namespace = strip_coefficients.__globals__
    original = namespace["section_hydrodynamics"]
    calls = []

    def counting(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    namespace["section_hydrodynamics"] = counting
    try:
        shared = strip_coefficients(x, sections, 16.0, [0.6], 10.0, panels=16)
    finally:
        namespace["section_hydrodynamics"] = original
    assert len(calls) == 14
    added = np.zeros((len(x), 1, 3, 3))
    for k, section in enumerate(sections):
        if x[k] in shared.stations:
            added[k] = original(section, 16.0, np.array([0.6]), 10.0, panels=16).added_mass
    assert np.array_equal(shared.added_mass, np.trapezoid(added, x, axis=0))


def test_where_the_command_line_keeps_the_tables(tmp_path):
    assert bem_cache_dir({"SLOSHROLL_CACHE_DIR": str(tmp_path)}) == tmp_path
    assert bem_cache_dir({"SLOSHROLL_CACHE_DIR": ""}) is None
    assert bem_cache_dir({"XDG_CACHE_HOME": str(tmp_path)}) == tmp_path / "sloshroll"
    assert bem_cache_dir({}).parts[-2:] == (".cache", "sloshroll")
