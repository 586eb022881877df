"""The KG axis of a survival sweep (``sloshroll survival --kg``): the per-KG summary and the
limiting-KG curve (Hs_crit against KG), the (KG, Hs, seed) sweep with its resume, the plot,
and the --kg errors; without --kg the sweep and its statistics as before.

References:
* synthetic rows built by hand from a known logistic, P(capsize | Hs) = 1 / (1 + exp(-2.5
  (Hs - Hs_crit(KG)))), Hs_crit 3.0 m at KG 9.0 m and 2.5 m at KG 9.5 m: at each height
  round(20 P) of 20 runs capsize, on a grid symmetric about that KG's Hs_crit. The counts are
  then symmetric too (round(20 (1 - P)) = 20 - round(20 P): no count falls on a half), so
  the log-likelihood is symmetric in the centre and its maximum is the true Hs_crit: within
  1e-6 m (the fit's bounded searches stop at 1e-9 m in Hs_crit and 1e-10 1/m in the slope;
  1e-6 m leaves room for their rounding). A KG at which every run survived has no Hs_crit
  ("every run survived", ``critical_height``'s reason), and nan in the curve.
* the per-KG numbers are the existing functions' on each KG's rows alone (exact equality: the
  same code on the same rows);
* the realisations are stand-ins (no physics: ``scenario.run_scenario`` replaced), so what is
  tested is the plumbing: which case each realisation gets (the KG and the roll period
  ``case_at_kg`` gives, the IMO weather criterion's estimate, exact), which rows the archive
  keeps and which a resume runs again.
"""
import math
from functools import partial
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.special import expit

import coupling.run.scenario as scenario
from coupling.app.cli import main
from coupling.case import load_case
from coupling.results.archive import Variable, read_archive
from coupling.run.survival import case_at_kg, msc141_case
from coupling.run.sweep import (KG_SURVIVAL_LAYOUT, KG_SURVIVAL_POINT_VARIABLES,
                                SURVIVAL_LAYOUT, SweepError, run_sweep)
from coupling.survival.statistics import (critical_height, kg_survival_attributes,
                                          limiting_kg, limiting_kg_table, stored_curves,
                                          survival_attributes)
from coupling.survival.summary import has_kg_axis, per_kg, summarise
from coupling.views.plotting import archive_figure, plt

RUNS, SLOPE = 20, 2.5
# (KG m, true Hs_crit m, heights m): each grid symmetric about its KG's Hs_crit
DESIGN = ((9.0, 3.0, np.arange(1.0, 5.01, 0.5)), (9.5, 2.5, np.arange(0.5, 4.51, 0.5)))
SURVIVING_KG = 10.0                        # every run survives, at the heights of KG 9.0
EXPOSURE = 600.0


def design_row(kg, height, seed):
    """The row of run ``seed`` (0..RUNS-1) at (``kg``, ``height``) of the synthetic design."""
    critical = {k: c for k, c, _ in DESIGN}.get(kg)
    capsizing = 0 if critical is None else round(RUNS * float(expit(SLOPE * (height - critical))))
    capsized = seed < capsizing
    return {"kg_m": float(kg), "significant_height_m": float(height), "seed": int(seed),
            "capsized": int(capsized),
            "status": "capsized at t = 100.000 s (roll +30.1 deg beyond 30 deg)" if capsized
            else "done",
            "deck_water_height_asymptotic_m": 0.1 * height,
            "time_to_capsize_s": 60.0 + 10.0 * seed if capsized else math.nan}


def design_points():
    points = [(kg, float(h), seed) for kg, _, heights in DESIGN for h in heights
              for seed in range(RUNS)]
    return points + [(SURVIVING_KG, float(h), seed) for h in DESIGN[0][2]
                     for seed in range(RUNS)]


def design_rows():
    return [design_row(*point) for point in design_points()]


