"""What the command line and the library say about a run: one line each, numbers with units,
nothing claimed that the run did not do (the fluid models used, values that apply)."""
import logging
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from ship import PrismaticHull
from ship.memory import memory_frequencies
from ship.seed_hulls import roro_vehicle_deck
from ship.strip import _coefficient_table
from ship.strip_stations import hull_waterline_beam
from coupling.app.cli import _output_path, main, rao_row_line
from coupling.run.analysis import BUDGET_NOT_CLOSED_IN_WAVES
from coupling.case import case_hull, load_case, water_models
from coupling.run.build import loaded_draft
from coupling.results.archive import read_archive
from coupling.views.labels import archive_models
from coupling.views.plotting import _title as plot_title


def test_a_one_frequency_bem_table_says_frequency(caplog):
    hull = PrismaticHull.box(length=40.0, breadth=12.0, depth=5.0)
    with caplog.at_level(logging.INFO, logger="ship.strip"):
        _coefficient_table(hull, 2.0, np.array([1.2345]), 2.5, 1025.0, 9.81, 16)
    messages = [r.getMessage() for r in caplog.records if "solving the BEM" in r.getMessage()]
    assert messages == ["solving the BEM on 1 frequency at draft 2.000 m (once per draft)"]


# --- A: the fluid models a run is labelled with are the ones it used -------------------------

