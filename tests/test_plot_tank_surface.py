"""``sloshroll plot`` of a swe1d archive: the tank water surface panel (ship-fixed frame, the
tank's walls, one curve per chosen snapshot labelled with its time and roll) and ``--times``.

Reference: the archive itself - the curves must be the archive's ``surface`` snapshots at the
snapshots nearest to the times asked, raised by the tank floor height of the archive's case, on
its ``cell`` centres. Compared to round-off (rtol 0, atol 1e-12 m: the panel adds one float to
each depth read from the same file, nothing else)."""
import re

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from coupling.case import parse_case  # noqa: E402
from coupling.app.cli import main  # noqa: E402
from coupling.results.archive import read_archive  # noqa: E402
from coupling.views.plotting import SURFACE_PANEL_TITLE, archive_figure  # noqa: E402

CURVE = re.compile(r"^t = ([0-9.]+) s, roll ([+-][0-9.]+) deg$")


def _surface_axes(figure):
    found = [ax for ax in figure.get_axes() if ax.get_title() == SURFACE_PANEL_TITLE]
    assert len(found) == 1, [ax.get_title() for ax in figure.get_axes()]
    return found[0]


def _curves(ax):
    """(time s, roll deg, line) of every labelled snapshot curve."""
    out = []
    for line in ax.get_lines():
        match = CURVE.match(line.get_label())
        if match:
            out.append((float(match.group(1)), float(match.group(2)), line))
    return out


def test_the_panel_draws_the_archive_snapshots_at_the_times_asked(decay_archive, capsys):
    data = read_archive(decay_archive)
    v = data["variables"]
    snapshot_times = v["time_snapshot"]["values"]
    surface, cell = v["surface"]["values"], v["cell"]["values"]
    tank = parse_case(data["attributes"]["case"]).tanks[0]
    asked = [0.0, 2.2, 4.9]
    figure = archive_figure(decay_archive, asked)
    try:
        ax = _surface_axes(figure)
        curves = _curves(ax)
        assert len(curves) == len(asked)
        for t, (shown_t, shown_roll, line) in zip(asked, curves):
            k = int(np.argmin(np.abs(snapshot_times - t)))
            assert shown_t == pytest.approx(snapshot_times[k], abs=0.05)   # label: 0.1 s
            np.testing.assert_allclose(line.get_xdata(), cell, rtol=0, atol=1e-12)
            np.testing.assert_allclose(line.get_ydata(), tank.floor_above_keel_m + surface[k],
                                       rtol=0, atol=1e-12)
            roll = np.degrees(np.interp(snapshot_times[k], v["time"]["values"],
                                        v["roll"]["values"]))
            assert shown_roll == pytest.approx(roll, abs=0.005)                # label: 0.01 deg
        # the first snapshot is the release at the case's 10 deg
        assert curves[0][1] == pytest.approx(10.0, abs=0.005)
        # the walls: a line through both tank sides, down to the floor
        half = 0.5 * tank.breadth_m
        walls = [line for line in ax.get_lines() if line.get_label().startswith("tank")]
        assert len(walls) == 1
        assert set(np.round(walls[0].get_xdata(), 9)) == {round(tank.center_y_m - half, 9),
                                                          round(tank.center_y_m + half, 9)}
        assert min(walls[0].get_ydata()) == pytest.approx(tank.floor_above_keel_m)
        assert "(m" in ax.get_xlabel() and "(m)" in ax.get_ylabel()
    finally:
        plt.close(figure)


def test_default_is_a_few_evenly_spaced_snapshots_and_the_cli_writes_it(decay_archive, tmp_path,
                                                                        capsys):
    times = read_archive(decay_archive)["variables"]["time_snapshot"]["values"]
    figure = archive_figure(decay_archive)
    try:
        shown = [t for t, _, _ in _curves(_surface_axes(figure))]
    finally:
        plt.close(figure)
    expected = times[np.unique(np.round(np.linspace(0, times.size - 1, 4)).astype(int))]
    np.testing.assert_allclose(shown, expected, rtol=0, atol=0.05)
    output = tmp_path / "surface.png"
    assert main(["plot", str(decay_archive), "--times", "1,3", "-o", str(output)]) == 0
    assert output.stat().st_size > 50_000
    assert f"figure: {output}" in capsys.readouterr().out


@pytest.mark.parametrize("times, shown", [("6.5", "span 0 to 6 s"), ("-1,2", "span 0 to 6 s"),
                                          ("1,x", "--times = '1,x'")])
def test_times_outside_the_snapshots_is_one_line_and_exit_2(decay_archive, tmp_path, capsys, times,
                                                            shown):
    # "--times=..." keeps a leading minus from being read as an option
    assert main(["plot", str(decay_archive), f"--times={times}",
                 "-o", str(tmp_path / "x.png")]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sloshroll: error:"), captured.err
    assert shown in lines[0], lines[0]
    assert "Traceback" not in captured.err
    assert not (tmp_path / "x.png").exists()