def test_the_limiting_kg_curve_recovers_the_hs_crit_of_each_kg():
    rows = design_rows()
    curve = limiting_kg(rows)
    assert [kg for kg, _ in curve] == [9.0, 9.5, SURVIVING_KG]
    for (kg, critical, _), (_, fit) in zip(DESIGN, curve):
        assert fit.estimable
        assert fit.height == pytest.approx(critical, abs=1e-6)
        assert fit.low < critical < fit.high            # the true value within its interval
        assert fit.runs == 9 * RUNS
        # the curve is critical_height of that KG's rows alone, not of the pooled rows
        alone = critical_height([r for r in rows if r["kg_m"] == kg])
        assert (fit.height, fit.low, fit.high, fit.slope) == \
            (alone.height, alone.low, alone.high, alone.slope)
    # pooled over the KGs the fit would mix the two ships: not the curve's value at either
    assert abs(critical_height(rows).height - 3.0) > 0.1
    _, surviving = curve[2]
    assert not surviving.estimable and math.isnan(surviving.height)
    assert surviving.reason == "every run survived"
    table = limiting_kg_table(curve)
    assert "Hs_crit m" in table[0] and "KG m" in table[0] and "95 % interval m" in table[0]
    assert table[1].split()[:2] == ["9.00", "3.00"] and table[2].split()[:2] == ["9.50", "2.50"]
    assert table[3].split()[:2] == ["10.00", "nan"]
    assert table[3].endswith("not estimable: every run survived")


def test_the_per_kg_summary_is_the_per_height_summary_of_each_kg():
    rows = design_rows()
    assert has_kg_axis(rows) and not has_kg_axis([{k: v for k, v in r.items() if k != "kg_m"}
                                                  for r in rows])
    groups = dict(per_kg(rows))
    assert list(groups) == [9.0, 9.5, SURVIVING_KG]
    for kg, group in groups.items():
        assert summarise(group) == summarise([r for r in rows if r["kg_m"] == kg])
    at_three = {kg: next(s for s in summarise(group) if s.significant_height == 3.0)
                for kg, group in groups.items()}
    # round(20 P) capsized of 20: P = 0.5 at KG 9.0, expit(1.25) = 0.777 at KG 9.5, 0 at 10.0
    assert [at_three[kg].capsized for kg in groups] == [10, 16, 0]
    assert all(s.runs == RUNS for s in at_three.values())


def test_the_archive_attributes_keep_the_limiting_kg_curve_and_the_curves_per_kg():
    rows = design_rows()
    attributes = kg_survival_attributes(rows, EXPOSURE)
    np.testing.assert_array_equal(attributes["kg_axis_m"], [9.0, 9.5, SURVIVING_KG])
    np.testing.assert_allclose(attributes["kg_hs_crit_m"][:2], [3.0, 2.5], atol=1e-6)
    assert math.isnan(attributes["kg_hs_crit_m"][2])
    assert np.all(np.isnan([attributes["kg_hs_crit_low_m"][2],
                            attributes["kg_hs_crit_high_m"][2]]))
    np.testing.assert_array_equal(attributes["kg_hs_crit_estimable"], [1, 1, 0])
    lines = attributes["kg_hs_crit"].splitlines()
    assert len(lines) == 3 and lines[0].startswith("KG 9.00 m: Hs_crit (50 % capsize) 3.00 m")
    assert lines[2].startswith("KG 10.00 m: Hs_crit not estimable (every run survived)")
    assert attributes["exposure_s"] == EXPOSURE and attributes["hs_crit_confidence"] == 0.95
    # one Kaplan-Meier curve per (KG, height), 9 heights at each of the three KGs
    assert attributes["survival_curve_kg_m"].tolist() == [9.0] * 9 + [9.5] * 9 + [10.0] * 9
    heights, times, surviving, _ = stored_curves(attributes, kg=9.5)
    assert heights.tolist() == DESIGN[1][2].tolist()
    assert times[0] == 0.0 and times[-1] == EXPOSURE and np.all(surviving[:, 0] == 1.0)
    # at KG 10.0 everyone survived: S = 1 throughout
    assert np.all(stored_curves(attributes, kg=SURVIVING_KG)[2] == 1.0)
    assert stored_curves(attributes)[0].size == 27


