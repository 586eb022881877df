"""sloshroll validate: the check builders' thresholds on synthetic rows, the exit code's reading of
known failures, and validate --quick (the whole validation suite on short runs) with every check
named and each known failure's measured number inside a stated band, so that a fix of the physics
behind a known failure fails here (and the band, the check's known flag and validation/README.md
get updated) instead of passing unnoticed."""
import json

import pytest

import coupling.validation.suite as suite
from coupling.app.cli import main
from coupling.validation.suite import (KNOWN_1M_PERIOD, KNOWN_4M_RAO_EDGES, KNOWN_16M_PERIOD,
                                       Check, decay_checks, rao_checks)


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


def _decay_row(case, model, period, periods=(10.0, 10.0, 10.0, 10.0), after_two=5.0,
               peaks=(10.0, 8.0, 6.0, 5.0, 4.0, 3.0)):
    return {"case": case, "model": model, "period_s": period, "periods_s": list(periods),
            "amplitude_after_two_cycles_deg": after_two, "peaks_deg": list(peaks)}


def _by_observation(checks, start):
    (check,) = [c for c in checks if c.observation.startswith(start)]
    return check


def test_the_known_failures_checks_pass_on_the_published_behaviour():
    """The three checks that fail today (validation/README.md) on synthetic rows at the edges of
    their thresholds: a 16 m period 0.51 s longer than intact passes and 0.49 s fails (band
    0.5-1.5 s); a 1 m decay whose periods fall from 11 s passes, the measured 9.67 s rising to
    9.99 s fails; a 4 m tank RAO below intact everywhere passes, one at 1.0 of intact (the check
    says "at or above") fails. Every failure keeps its documented known flag and every pass
    says "pass". Catches an inverted or shifted threshold, or a known flag moved to another
    check, which the suite's run alone cannot tell from the physics."""
    def rows(shift, one_m_periods):
        return [_decay_row("dekat-intact", "frozen", 10.0),
                _decay_row("dekat-16m", "oscillator", 10.0 + shift),
                _decay_row("dekat-1m", "swe1d", 10.5, one_m_periods, after_two=4.0),
                _decay_row("dekat-1m", "quasi-static", 12.0, after_two=6.0),
                _decay_row("dekat-4m", "swe1d", 11.8, (10.9, 12.9, 11.7, 11.7), after_two=1.6),
                _decay_row("dekat-4m", "quasi-static", 10.7, after_two=5.6)]
    good = decay_checks(rows(0.51, (11.0, 10.8, 10.5, 10.2)))
    bad = decay_checks(rows(0.49, (9.67, 9.95, 9.77, 9.99)))
    assert len(good) == len(bad) == 7
    for start, known in (("16 m: natural period", KNOWN_16M_PERIOD),
                         ("1 m: period falling", KNOWN_1M_PERIOD)):
        assert _by_observation(good, start).verdict == "pass", start
        assert _by_observation(bad, start).verdict == f"FAIL (known: {known})", start
    assert all(c.passed for c in good)
    assert [c.passed for c in bad].count(False) == 2
    intact = _rows({8.5: 1.9, 10.0: 7.2, 12.0: 2.5})
    for tank, verdict in (({8.5: 1.8, 10.0: 2.2, 12.0: 2.4}, "pass"),
                          ({8.5: 1.9, 10.0: 2.2, 12.0: 2.4},
                           f"FAIL (known: {KNOWN_4M_RAO_EDGES})")):
        checks = rao_checks({("dekat-intact", "frozen", 2.0): intact,
                             ("dekat-4m", "swe1d", 2.0): _rows(tank)})
        assert _by_observation(checks, "4 m, H = 2 m: ... over the whole range").verdict \
            == verdict


@pytest.mark.parametrize("checks, code, verdicts", [
    ([Check("a", "1", True), Check("b", "2", False, known="README")], 0,
     ["pass", "FAIL (known: README)"]),
    ([Check("a", "1", True), Check("b", "2", False)], 1, ["pass", "FAIL"]),
    ([Check("a", "1", True), Check("b", "2", True, known="README")], 0, ["pass", "pass"]),
])
def test_validate_exit_code_counts_only_unexpected_failures(monkeypatch, tmp_path, capsys,
                                                            checks, code, verdicts):
    """The table and exit code of ``sloshroll validate`` for given checks (the suite's runs
    replaced): a documented failure leaves the exit code 0, an undocumented one makes it 1, and a
    known check that passes is a pass. Catches a known failure counted as unexpected (every
    validate would fail) or an unexpected one counted as known (a new failure would pass)."""
    monkeypatch.setattr(suite, "validate", lambda folder, quick=False, workers=None: checks)
    assert main(["validate", "--quick", "-o", str(tmp_path)]) == code
    lines = capsys.readouterr().out.splitlines()
    assert [line.rsplit("  [", 1)[1] for line in lines[2:-1]] == [v + "]" for v in verdicts]
    known = sum(v.startswith("FAIL (known") for v in verdicts)
    assert lines[-1] == (f"{verdicts.count('pass')} passed, {known} known failures, "
                         f"{len(verdicts) - verdicts.count('pass') - known} unexpected failures")


# ---- validate --quick --------------------------------------------------------------------------

