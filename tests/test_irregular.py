"""Irregular seas: record statistics against the spectral prediction of a linear roll, the wave
elevation record and the statistics attributes of a JONSWAP run, too few components refused,
the spectra in the plot."""
import math

import matplotlib
import numpy as np
import pytest
from scipy.integrate import quad

from coupling.views import plotting
from coupling.results.archive import read_archive
from coupling.case import CaseError, parse_case, with_overrides
from coupling.app.cli import main
from coupling.run.record import STATISTICS_ATTRIBUTES
from coupling.run.scenario import run_decay, run_scenario
from ship import GZCurve, RollModel, Sea, simulate_roll
from ship.statistics import TRANSIENT_PERIODS, record_statistics, response_statistics
from ship.waves import jonswap_spectrum

# ---- the statistics of a linear 1-DOF roll in a JONSWAP sea ---------------------------------
# (I + A) phi'' + B phi' + C phi = X zeta(t): the moment is X times the wave elevation at G,
# so the roll's transfer function per metre of wave is X H(omega), H = 1 / (C - I w^2 + i B w).
TN, ZETA, INERTIA = 12.0, 0.1, 1.0e10          # s, -, kg m2: a tanker-like roll
OMEGA_N = 2.0 * math.pi / TN
STIFFNESS = INERTIA * OMEGA_N ** 2
HS, TP = 3.0, 11.0                              # m, s: the peak near the roll resonance


def _damping(zeta):
    return 2.0 * zeta * math.sqrt(STIFFNESS * INERTIA)


MOMENT_PER_M = 0.01 * STIFFNESS                 # N m/m: about 5 deg significant roll


def _transfer(omega, zeta=ZETA):
    """|X H(omega)| (rad/m) of the 1-DOF roll."""
    return MOMENT_PER_M / np.abs(STIFFNESS - INERTIA * omega ** 2 + 1j * _damping(zeta) * omega)


def _predicted_significant_deg(zeta=ZETA):
    """4 sqrt(m0) (deg) of the response spectrum |X H|^2 S_JONSWAP over the Sea's band
    0.2..5 omega_p (Price & Bishop, Probabilistic Theory of Ship Dynamics, 1974, ch. 6: the
    response spectrum of a linear system is |H|^2 times the input spectrum)."""
    omega_p = 2.0 * math.pi / TP
    m0 = quad(lambda w: _transfer(w, zeta) ** 2 * jonswap_spectrum(w, HS, TP), 0.2 * omega_p,
              5.0 * omega_p, points=[OMEGA_N], limit=400)[0]
    return 4.0 * math.degrees(math.sqrt(m0))


@pytest.fixture(scope="module")
def linear_roll():
    """An hour of the seeded linear roll, RK4 at 0.1 s (ship.roll.simulate_roll, the pattern of
    coupling.run.rao.linear_roll_point), with its statistics against the wave record."""
    sea = Sea.jonswap(HS, peak_period=TP, seed=1, components=400)
    heel = np.linspace(0.0, 1.0, 11)
    displacement, g = 1e5, 9.81
    model = RollModel(INERTIA, _damping(ZETA), 0.0, displacement,
                      GZCurve(heel, STIFFNESS / (displacement * g) * heel), g)
    amplitudes = MOMENT_PER_M * sea.amplitudes
    history = simulate_roll(model, 0.0, 0.0, 0.1, 3600.0, lambda t, roll, rate: float(
        np.cos(sea.omegas * t + sea.phases) @ amplitudes))
    assert history.status == "done"
    roll, wave = response_statistics(history.time, np.degrees(history.roll),
                                     sea.elevation(0.0, history.time), "roll", "deg",
                                     peak_period=TP)
    return sea, history, roll, wave


def test_linear_roll_significant_amplitude_matches_the_spectral_prediction(linear_roll):
    # Reference: 4 sqrt(m0) of |X H|^2 S (Price & Bishop 1974, ch. 6). Tolerance 5 %: an hour
    # (3240 s analysed) of a response of bandwidth 2 zeta omega_n = 0.1 rad/s holds about 50
    # independent samples of its variance, a standard error of about 3 % on m0, 1.5 % on
    # sqrt(m0); four seeds gave -2.0 %, +1.5 %, +2.3 %, +1.3 %. 400 components place about 20
    # inside the resonance, so the discrete sea's own m0 is within 1 % of the integral.
    _, history, roll, _ = linear_roll
    predicted = _predicted_significant_deg()
    assert roll.significant_height == pytest.approx(predicted, rel=0.05)
    assert roll.significant_amplitude == pytest.approx(0.5 * roll.significant_height, rel=1e-12)
    # The check can fail: 30 % more damping predicts 12 % less roll, outside the tolerance.
    assert abs(roll.significant_height / _predicted_significant_deg(1.3 * ZETA) - 1.0) > 0.05
    # m0 estimates the variance of the analysed record, but not as its plain mean square: the
    # Hann segments weight the record's first and last half-segments less, and with a
    # correlation time 1 / (zeta omega_n) = 19 s those parts differ. 10 %: measured 5.9 %
    # (seed 1) and 1.7 % (seed 2).
    analysed = np.degrees(history.roll[history.time >= roll.start])
    assert roll.m0 == pytest.approx(np.var(analysed), rel=0.10)
    assert roll.maximum == pytest.approx(np.max(np.abs(analysed)), rel=1e-12)
    # The default transient: 5 peak periods (55 s) is less than 10 % of the hour (360 s).
    assert roll.start == pytest.approx(360.0, abs=0.1)