def test_without_a_kg_axis_the_statistics_keep_their_attributes():
    """The attributes of a sweep without the KG axis: the same names, in the same order, as
    before the axis existed (the archive's layout, docs/archives.md)."""
    rows = [{k: v for k, v in r.items() if k != "kg_m"} for r in design_rows()
            if r["kg_m"] == 9.0]
    attributes = survival_attributes(rows, EXPOSURE)
    assert list(attributes) == [
        "hs_crit_m", "hs_crit_low_m", "hs_crit_high_m", "hs_crit_slope_per_m",
        "hs_crit_confidence", "hs_crit_estimable", "hs_crit", "exposure_s",
        "survival_curve_heights_m", "survival_curve_time_s", "survival_curve",
        "survival_curve_standard_error"]
    assert attributes["hs_crit_m"] == pytest.approx(3.0, abs=1e-6)


DESIGN_VARIABLES = {**KG_SURVIVAL_POINT_VARIABLES,
                    "capsized": Variable("1", "capsized", kind="int"),
                    "deck_water_height_asymptotic_m": Variable("m", "deck water"),
                    "time_to_capsize_s": Variable("s", "time to capsize"),
                    "status": Variable("", "status", kind="str")}


def _design_point(point):
    row = design_row(*point)
    return {name: row[name] for name in DESIGN_VARIABLES}


def _design_figure(point_function, output):
    """The plot of the synthetic design's sweep, its rows from ``point_function``."""
    run_sweep(point_function, design_points(), output, variables=DESIGN_VARIABLES,
              case="name = 'synthetic'\n", fluid_model="none", workers=1,
              layout=KG_SURVIVAL_LAYOUT,
              summary=partial(kg_survival_attributes, exposure=EXPOSURE))
    return archive_figure(output)


def test_the_plot_draws_the_limiting_kg_curve(tmp_path):
    output = tmp_path / "design.h5"
    figure = _design_figure(_design_point, output)
    try:
        # the three panels of one KG (the middle one: the stored case names none) and the curve
        assert len(figure.axes) == 4
        assert figure.axes[0].get_title().startswith("at KG 9.50 m (one of 3 KGs")
        curve = figure.axes[3]
        assert curve.get_xlabel() == "KG, centre of gravity above the keel (m)"
        assert curve.get_ylabel() == "critical significant wave\nheight Hs_crit (m)"
        (estimate,) = [c.lines[0] for c in curve.containers
                       if c.get_label() == "Hs_crit (50 % capsize)"]
        assert estimate.get_xdata().tolist() == [9.0, 9.5]
        np.testing.assert_allclose(estimate.get_ydata(), [3.0, 2.5], atol=1e-6)
        (marks,) = [line for line in curve.get_lines()
                    if line.get_label() == "Hs_crit not estimable (see the summary)"]
        assert marks.get_xdata().tolist() == [10.0]
        assert curve.get_ylim() == (0.0, 5.0)        # Hs_crit from 0 to the highest Hs sampled
        assert any(c.get_label().startswith("95 % interval") for c in curve.collections)
    finally:
        plt.close(figure)


def _flagged_point(point):
    """The design's row, its status flagged unreliable for seed 0 (a capsize or a survivor)."""
    row = _design_point(point)
    if row["seed"] == 0:
        row["status"] += " (unreliable: the volume correction handed back 16.5 %)"
    return row


def test_the_plot_rings_the_unreliable_realisations(tmp_path):
    """Every realisation whose status is flagged is ringed on the deck-water panel, at its
    (Hs, height); the legend counts them (here seed 0 at each of the shown KG's 9 heights)."""
    output = tmp_path / "flagged.h5"
    figure = _design_figure(_flagged_point, output)
    try:
        (rings,) = [line for line in figure.axes[0].get_lines()
                    if line.get_label().startswith("unreliable (")]
        heights = DESIGN[1][2]                       # the shown KG, 9.5 m
        assert rings.get_label() == f"unreliable ({heights.size}; see the status)"
        np.testing.assert_allclose(rings.get_xdata(), heights, atol=1e-12)
        np.testing.assert_allclose(rings.get_ydata(), 0.1 * heights, rtol=1e-12)
    finally:
        plt.close(figure)


