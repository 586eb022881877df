"""The command line starts light: importing it, ``--version`` and every ``--help`` load none of
numba, scipy, h5py or matplotlib (nor numpy); each command imports what it runs when it runs.
Start-up times are in benchmarks/README.md (tests assert no times)."""
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("numpy", "numba", "scipy", "h5py", "matplotlib")

# Run in a fresh interpreter (this test session has loaded everything already): import the
# command line, then parse --version, --help and every command's --help, noting after each
# which of HEAVY are loaded.
PROBE = """
import argparse, contextlib, io, json, sys
HEAVY = {heavy!r}

def loaded():
    return sorted(m for m in sys.modules if m.split(".")[0] in HEAVY and "." not in m)

import coupling.app.cli as cli
found = {{"import": loaded()}}
commands = [a for a in cli._parser()._actions if isinstance(a, argparse._SubParsersAction)]
names = sorted(commands[0].choices)
for argv in [["--version"], ["--help"]] + [[name, "--help"] for name in names]:
    with contextlib.redirect_stdout(io.StringIO()) as out:
        try:
            cli.main(argv)
        except SystemExit as stop:
            assert stop.code == 0, (argv, stop.code)
    assert out.getvalue().strip(), argv
    found[" ".join(argv)] = loaded()
found["commands"] = names
print(json.dumps(found))
"""


def test_cli_import_version_and_help_load_no_heavy_module():
    result = subprocess.run([sys.executable, "-c", PROBE.format(heavy=HEAVY)], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    found = json.loads(result.stdout)
    commands = found.pop("commands")
    # every command's help was asked (a probe that parsed nothing would pass vacuously)
    assert {"decay", "run", "rao", "survival", "hull", "plot"} <= set(commands)
    assert len(found) == 3 + len(commands)
    assert {step: modules for step, modules in found.items() if modules} == {}


def test_bad_input_errors_are_every_commands_one_line_errors():
    """Once their modules are loaded (as the command that raises them has), every error class
    reported as bad input is among those main() catches; before, only the CLI's own."""
    from coupling.app import cli
    from coupling.case import CaseError
    from coupling.results.archive import ArchiveError
    from coupling.run.sweep import SweepError
    from ship import HullError, WaveError
    from sloshing import SloshingError
    assert set(cli._bad_input_errors()) == {cli.InputError, CaseError, ArchiveError, SweepError,
                                            HullError, WaveError, SloshingError}


def test_light_modules_agree_with_the_ones_they_stand_in_for():
    """Every fluid model name the parser offers builds a rung of the ladder; the version string
    is the archive's creator."""
    from coupling.dynamics import fluids, ladder, models
    from coupling.results import archive, provenance
    tank = fluids.Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.8, fill_depth=4.0)
    built = {name: type(ladder.make_fluid(name, tank)).__name__ for name in models.FLUID_MODELS}
    assert len(set(built.values())) == len(models.FLUID_MODELS), built
    assert archive.creator is provenance.creator and archive.git_revision is provenance.git_revision
