"""The survival layer: the capsize criterion, a damaged run's outcomes, the binomial summary
and the ``sloshroll survival`` sweep (short, on two workers, resumed after an interruption)."""
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from coupling.case import load_case, with_overrides
from coupling.app.cli import main, outcome_lines
from coupling.run.analysis import outcome_attributes
from coupling.views.plotting import archive_figure, plt
from coupling.results.archive import read_archive
from coupling.survival import CapsizeCriterion, FloodRecord, flooding_outcomes
from coupling.survival.outcomes import capsize_time
from coupling.run.survival import run_survival
from coupling.survival.statistics import stored_curves, survival_attributes
from coupling.survival.summary import archive_rows, summarise, summary_table


def test_capsize_criterion_roll_beyond_30_degrees_at_once():
    """Stockholm Agreement criterion 1: any |roll| > 30 deg is a capsize, either side; 29.9 deg
    is not (exact thresholds, no tolerance)."""
    criterion = CapsizeCriterion()
    assert criterion.check(0.0, math.radians(29.9)) == ""
    assert criterion.check(0.1, math.radians(-29.9)) == ""
    reason = criterion.check(0.2, math.radians(-30.1))
    assert reason.startswith("capsized at t = 0.200 s") and "-30.1 deg" in reason


def test_capsize_criterion_mean_heel_over_three_minutes():
    """Criterion 2: the running mean over 180 s beyond 20 deg. A steady 21 deg heel with a
    +-8 deg roll (max 29 deg, never criterion 1) capsizes once a full window exists, at
    t = 180 s (0.1 s samples: the first sample at or after 180 s); 19 deg with the same roll
    never does; a +-25 deg roll about upright never does."""
    t = np.arange(0.0, 400.0, 0.1)
    roll = lambda mean: np.radians(mean + 8.0 * np.sin(2 * np.pi * t / 9.0))  # noqa: E731
    for mean, expected in ((21.0, 180.0), (19.0, None)):
        criterion = CapsizeCriterion()
        reasons = [(ti, criterion.check(ti, ri)) for ti, ri in zip(t, roll(mean))]
        hit = next((ti for ti, r in reasons if r), None)
        if expected is None:
            assert hit is None
        else:
            assert hit == pytest.approx(expected, abs=0.1 + 1e-9)
            assert "mean heel +2" in dict(reasons)[hit]
    criterion = CapsizeCriterion()
    assert not any(criterion.check(ti, ri) for ti, ri in zip(t, np.radians(25.0) * np.sin(t)))


def test_a_decay_from_beyond_30_degrees_runs_to_its_end(tmp_path):
    """The capsize criterion is a flooding run's, not a decay's: ``sloshroll decay`` of the
    damaged box barge (box-flooding: free ship, quasi-static wing and store, water entering
    through the damage) from 35 deg, beyond criterion 1's 30 deg, for 3 s runs to its end:
    status "done", the last record at 3 s, the first at exactly 35 deg, the roll beyond 30 deg
    for the first records (so a watching criterion would have stopped the run at t = 0, as
    ``CapsizeCriterion`` does on that first record), water in the wing at the end, no capsize
    in the outcomes and the criterion said not to be watched. Catches decays wired to the
    flooding runs' capsize stop (watch_capsize), which would end every decay from a large
    angle at its first step."""
    from coupling.results.archive import read_archive as read
    output = tmp_path / "decay35.h5"
    assert main(["decay", "box-flooding", "--roll0-deg", "35", "--duration", "3", "-o",
                 str(output)]) == 0
    archive = read(output)
    attributes, variables = archive["attributes"], archive["variables"]
    assert archive["complete"] and attributes["status"] == "done"
    time_s, roll = variables["time"]["values"], variables["roll"]["values"]
    assert variables["roll"]["units"] == "rad"
    assert time_s[0] == 0.0 and time_s[-1] == pytest.approx(3.0, abs=1e-9)
    assert roll[0] == math.radians(35.0)
    assert np.all(np.abs(roll[:4]) > math.radians(30.0))
    assert CapsizeCriterion().check(time_s[0], roll[0]).startswith("capsized at t = 0.000 s")
    wing = list(variables["compartment"]["values"]).index("wing")
    assert variables["compartment_volume"]["values"][-1][wing] > 0.0
    assert attributes["capsized"] == 0 and math.isnan(attributes["capsize_time_s"])
    assert attributes["capsize_criterion"].startswith("not watched (a decay")