@pytest.mark.parametrize("layout, points, message", [
    (KG_SURVIVAL_LAYOUT, [(2.5, 0)], "survival point (2.5, 0): must be a triple (KG in m, Hs in "
                                     "m, seed)"),
    (KG_SURVIVAL_LAYOUT, [(-9.0, 2.5, 0)], "KG must be a finite height > 0 m"),
    (KG_SURVIVAL_LAYOUT, [(9.0, math.nan, 0)], "Hs must be a finite height > 0 m"),
    (KG_SURVIVAL_LAYOUT, [(9.0, 2.5, 0.5)], "the seed must be an integer"),
    (KG_SURVIVAL_LAYOUT, [], "need at least one (KG, Hs, seed) point"),
    (SURVIVAL_LAYOUT, [(9.0, 2.5, 0)], "survival point (9.0, 2.5, 0): must be a pair (Hs in m, "
                                       "seed)"),
])
def test_the_sweep_refuses_malformed_points(layout, points, message, tmp_path):
    with pytest.raises(SweepError) as error:
        run_sweep(_design_point, points, tmp_path / "bad.h5", variables=DESIGN_VARIABLES,
                  case="", fluid_model="none", workers=1, layout=layout)
    assert message in str(error.value)
    assert not list(tmp_path.iterdir())


class StandIn:
    """A stand-in for ``scenario.run_scenario`` (no physics): records the case of every call;
    capsizes when Hs + 0.5 (seed mod 3 - 1) >= 3 - 2 (KG - 9) (m)."""

    def __init__(self):
        self.cases = []

    def __call__(self, case, output=None, check_panels=True):
        self.cases.append(case)
        hs, seed, kg = case.waves.significant_height_m, case.waves.seed, case.ship.vcg_m
        capsized = hs + 0.5 * (seed % 3 - 1) >= 3.0 - 2.0 * (kg - 9.0)
        outcomes = {name: math.nan for name in (
            "capsize_time_s", "time_to_capsize_s", "deck_water_height_before_capsize_m",
            "capsize_towards_damage")}
        outcomes.update(capsized=int(capsized), capsize_heel_sign=int(capsized),
                        deck_water_height_asymptotic_m=0.05 * hs, deck_water_volume_max_m3=1.0,
                        hold_water_volume_final_m3=2.0, mean_heel_deg=0.5, roll_max_deg=5.0)
        if capsized:
            outcomes.update(capsize_time_s=70.0, time_to_capsize_s=50.0, capsize_towards_damage=1)
        status = "capsized at t = 70.000 s (roll +30.1 deg beyond 30 deg)" if capsized \
            else "done"
        return SimpleNamespace(outcomes=outcomes, statistics=None,
                               trust=SimpleNamespace(volume_correction=0.0), status=status)

    def points(self):
        return sorted((c.ship.vcg_m, c.waves.significant_height_m, c.waves.seed)
                      for c in self.cases)


def _survival(output, *options):
    return main(["survival", "roro-s2", "--hs", "2:4:1", "--seeds", "3", "--duration", "100",
                 "--min-exposure", "0", "--workers", "1", "-o", str(output), *options])


def test_a_kg_sweep_runs_every_kg_height_and_seed_and_resumes(tmp_path, monkeypatch, capsys):
    stand_in = StandIn()
    monkeypatch.setattr(scenario, "run_scenario", stand_in)
    case = load_case("roro-s2")
    output = tmp_path / "kg.h5"
    assert _survival(output, "--kg", "9.0,9.86") == 0
    text = capsys.readouterr().out
    seeds = [case.waves.seed + k for k in range(3)]
    expected = [(kg, hs, seed) for kg in (9.0, 9.86) for hs in (2.0, 3.0, 4.0) for seed in seeds]
    assert stand_in.points() == expected
    # each realisation at its KG: the roll period re-estimated (case_at_kg), the case's own at
    # its own KG; the mass and the hull kept
    for run in stand_in.cases:
        expected_period = case_at_kg(case, run.ship.vcg_m).ship.roll_period_s
        assert run.ship.roll_period_s == run.ship.coefficient_period_s == expected_period
        assert run.ship.mass_kg == case.ship.mass_kg and run.ship.builtin == case.ship.builtin
    assert {c.ship.roll_period_s for c in stand_in.cases if c.ship.vcg_m == 9.86} == {14.09}
    assert "over 2 KGs" in text and "KG 9.00 m (intact roll period 11.54 s):" in text
    assert "KG 9.86 m (intact roll period 14.09 s, the case's own):" in text
    assert text.count("P(capsize)") == 2 and "limiting KG: Hs_crit" in text

    data = read_archive(output)
    variables = data["variables"]
    assert variables["kg_m"]["units"] == "m" and "above the keel" in variables["kg_m"]["long_name"]
    assert variables["realisation"]["long_name"] == KG_SURVIVAL_LAYOUT.dimension[2]
    assert [(k, h, s) for k, h, s in zip(variables["kg_m"]["values"],
                                         variables["significant_height_m"]["values"],
                                         variables["seed"]["values"])] == expected
    np.testing.assert_array_equal(data["attributes"]["kg_axis_m"], [9.0, 9.86])
    assert "hs_crit_m" not in data["attributes"]            # no fit pooled over the KGs

    # rerun: nothing runs again; another KG grid runs its new KG alone and keeps the rest
    # (as another height grid does)
    stand_in.cases.clear()
    assert _survival(output, "--kg", "9.0,9.86") == 0
    assert stand_in.points() == []
    assert _survival(output, "--kg", "9.0,9.5") == 0
    assert stand_in.points() == [(9.5, hs, seed) for hs in (2.0, 3.0, 4.0) for seed in seeds]
    np.testing.assert_array_equal(read_archive(output)["attributes"]["kg_axis_m"],
                                  [9.0, 9.5, 9.86])
    capsys.readouterr()
    # ... but a sweep without the KG axis cannot resume it: its rows are keyed differently
    stand_in.cases.clear()
    assert _survival(output) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and "holds a sweep of another layout" in error[0]
    assert stand_in.points() == []


