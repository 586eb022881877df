"""sloshroll validate --quick: the whole validation suite on short runs, inside the test suite."""
from coupling.app.cli import main


def test_validate_quick_passes_and_prints_the_table(tmp_path, capsys):
    # Exit code 0: every check passes or is a documented known failure (the 1 m decay period,
    # validation/README.md). The table names each observation with the number the runs give.
    assert main(["validate", "--quick", "-o", str(tmp_path), "--workers", "1"]) == 0
    out = capsys.readouterr().out
    for words in ("intact: roll period ~10 s", "16 m: natural period ~1 s longer",
                  "4 m: very fast decay", "anti-roll tank", "heave falls",
                  "shallow-water first-mode period", "0 unexpected failures"):
        assert words in out, words
    assert "FAIL (known" in out
    for figure in ("dekat_decays.png", "dekat_raos.png", "sloshing_period.png"):
        assert (tmp_path / figure).stat().st_size > 10_000
