"""``sloshroll animate`` of swe2d decks and flooding runs: the deck's depth map beside the
rolling section, the hull drawn from its offsets, and refusals that say why an archive cannot
be animated and what would make it so.

References: the archive itself - each map's colour field at a frame is the archived depth of
that snapshot (compared exactly: the map only transposes it); the hull's midship section from
``coupling.case.case_hull`` turned by the frame's roll about G (the animation's own formula,
Y = y cos(phi) - (z - vcg) sin(phi), Z = vcg + y sin(phi) + (z - vcg) cos(phi); atol 1e-9 m
on coordinates of ~25 m: a rotation in float64)."""
import math

import numpy as np
import pytest
from PIL import Image

from conftest import DEKAT_4M_CASE
from coupling.app.cli import main
from coupling.case import case_hull, parse_case, with_overrides
from coupling.results.archive import read_archive
from coupling.run.scenario import run_decay, run_scenario
from coupling.views.animation import AnimationError, animate_archive, animation_scene
from coupling.views.plotting import plt

from test_deck_views import small_box


@pytest.fixture(scope="module")
def two_decks(tmp_path_factory):
    path = tmp_path_factory.mktemp("anim") / "box-run.h5"
    run_scenario(small_box(("swe2d", "swe2d"), duration=6.0), path)
    return path


def test_a_flooding_run_animates_with_each_deck_map_beside_the_section(two_decks, tmp_path):
    v = read_archive(two_decks)["variables"]
    count = v["time_snapshot"]["values"].size                   # 0, 2, 4, 6 s
    scene = animation_scene(two_decks)
    try:
        assert scene.frames == count
        maps = scene.artists["maps"]
        assert sorted(maps) == ["store", "wing"]
        for frame in range(count):
            scene.update(frame)
            for k, name in enumerate(("wing", "store")):
                ax, mesh = maps[name]
                expected = v[f"compartment_depth_{k}"]["values"][frame].T
                np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(
                    expected.shape), expected)
                assert ax.get_xlabel() == "x, forward of G (m)"
                assert name in ax.get_title()
        labels = [p.get_label() for p in scene.artists["section"].patches]
        assert "wing (mean along x)" in labels and "store (mean along x)" in labels
    finally:
        plt.close(scene.figure)
    output = tmp_path / "run.gif"
    assert main(["animate", str(two_decks), "-o", str(output)]) == 0
    with Image.open(output) as image:
        assert image.n_frames == count


def test_a_swe2d_decay_animates_its_tank_deck(tmp_path, capsys):
    path = tmp_path / "deck.h5"
    assert main(["decay", "dekat-4m", "--fluid", "swe2d", "--duration", "1", "-o",
                 str(path)]) == 0
    scene = animation_scene(path)
    try:
        assert list(scene.artists["maps"]) == ["tank"] and scene.frames == 3
    finally:
        plt.close(scene.figure)


def test_the_hull_is_drawn_from_its_offsets(tmp_path):
    case = parse_case(DEKAT_4M_CASE.replace('builtin = "dekat-tanker"',
                                            'builtin = "dekat-tanker"\nhull = "dekat-tanker"'))
    path = tmp_path / "tanker.h5"
    run_decay(with_overrides(case, decay__duration_s=1.0), path)
    hull = case_hull(case)
    areas = [0.5 * abs(np.dot(s[:, 0], np.roll(s[:, 1], -1)) -
                       np.dot(s[:, 1], np.roll(s[:, 0], -1))) for s in hull.sections]
    midship = np.asarray(hull.sections[int(np.argmax(areas))])
    assert len(midship) > 4                       # a hull section, not the box's 4 corners
    v = read_archive(path)["variables"]
    scene = animation_scene(path)
    try:
        scene.update(1)
        roll = float(np.interp(v["time_snapshot"]["values"][1], v["time"]["values"],
                               v["roll"]["values"]))
        c, s, vcg = math.cos(roll), math.sin(roll), case.ship.vcg_m
        y, dz = midship[:, 0], midship[:, 1] - vcg
        expected = np.column_stack((y * c - dz * s, vcg + y * s + dz * c))
        drawn = scene.artists["hull"].get_xy()[:len(midship)]
        np.testing.assert_allclose(drawn, expected, rtol=0, atol=1e-9)
        assert scene.artists["hull"].get_label() == "hull midship section from offsets"
    finally:
        plt.close(scene.figure)


def _refusal(path, tmp_path):
    with pytest.raises(AnimationError) as error:
        animate_archive(path, tmp_path / "x.gif")
    message = str(error.value)
    assert "\n" not in message and not (tmp_path / "x.gif").exists()
    return message


def test_refusals_say_why(tmp_path):
    quasi = tmp_path / "quasi.h5"
    assert main(["decay", "dekat-4m", "--duration", "1", "--fluid", "quasi-static",
                 "-o", str(quasi)]) == 0
    message = _refusal(quasi, tmp_path)
    assert "quasi-static" in message and "swe1d" in message and "swe2d" in message
    assert "snapshot_every_s" not in message          # its interval was never the reason
    box = tmp_path / "box.h5"
    run_scenario(with_overrides(small_box(("swe2d", "quasi-static"), duration=1.0),
                                run__snapshot_every_s=0.0), box)
    message = _refusal(box, tmp_path)
    assert "run.snapshot_every_s = 0 s" in message and "'wing' (swe2d)" in message
