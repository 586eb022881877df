"""Deck water seen from above: the depth snapshots every shallow-water flooding compartment
leaves in a run's archive (several at once, a fixed rig's too) and the top-view maps of
``sloshroll plot --times`` for swe2d decks of flooding runs and decays.

References: the compartment's own volume bookkeeping (``compartment_volume``) against the
snapshot's depths times the cell area, which must agree to round-off for the conservative
scheme (rtol 1e-12: a sum of a few dozen cells, the bookkeeping a running sum of the same
flows); the archive itself for the maps - each panel's colour field is the archived depth at
the snapshot nearest the time asked (compared exactly: the panel only transposes the array)."""
import numpy as np
import pytest

from coupling.app.cli import main
from coupling.case import parse_case
from coupling.results.archive import read_archive
from coupling.run.scenario import run_scenario
from coupling.views.plotting import archive_figure, plt

from test_flooding_swe import raw_case, toml_of

SNAPSHOT_EVERY_S = 2.0


def small_box(models, duration=10.0, cells=8, cells_x=4):
    """box-flooding with its two compartments on small shallow-water grids (``models``: the
    wing's and the store's), run for ``duration`` s with snapshots every SNAPSHOT_EVERY_S."""
    raw = raw_case("box-flooding")
    for compartment, model in zip(raw["compartments"], models):
        compartment["model"] = model
        if model.startswith("swe"):
            compartment["cells"] = cells
        if model == "swe2d":
            compartment["cells_x"] = cells_x
    raw["run"].update(duration_s=duration, snapshot_every_s=SNAPSHOT_EVERY_S)
    return parse_case(toml_of(raw))


@pytest.fixture(scope="module")
def two_decks(tmp_path_factory):
    path = tmp_path_factory.mktemp("decks") / "box-run.h5"
    run_scenario(small_box(("swe2d", "swe2d")), path)
    return path


@pytest.fixture(scope="module")
def one_deck(tmp_path_factory):
    """The Ro-Ro layout in small: one swe2d compartment (the wing), the other quasi-static."""
    path = tmp_path_factory.mktemp("deck") / "wing-run.h5"
    run_scenario(small_box(("swe2d", "quasi-static")), path)
    return path


def test_every_swe2d_compartment_keeps_its_deck_snapshots(two_decks):
    data = read_archive(two_decks)
    v = data["variables"]
    t, snapshot_time = v["time"]["values"], v["time_snapshot"]["values"]
    # atol 1e-9 s: the loop's time is a running sum of its steps (rounding ~1e-14 s)
    np.testing.assert_allclose(snapshot_time, np.arange(0.0, 10.0 + 1e-9, SNAPSHOT_EVERY_S),
                               rtol=0, atol=1e-9)
    rows = [int(np.argmin(np.abs(t - s))) for s in snapshot_time]
    case = parse_case(data["attributes"]["case"])
    for k, compartment in enumerate(case.compartments):
        name = f"compartment_depth_{k}"
        assert v[name]["dims"] == ("time_snapshot", f"compartment_x_{k}", f"compartment_y_{k}")
        assert v[name]["units"] == "m" and repr(compartment.name) in v[name]["long_name"]
        x, y = v[f"compartment_x_{k}"]["values"], v[f"compartment_y_{k}"]["values"]
        assert v[f"compartment_x_{k}"]["units"] == v[f"compartment_y_{k}"]["units"] == "m"
        assert (x.size, y.size) == (4, 8)
        assert compartment.x_min_m < x[0] and x[-1] < compartment.x_max_m
        assert compartment.y_min_m < y[0] and y[-1] < compartment.y_max_m
        depth = v[name]["values"]
        volume = depth.sum(axis=(1, 2)) * (x[1] - x[0]) * (y[1] - y[0])
        assert volume[-1] > 1.0                       # both compartments took water in
        np.testing.assert_allclose(volume, v["compartment_volume"]["values"][rows, k],
                                   rtol=1e-12, atol=1e-12)