# Every check the quick suite makes, by the start of its observation: True passes, else the
# known failure's reference (validation/README.md).
QUICK_CHECKS = {
    "intact: roll period ~10 s": True,
    "16 m: natural period ~1 s longer than intact": KNOWN_16M_PERIOD,
    "1 m: more damping than the quasi-static model": True,
    "4 m: very fast decay over the first two cycles": True,
    "1 m: monotonic decay": True,
    "1 m: period falling from ~11 s toward 10 s": KNOWN_1M_PERIOD,
    "4 m: period growing after the first cycle": True,
    "4 m, H = 2 m: the water acts as a well-tuned anti-roll tank": True,
    "4 m, H = 2 m: ... over the whole range, below intact at every period": KNOWN_4M_RAO_EDGES,
    "H = 2 m: heave falls as the fluid mass grows": True,
    "Glimm solver rings at the shallow-water first-mode period": True,
    "the shallow-water solver rings too fast for deep fills": True,
}


def _known_failure(check, reference):
    assert not check.passed, (
        f"the known failure {check.observation!r} now passes ({check.measured}): the physics "
        "moved; update validation/README.md, the check's known flag in "
        "coupling/validation/suite.py and this test's band")
    assert check.known == reference


@pytest.mark.slow
def test_validate_quick_passes_and_its_known_failures_stay_in_their_bands(tmp_path, capsys,
                                                                           monkeypatch):
    """``sloshroll validate --quick`` once (about 60-90 s): exit code 0, the table, the figures;
    every check by name, the passing ones passing, and each known failure failing with its
    number inside a band (numbers from the suite's own summaries, not the rounded table):

    * 16 m, oscillator (deterministic, no random choice): the period's excess over intact,
      measured +0.462 s (the full suite's 300 s decays: +0.47 s, validation/README.md); band
      0.43 to 0.50 s: the upper edge is the check's own 0.5 s (reaching it, the check passes and
      this test fails), the lower edge 0.03 s down, 3x the 0.01 s between the 60 s and 300 s
      records. Catches the oscillator losing its fixed part's impulsive roll inertia (-0.09 s,
      a past bug, validation/README.md) as well as a fix.
    * 1 m, swe1d (random choice): the first period, against the observed ~11 s (the check wants
      > 10.5 s, then falling), measured 9.669 s; over sequence starts 1-10 of the same 60 s
      decay median 9.669 s, range 9.659-9.673 s. Band 9.62-9.72 s: +-0.05 s, 3x the range over
      starts. The fourth period exceeds the first (rising, not falling) by +0.326 s median,
      range 0.318-0.336 s over the same starts; band 0.26-0.40 s (+-0.07 s, 4x the range).
    * 4 m, swe1d, H 2 m: the RAO over intact at the quick grid's ends, where the ship-tank modes
      lift it (validation/README.md, de Kat RAOs): over sequence starts 1-10, 8.5 s median 1.409
      (range 1.406-1.417), 12 s median 1.191 (1.184-1.208); bands the median +-5 %, the quick
      sweep's steady-state tolerance on each point (tolerance 0.05): 1.34-1.48 and 1.13-1.25;
      exactly the periods 8.5 and 12 s at or above intact (10 s: 0.31 of it).
    """
    captured = []
    validate = suite.validate

    def capturing(*args, **kwargs):
        captured.extend(validate(*args, **kwargs))
        return captured

    monkeypatch.setattr(suite, "validate", capturing)
    assert main(["validate", "--quick", "-o", str(tmp_path), "--workers", "1"]) == 0
    out = capsys.readouterr().out
    assert "0 unexpected failures" in out
    observations = [c.observation for c in captured]
    assert len(observations) == len(QUICK_CHECKS)
    checks = {start: _by_observation(captured, start) for start in QUICK_CHECKS}
    for start, expected in QUICK_CHECKS.items():
        if expected is True:
            assert checks[start].passed, (start, checks[start].measured)
        else:
            _known_failure(checks[start], expected)
        assert f"{checks[start].measured}  [{checks[start].verdict}]" in out, start

    decays = {(r["case"], r["model"]): r
              for r in json.loads((tmp_path / "decays" / "summary.json").read_text())}
    shift = (decays[("dekat-16m", "oscillator")]["period_s"]
             - decays[("dekat-intact", "frozen")]["period_s"])
    assert 0.43 <= shift < 0.50, shift
    periods = decays[("dekat-1m", "swe1d")]["periods_s"]
    assert 9.62 <= periods[0] <= 9.72, periods
    assert 0.26 <= periods[3] - periods[0] <= 0.40, periods

    raos = {(t["case"], t["model"]): {r["period"]: r for r in t["rows"]}
            for t in json.loads((tmp_path / "raos" / "rao_summary.json").read_text())}
    intact, tank = raos[("dekat-intact", "frozen")], raos[("dekat-4m", "swe1d")]
    ratio = {p: tank[p]["roll_rao_deg_per_m"] / intact[p]["roll_rao_deg_per_m"] for p in tank}
    assert sorted(ratio) == [8.5, 10.0, 12.0]
    assert 1.34 <= ratio[8.5] <= 1.48 and 1.13 <= ratio[12.0] <= 1.25, ratio
    assert [p for p in sorted(ratio) if ratio[p] >= 1.0] == [8.5, 12.0], ratio
    whole_range = checks["4 m, H = 2 m: ... over the whole range, below intact at every period"]
    assert whole_range.observation.endswith("(periods run: 8.5-12 s (3 periods))")
    assert whole_range.measured.endswith("at or above intact at 8.5, 12 s")
    for figure in ("dekat_decays.png", "dekat_raos.png", "sloshing_period.png"):
        assert (tmp_path / figure).stat().st_size > 10_000
