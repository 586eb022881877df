"""The MSC.141(76) protocol pieces of a survival sweep: how the period follows Hs
(waves.period_rule), the start heeled towards the damage (run.initial_roll_deg), and
``sloshroll survival --msc141``.

References: Tp = 4 sqrt(Hs) (MSC.141(76)); Tz = 3.13 sqrt(Hs) (Stockholm Agreement) with
Tz / Tp = 0.6673 + 0.05037 g - 0.006230 g^2 + 0.0003341 g^3 (DNV-RP-C205 eq. 3.5.5.2, gamma g):
both exact formulas (rtol 1e-14). The run's first recorded roll is the initial roll (rtol
1e-12: the stored float).
"""
import math

import numpy as np
import pytest

from coupling.app.cli import main
from coupling.case import load_case, parse_case, with_overrides
from coupling.results.archive import read_archive
from coupling.run.scenario import run_scenario
from coupling.run.survival import peak_period, realisation_case


@pytest.mark.parametrize("rule, hs, expected", [
    ("msc141", 4.0, 8.0), ("msc141", 2.25, 6.0),
    ("stockholm", 4.0, 3.13 * 2.0 / (0.6673 + 0.05037 * 3.3 - 0.006230 * 3.3 ** 2
                                      + 0.0003341 * 3.3 ** 3)),
])
def test_the_period_follows_hs_by_the_rule(rule, hs, expected):
    case = with_overrides(load_case("roro-s2"), waves__period_rule=rule)
    assert peak_period(case.waves, hs) == pytest.approx(expected, rel=1e-14)
    realised = realisation_case(case, hs, 3, 100.0)
    assert realised.waves.peak_period_s == pytest.approx(expected, rel=1e-14)
    assert realised.waves.significant_height_m == hs and realised.waves.seed == 3


def test_a_fixed_rule_keeps_the_case_period():
    case = load_case("roro-s2")
    assert case.waves.period_rule == "fixed"
    assert realisation_case(case, 4.0, 1, 100.0).waves.peak_period_s == case.waves.peak_period_s


@pytest.mark.slow          # the Ro-Ro hull's BEM table, about 30 s of a fresh session
def test_a_run_starts_from_its_initial_roll(tmp_path):
    case = with_overrides(load_case("roro-s1"), ship__radiation="single-period",
                          run__duration_s=1.0, run__initial_roll_deg=1.0)
    run_scenario(case, output=tmp_path / "heeled.h5")
    roll = read_archive(tmp_path / "heeled.h5")["variables"]["roll"]["values"]
    assert roll[0] == pytest.approx(math.radians(1.0), rel=1e-12)


@pytest.mark.slow
def test_msc141_sweeps_with_tp_4_sqrt_hs_heeled_towards_the_damage(tmp_path, capsys):
    case = with_overrides(load_case("roro-s2"), ship__radiation="single-period")
    path = tmp_path / "roro-s2.toml"
    path.write_text(case.to_toml())
    output = tmp_path / "msc.h5"
    settle = 3.0 * case.ship.roll_period_s              # 42.3 s: later than the case's 20 s
    assert settle > 40.0
    assert main(["survival", str(path), "--hs", "2,4", "--seeds", "1", "--duration",
                 f"{settle + 2.0:g}", "--min-exposure", "0", "--msc141", "--workers", "1", "-o", str(output)]) == 0
    text = capsys.readouterr().out
    assert "Tp = 4 sqrt(Hs) (MSC.141(76))" in text and f"the damage at {settle:g} s" in text
    data = read_archive(output)
    np.testing.assert_allclose(data["variables"]["peak_period_s"]["values"],
                               [4.0 * math.sqrt(2.0), 8.0], rtol=1e-14)
    resolved = parse_case(data["attributes"]["case"])
    assert resolved.waves.period_rule == "msc141" and resolved.run.initial_roll_deg == 1.0
    # every opening moved by the same shift: the first opens three roll periods in
    original = [o.opens_at_s for o in case.openings]
    shifted = [o.opens_at_s for o in resolved.openings]
    assert min(shifted) == pytest.approx(settle, rel=1e-15)
    np.testing.assert_allclose(np.subtract(shifted, original), settle - min(original),
                               rtol=1e-14)


@pytest.mark.parametrize("arguments, message", [
    (["--msc141", "--period-rule", "stockholm"], "--period-rule = stockholm: --msc141 takes"),
])
def test_bad_protocol_options_are_one_line_and_exit_code_2(arguments, message, capsys):
    assert main(["survival", "roro-s2", "--hs", "2", "--seeds", "1", *arguments]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], lines


@pytest.mark.parametrize("name, old, new, message", [
    ("roro-s2", 'period_rule = "fixed"', 'period_rule = "tz"',
     "waves.period_rule = 'tz': must be one of"),
    ("roro-s2", "initial_roll_deg = 0.0", "initial_roll_deg = 90.0",
     "run.initial_roll_deg = 90 deg: must lie in [-60, 60]"),
    ("bucket-drain", "initial_roll_deg = 0.0", "initial_roll_deg = 1.0",
     "run.initial_roll_deg = 1 deg: must be 0 for a ship held fixed"),
])
def test_bad_protocol_keys_are_one_line_and_exit_code_2(name, old, new, message, tmp_path,
                                                        capsys):
    text = load_case(name).to_toml()
    assert text.count(old) == 1
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new))
    assert main(["run", str(path), "-o", str(tmp_path / "o.h5")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], lines