def test_without_kg_the_rows_are_those_of_a_sweep_at_the_own_kg(tmp_path, monkeypatch, capsys):
    """A sweep without --kg and one with --kg at the case's own KG give the same rows (the KG
    column aside), bit for bit; the one without keeps no KG anywhere in its archive, and a KG
    sweep cannot resume it."""
    monkeypatch.setattr(scenario, "run_scenario", StandIn())
    plain, own = tmp_path / "plain.h5", tmp_path / "own.h5"
    assert _survival(plain) == 0
    assert "KG" not in capsys.readouterr().out
    assert _survival(own, "--kg", "9.86") == 0
    without, with_kg = read_archive(plain), read_archive(own)
    assert set(with_kg["variables"]) - set(without["variables"]) == {"kg_m"}
    for name, variable in without["variables"].items():
        np.testing.assert_array_equal(variable["values"], with_kg["variables"][name]["values"],
                                      err_msg=name)
    assert not any(name.startswith("kg_") for name in without["attributes"])
    assert without["attributes"]["hs_crit"] == \
        with_kg["attributes"]["kg_hs_crit"].removeprefix("KG 9.86 m: ")
    capsys.readouterr()
    assert _survival(plain, "--kg", "9.86") == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and "holds a sweep of another layout" in error[0]


def test_msc141_with_a_kg_axis_settles_for_the_longest_roll_period():
    case = load_case("roro-s2")
    assert msc141_case(case).to_toml() == msc141_case(case, case.ship.roll_period_s).to_toml()
    longest = case_at_kg(case, 10.5).ship.roll_period_s          # 17.66 s, longer than 14.09 s
    shifted = msc141_case(case, longest)
    assert min(o.opens_at_s for o in shifted.openings) == pytest.approx(3.0 * longest,
                                                                         rel=1e-15)


@pytest.mark.parametrize("value, message", [
    ("3:1:0.5", "--kg = '3:1:0.5': must be A:B:STEP with 0 < A <= B and STEP > 0, or a comma "
                "list of KG values above the keel in m"),
    ("heavy", "--kg = 'heavy': must be A:B:STEP"),
    ("0", "--kg = '0': every value must lie between 0.01 and 12.6 m"),
    ("9:14:1", "--kg = '9:14:1': every value must lie between 0.01 and 12.6 m"),
    ("9,12", "--kg = '9,12': at KG 12 m the intact ship's GM would be -0.38"),
    ("12", "a KG must lie below its KM, 11.62 m above the keel"),
])
def test_kg_bad_input_is_one_line_and_exit_code_2(value, message, capsys):
    assert main(["survival", "roro-s2", "--hs", "2", "--seeds", "1", "--kg", value]) == 2
    error = capsys.readouterr().err.strip()
    assert message in error and len(error.splitlines()) == 1, error
