"""The sloshroll command line: the built-in sloshing run and one-line errors with exit code 2."""
import subprocess
import sys

import pytest

from coupling.cli import main


def test_slosh_runs_and_reports_units(capsys):
    assert main(["slosh", "--periods", "6", "--cells", "32"]) == 0
    out = capsys.readouterr().out
    assert "MN m per metre" in out and "real-time factor" in out and "deg" in out


@pytest.mark.parametrize("argv, field", [
    (["slosh", "--fill", "-1"], "--fill = -1 m"),
    (["slosh", "--fill", "25"], "--fill = 25 m"),
    (["slosh", "--fill", "nan"], "--fill"),
    (["slosh", "--fill", "deep"], "--fill"),
    (["slosh", "--roll-amplitude-deg", "45"], "--roll-amplitude-deg = 45"),
    (["slosh", "--period", "0"], "--period = 0"),
    (["slosh", "--cells", "2"], "--cells = 2"),
    (["slosh", "--unknown"], "unrecognized arguments"),
    (["nonsense"], "invalid choice"),
    (["slosh", "--fill", "19", "--roll-amplitude-deg", "10"], "reach the lid"),
    (["slosh", "--period", "0.5"], "normal to the deck became <= 0"),
])
def test_bad_input_is_one_line_and_exit_code_2(argv, field, capsys):
    assert main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and lines[0].startswith("sloshroll: error:")
    assert "Traceback" not in captured.err


def test_console_entry_point_exit_code():
    result = subprocess.run([sys.executable, "-m", "coupling.cli", "slosh", "--fill", "-2"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
