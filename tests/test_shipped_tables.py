"""The BEM tables shipped with the package (``ship/data/bem``, written by
scripts/make_bem_tables.py): every built-in case finds its tables there, so a first run solves
no BEM; they are read before any cache folder; and they are what a fresh solve gives.

Reference for the comparison with a fresh solve: the same code on the same inputs (the table's
name is the digest of both), solved with one BLAS thread (``ship.strip_stations``). On the
machine that wrote the tables the numbers are the same bits; another machine's LAPACK may round
the dense panel solves differently, so the comparison allows rtol 1e-8 (the panel systems are
well conditioned away from the irregular frequencies, which the frequency grid avoids: rounding
stays some decades below that) and an absolute floor of 1e-10 of the table's largest entry, for
entries that are rounding-level small.
"""
import math

import numpy as np
import pytest

import ship.strip as strip_module
from coupling.case import builtin_cases, case_hull, load_case, own_mass_and_kg
from coupling.run import build
from ship.constants import GRAVITY, RHO_SEA
from ship.strip import SHIPPED_TABLES, ship_tables, table_name
from ship.strip_stations import hull_hydrodynamics


@pytest.fixture
def no_solving(monkeypatch):
    """The BEM cannot be solved (a table that is not found fails the test) and nothing is
    remembered in this process or read from a cache folder."""
    def refuse(*args, **kwargs):
        raise AssertionError("a BEM table was solved")
    monkeypatch.setattr(strip_module, "hull_hydrodynamics", refuse)
    monkeypatch.setattr(strip_module, "_TABLES", {})
    monkeypatch.setattr(strip_module, "_SHIPS", {})
    monkeypatch.setenv(build.CACHE_VARIABLE, "")


@pytest.mark.parametrize("name", builtin_cases())
def test_every_built_in_case_finds_its_tables_shipped(name):
    """Fails when a built-in case changes its ship, its loading (the draft) or its waves, or the
    BEM changes, without scripts/make_bem_tables.py run again."""
    case = load_case(name)
    names = build.bem_table_names(case)
    if not case.ship_fixed:
        assert names                    # the intact ship's table at least
    missing = [table for table in names if not (SHIPPED_TABLES / table).is_file()]
    assert missing == [], (f"{name}: tables not shipped, run scripts/make_bem_tables.py: "
                           f"{missing}")


def test_the_tables_a_ship_is_built_on_are_the_ones_named(tmp_path, monkeypatch):
    """``bem_table_names`` names what ``prepare`` and the run's excitation actually ask for (the
    de Kat tanker with 4 m of water: the intact and the memory table, and the wave's)."""
    monkeypatch.setattr(strip_module, "_TABLES", {})
    monkeypatch.setattr(strip_module, "_SHIPS", {})
    monkeypatch.setenv(build.CACHE_VARIABLE, str(tmp_path))
    asked = []

    def recording(*args):
        asked.append(table_name(*args))
        return asked[-1]
    monkeypatch.setattr(strip_module, "table_name", recording)
    case = load_case("dekat-4m")
    prepared = build.prepare(case)
    prepared.strip.excitation(build.excitation_periods(build.sea_of(case)))
    assert len(set(asked)) == 3
    monkeypatch.undo()
    assert sorted(set(asked)) == sorted(build.bem_table_names(case))


def test_a_shipped_table_is_read_first(no_solving):
    """A shipped table answers with no solve and no cache folder (the first run of a fresh
    installation); it is the table read from its file, bit for bit."""
    case = load_case("dekat-4m")
    hull = case_hull(case)
    mass, vcg = own_mass_and_kg(case)
    draft, frequencies = ship_tables(hull, mass, vcg, case.ship.roll_period_s,
                                     case.ship.coefficient_period_s,
                                     build.carried_mass(case, hull), case.ship.radiation)[-1]
    assert frequencies.size > 50                     # the radiation memory's table
    table = strip_module._coefficient_table(hull, draft, frequencies, vcg, RHO_SEA, GRAVITY,
                                            case.ship.panels, cache_dir=None)
    name = table_name(hull, draft, frequencies, vcg, RHO_SEA, GRAVITY, case.ship.panels)
    with np.load(SHIPPED_TABLES / name) as stored:
        for value, key in zip(table, ("added_mass", "damping", "excitation")):
            assert np.array_equal(value, stored[key]), key


def test_another_draft_is_not_read_from_the_shipped_tables(no_solving):
    """A draft 1 mm off names another table: it is solved (refused here), never read from a
    shipped one."""
    case = load_case("dekat-4m")
    hull = case_hull(case)
    mass, vcg = own_mass_and_kg(case)
    (draft, omega), = ship_tables(hull, mass, vcg, case.ship.roll_period_s,
                                  case.ship.coefficient_period_s, 0.0, "single-period")
    strip_module._coefficient_table(hull, draft, omega, vcg, RHO_SEA, GRAVITY, case.ship.panels)
    with pytest.raises(AssertionError, match="solved"):
        strip_module._coefficient_table(hull, draft + 1e-3, omega, vcg, RHO_SEA, GRAVITY,
                                        case.ship.panels)


def shipped_and_fresh(case_name, which):
    case = load_case(case_name)
    hull = case_hull(case)
    mass, vcg = own_mass_and_kg(case)
    draft, frequencies = ship_tables(hull, mass, vcg, case.ship.roll_period_s,
                                     case.ship.coefficient_period_s,
                                     build.carried_mass(case, hull), case.ship.radiation)[which]
    name = table_name(hull, draft, frequencies, vcg, RHO_SEA, GRAVITY, case.ship.panels)
    with np.load(SHIPPED_TABLES / name) as stored:
        shipped = [stored[key] for key in ("added_mass", "damping", "excitation")]
    added, damping, excitation = hull_hydrodynamics(hull, draft, frequencies, vcg, RHO_SEA,
                                                    GRAVITY, panels=case.ship.panels)
    pairs = [strip_module._cleaned(a, b) for a, b in zip(added, damping)]
    fresh = [np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs]), excitation]
    return shipped, fresh


def assert_same_table(shipped, fresh):
    for kept, solved, key in zip(shipped, fresh, ("added mass", "damping", "excitation")):
        np.testing.assert_allclose(kept, solved, rtol=1e-8, atol=1e-10 * np.abs(kept).max(),
                                   err_msg=key)


def test_the_intact_tankers_shipped_table_is_a_fresh_solve():
    """One frequency (the roll period's) on the de Kat tanker's stations: half a second."""
    shipped, fresh = shipped_and_fresh("dekat-4m", 0)
    assert shipped[0].shape == (1, 3, 3) and math.isfinite(shipped[0][0, 2, 2])
    assert_same_table(shipped, fresh)


@pytest.mark.slow
def test_the_loaded_tankers_memory_table_is_a_fresh_solve():
    """The 76-frequency radiation-memory table of dekat-4m (tens of seconds)."""
    shipped, fresh = shipped_and_fresh("dekat-4m", -1)
    assert shipped[0].shape[0] > 50
    assert_same_table(shipped, fresh)