def test_outcomes_of_a_synthetic_record():
    """A deck filling linearly to 300 m3 at t = 100 s and then holding it (deck 150 m2, so
    2 m), a hold at 50 m3, damage at 20 s, a 300 s run: the window is 160-300 s (the second
    half after the damage), the asymptotic height exactly 2 m (trapezoidal mean of a constant,
    rtol 1e-12), steady; with the deck still filling over the window the steady-state check
    fails and says why. Heel mean of a constant 3 deg: 3 deg."""
    t = np.arange(0.0, 300.01, 0.5)
    deck = np.clip((t - 20.0) / 80.0, 0.0, 1.0) * 300.0
    record = FloodRecord(("deck", "hold"), (True, False), (150.0, 40.0))
    for ti, di in zip(t, deck):
        record.append(ti, math.radians(3.0), (di, 50.0))
    out, steady = flooding_outcomes(record, "done", 20.0)
    assert out["outcome_window_start_s"] == pytest.approx(160.0)
    assert out["deck_water_height_asymptotic_m"] == pytest.approx(2.0, rel=1e-12)
    assert out["mean_heel_deg"] == pytest.approx(3.0, rel=1e-12)
    assert out["hold_water_volume_final_m3"] == 50.0 and out["capsized"] == 0
    assert math.isnan(out["time_to_capsize_s"]) and steady == ""
    filling = FloodRecord(("deck", "hold"), (True, False), (150.0, 40.0))
    for ti in t:
        filling.append(ti, 0.0, (ti, 0.0))           # still filling at 1 m3/s
    _, steady = flooding_outcomes(filling, "done", 20.0)
    assert steady.startswith("the water on deck had not settled")


ROLL_ON_ROLL_OFF = load_case("roro-s2")


def test_a_run_that_survives_less_than_msc141s_30_minutes_is_said_to_be_no_verdict():
    """The exposure after the damage is the record's end less the damage time (exact: 280 s
    of a 300 s record with the damage at 20 s); a survivor of less than MSC.141(76)'s 1800 s
    is flagged in the run's summary and archive, one of 1800 s or a capsize is not."""
    t = np.arange(0.0, 300.01, 0.5)
    record = FloodRecord(("deck",), (True,), (150.0,))
    for ti in t:
        record.append(ti, 0.0, (10.0,))
    out, _ = flooding_outcomes(record, "done", 20.0, minimum_exposure=1800.0)
    assert out["exposure_after_damage_s"] == 280.0
    lines = outcome_lines(out, ROLL_ON_ROLL_OFF)
    assert lines[0] == "  outcome: survived 280 s after the damage (t = 20 s)"
    assert lines[1] == ("  SHORT EXPOSURE: 280 s of exposure after the damage, under the 1800 s "
                        "a survival verdict needs (MSC.141(76): 30 min after the damage), so "
                        "surviving it is no verdict; give --duration 1820 or more")
    assert outcome_attributes(out, None)["short_exposure"].startswith("280 s of exposure")
    long_enough, _ = flooding_outcomes(record, "done", -1500.0, minimum_exposure=1800.0)
    assert long_enough["exposure_after_damage_s"] == 1800.0
    assert not any("SHORT" in line for line in outcome_lines(long_enough, ROLL_ON_ROLL_OFF))
    assert outcome_attributes(long_enough, None)["short_exposure"] == "none"
    # a damaged ship in calm water: its survival is not judged
    calm, _ = flooding_outcomes(record, "done", 20.0)
    assert calm["short_exposure"] == "none"
    capsized, _ = flooding_outcomes(record, "capsized at t = 300.000 s (roll 31 deg)", 20.0,
                                    minimum_exposure=1800.0)
    assert not any("SHORT" in line for line in outcome_lines(capsized, ROLL_ON_ROLL_OFF))


