"""The coupling step and the record interval of a decay or run are checked against the case's
shortest natural period (coupling.case.checks: at least 40 steps and 10 records a period; the
measurement behind the numbers in docs/model-ladder.md, "Time step"): a coarser one is refused in
one line, exit code 2."""
import pytest

from coupling.app.cli import main
from coupling.case import CaseError, builtin_cases, load_case, parse_case, with_overrides
from coupling.case.checks import shortest_natural_period


def _dekat_4m_with(tmp_path, key, value):
    """dekat-4m as a case file with ``[decay] key = value``."""
    text = load_case("dekat-4m").to_toml()
    decay = text.index("[decay]")
    start = text.index(f"\n{key} = ", decay) + 1
    end = text.index("\n", start)
    case = tmp_path / "coarse.toml"
    case.write_text(text[:start] + f"{key} = {value}" + text[end:])
    return case


def test_a_time_step_of_ten_a_roll_period_is_refused(tmp_path, capsys):
    """dekat-4m at decay.time_step_s = 1 s: 10 steps a 10 s intact roll period, accepted
    before without a word (1.79 deg after two cycles against 1.62-1.66 at 0.05-0.025 s, and
    1.00 deg with its default records every 2 s); the limit is 40 steps a shortest natural
    period, 0.25 s here."""
    case = _dekat_4m_with(tmp_path, "time_step_s", "1.0")
    assert main(["decay", str(case), "--duration", "2", "-o", str(tmp_path / "c.h5")]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "Traceback" not in error
    assert error.startswith("sloshroll: error: decay.time_step_s = 1 s: gives 10 steps per "
                            "the intact roll period (ship.roll_period_s), 10 s; must be at "
                            "most 0.25 s")
    assert not (tmp_path / "c.h5").exists()


def test_records_too_far_apart_for_the_decay_analysis_are_refused(tmp_path):
    with pytest.raises(CaseError, match=r"decay.record_every = 8: records every 2 s .*"
                                        r"\(record_every at most 4\)"):
        with_overrides(load_case("dekat-4m"), decay__time_step_s=0.25, decay__record_every=8)


def test_the_step_limit_follows_the_shortest_period():
    """The shortest natural period is the tank's first sloshing period where that is shorter
    than the roll: dekat-16m's oscillator, 6.65 s (linear theory, 2 pi / sqrt(g k tanh(k h)),
    k = pi / b), against the 10 s roll."""
    period, what = shortest_natural_period(load_case("dekat-16m"))
    assert period == pytest.approx(6.6535, abs=1e-4) and "tanks[0] (oscillator)" in what
    assert shortest_natural_period(load_case("bucket-drain")) is None     # a rig: no motion
    for name in builtin_cases():
        load_case(name)                                   # every built-in within the limits


def test_a_case_read_back_from_an_archive_to_be_drawn_skips_the_run_limits(tmp_path):
    """An archive of a run at a time step coarser than today's limit is still drawn: its case
    is read without the limits (they are checked when a case runs, not when one is shown)."""
    text = _dekat_4m_with(tmp_path, "time_step_s", "1.0").read_text()
    with pytest.raises(CaseError, match="decay.time_step_s = 1 s"):
        parse_case(text)
    assert parse_case(text, run_limits=False).decay.time_step_s == 1.0