def test_a_fixed_rig_keeps_its_swe2d_snapshots(tmp_path):
    raw = raw_case("bucket-drain")
    raw["compartments"][0].update(model="swe2d", cells=8, cells_x=4)
    raw["run"].update(duration_s=4.0, snapshot_every_s=1.0)
    path = tmp_path / "bucket.h5"
    run_scenario(parse_case(toml_of(raw)), path)
    v = read_archive(path)["variables"]
    np.testing.assert_allclose(v["time_snapshot"]["values"], [0.0, 1.0, 2.0, 3.0, 4.0], rtol=0,
                               atol=1e-9)
    assert v["compartment_depth"]["values"].shape == (5, 4, 8)
    assert v["compartment_depth"]["dims"] == ("time_snapshot", "x", "y")


def _maps(figure):
    """{panel title: the panel's mesh} of the deck maps of ``figure``."""
    found = {}
    for ax in figure.axes:
        meshes = [c for c in ax.collections if hasattr(c, "get_array")]
        if ax.get_title() and meshes:
            found[ax.get_title()] = (ax, meshes[0])
    return found


@pytest.mark.parametrize("archive, spaces", [("two_decks", ("wing", "store")),
                                             ("one_deck", ("wing",))])
def test_plot_times_draws_one_map_per_time_per_deck(archive, spaces, request):
    path = request.getfixturevalue(archive)
    v = read_archive(path)["variables"]
    asked = [2.0, 5.9, 10.0]
    shown = [2.0, 6.0, 10.0]                 # the nearest snapshots
    figure = archive_figure(path, asked)
    try:
        maps = _maps(figure)
        assert sorted(maps) == sorted(f"{space}, t = {t:.1f} s" for space in spaces
                                      for t in shown)
        names = {"wing": 0, "store": 1}
        for title, (ax, mesh) in maps.items():
            space, t = title.split(", t = ")
            name = "compartment_depth" if len(spaces) == 1 else \
                f"compartment_depth_{names[space]}"
            i = int(np.argmin(np.abs(v["time_snapshot"]["values"] - float(t[:-2]))))
            np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(
                v[name]["values"][i].T.shape), v[name]["values"][i].T)
            assert ax.get_xlabel() == "x, forward of G (m)"
            assert ax.get_aspect() == 1.0
        bars = [ax for ax in figure.axes if ax.get_ylabel() == "water depth above the floor (m)"]
        assert len(bars) == len(spaces)                 # one colour bar per deck
        assert any(ax.get_ylabel() == "y, to port of G (m)" for ax, _ in maps.values())
    finally:
        plt.close(figure)


def test_cli_plot_times_of_a_flooding_run(one_deck, tmp_path, capsys):
    output = tmp_path / "maps.png"
    assert main(["plot", str(one_deck), "--times", "4,8", "-o", str(output)]) == 0
    assert output.stat().st_size > 20_000
    capsys.readouterr()
    assert main(["plot", str(one_deck), "--times", "30", "-o", str(output)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "span 0 to 10 s" in lines[0], lines


def test_a_swe2d_decay_names_its_tank_in_every_map(tmp_path, capsys):
    path = tmp_path / "deck.h5"
    assert main(["decay", "dekat-4m", "--fluid", "swe2d", "--duration", "2", "-o",
                 str(path)]) == 0
    figure = archive_figure(path, [0.0, 1.0])
    try:
        assert sorted(_maps(figure)) == ["tank, t = 0.0 s", "tank, t = 1.0 s"]
    finally:
        plt.close(figure)


def test_times_without_any_snapshots_says_how_to_get_them(tmp_path, capsys):
    path = tmp_path / "box.h5"
    run_scenario(small_box(("quasi-static", "quasi-static"), duration=1.0), path)
    assert main(["plot", str(path), "--times", "1", "-o", str(tmp_path / "x.png")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "run.snapshot_every_s" in lines[0], lines