def test_outcomes_of_a_capsized_record():
    """Capsize at 80 s after damage at 20 s: time to capsize 60 s, the deck height before it
    the mean over the last 60 s (a constant 0.4 m), no steady-state verdict."""
    record = FloodRecord(("deck",), (True,), (100.0,))
    for ti in np.arange(0.0, 80.01, 0.5):
        record.append(ti, 0.1, (40.0,))
    status = "capsized at t = 80.000 s (roll +30.1 deg beyond 30 deg)"
    out, steady = flooding_outcomes(record, status, 20.0)
    assert capsize_time(status) == 80.0 and out["capsized"] == 1
    assert out["time_to_capsize_s"] == pytest.approx(60.0)
    assert out["deck_water_height_before_capsize_m"] == pytest.approx(0.4, rel=1e-12)
    assert steady == ""
    # the rule from the status; the side from the last roll (+: starboard down); towards the
    # damage when that is the damage's side
    assert out["capsize_rule"] == "roll" and out["capsize_heel_sign"] == 1
    assert math.isnan(out["capsize_towards_damage"])          # no damage side given
    assert flooding_outcomes(record, status, 20.0, damage_heel_sign=1)[0][
        "capsize_towards_damage"] == 1.0
    assert flooding_outcomes(record, status, 20.0, damage_heel_sign=-1)[0][
        "capsize_towards_damage"] == 0.0
    heel = "capsized at t = 80.000 s (mean heel -21.0 deg over the last 180 s beyond 20 deg)"
    assert flooding_outcomes(record, heel, 20.0)[0]["capsize_rule"] == "mean heel"
    vanishing = "capsized at t = 80.000 s (roll 41.0 deg beyond the vanishing angle 40.0 deg)"
    assert flooding_outcomes(record, vanishing, 20.0)[0]["capsize_rule"] == "vanishing angle"
    # a flagged capsize keeps its rule: the flag's reasons ("its mean height was ...", "(roll")
    # are not read as the rule
    flagged = (status + " (unreliable: the water on deck had not settled: its mean height "
               "was 0.035 m over 221-311 s (roll ...))")
    assert flooding_outcomes(record, flagged, 20.0)[0]["capsize_rule"] == "roll"
    heel_status = ("capsized at t = 80.000 s (mean heel -21.0 deg over the last "
                                  "180 s beyond 20 deg) (unreliable: beyond the vanishing angle)")
    assert flooding_outcomes(record, heel_status, 20.0)[0]["capsize_rule"] == "mean heel"
    assert capsize_time(heel_status) == 80.0
    survived = flooding_outcomes(record, "done", 20.0, damage_heel_sign=1)[0]
    assert survived["capsize_rule"] == "" and survived["capsize_heel_sign"] == 0
    assert math.isnan(survived["capsize_towards_damage"])


def test_summary_intervals_are_the_exact_binomial_ones():
    """Clopper-Pearson limits in closed form where they have one (Clopper & Pearson 1934):
    k = 0 of n: [0, 1 - (alpha/2)^(1/n)]; k = n: [(alpha/2)^(1/n), 1]; alpha = 0.05, n = 10:
    0.30850 and 0.69150 (rtol 1e-9: scipy's beta quantiles)."""
    rows = [{"significant_height_m": 1.0, "seed": s, "capsized": 0, "status": "done",
             "deck_water_height_asymptotic_m": 0.1 * s, "time_to_capsize_s": math.nan}
            for s in range(10)]
    rows += [{"significant_height_m": 3.0, "seed": s, "capsized": 1,
              "status": "capsized at t = 50.000 s (...)",
              "deck_water_height_asymptotic_m": 0.5, "time_to_capsize_s": 30.0 + s}
             for s in range(10)]
    low, high = summarise(rows)
    assert (low.runs, low.capsized, low.fraction, low.low) == (10, 0, 0.0, 0.0)
    assert low.high == pytest.approx(1.0 - 0.025 ** 0.1, rel=1e-9)
    assert low.deck_height == pytest.approx(0.45, rel=1e-12)
    assert high.low == pytest.approx(0.025 ** 0.1, rel=1e-9) and high.high == 1.0
    assert high.time_to_capsize == pytest.approx(34.5, rel=1e-12)
    assert math.isnan(high.deck_height_survivors)
    assert (low.unreliable, high.unreliable) == (0, 0)


