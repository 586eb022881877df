"""Runs whose numerical safeguards carried real weight say so (coupling.dynamics.trust): in the
summary, in the archive's status and attributes, in RAO rows and their plot.

References: the tank's own height (water deeper than the tank is high cannot be, the lid is
not modelled), and the volume-correction threshold VOLUME_CORRECTION_LIMIT (documented in
coupling/dynamics/trust.py with the values measured on the de Kat cases).
"""
import math
import re

import h5py
import numpy as np
import pytest

from coupling.case import parse_case, with_overrides
from coupling.results.archive import read_archive
from coupling.app.cli import main
from coupling.run.scenario import run_decay, run_scenario
from coupling.dynamics.trust import CENTRE_CORRECTION_LIMIT, VOLUME_CORRECTION_LIMIT, Trust

TANK = """
name = "{name}"
[ship]
builtin = "dekat-tanker"
{ship}
[[tanks]]
breadth_m = 31.76
length_m = 82.5
height_m = 20.87
floor_above_keel_m = 5.2
fill_depth_m = {fill}
[fluid]
model = "swe1d"
{fluid}
[waves]
kind = "regular"
height_m = {wave}
period_s = 10.5
[run]
duration_s = {duration}
"""


def case_text(name, fill, wave, duration, fluid="", ship=""):
    return TANK.format(name=name, fill=fill, wave=wave, duration=duration, fluid=fluid,
                       ship=ship)


def case_file(tmp_path, name, fill, wave, duration, fluid="", ship=""):
    path = tmp_path / f"{name}.toml"
    path.write_text(case_text(name, fill, wave, duration, fluid, ship))
    return path


# 18 m in the 20.87 m de Kat compartment, 6 m regular waves at 10.5 s, 100 s (single-period
# coefficients: the regular wave's, and no radiation-memory tables to compute).
LID = {"name": "lid", "fill": 18.0, "wave": 6.0, "duration": 100.0,
       "ship": 'radiation = "single-period"'}
LID_STARTS = range(1, 9)
LID_CONTACT = re.compile(r"first at t = ([0-9.]+) s .*; deepest ([0-9.]+) m in a ([0-9.]+) m tank")


@pytest.mark.slow
def test_water_above_the_tank_top_is_detected_recorded_and_flagged(tmp_path, capsys):
    """The water used to reach 21.61 m in this run with status "done". Reference: the tank's
    height, 20.87 m (the lid is not modelled). Whether and when the water reaches it is a
    random-choice outcome, so over 8 sequence starts (measured): first contact at 47.10 s for
    every start, the deepest water 21.51 to 21.54 m (median 21.535 m), the volume correction
    0.0006 to 0.10 % (median 0.021 %). Asserted: every start flagged, its deepest water above
    the tank's height, the median above it by more than 0.3 m, first contacts within one wave
    period of each other, and no start's volume correction above the limit (the lid, not the
    sampling, makes the run unreliable). The command line's run (start 1) says when and where
    in its summary and archive. Catches a lid watch that looks at the wrong depth (the fill, a
    mean) or at one record only, a verdict lost on the way to the user, and an outcome that
    depends on the draw."""
    base = parse_case(case_text(**LID))
    deepest, first = [], []
    for start in LID_STARTS:
        trust = run_scenario(with_overrides(base, fluid__sequence_start=start)).trust
        contact = LID_CONTACT.search(trust.lid_contact)
        assert contact is not None and trust.status("done").startswith(
            "done (unreliable: water reached the tank top")
        assert trust.volume_correction < VOLUME_CORRECTION_LIMIT
        first.append(float(contact.group(1)))
        deepest.append(float(contact.group(2)))
        assert float(contact.group(3)) == pytest.approx(20.87)
    assert min(deepest) > 20.87 and np.median(deepest) > 20.87 + 0.3
    assert max(first) - min(first) < 10.5
    output = tmp_path / "lid.h5"
    assert main(["run", str(case_file(tmp_path, **LID)), "-o", str(output)]) == 0
    out = capsys.readouterr().out
    assert "status: done (unreliable: water reached the tank top" in out
    assert "UNRELIABLE: water reached the tank top (not modelled) first at t = " in out
    attributes = read_archive(output)["attributes"]
    assert attributes["status"].startswith("done (unreliable: water reached the tank top")
    assert "in a 20.87 m tank" in attributes["lid_contact"]
    assert attributes["volume_correction"] < VOLUME_CORRECTION_LIMIT


# A 5 cm layer in the compartment rolled from 10 deg: the water runs to the low side as a thin
# wedge on a dry floor, where the random choice's sampling moves water the correction then
# hands back. Coarse and short (32 cells, 20 s), and with single-period coefficients (no
# radiation-memory tables to compute), so that 20 sequence starts stay cheap.
THIN = {"name": "thin", "fill": 0.05, "wave": 2.0, "duration": 100.0, "fluid": "cells = 32",
        "ship": 'radiation = "single-period"'}
THIN_DECAY_S = 20.0
THIN_STARTS = range(1, 21)


def test_a_thin_layer_decay_leans_on_the_volume_correction_for_every_start():
    """What the volume correction hands back on the thin layer is a random-choice statistic:
    over 20 sequence starts, median 96 % of the water, range 69 to 164 % (measured), against
    the limit VOLUME_CORRECTION_LIMIT of 5 %. The verdict must not depend on the draw: the
    median above five times the limit and the smallest of the 20 above the limit (measured
    14 times it), and every start's status marked unreliable. Catches a trust check that
    divides by the wrong volume, keeps only the last step's correction instead of the net, or
    judges the clipped volume instead, and a thin-layer sampling gone quiet."""
    base = parse_case(case_text(**THIN))
    fractions = []
    for start in THIN_STARTS:
        result = run_decay(with_overrides(base, fluid__sequence_start=start,
                                          decay__duration_s=THIN_DECAY_S))
        fractions.append(result.trust.volume_correction)
        assert result.trust.status("done").startswith(
            "done (unreliable: the volume correction handed back")
    assert np.median(fractions) > 5 * VOLUME_CORRECTION_LIMIT
    assert min(fractions) > VOLUME_CORRECTION_LIMIT


def test_a_decay_the_volume_correction_dominated_is_flagged(tmp_path, capsys):
    """The thin-layer decay above through the command line (its first sequence start, 71 %
    handed back): the summary, the archive's status and attributes say it is unreliable, and
    that the water never reached the lid. Catches a verdict lost between the run and what the
    user reads."""
    output = tmp_path / "thin.h5"
    assert main(["decay", str(case_file(tmp_path, **THIN)), "--duration", str(THIN_DECAY_S),
                 "-o", str(output)]) == 0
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
