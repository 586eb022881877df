"""An archive's output path never replaces what is not the command's own: the case file it
reads, a file that is not a sloshroll archive, another command's archive - each refused in one
line with exit code 2 and the file left byte for byte, unless --force; the command's own
archive is replaced (decay, run) or resumed (rao, survival) as before."""
import h5py
import pytest

from conftest import DEKAT_4M_CASE
from coupling.app.cli import EXIT_BAD_INPUT, main
from coupling.results.archive import archive_scenario


def _one_line_error(capsys, *words):
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sloshroll: error:"), err
    assert "Traceback" not in err
    for word in words:
        assert word in lines[0], lines[0]


@pytest.fixture(scope="module")
def decay_archive(tmp_path_factory):
    """A finished decay archive (0.1 s simulated: the guard reads only its attributes)."""
    path = tmp_path_factory.mktemp("guard") / "decay.h5"
    assert main(["decay", "dekat-4m", "--duration", "0.1", "-o", str(path)]) == 0
    return path


def test_archive_scenario_tells_what_a_file_holds(decay_archive, tmp_path):
    text = tmp_path / "notes.txt"
    text.write_text("not an archive\n")
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as f:
        f.attrs["scenario"] = "decay"          # HDF5 with the name, but not sloshroll's
    assert archive_scenario(decay_archive) == "decay"
    assert archive_scenario(text) is None
    assert archive_scenario(foreign) is None
    assert archive_scenario(tmp_path / "missing.h5") is None


def test_decay_refuses_to_write_over_its_own_case_file(tmp_path, capsys):
    case = tmp_path / "victim.toml"
    case.write_text(DEKAT_4M_CASE)
    before = case.read_bytes()
    assert main(["decay", str(case), "--duration", "0.1", "-o", str(case)]) == EXIT_BAD_INPUT
    _one_line_error(capsys, f"-o {case}", "is the case file this command reads")
    assert case.read_bytes() == before
    # --force does not make a case file an archive's place either
    assert main(["decay", str(case), "--duration", "0.1", "-o", str(case), "--force"]) \
        == EXIT_BAD_INPUT
    assert case.read_bytes() == before


def test_decay_refuses_a_file_that_is_no_archive_unless_forced(tmp_path, capsys):
    notes = tmp_path / "notes.h5"
    notes.write_text("my notes\n")
    assert main(["decay", "dekat-4m", "--duration", "0.1", "-o", str(notes)]) == EXIT_BAD_INPUT
    _one_line_error(capsys, f"-o {notes}", "not a sloshroll archive", "--force")
    assert notes.read_text() == "my notes\n"
    assert main(["decay", "dekat-4m", "--duration", "0.1", "-o", str(notes), "--force"]) == 0
    assert archive_scenario(notes) == "decay"


@pytest.mark.parametrize("argv, command", [
    (["run", "dekat-4m", "--duration", "0.1"], "run"),
    (["rao", "dekat-4m", "--periods", "10"], "rao"),
    (["survival", "roro-s2", "--hs", "2", "--seeds", "1", "--duration", "30", "--min-exposure",
      "0"], "survival"),
])
def test_other_commands_refuse_a_decay_archive(decay_archive, argv, command, capsys):
    before = decay_archive.read_bytes()
    assert main([*argv, "-o", str(decay_archive)]) == EXIT_BAD_INPUT
    _one_line_error(capsys, "a sloshroll decay archive", f"not a {command} archive")
    assert decay_archive.read_bytes() == before


def test_decay_replaces_its_own_archive(tmp_path):
    path = tmp_path / "again.h5"
    assert main(["decay", "dekat-4m", "--duration", "0.1", "-o", str(path)]) == 0
    assert main(["decay", "dekat-4m", "--duration", "0.2", "-o", str(path)]) == 0
    with h5py.File(path, "r") as f:
        assert f["time"][-1] == pytest.approx(0.2, abs=0.051)   # the second run's record