def test_summary_counts_and_table_show_unreliable_realisations():
    """A realisation whose status carries the flag - a survivor's or a capsize's - is counted
    per height and named in the table; the capsize statistics still count it."""
    rows = [{"significant_height_m": 2.0, "seed": 1, "capsized": 1,
             "status": "capsized at t = 50.000 s (roll +30.1 deg beyond 30 deg) (unreliable: "
                       "the volume correction handed back 16.5 %)",
             "deck_water_height_asymptotic_m": 0.3, "time_to_capsize_s": 30.0},
            {"significant_height_m": 2.0, "seed": 2, "capsized": 0,
             "status": "done (unreliable: the water on deck had not settled)",
             "deck_water_height_asymptotic_m": 0.2, "time_to_capsize_s": math.nan},
            {"significant_height_m": 2.0, "seed": 3, "capsized": 0, "status": "done",
             "deck_water_height_asymptotic_m": 0.1, "time_to_capsize_s": math.nan}]
    (summary,) = summarise(rows)
    assert (summary.runs, summary.capsized, summary.unreliable) == (3, 1, 2)
    line = summary_table([summary])[1]
    assert line.endswith("(2 unreliable)"), line


@pytest.fixture(scope="module")
def short_case(tmp_path_factory):
    """roro-s2 with single-period radiation (no memory table to build), as a TOML file."""
    case = with_overrides(load_case("roro-s2"), ship__radiation="single-period")
    path = tmp_path_factory.mktemp("survival") / "roro-s2-short.toml"
    path.write_text(case.to_toml())
    return path


def _datasets(path):
    variables = read_archive(path)["variables"]
    return {name: np.asarray(v["values"]) for name, v in variables.items()}


@pytest.mark.slow
def test_survival_sweep_on_two_workers_resumes_after_an_interruption(short_case, tmp_path,
                                                                      capsys):
    """``sloshroll survival`` over 2 heights x 2 seeds of 30 s (the damage at 20 s) on two
    workers; the same sweep interrupted after its first finished realisation (Ctrl-C from
    the progress callback) and run again completes from its partial archive to the same
    datasets, bit for bit (determinism of the realisations). The outcome is known: all four
    survive (no rule can fire in 10 s after the damage at rolls under 1 deg), so a capsize or
    a failed row here is a bug, not chance."""
    from coupling.case import load_case as load
    output = tmp_path / "full.h5"
    assert main(["survival", str(short_case), "--hs", "1.5,3", "--seeds", "2", "--duration",
                 "30", "--min-exposure", "10", "--workers", "2", "-o", str(output)]) == 0
    text = capsys.readouterr().out
    assert "P(capsize)" in text and "95 % interval" in text
    # 10 s after the damage, accepted by --min-exposure 10, is said to be no verdict
    assert "SHORT EXPOSURE (--min-exposure 10): 10 s of exposure after the damage" in text
    attributes = read_archive(output)["attributes"]
    assert attributes["minimum_exposure_s"] == 10.0
    assert attributes["short_exposure"].startswith("10 s of exposure after the damage")
    full = _datasets(output)
    assert full["significant_height_m"].tolist() == [1.5, 1.5, 3.0, 3.0]
    assert full["seed"].tolist() == [1, 2, 1, 2]
    # The known outcome: every realisation survives its 10 s after the damage. The mean-heel
    # rule needs a 180 s window (the record is 30 s) and the roll rule 30 deg; the sea rolls
    # the ship at most 0.13-0.70 deg in these records (measured), asserted below 3 deg.
    assert full["status"].astype(str).tolist() == ["done"] * 4
    assert full["capsized"].tolist() == [0] * 4
    assert np.all(full["roll_max_deg"] < 3.0), full["roll_max_deg"]

    case = load(str(short_case))
    interrupted = tmp_path / "resumed.h5"

    def stop_after_first(done, total):
        if done == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_survival(case, [1.5, 3.0], 2, 30.0, interrupted, workers=2,
                     progress=stop_after_first, minimum_exposure=0.0)
    partial = interrupted.with_name(interrupted.name + ".partial")
    assert partial.exists() and not interrupted.exists()
    assert 1 <= read_archive(partial)["dimensions"]["realisation"] < 4
    run_survival(case, [1.5, 3.0], 2, 30.0, interrupted, workers=2, minimum_exposure=0.0)
    resumed = _datasets(interrupted)
    assert resumed.keys() == full.keys()
    for name in full:
        np.testing.assert_array_equal(resumed[name], full[name], err_msg=name)
    # The finished archives keep Hs_crit and the survival curves of their rows, the survivors
    # censored at the exposure (30 s less the damage at 20 s), the same after the resume.
    kept, again = read_archive(output)["attributes"], read_archive(interrupted)["attributes"]
    expected = survival_attributes(archive_rows(read_archive(output)["variables"]), 10.0)
    assert kept["exposure_s"] == 10.0
    heights, times, surviving, error = stored_curves(kept)
    assert heights.tolist() == [1.5, 3.0] and surviving.shape == error.shape == (2, times.size)
    assert times[0] == 0.0 and times[-1] == 10.0 and np.all(surviving[:, 0] == 1.0)
    for name, value in expected.items():
        np.testing.assert_array_equal(np.asarray(kept[name]), np.asarray(value), err_msg=name)
        np.testing.assert_array_equal(np.asarray(again[name]), np.asarray(value), err_msg=name)
    # The plot gains the survival curves' panel, its time axis in s after the damage.
    figure = archive_figure(output)
    try:
        assert len(figure.axes) == 3
        assert figure.axes[2].get_xlabel() == "time after the damage (s)"
    finally:
        plt.close(figure)


