"""Plot details: the RAO figure's title gives the wave height, a decay's figure has its roll
extinction curve, the draining bucket's figure gives the drain times it is validated by (and
no panels of zeros), the quick validation's decay axes end with the data, and the RAO progress
lines count the periods the refining sweep actually runs.

References: a linear damped oscillation phi0 exp(-zeta w t) cos(w_d t), whose half-cycle
decrement over the mean amplitude is 2 (1 - q) / (1 + q), q = exp(-pi zeta / sqrt(1 - zeta^2))
(exactly linear: b = 0); the bucket's archived level, interpolated linearly at the published
heads (the test's own crossing times); the archives themselves."""
import io
import json
import math

import numpy as np

from coupling.app import cli
from coupling.case import load_case
from coupling.results.archive import (ArchiveWriter, PERIOD_DIMENSION, RAO_VARIABLES,
                                      TIME_DIMENSION, TIME_VARIABLES, read_archive)
from coupling.run.scenario import run_scenario
from coupling.validation import figures
from coupling.views.plotting import EXTINCTION_TITLE, archive_figure, plt

from test_flooding_runs import PUBLISHED_LEVELS, crossing_times


def test_the_rao_title_gives_the_wave_height(tmp_path):
    path = tmp_path / "rao.h5"
    with ArchiveWriter(path, dimension=PERIOD_DIMENSION, variables=RAO_VARIABLES, case="",
                       fluid_model="swe1d", sequence_start=1,
                       attributes={"scenario": "rao", "wave_height_m": 2.0}) as archive:
        for period in (8.0, 10.0, 12.0):
            archive.append(period=period, roll_rao_deg_per_m=1.0, roll_rao_per_slope=1.0,
                           heave_rao=0.9, wave_height=2.0, steepness=0.02, status="done")
    figure = archive_figure(path)
    try:
        assert "regular beam waves H = 2 m" in figure._suptitle.get_text()
    finally:
        plt.close(figure)


def _decay_archive(path, zeta=0.03, period=10.0, roll0=math.radians(10.0)):
    omega = 2 * math.pi / period
    t = np.arange(0.0, 80.0 + 1e-9, period / 400)
    roll = roll0 * np.exp(-zeta * omega * t) * np.cos(omega * math.sqrt(1 - zeta ** 2) * t)
    zero = np.zeros_like(t)
    with ArchiveWriter(path, dimension=TIME_DIMENSION, variables=TIME_VARIABLES, case="",
                       fluid_model="frozen", sequence_start=1,
                       attributes={"scenario": "decay"}) as archive:
        archive.append(time=t, roll=roll, roll_rate=zero, sway=zero, heave=zero,
                       fluid_roll_moment=zero, fluid_volume=zero)


def test_a_decay_figure_has_its_roll_extinction_curve(tmp_path):
    zeta = 0.03
    path = tmp_path / "decay.h5"
    _decay_archive(path, zeta)
    figure = archive_figure(path)
    try:
        (ax,) = [ax for ax in figure.axes if ax.get_title() == EXTINCTION_TITLE]
        assert ax.get_xlabel() == "mean roll amplitude phi_m of a half cycle (deg)"
        assert ax.get_ylabel() == "decrement dphi per\nhalf cycle (deg)"
        points, fit = ax.get_lines()
        q = math.exp(-math.pi * zeta / math.sqrt(1 - zeta ** 2))
        # rtol 2e-3: the peaks are found on a record sampled 400 times a period (parabolic
        # interpolation) and lie off the cosine's extrema by the damping's phase
        np.testing.assert_allclose(points.get_ydata() / points.get_xdata(),
                                   2 * (1 - q) / (1 + q), rtol=2e-3)
        assert len(points.get_xdata()) >= 10
        assert "a = " in fit.get_label() and "1/rad" in fit.get_label()
    finally:
        plt.close(figure)


def test_the_bucket_figure_gives_its_drain_times_and_no_panels_of_zeros(tmp_path):
    path = tmp_path / "bucket.h5"
    case = load_case("bucket-drain")
    run_scenario(case, path)
    v = read_archive(path)["variables"]
    opening = case.openings[0]
    head = v["compartment_level"]["values"][:, 0] - opening.center_z_above_keel_m
    expected = crossing_times(v["time"]["values"], head, PUBLISHED_LEVELS)
    figure = archive_figure(path)
    try:
        labels = [ax.get_ylabel() for ax in figure.axes]
        assert "heel, trim (deg)" not in labels            # the rig is held upright
        assert "air gauge\npressure (kPa)" not in labels   # the bucket is open to the air
        level = figure.axes[0]
        (marks,) = [line for line in level.get_lines()
                    if line.get_label() == "bucket: drain times (listed)"]
        # the same interpolation of the same records: atol 1e-12 s
        np.testing.assert_allclose(sorted(marks.get_xdata()), expected, rtol=0, atol=1e-12)
        (listing,) = [text.get_text() for text in level.texts]
        for target, time in zip(PUBLISHED_LEVELS, expected):
            assert f"{target:.3g} m at {time:.2f} s" in listing
    finally:
        plt.close(figure)


def test_the_quick_validation_decay_axes_end_with_the_data(tmp_path, monkeypatch):
    _decay_archive(tmp_path / "intact.h5")
    (tmp_path / "summary.json").write_text(json.dumps(
        [{"case": "dekat-intact", "model": "swe1d", "archive": "intact.h5"}]))
    drawn = []
    monkeypatch.setattr(figures, "_save", lambda figure, output, dpi: drawn.append(figure))
    figures.decay_figure(tmp_path, tmp_path / "decays.png")
    try:
        assert drawn[0].axes[0].get_xlim() == (0.0, 80.0)     # 80 s of data, not 120 s
    finally:
        plt.close(drawn[0])


def test_rao_progress_counts_the_periods_the_refinement_adds(monkeypatch):
    err = io.StringIO()
    monkeypatch.setattr(cli.sys, "stderr", err)
    bar, progress = cli._sweep_bar(3, "periods", "case RAO (swe1d)")
    for done in (1, 2, 3):
        progress(done, 3)
    for done in range(4, 12):                      # the refinement adds 8 periods
        progress(done, 11)
    bar.close()
    lines = err.getvalue().strip().splitlines()
    assert "+8 periods (refined), 11 in all" in lines[3]
    assert lines[-1].endswith("100 % (11 of 11 periods)")