def test_linear_roll_rao_estimate_is_the_transfer_function(linear_roll):
    # Reference: |X H(omega)| in deg/m. Tolerance 10 %: the record is noise free (the roll is a
    # linear function of the wave), so the ratio errs only by the Welch resolution
    # (2 pi / 810 s = 0.008 rad/s) against the 0.1 rad/s resonance and by the transient's
    # remainder; measured within 4.5 % on four seeds.
    _, _, roll, wave = linear_roll
    band = np.isfinite(roll.rao)
    assert np.sum(band) > 20 and roll.rao_units == "deg/m"
    assert roll.omega[band].min() < OMEGA_N < roll.omega[band].max()
    expected = np.degrees(_transfer(roll.omega[band]))
    assert np.allclose(roll.rao[band], expected, rtol=0.10)
    # Where the wave spectrum is below 1 % of its peak there is no estimate.
    assert np.all(np.isnan(roll.rao[wave.spectrum <= 0.01 * wave.spectrum.max()]))


def test_wave_record_significant_height_is_the_seas(linear_roll):
    # Reference: 4 sqrt(sum a_i^2 / 2) of the components (their variance). Tolerance 5 %: the
    # 3240 s record against a sea of bandwidth ~0.3 rad/s holds ~150 independent samples of the
    # variance (4 % on m0, 2 % on Hs).
    sea, _, _, wave = linear_roll
    assert wave.significant_height == pytest.approx(
        4.0 * math.sqrt(np.sum(sea.amplitudes ** 2) / 2.0), rel=0.05)
    assert wave.units == "m" and wave.rao is None


def test_statistics_refuse_short_or_uneven_records():
    t = np.arange(100) * 0.5
    with pytest.raises(ValueError, match="at least 64"):
        record_statistics(t, np.sin(t), peak_period=5.0)      # 25 s of transient of 49.5 s
    with pytest.raises(ValueError, match="uniform"):
        record_statistics(np.r_[t, 60.0], np.r_[np.sin(t), 0.0])


# ---- a sloshroll run of a short JONSWAP case ------------------------------------------------
JONSWAP_CASE = """
name = "jonswap-short"
[ship]
builtin = "dekat-tanker"
[run]
duration_s = 200.0
time_step_s = 0.1
[waves]
kind = "jonswap"
significant_height_m = 2.0
peak_period_s = 10.0
components = {components}
seed = 3
"""


@pytest.fixture(scope="module")
def jonswap_archive(tmp_path_factory):
    folder = tmp_path_factory.mktemp("jonswap")
    case = folder / "jonswap.toml"
    case.write_text(JONSWAP_CASE.format(components=100))
    output = folder / "run.h5"
    assert main(["run", str(case), "-o", str(output)]) == 0
    return case, output


def test_jonswap_run_writes_the_wave_elevation_and_the_statistics(jonswap_archive):
    case_path, output = jonswap_archive
    data = read_archive(output)
    variables, attributes = data["variables"], data["attributes"]
    wave = variables["wave_elevation"]
    assert wave["units"] == "m" and "G's calm position" in wave["long_name"]
    # Reference: the Sea's own elevation at Y = 0 (ship.waves.Sea.elevation) at the record
    # times, ramped up from calm over the case's waves.ramp_periods (3) peak periods as the
    # run's sea is; the archive holds it to rounding.
    time = variables["time"]["values"]
    sea = Sea.jonswap(2.0, peak_period=10.0, seed=3, components=100).ramped(3 * 10.0)
    assert np.allclose(wave["values"], sea.elevation(0.0, time), rtol=0, atol=1e-12)
    for name in STATISTICS_ATTRIBUTES:
        assert math.isfinite(attributes[name]), name
    assert "4 sqrt(m0)" in attributes["statistics"]
    # The attributes are the statistics of the archive's own records after the transient
    # (5 peak periods, 50 s, is more than 10 % of 200 s).
    assert attributes["statistics_start_s"] == pytest.approx(TRANSIENT_PERIODS * 10.0)
    roll = record_statistics(time, np.degrees(variables["roll"]["values"]), peak_period=10.0)
    assert attributes["roll_significant_amplitude_deg"] == pytest.approx(
        roll.significant_amplitude, rel=1e-12)
    after = time >= attributes["statistics_start_s"] - 1e-6
    assert attributes["roll_max_deg"] == pytest.approx(
        np.degrees(np.max(np.abs(variables["roll"]["values"][after]))), rel=1e-12)
    assert attributes["heave_max_m"] == pytest.approx(
        np.max(np.abs(variables["heave"]["values"][after])), rel=1e-12)
    # The measured Hs of a 150 s record of a 2 m sea: within 25 % (about 15 wave periods, a
    # standard error near 10 % on Hs).
    assert attributes["wave_significant_height_m"] == pytest.approx(2.0, rel=0.25)
    # The run's result carries the same numbers (a run is deterministic).
    result = run_scenario(parse_case(case_path.read_text()))
    assert result.statistics_error == ""
    assert result.statistics["roll"].significant_amplitude == \
        attributes["roll_significant_amplitude_deg"]
    assert result.statistics["heave"].significant_amplitude == \
        attributes["heave_significant_amplitude_m"]
    assert result.statistics["wave"].significant_height == attributes["wave_significant_height_m"]