@pytest.mark.slow
def test_real_roro_survival_realisations_are_the_same_on_one_and_two_workers(tmp_path, capsys):
    """``sloshroll survival roro-s2`` as built in (radiation memory, the vehicle deck in 2-D
    shallow water, the quasi-static hold, the JONSWAP sea): two realisations (Hs 2.45 m, seeds
    1 and 2) of 40 s, the damage at 20 s, on one worker and on two. Every dataset of the two
    archives bit for bit (each realisation on its own process on two workers, both in turn in
    one on one). Both survive (20 s after the damage, rolls of 4.5 and 7.8 deg measured), water
    reached the hold (about 2,700 m3) and the deck (3.4 and 5.3 m3 at most), and the two seeds
    differ, so the data compared is the physics' and not one realisation twice. About 30 s.
    Catches a realisation that depends on what ran before it in the same process (a cache, a
    sea or sampling sequence not reseeded per realisation, a memory table built differently
    when read back) or on the worker count (threads)."""
    from test_sweep import assert_same_archive_data
    outputs = [tmp_path / f"workers{w}.h5" for w in (1, 2)]
    for workers, output in zip((1, 2), outputs):
        assert main(["survival", "roro-s2", "--hs", "2.45", "--seeds", "2", "--duration", "40",
                     "--min-exposure", "0", "--workers", str(workers), "-o", str(output)]) == 0
    capsys.readouterr()
    assert_same_archive_data(*outputs)
    rows = _datasets(outputs[0])
    assert rows["seed"].tolist() == [1, 2]
    assert rows["status"].astype(str).tolist() == ["done", "done"]
    assert np.all(rows["hold_water_volume_final_m3"] > 1000.0)
    assert np.all(rows["deck_water_volume_max_m3"] > 0.0)
    assert rows["roll_max_deg"][0] != rows["roll_max_deg"][1]


