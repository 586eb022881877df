"""The shallow-water scheme per water body in cases (``[fluid].scheme`` for tanks,
``[[compartments]].scheme`` for flooded compartments and decks) and the trust check that holds
each scheme to its own rule (coupling/dynamics/trust.py).

References: the case layout's documented defaults (coupling/case/, docs/model-ladder.md,
docs/flooding.md: tanks "glimm", compartments "conservative"); the scheme names of
``sloshing.glimm1d.SCHEMES``; the trust rules as documented (docs/archives.md): a Glimm body's
net correction above ``VOLUME_CORRECTION_LIMIT`` (5 %) of the Glimm water, a conservative body's
correction beyond the dry-depth clipping, |handed back + clipped|, above
``CONSERVATIVE_VOLUME_LIMIT`` (1e-10) of its largest volume. The built-in cases' summaries are
checked against labels built here from the parsed case alone ("tank 0: swe1d, glimm",
"compartment vehicle deck: swe2d, conservative", a model without a scheme bare), not from the
trust code under test.

Cost: the built-in runs are shortened (1-25 s simulated) and use single-period radiation (the
radiation model does not enter what is checked; the memory table would cost a BEM solve per
draft and KG); most of the time is the Ro-Ro hull set-up at its two flooded drafts.
"""
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import DEKAT_4M_CASE
from coupling.case import builtin_cases, load_case, parse_case, with_overrides
from coupling.app.cli import main
from coupling.run.scenario import run_scenario
from coupling.dynamics.trust import (CONSERVATIVE_VOLUME_LIMIT, VOLUME_CORRECTION_LIMIT, Trust,
                                     WaterBody)
from coupling.results.archive import read_archive
from sloshing import Glimm1D, Glimm2D
from sloshing.glimm1d import SCHEMES

SHALLOW = ("swe1d", "swe2d")
DECK_FLOODING = load_case("deck-flooding").to_toml()
ALLOWED = "must be one of glimm, conservative"


def expected_labels(case):
    """Every water body of the case as the summary must name it, from the case alone: tanks in
    order ("tank 0", ...), then compartments by name; swe1d and swe2d with their scheme."""
    labels = []
    for index, _ in enumerate(case.tanks):
        model = case.fluid.model
        labels.append(f"tank {index}: {model}"
                      + (f", {case.fluid.scheme}" if model in SHALLOW else ""))
    for c in case.compartments:
        labels.append(f"compartment {c.name}: {c.model}"
                      + (f", {c.scheme}" if c.model in SHALLOW else ""))
    return labels


def one_error_line(capsys):
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sloshroll: error:"), captured.err
    assert "Traceback" not in captured.err
    return lines[0]


# ---- parsing and defaults --------------------------------------------------------------------
def test_scheme_defaults_as_documented():
    assert SCHEMES == ("glimm", "conservative")
    assert parse_case(DEKAT_4M_CASE).fluid.scheme == "glimm"
    for name in ("dekat-1m", "dekat-4m"):
        assert load_case(name).fluid.scheme == "glimm"
    deck = load_case("deck-flooding").compartments[0]
    assert deck.model == "swe1d" and deck.scheme == "conservative"
    for name in ("roro-s1", "roro-s2", "roro-s3"):
        decks = [c for c in load_case(name).compartments if c.model == "swe2d"]
        assert [c.scheme for c in decks] == ["conservative"]


def test_scheme_is_read_and_round_trips():
    case = parse_case(DEKAT_4M_CASE + '[fluid]\nscheme = "conservative"\n')
    assert case.fluid.scheme == "conservative"
    assert parse_case(case.to_toml()) == case
    text = DECK_FLOODING.replace('scheme = "conservative"', 'scheme = "glimm"')
    assert text.count('scheme = "glimm"') == 2          # the tanks' [fluid] and the deck
    case = parse_case(text)
    assert case.compartments[0].scheme == "glimm"
    assert parse_case(case.to_toml()).to_toml() == case.to_toml()