def test_regular_runs_record_the_wave_but_calm_runs_and_decays_do_not(tmp_path):
    case = parse_case(JONSWAP_CASE.format(components=100).replace('"jonswap"', '"regular"'))
    case = with_overrides(case, run__duration_s=5.0)
    result = run_scenario(case, tmp_path / "regular.h5")
    data = read_archive(tmp_path / "regular.h5")
    assert "wave_elevation" in data["variables"] and result.statistics is None
    assert "roll_max_deg" not in data["attributes"]
    calm = with_overrides(case, waves__kind="none")
    run_scenario(calm, tmp_path / "calm.h5")
    assert "wave_elevation" not in read_archive(tmp_path / "calm.h5")["variables"]
    jonswap = with_overrides(case, waves__kind="jonswap", decay__duration_s=5.0)
    run_decay(jonswap, tmp_path / "decay.h5")
    assert "wave_elevation" not in read_archive(tmp_path / "decay.h5")["variables"]


def test_too_short_a_jonswap_run_says_why_it_has_no_statistics(tmp_path):
    case = with_overrides(parse_case(JONSWAP_CASE.format(components=100)), run__duration_s=10.0)
    result = run_scenario(case, tmp_path / "short.h5")
    assert result.statistics is None and "at least 64" in result.statistics_error
    assert read_archive(tmp_path / "short.h5")["attributes"]["statistics"].startswith(
        "not computed")


# ---- too few components ----------------------------------------------------------------------
def test_too_few_jonswap_components_are_refused_in_one_line(tmp_path, capsys):
    case = tmp_path / "few.toml"
    case.write_text(JONSWAP_CASE.format(components=49))
    assert main(["run", str(case), "-o", str(tmp_path / "out.h5")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "waves.components = 49" in err[0] and "50..10000" in err[0]
    assert "repeat" in err[0]
    with pytest.raises(CaseError, match="waves.components = 49"):
        parse_case(JONSWAP_CASE.format(components=49))
    assert parse_case(JONSWAP_CASE.format(components=50)).waves.components == 50
    # Regular waves do not use the components: any count in 1..10000 still loads.
    regular = JONSWAP_CASE.format(components=1).replace('"jonswap"', '"regular"')
    assert parse_case(regular).waves.components == 1


# ---- the plot ----------------------------------------------------------------------------------
def test_plot_of_a_jonswap_run_has_the_spectra(jonswap_archive, tmp_path, monkeypatch):
    _, output = jonswap_archive
    figures = []
    close = plotting.plt.close
    monkeypatch.setattr(plotting.plt, "close", lambda figure: figures.append(figure))
    png = plotting.plot_archive(output, tmp_path / "run.png")
    assert png.stat().st_size > 20_000
    figure = figures[0]
    axes = [ax for sub in figure.subfigs for ax in sub.axes]
    labels = {ax.get_ylabel(): ax for ax in axes}
    # The time series stay as they were (roll, motion of G, water moment) ...
    assert {"roll (deg)", "motion of G (m)", "water roll moment (MN m)"} <= set(labels)
    # ... with the wave trace and the three spectra below, frequency in rad/s, units labelled.
    assert "wave elevation\nat G (m)" in labels
    for label in ("wave elevation spectrum (m² s/rad)", "roll spectrum (deg² s/rad)",
                  "heave spectrum (m² s/rad)"):
        ax = labels[label]
        assert ax.get_xlabel() == "frequency (rad/s)"
        line = ax.get_lines()[0]
        assert np.max(line.get_ydata()) > 0.0
    close(figure)
    assert isinstance(figure, matplotlib.figure.Figure)