@pytest.mark.slow
def test_survival_sweep_on_a_local_dask_cluster_equals_the_process_pool_s(short_case,
                                                                          tmp_path):
    """The survival sweep of the short Ro-Ro case (two realisations of 21 s, the damage at
    20 s) on a dask.distributed local cluster of two worker processes, one thread each, and
    on the process pool of two workers: every dataset of the two archives bit for bit (both
    run each realisation in a spawned process of their own, with one BLAS thread). The dask
    archive's timing counts the cluster's two worker threads. About 40 s on a warm BEM cache
    (the pool's workers solve the sea's excitation table first, a minute or two)."""
    distributed = pytest.importorskip("distributed")
    from test_sweep import assert_consistent_timing, assert_same_archive_data
    case = load_case(str(short_case))
    pool, dask = tmp_path / "pool.h5", tmp_path / "dask.h5"
    run_survival(case, [2.0], 2, 21.0, pool, workers=2, minimum_exposure=0.0)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        run_survival(case, [2.0], 2, 21.0, dask, scheduler=client, minimum_exposure=0.0)
    assert_same_archive_data(pool, dask)
    rows = _datasets(dask)
    assert rows["seed"].tolist() == [1, 2]
    assert all(status.startswith("done") for status in rows["status"].astype(str))
    assert rows["roll_max_deg"][0] != rows["roll_max_deg"][1]
    assert_consistent_timing(read_archive(dask)["attributes"], 2, 2, 2)
    assert_consistent_timing(read_archive(pool)["attributes"], 2, 2, 2)


@pytest.mark.parametrize("arguments, message", [
    (["dekat-4m"], "needs a free ship with compartments and openings"),
    (["box-flooding"], "needs a JONSWAP sea"),
    (["roro-s2", "--seeds", "0"], "--seeds = 0"),
    (["roro-s2", "--hs", "3:1:0.5"], "--hs = '3:1:0.5'"),
    (["roro-s2", "--duration", "10"], "must exceed the damage time, 20 s"),
    # 5 s after the damage at 20 s: no survival verdict (MSC.141(76) asks 30 min after it)
    (["roro-s2", "--hs", "1:3:0.5", "--seeds", "4", "--duration", "25"],
     "--duration = 25 s: 5 s after the damage at 20 s, under the 1800 s"),
    (["roro-s2", "--duration", "1819"], "give --duration 1820 or more"),
    (["roro-s2", "--duration", "100", "--min-exposure", "-1"], "--min-exposure = -1 s"),
])
def test_survival_bad_input_is_one_line_and_exit_code_2(arguments, message, capsys):
    assert main(["survival", *arguments]) == 2
    error = capsys.readouterr().err.strip()
    assert message in error and len(error.splitlines()) == 1


def test_a_realisation_that_cannot_run_is_a_failed_row(short_case, monkeypatch):
    """A solver failure in one realisation gives a row with status "failed: ...", counted as
    failed and left out of the capsize fraction, instead of ending the sweep."""
    import coupling.run.scenario as scenario
    from sloshing import SloshingError
    from coupling.run.survival import survival_point

    def broken(case, output=None, check_panels=True):
        raise SloshingError("non-finite state at t = 31.000 s")

    monkeypatch.setattr(scenario, "run_scenario", broken)
    row = survival_point(short_case.read_text(), 60.0, (2.0, 7))
    assert row["status"] == "failed: non-finite state at t = 31.000 s"
    assert (row["significant_height_m"], row["seed"], row["capsized"]) == (2.0, 7, 0)
    ok = dict(row, status="done", capsized=1, deck_water_height_asymptotic_m=0.2,
              time_to_capsize_s=40.0)
    (summary,) = summarise([row, ok])
    assert (summary.runs, summary.failed, summary.capsized, summary.fraction) == (1, 1, 1, 1.0)


def _counting_point(folder, point):
    """A stand-in realisation (no physics): counts its calls in ``folder``; Hs 3 capsizes."""
    import os
    hs, seed = point
    (folder / f"{hs}-{seed}-{os.getpid()}-{len(list(folder.iterdir()))}").touch()
    capsized = hs >= 3.0
    return {"significant_height_m": hs, "seed": seed, "capsized": int(capsized),
            "status": "capsized at t = 50.000 s (roll +30.1 deg beyond 30 deg)" if capsized
            else "done"}