@pytest.mark.parametrize("edit, command, field", [
    (lambda: DEKAT_4M_CASE + '[fluid]\nscheme = "godunov"\n', "decay",
     f"fluid.scheme = 'godunov': {ALLOWED}"),
    (lambda: DEKAT_4M_CASE + '[fluid]\nscheme = "Glimm"\n', "decay",
     f"fluid.scheme = 'Glimm': {ALLOWED}"),
    (lambda: DEKAT_4M_CASE + '[fluid]\nscheme = 2\n', "decay",
     "fluid.scheme = 2: must be a string"),
    (lambda: DECK_FLOODING.replace('scheme = "conservative"', 'scheme = "godunov"'), "run",
     f"compartments[0].scheme = 'godunov': {ALLOWED}"),
    # an unknown key is still refused, next to the new one
    (lambda: DEKAT_4M_CASE + '[fluid]\nschemes = "glimm"\n', "decay",
     "fluid.schemes: unknown key"),
    (lambda: DECK_FLOODING.replace('scheme = "conservative"', 'solver = "conservative"'), "run",
     "compartments[0].solver: unknown key"),
])
def test_bad_scheme_is_one_line_and_exit_code_2(edit, command, field, tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(edit())
    assert main([command, str(path), "-o", str(tmp_path / "out.h5")]) == 2
    assert field in one_error_line(capsys)
    assert list(tmp_path.glob("out.h5*")) == []


def test_bad_scheme_from_the_console_entry_point(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(DEKAT_4M_CASE + '[fluid]\nscheme = "godunov"\n')
    result = subprocess.run([sys.executable, "-m", "coupling.app.cli", "decay", str(path),
                             "-o", str(tmp_path / "out.h5")],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert "fluid.scheme = 'godunov'" in result.stderr and "glimm, conservative" in result.stderr


# ---- the trust rules -------------------------------------------------------------------------
VOLUME = 1000.0              # m3


def conservative(handed_back, clipped, volume=VOLUME, name="compartment deck"):
    return WaterBody(name, "swe2d", "conservative", handed_back, clipped, volume)


def glimm(handed_back, volume=VOLUME, name="tank 0"):
    return WaterBody(name, "swe1d", "glimm", handed_back, 0.0, volume)


@pytest.mark.parametrize("handed_back, clipped", [
    (0.0, 0.0),
    (-0.37, 0.37),                                   # the correction undoing the clipping
    (2.5e-3, -2.5e-3 + 0.5 * CONSERVATIVE_VOLUME_LIMIT * VOLUME),   # half the limit beyond
])
def test_a_conservative_body_within_its_clipping_stays_done(handed_back, clipped):
    trust = Trust.of([conservative(handed_back, clipped)])
    assert trust.reasons() == [] and trust.status("done") == "done"
    assert trust.volume_correction == 0.0            # no Glimm water
    assert trust.volume_beyond_clipping <= CONSERVATIVE_VOLUME_LIMIT


@pytest.mark.parametrize("handed_back, clipped, volume", [
    (2.0 * CONSERVATIVE_VOLUME_LIMIT * VOLUME, 0.0, VOLUME),      # twice the limit
    (-0.37, 0.37 + 1e-6, VOLUME),                    # the clipping undone, and 1e-9 more
    (0.01, 0.0, VOLUME),                             # 1e-5: far within Glimm's 5 %
    (1e-3, 0.0, 0.0),                                # corrected water it never held
    (math.nan, 0.0, VOLUME),
])
def test_a_conservative_body_beyond_its_clipping_is_a_regression(handed_back, clipped, volume):
    trust = Trust.of([conservative(handed_back, clipped, volume)])
    assert trust.status("done").startswith(
        "done (unreliable: regression of the conservative scheme in compartment deck: its "
        "volume correction acted beyond the dry-depth clipping")
    assert trust.volume_correction == 0.0            # the 5 % rule is not what flags it
    # a capsize keeps the flag after its verdict; a failed run keeps its own status
    assert trust.status("capsized at t = 51.2 s").startswith(
        "capsized at t = 51.2 s (unreliable: regression of the conservative scheme")
    assert trust.status("failed: solver") == "failed: solver"
    lines = trust.summary_lines()
    assert any(line.startswith("  UNRELIABLE: regression of the conservative scheme")
               for line in lines)
    assert "unreliable: regression" in trust.attributes("done")["status"]


@pytest.mark.parametrize("share, flagged", [(0.04, False), (0.06, True), (-0.06, True)])
def test_glimm_bodies_keep_the_five_percent_rule(share, flagged):
    """A Glimm tank's correction is judged by the 5 % rule only: 4 % of its water (far beyond
    1e-10) is done, 6 % either way is unreliable."""
    trust = Trust.of([glimm(share * VOLUME)])
    assert trust.volume_correction == pytest.approx(abs(share), rel=1e-12)
    assert VOLUME_CORRECTION_LIMIT == 0.05
    if flagged:
        assert trust.status("done").startswith("done (unreliable: the volume correction handed "
                                               "back 6.0 % of the water volume (limit 5 %)")
    else:
        assert trust.status("done") == "done"
    assert "regression" not in trust.status("done")


def test_each_body_is_held_to_its_own_schemes_rule():
    """A Glimm tank at 4 % beside a conservative deck 1 % off: the 5 % rule sums the Glimm water
    only (4 %, not 41 m3 over 1010 m3), the deck alone is the regression; quasi-static water is
    never judged."""
    bodies = [glimm(40.0), conservative(0.1, 0.0, volume=10.0),
              WaterBody("compartment lower hold", "quasi-static", volume=4000.0)]
    trust = Trust.of(bodies)
    assert trust.volume_correction == pytest.approx(0.04, rel=1e-12)
    reasons = trust.reasons()
    assert len(reasons) == 1 and reasons[0].startswith("regression of the conservative scheme "
                                                       "in compartment deck")
    lines = trust.summary_lines()
    assert lines[:4] == [
        "  water bodies:",
        "    tank 0: swe1d, glimm: volume correction +4.00 % of its water",
        "    compartment deck: swe2d, conservative: volume correction beyond the dry-depth "
        "clipping 0.01 of its largest volume (limit 1e-10); the clipping moved +0 %",
        "    compartment lower hold: quasi-static"]
    assert any(line.startswith("  volume correction: 4.00 % of the water volume") for line in lines)
    attributes = trust.attributes("done")
    assert attributes["water_bodies"] == ("tank 0: swe1d, glimm; compartment deck: swe2d, "
                                          "conservative; compartment lower hold: quasi-static")
    assert attributes["volume_beyond_clipping"] == pytest.approx(0.01, rel=1e-12)
    assert attributes["volume_correction"] == pytest.approx(0.04, rel=1e-12)


def test_without_glimm_water_the_summary_has_no_glimm_percentage():
    lines = Trust.of([conservative(0.0, 0.0)]).summary_lines()
    assert lines == ["  water bodies:",
                     "    compartment deck: swe2d, conservative: volume correction beyond the "
                     "dry-depth clipping 0 of its largest volume (limit 1e-10); the clipping "
                     "moved +0 %"]
    assert Trust.of([]).attributes("done")["water_bodies"] == "none"


# ---- runs: the scheme reaches the solver, the archive and the summary ------------------------
def short(case, section, duration):
    """The case as a TOML file's text: ``section``'s duration set, single-period radiation."""
    changes = {f"{section}__duration_s": duration}
    if not case.ship_fixed:
        changes["ship__radiation"] = "single-period"
    return with_overrides(case, **changes).to_toml()


def run_cli(tmp_path, capsys, text, command, name="case", extra=()):
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    output = tmp_path / f"{name}.h5"
    assert main([command, str(path), "-o", str(output), *extra]) == 0
    out = capsys.readouterr().out
    return out, read_archive(output)["attributes"]


def summary_bodies(out):
    """The lines under "water bodies:" of a summary (their labels and figures)."""
    lines = out.splitlines()
    if "  water bodies:" not in lines:
        return []
    start = lines.index("  water bodies:") + 1
    bodies = []
    for line in lines[start:]:
        if not line.startswith("    "):
            break
        bodies.append(line.strip())
    return bodies


@pytest.mark.slow
def test_a_conservative_tank_runs_with_it_and_the_archive_says_so(tmp_path, capsys):
    """dekat-4m with ``[fluid] scheme = "conservative"``, swe1d and swe2d, 2 s decays: the
    resolved case in the archive carries the scheme, the solver ran it (the water bodies come
    from the solver's own scheme) and its correction stayed within the clipping."""
    text = short(parse_case(load_case("dekat-4m").to_toml().replace(
        'scheme = "glimm"', 'scheme = "conservative"')), "decay", 2.0)
    for model in SHALLOW:
        out, attributes = run_cli(tmp_path, capsys, text, "decay", model, ("--fluid", model))
        assert parse_case(attributes["case"]).fluid.scheme == "conservative"
        assert 'scheme = "conservative"' in attributes["case"]
        assert attributes["water_bodies"] == f"tank 0: {model}, conservative"
        lines = summary_bodies(out)
        assert len(lines) == 1 and lines[0].startswith(
            f"tank 0: {model}, conservative: volume correction beyond the dry-depth clipping "
            f"{attributes['volume_beyond_clipping']:.2g} of its largest volume (limit 1e-10); "
            "the clipping moved ")
        assert attributes["volume_beyond_clipping"] <= CONSERVATIVE_VOLUME_LIMIT
        assert attributes["volume_correction"] == 0.0
        assert attributes["status"] == "done"
        assert "volume correction: " not in out       # no Glimm water, no Glimm percentage


def test_a_glimm_deck_compartment_runs_with_it(tmp_path, capsys):
    """deck-flooding with its tween deck on Glimm, 5 s: the archive's case and water bodies
    say glimm, the summary gives its correction as a share and the Glimm percentage line."""
    text = short(parse_case(DECK_FLOODING.replace('scheme = "conservative"',
                                                  'scheme = "glimm"')), "run", 5.0)
    out, attributes = run_cli(tmp_path, capsys, text, "run")
    assert parse_case(attributes["case"]).compartments[0].scheme == "glimm"
    assert attributes["water_bodies"] == "compartment tween deck: swe1d, glimm"
    (line,) = summary_bodies(out)
    assert line.startswith("compartment tween deck: swe1d, glimm: volume correction ")
    assert line.endswith(" % of its water")
    assert "  volume correction: " in out


def test_a_fixed_ship_compartment_is_judged_on_the_largest_volume_it_held():
    """The draining bucket (ship held fixed) with its bucket as a conservative swe1d
    compartment, 5 s: the trust check divides by the largest volume the bucket held (its
    start, 0.6 x 0.46 x 0.3 m), not by what is left at the end, as a free ship's run does (the
    fixed-ship run used the last volume: a compartment drained by the end would have divided
    by almost nothing)."""
    text = load_case("bucket-drain").to_toml()
    head, tail = text.split("[[compartments]]", 1)
    tail = tail.replace('model = "quasi-static"', 'model = "swe1d"', 1)
    case = with_overrides(parse_case(head + "[[compartments]]" + tail.replace(
        "cells = 64", "cells = 16", 1)), run__duration_s=5.0)
    result = run_scenario(case)
    (body,) = result.trust.bodies
    assert body.label == "compartment bucket: swe1d, conservative"
    assert result.history.fluid_volume[-1] < 0.95 * result.history.fluid_volume[0]
    assert body.volume == pytest.approx(0.6 * 0.46 * 0.3, rel=1e-12)
    assert body.beyond_clipping <= CONSERVATIVE_VOLUME_LIMIT


# Each built-in case runs once for the two tests below: name -> (summary, archive attributes).
_BUILTIN_RUNS = {}


def builtin_run(name, tmp_path_factory, capsys):
    """The built-in case run through the command line (`sloshroll run`, its own scenario) for a
    short while: the Ro-Ro cases 25 s, past their damage at 20 s; the deck flooding 5 s (water
    enters from the start); the rest 1 s. Its summary and its archive's attributes."""
    if name not in _BUILTIN_RUNS:
        case = load_case(name)
        duration = 25.0 if name.startswith("roro") else 5.0 if name == "deck-flooding" else 1.0
        _BUILTIN_RUNS[name] = run_cli(tmp_path_factory.mktemp(name), capsys,
                                      short(case, "run", duration), "run", name)
    return _BUILTIN_RUNS[name]


@pytest.mark.slow
@pytest.mark.parametrize("name", builtin_cases())
def test_every_builtin_case_reports_the_scheme_of_every_water_body(name, tmp_path_factory,
                                                                    capsys):
    """Every built-in case, run shortly through the command line: the summary lists every tank
    and every compartment with its model, and with its scheme where it has one (swe1d, swe2d),
    in the case's order, as the archive's ``water_bodies`` does; the resolved case in the
    archive carries each scheme."""
    case = load_case(name)
    out, attributes = builtin_run(name, tmp_path_factory, capsys)
    labels = expected_labels(case)
    assert attributes["water_bodies"] == ("; ".join(labels) or "none")
    lines = summary_bodies(out)
    assert len(lines) == len(labels)
    for label, line in zip(labels, lines):
        assert line == label or line.startswith(label + ": ")
    resolved = parse_case(attributes["case"])
    assert resolved.fluid.scheme == case.fluid.scheme
    assert [c.scheme for c in resolved.compartments] == [c.scheme for c in case.compartments]


# The Ro-Ro cases' runs (35-40 s each, most of it their hull's BEM tables) are slow tests; the
# default run keeps deck-flooding's conservative swe2d deck.
@pytest.mark.parametrize("name", [
    pytest.param(name, marks=pytest.mark.slow) if name.startswith("roro") else name
    for name in builtin_cases()
    if any(c.model in SHALLOW and c.scheme == "conservative"
           for c in load_case(name).compartments)])
def test_builtin_conservative_bodies_need_no_correction_beyond_the_clipping(
        name, tmp_path_factory, capsys):
    _, attributes = builtin_run(name, tmp_path_factory, capsys)
    assert attributes["volume_beyond_clipping"] <= CONSERVATIVE_VOLUME_LIMIT
    assert "regression" not in attributes["status"]


@pytest.mark.slow
@pytest.mark.parametrize("plane", ["1d", "2d"])
@pytest.mark.parametrize("scheme", SCHEMES)
def test_water_dropped_from_a_handed_in_state_is_clipping_that_took(plane, scheme):
    """A state handed to ``run`` with a cell below the dry depth (4e-10 m): ``_state`` sets it
    dry, and the correction hands that water back. Reference: the documented sign of
    ``clipped_volume`` (added by the clipping, negative when it took; the kernels'), so
    volume_added + clipped_volume = 0 to rounding (before the sign was fixed: twice the dropped
    water)."""
    if plane == "1d":
        solver = Glimm1D(32, 10.0, scheme=scheme)
        h = np.full(32, 0.5)
        h[-1] = 4e-10
        solver.run(h, np.zeros(32), 0.2)
        dropped = 4e-10 * solver.cell_width
    else:
        solver = Glimm2D(4, 16, 8.0, 10.0, scheme=scheme)
        h = np.full((4, 16), 0.5)
        h[:, -1] = 4e-10
        solver.run(h, np.zeros_like(h), np.zeros_like(h), 0.2)
        dropped = 4 * 4e-10 * solver.cell_area
    assert solver.clipped_volume == pytest.approx(-dropped, rel=1e-6, abs=1e-16)


def test_the_builtins_cover_every_kind_of_water_body():
    """What the parametrised run above covers among the built-ins: a Glimm swe1d tank, a
    conservative swe1d compartment and a conservative swe2d deck, model-only water (oscillator
    tank, quasi-static compartments) and a case without water."""
    labels = {label for name in builtin_cases() for label in expected_labels(load_case(name))}
    kinds = {label.split(": ", 1)[1] for label in labels}
    assert {"swe1d, glimm", "swe1d, conservative", "swe2d, conservative", "oscillator",
            "quasi-static"} <= kinds
    assert any(expected_labels(load_case(name)) == [] for name in builtin_cases())


def test_the_summary_reports_what_the_clipping_moved():
    # A deck of 10 m3 at most whose clipping took 0.02 m3 (depths left below the dry depth),
    # which the correction handed back: within the guard (the excess is 0), and the line says
    # the clipping moved -0.2 % of the largest volume.
    body = conservative(0.02, -0.02, volume=10.0)
    assert body.beyond_clipping == 0.0
    assert body.figure().endswith("the clipping moved -0.2 %")
    assert Trust.of([body]).status("done") == "done"
