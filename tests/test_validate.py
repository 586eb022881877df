"""sloshroll validate --quick: the whole validation suite on short runs, inside the test suite."""
import pytest

from coupling.app.cli import main
from coupling.validation.suite import rao_checks


def _rows(rao_of_period):
    return [{"period": p, "roll_rao_deg_per_m": rao, "heave_rao": 1.0, "status": "done"}
            for p, rao in rao_of_period.items()]


def test_rao_checks_name_the_periods_they_judged():
    """Three periods are not 8-12 s: the labels give the span and count of the periods run."""
    intact = _rows({9.0: 5.0, 10.0: 7.0, 11.0: 5.0})
    tank = _rows({9.0: 2.0, 10.0: 2.1, 11.0: 2.5})
    checks = rao_checks({("dekat-intact", "frozen", 2.0): intact,
                         ("dekat-4m", "swe1d", 2.0): tank})
    measured = [c.measured for c in checks]
    assert measured[0].startswith("peak roll RAO 9-11 s (3 periods) 2.50 deg/m")
    assert checks[1].observation.endswith("below intact at every period (periods run: 9-11 s "
                                          "(3 periods))")
    assert checks[1].passed and measured[2].startswith("mean heave RAO 9-11 s (3 periods): ")


@pytest.mark.slow
def test_validate_quick_passes_and_prints_the_table(tmp_path, capsys):
    # Exit code 0: every check passes or is a documented known failure (the 1 m decay period,
    # validation/README.md). The table names each observation with the number the runs give.
    assert main(["validate", "--quick", "-o", str(tmp_path), "--workers", "1"]) == 0
    out = capsys.readouterr().out
    for words in ("intact: roll period ~10 s", "16 m: natural period ~1 s longer",
                  "4 m: very fast decay", "anti-roll tank", "heave falls",
                  "shallow-water first-mode period", "0 unexpected failures"):
        assert words in out, words
    # The quick grid keeps the full suite's verdict on the 4 m tank over the whole range: its
    # ship-tank modes lift the RAO above the intact ship's at both ends (validation/README.md,
    # de Kat RAOs), and the table says which periods it ran.
    whole_range = next(line for line in out.splitlines() if "over the whole range" in line)
    assert "(periods run: 8.5-12 s (3 periods))" in whole_range
    assert "at or above intact at 8.5, 12 s" in whole_range
    assert "FAIL (known" in whole_range
    for figure in ("dekat_decays.png", "dekat_raos.png", "sloshing_period.png"):
        assert (tmp_path / figure).stat().st_size > 10_000