def test_a_resumed_survival_sweep_keeps_capsized_realisations(tmp_path):
    """Capsized rows are finished points: rerunning a finished sweep, or resuming one, runs
    nothing again (calls counted in files), whether a realisation survived or capsized."""
    from functools import partial
    from coupling.run.sweep import SURVIVAL_LAYOUT, SURVIVAL_POINT_VARIABLES, run_sweep
    from coupling.results.archive import Variable
    calls = tmp_path / "calls"
    calls.mkdir()
    variables = {**SURVIVAL_POINT_VARIABLES, "capsized": Variable("1", "capsized", kind="int"),
                 "status": Variable("", "status", kind="str")}
    points = [(1.0, 1), (1.0, 2), (3.0, 1), (3.0, 2)]
    arguments = dict(variables=variables, case="stand-in", fluid_model="none", workers=1,
                     layout=SURVIVAL_LAYOUT)
    run_sweep(partial(_counting_point, calls), points, tmp_path / "s.h5", **arguments)
    assert len(list(calls.iterdir())) == 4
    run_sweep(partial(_counting_point, calls), points, tmp_path / "s.h5", **arguments)
    assert len(list(calls.iterdir())) == 4


def test_a_realisation_ending_otherwise_is_failed_not_survived(short_case, monkeypatch):
    """A run that ends neither done nor capsized (here the hull left its hydrostatic range, as
    a sinking ship does) is a failed row, not a survivor."""
    from types import SimpleNamespace
    import coupling.run.scenario as scenario
    from coupling.run.survival import survival_point
    outcomes = {name: 0.0 for name in ("capsize_time_s", "time_to_capsize_s",
                                       "deck_water_height_asymptotic_m",
                                       "deck_water_height_before_capsize_m",
                                       "deck_water_volume_max_m3", "hold_water_volume_final_m3",
                                       "mean_heel_deg", "roll_max_deg",
                                       "capsize_towards_damage")}
    outcomes["capsized"] = outcomes["capsize_heel_sign"] = 0
    status = "left the hydrostatic range at t = 80.000 s"
    monkeypatch.setattr(scenario, "run_scenario", lambda case, output=None, check_panels=True: SimpleNamespace(
        outcomes=outcomes, statistics=None, trust=SimpleNamespace(volume_correction=0.0),
        status=status))
    row = survival_point(short_case.read_text(), 100.0, (2.0, 1))
    assert row["status"] == f"failed: {status}" and row["capsized"] == 0


def _children(pid):
    """The process ids of the children of process ``pid`` (Linux /proc)."""
    try:
        return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except OSError:
        return []


