"""Runs whose numerical safeguards carried real weight say so (coupling.dynamics.trust): in the
summary, in the archive's status and attributes, in RAO rows and their plot.

References: the tank's own height (water deeper than the tank is high cannot be, the lid is
not modelled), and the volume-correction threshold VOLUME_CORRECTION_LIMIT (documented in
coupling/dynamics/trust.py with the values measured on the de Kat cases).
"""
import math

import h5py
import pytest

from coupling.results.archive import read_archive
from coupling.app.cli import main
from coupling.dynamics.trust import CENTRE_CORRECTION_LIMIT, VOLUME_CORRECTION_LIMIT, Trust

TANK = """
name = "{name}"
[ship]
builtin = "dekat-tanker"
[[tanks]]
breadth_m = 31.76
length_m = 82.5
height_m = 20.87
floor_above_keel_m = 5.2
fill_depth_m = {fill}
[fluid]
model = "swe1d"
[waves]
kind = "regular"
height_m = {wave}
period_s = 10.5
[run]
duration_s = {duration}
"""


def case_file(tmp_path, name, fill, wave, duration):
    path = tmp_path / f"{name}.toml"
    path.write_text(TANK.format(name=name, fill=fill, wave=wave, duration=duration))
    return path


@pytest.mark.slow
def test_water_above_the_tank_top_is_detected_recorded_and_flagged(tmp_path, capsys):
    """18 m in the 20.87 m de Kat compartment, 6 m waves at 10.5 s: the water used to reach
    21.61 m with status "done". Now the run says when and where it first touched the top."""
    output = tmp_path / "lid.h5"
    assert main(["run", str(case_file(tmp_path, "lid", 18.0, 6.0, 100.0)), "-o",
                 str(output)]) == 0
    out = capsys.readouterr().out
    assert "status: done (unreliable: water reached the tank top" in out
    assert "UNRELIABLE: water reached the tank top (not modelled) first at t = " in out
    attributes = read_archive(output)["attributes"]
    assert attributes["status"].startswith("done (unreliable: water reached the tank top")
    assert "in a 20.87 m tank" in attributes["lid_contact"]
    assert attributes["volume_correction"] < VOLUME_CORRECTION_LIMIT


@pytest.mark.slow
def test_a_decay_the_volume_correction_dominated_is_flagged(tmp_path, capsys):
    """A 5 cm layer in the compartment: its bores on a thin layer make the correction hand back
    25 % of the water over 300 s (measured), five times the limit."""
    output = tmp_path / "thin.h5"
    assert main(["decay", str(case_file(tmp_path, "thin", 0.05, 2.0, 100.0)), "-o",
                 str(output)]) == 0
    out = capsys.readouterr().out
    assert "UNRELIABLE: the volume correction handed back" in out
    with h5py.File(output, "r") as archive:
        assert archive.attrs["volume_correction"] > VOLUME_CORRECTION_LIMIT
        assert "unreliable" in archive.attrs["status"] and archive.attrs["lid_contact"] == "none"


def test_reliable_runs_report_their_correction_and_stay_done(tmp_path, capsys):
    output = tmp_path / "d.h5"
    assert main(["decay", "dekat-4m", "--duration", "60", "-o", str(output)]) == 0
    out = capsys.readouterr().out
    assert "volume correction: " in out and "UNRELIABLE" not in out
    assert "centre-of-mass correction: " in out
    attributes = read_archive(output)["attributes"]
    assert attributes["status"] == "done"
    # the de Kat decays' correction takes 0.3-1.5 % of the water's sway load (measured)
    assert 1e-3 < attributes["centre_correction"] < CENTRE_CORRECTION_LIMIT


def test_trust_status_strings():
    assert Trust(0.01).status("done") == "done"
    assert Trust(0.2).status("done").startswith("done (unreliable: the volume correction "
                                                "handed back 20.0 %")
    # a capsize that leaned on the correction says so; failed and interrupted runs do not
    # carry a verdict to qualify
    assert Trust(0.2).status("capsized at t = 3 s").startswith(
        "capsized at t = 3 s (unreliable: the volume correction handed back 20.0 %")
    assert Trust(0.01).status("capsized at t = 3 s") == "capsized at t = 3 s"
    assert Trust(0.2).status("failed: NaN") == "failed: NaN"
    assert Trust(0.2).status("interrupted") == "interrupted"
    assert Trust(0.0, "water reached the tank top").reasons() == ["water reached the tank top"]
    # the centre-of-mass correction: judged when there is dynamic water, nan in the archive
    # when there is none
    assert Trust(0.0, centre_correction=0.049).status("done") == "done"
    assert Trust(0.0, centre_correction=0.2).reasons() == [
        "the centre-of-mass correction reached 20.0 % of the water's largest sway load "
        "(limit 5 %)"]
    assert Trust(0.0, centre_correction=float("nan")).reasons()      # never passes unseen
    none = Trust(0.0)
    assert not any("centre-of-mass" in line for line in none.summary_lines())
    assert math.isnan(none.attributes("done")["centre_correction"])