def test_fluid_is_refused_for_a_flooding_case_without_tanks(tmp_path, monkeypatch, capsys):
    """box-flooding's water is in its compartments, each with its own model from the case:
    --fluid (the tanks' model) would change nothing, so it is refused, not written into the
    summary and the archive."""
    monkeypatch.chdir(tmp_path)
    assert main(["run", "box-flooding", "--fluid", "swe2d", "--duration", "1"]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "Traceback" not in error
    assert "--fluid" in error and "compartments[].model" in error
    assert "wing quasi-static, store quasi-static" in error
    assert not list(tmp_path.iterdir())              # nothing run, nothing written


@pytest.mark.parametrize("command", ["decay", "run", "rao"])
def test_fluid_is_refused_for_a_ship_without_water(tmp_path, monkeypatch, capsys, command):
    monkeypatch.chdir(tmp_path)
    assert main([command, "dekat-intact", "--fluid", "swe1d"]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "no water on board" in error


@pytest.mark.parametrize("name, section, expected", [
    ("dekat-intact", "decay", "dekat-intact-no-water-decay.h5"),
    ("dekat-4m", "decay", "dekat-4m-swe1d-decay.h5"),
    ("box-flooding", "run", "box-flooding-quasi-static-run.h5"),
    ("roro-s1", "run", "roro-s1-swe2d+quasi-static-run.h5"),
])
def test_default_archive_names_carry_the_models_used(name, section, expected):
    args = SimpleNamespace(output=None)
    assert str(_output_path(args, load_case(name), section)) == expected


def test_water_models_name_every_body_by_its_model():
    assert water_models(load_case("dekat-intact")) == "no water on board"
    assert water_models(load_case("dekat-4m")) == "tank swe1d"
    assert water_models(load_case("roro-s1")) == "vehicle deck swe2d, lower hold quasi-static"


def test_a_flooding_run_is_labelled_with_its_spaces_models(tmp_path, capsys):
    output = tmp_path / "flood.h5"
    assert main(["run", "box-flooding", "--duration", "2", "-o", str(output)]) == 0
    summary = capsys.readouterr().out
    first = summary.splitlines()[0]
    assert first.startswith("box-flooding: calm water, water: wing quasi-static, store "
                            "quasi-static, 2 s simulated")
    assert "none waves" not in summary and "fluid model" not in summary
    data = read_archive(output)
    assert data["attributes"]["water_models"] == "wing quasi-static, store quasi-static"
    assert data["attributes"]["fluid_model"] == "none"       # no tanks
    assert "water: wing quasi-static, store quasi-static" in plot_title(data)


def test_an_older_archive_is_titled_from_its_stored_case():
    """An archive from before ``water_models`` was kept: the title reads the models from the
    case it stores, not from its ``fluid_model`` (the tanks' model even without tanks)."""
    attributes = {"case": load_case("roro-s1").to_toml(), "fluid_model": "quasi-static"}
    assert archive_models(attributes) == ("water: vehicle deck swe2d, lower hold "
                                          "quasi-static")


# --- D: values that do not apply are not printed ---------------------------------------------

def test_flooding_outcomes_name_the_spaces_and_leave_out_a_deck_there_is_not(tmp_path, capsys):
    """box-flooding has a wing and a store, both quasi-static (not decks): no water on deck to
    report (it was "nan m"), and the water is in the wing and the store, not "the hold"."""
    assert main(["run", "box-flooding", "--duration", "2", "-o", str(tmp_path / "f.h5")]) == 0
    summary = capsys.readouterr().out
    assert "nan" not in summary
    assert "water on deck" not in summary and "in the hold" not in summary
    assert "water in wing and store at the end" in summary


def test_a_calm_flooding_decay_books_the_flood_waters_fall(tmp_path, capsys):
    """Reference: energy conservation. Flood water enters from the calm sea at zero head
    (p / rho + g Z = 0 on the sea's side of the damage): the energy it holds at the end, below
    the sea surface, it released falling in, so the budget books it beside the start's, and
    what is left is the ship's own energy (>= 0). The checks that can fail: the fall is booked
    (> 0), nothing left is negative and no share is negative (the unbooked fall gave -165 %
    left before). The closure to rounding below is bookkeeping, not physics: the water's share
    is the residual of the recorded energies, so it only checks that the summary and the
    archive add up the same terms."""
    output = tmp_path / "d.h5"
    assert main(["decay", "box-flooding", "--duration", "10", "-o", str(output)]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if "energy budget" in x)
    assert "released by the flood water falling in" in line
    assert "(-" not in line                                     # no negative share
    attributes = read_archive(output)["attributes"]
    supplied = attributes["energy_initial_J"] + attributes["energy_inflow_J"]
    assert attributes["energy_inflow_J"] > 0.0 and attributes["energy_final_J"] >= 0.0
    taken = (attributes["energy_ship_damping_J"] + attributes["energy_water_J"]
             + attributes["energy_final_J"])
    assert taken == pytest.approx(supplied, abs=1e-9 * supplied)


def test_a_flooding_run_in_waves_says_why_it_has_no_budget(tmp_path, capsys):
    """deck-flooding's damage is fed by waves: the head the inflow brings is not booked, so
    the summary says the budget is not given rather than printing shares that do not close."""
    output = tmp_path / "w.h5"
    assert main(["run", "deck-flooding", "--duration", "2", "-o", str(output)]) == 0
    lines = [x for x in capsys.readouterr().out.splitlines() if "energy budget" in x]
    assert lines == [f"  energy budget: {BUDGET_NOT_CLOSED_IN_WAVES}"]
    attributes = read_archive(output)["attributes"]
    assert attributes["energy_budget"] == BUDGET_NOT_CLOSED_IN_WAVES
    assert "energy_water_J" not in attributes


def test_a_ship_without_water_has_no_water_share(tmp_path, capsys):
    assert main(["decay", "dekat-intact", "--duration", "3", "-o", str(tmp_path / "i.h5")]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if "energy budget" in x)
    assert "by the water" not in line and "no water on board" in line


def test_rao_rows_give_no_volume_correction_for_water_without_one():
    row = {"period": 10.0, "roll_rao_deg_per_m": 1.0, "roll_rao_per_slope": 0.5,
           "heave_rao": 0.9, "steepness": 0.01, "volume_correction": 0.0, "status": "done"}
    assert rao_row_line(row, glimm=False).split()[-2:] == ["n/a", "done"]
    assert rao_row_line(row, glimm=True).split()[-2:] == ["0.00", "done"]


def test_the_slosh_summary_gives_the_volume_correction_line(capsys):
    """docs/archives.md: every summary gives the Glimm water's volume correction as a fraction
    held to its 5 % limit, the slosh command's included."""
    assert main(["slosh", "--periods", "6", "--cells", "32"]) == 0
    out = capsys.readouterr().out
    assert any(line.startswith("volume correction: ") and line.endswith(
        "% of the water volume handed back (limit 5 %)") for line in out.splitlines())


# --- C: the docs say what the code does --------------------------------------------------------

DOCS = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("name", ["roro-s1", "roro-s2", "roro-s3"])
def test_the_ro_ro_vehicle_deck_is_the_one_the_docs_give(name):
    """The vehicle deck of the Ro-Ro cases is ship.seed_hulls.roro_vehicle_deck at their flare
    (the cases give it to the mm: atol 5e-4 m), and docs/ship-model.md quotes that height."""
    case = load_case(name)
    deck = roro_vehicle_deck(case_hull(case))
    floor = next(c.floor_above_keel_m for c in case.compartments if c.name == "vehicle deck")
    assert floor == pytest.approx(deck, abs=5e-4)
    assert f"{deck:.3f} m above the\n  keel with the Ro-Ro cases' flare {case.ship.hull_flare:g}" \
        in (DOCS / "docs" / "ship-model.md").read_text()


def test_the_readme_gives_the_memory_tables_count_for_dekat_4m():
    """The README's first command (sloshroll decay dekat-4m) logs the count of its memory
    table: ship.memory.memory_frequencies at the loaded draft, 76 (77 at the design draft)."""
    case = load_case("dekat-4m")
    hull = case_hull(case)
    draft = loaded_draft(case, hull)
    count = memory_frequencies(hull_waterline_beam(hull, draft), draft).size
    assert count == 76
    # (whatever the line wrapping)
    readme = " ".join((DOCS / "README.md").read_text().split())
    assert f"{count} frequencies at the 4 m fill's {draft:.2f} m draft" in readme