def _alive(pid):
    """Whether process ``pid`` exists and is not a zombie."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(") ", 1)[1][0] != "Z"
    except (OSError, IndexError):
        return False


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="reads children from /proc")
@pytest.mark.parametrize("stop, to_group, code", [(signal.SIGTERM, False, 143),
                                                  (signal.SIGINT, True, 130)])
def test_a_stopped_survival_sweep_stops_its_workers_at_once(short_case, tmp_path, stop,
                                                            to_group, code):
    """A survival sweep on two workers, each inside a 600 s realisation, stopped by SIGTERM to
    its own process (kill, a batch scheduler) or by SIGINT to its whole process group (Ctrl-C
    at a terminal): it exits with 128 + the signal's number and one line saying what was kept,
    and its workers are gone by then: no traceback from them, no leaked semaphores reported,
    stderr closed with the sweep's exit (the workers hold it too, so a worker still running
    would hold up the read below)."""
    output = tmp_path / "stopped.h5"
    process = subprocess.Popen(
        [sys.executable, "-m", "coupling.app.cli", "survival", str(short_case), "--hs", "1.5,3",
         "--seeds", "2", "--duration", "600", "--min-exposure", "0", "--workers", "2", "-o",
         str(output)],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    workers = []
    try:
        # the two workers and multiprocessing's resource tracker, once the sweep has started
        deadline = time.time() + 300
        while time.time() < deadline and not (output.with_name("stopped.h5.partial").exists()
                                               and len(_children(process.pid)) >= 3):
            time.sleep(0.2)
        time.sleep(3.0)                     # the workers are inside their first realisations
        workers = _children(process.pid)
        assert len(workers) >= 3
        if to_group:
            os.killpg(process.pid, stop)
        else:
            process.send_signal(stop)
        _, err = process.communicate(timeout=120)
    finally:
        # the resource tracker ends on its own once the sweep's process is gone
        grace = time.time() + 10.0
        while time.time() < grace and any(_alive(pid) for pid in workers):
            time.sleep(0.1)
        left = [pid for pid in workers if _alive(pid)]
        if process.poll() is None:
            process.kill()
            process.wait()
        for pid in left:                    # a failed run of this test leaves no orphans
            os.kill(pid, signal.SIGKILL)
    assert not left
    assert process.returncode == code, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sloshroll: interrupted ("), err
    assert "run the same command again (the same -o)" in lines[0]
    assert "Traceback" not in err and "leaked" not in err


# The main script of a sweep whose workers are slow to start: a spawned worker imports the main
# module (as __mp_main__) before its initializer runs, here marking that it is importing (with
# whether SIGINT is blocked in it) and waiting there, and marking a KeyboardInterrupt if one
# reaches it.
SLOW_STARTING_SWEEP = '''
import os, signal, sys, time
from pathlib import Path
folder = Path(sys.argv[1])
if __name__ == "__mp_main__":
    try:
        blocked = signal.SIGINT in signal.pthread_sigmask(signal.SIG_BLOCK, set())
        (folder / f"importing-{os.getpid()}").write_text("blocked" if blocked else "open")
        time.sleep(60.0)
    except KeyboardInterrupt:
        (folder / f"interrupted-{os.getpid()}").touch()
        raise
elif __name__ == "__main__":
    from coupling.run.sweep import _Executor
    try:
        with _Executor(2, None) as executor:
            list(executor.run(abs, [1, 2]))
    except KeyboardInterrupt:
        sys.exit(130)
'''


@pytest.mark.skipif(not hasattr(signal, "pthread_sigmask"), reason="POSIX signal masks")
def test_ctrl_c_while_a_sweep_worker_starts_does_not_reach_the_worker(tmp_path):
    """Ctrl-C (SIGINT to the process group) while a sweep's worker is still importing, before
    its initializer ignores SIGINT (seconds on a loaded machine: the stopped-sweep test above
    failed 1 run in 3 so, a worker's KeyboardInterrupt traceback in its stderr). The worker
    here waits inside that import, so the moment is certain: SIGINT is blocked in it there
    (the deterministic part: unblocked, a Ctrl-C raises in the worker unless the sweep's
    SIGTERM beats it), the sweep's process exits on the Ctrl-C (130), the worker never sees it
    (no KeyboardInterrupt marked, nothing on stderr) and is gone. Catches workers started
    without SIGINT blocked."""
    script = tmp_path / "slow_start.py"
    script.write_text(SLOW_STARTING_SWEEP)
    repository = Path(__file__).resolve().parents[1]
    environment = dict(os.environ, PYTHONPATH=os.pathsep.join(
        filter(None, [str(repository), os.environ.get("PYTHONPATH")])))
    process = subprocess.Popen(
        [sys.executable, str(script), str(tmp_path)], cwd=repository, env=environment,
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not list(tmp_path.glob("importing-*")):
            assert process.poll() is None, process.communicate()[1]
            time.sleep(0.1)
        os.killpg(process.pid, signal.SIGINT)
        _, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    # both workers start at once: one or both may be inside the import at the Ctrl-C
    markers = list(tmp_path.glob("importing-*"))
    assert markers and all(marker.read_text() == "blocked" for marker in markers)
    workers = [int(marker.name.split("-")[1]) for marker in markers]
    grace = time.time() + 10.0
    while time.time() < grace and any(_alive(worker) for worker in workers):
        time.sleep(0.1)
    left = [worker for worker in workers if _alive(worker)]
    for worker in left:
        os.kill(worker, signal.SIGKILL)
    if left:
        pytest.fail("a worker outlived its sweep")
    assert process.returncode == 130, err
    assert not list(tmp_path.glob("interrupted-*")) and err == "", err
