"""Free-surface animation of an archive: one GIF frame per surface snapshot (every n-th with
every=n), and one-line AnimationErrors for a suffix that cannot be written, mp4 without ffmpeg
and an archive without surface snapshots."""
import math

import matplotlib.animation as manimation
import pytest
from PIL import Image

from ship.constants import RHO_SEA

from coupling.case import case_hull, load_case, own_mass_and_kg
from coupling.views.animation import AnimationError, animate_archive
from coupling.results.archive import read_archive
from coupling.app.cli import main

# minutes of runs: the slow tests, run by CI as `pytest -m slow` (README)
pytestmark = pytest.mark.slow

SNAPSHOTS = 13          # 6 s at the decay's default snapshot_every_s = 0.5 s, both ends


def _gif_frames(path):
    with Image.open(path) as image:
        return image.n_frames


def test_one_gif_frame_per_snapshot(decay_archive, tmp_path):
    assert read_archive(decay_archive)["variables"]["surface"]["values"].shape[0] == SNAPSHOTS
    output = tmp_path / "decay.gif"
    assert animate_archive(decay_archive, output) == SNAPSHOTS
    assert _gif_frames(output) == SNAPSHOTS
    assert output.stat().st_size > 20_000        # 640 x 640 frames with a moving ship


def test_the_archive_keeps_the_loaded_draft_the_waterline_is_drawn_at(decay_archive):
    """Reference: the hull's own draft for the ship's mass plus its tank water (Archimedes,
    solved by the hull); the ship model floats at exactly that draft (rtol 1e-12: one solve)."""
    case = load_case("dekat-4m")
    mass = own_mass_and_kg(case)[0] + sum(t.mass_kg for t in case.tanks)
    draft = read_archive(decay_archive)["attributes"]["loaded_draft_m"]
    assert draft == pytest.approx(case_hull(case).draft(mass, RHO_SEA), rel=1e-12)


def test_every_second_snapshot_and_max_frames(decay_archive, tmp_path):
    output = tmp_path / "every2.gif"
    assert animate_archive(decay_archive, output, every=2) == math.ceil(SNAPSHOTS / 2)
    assert _gif_frames(output) == math.ceil(SNAPSHOTS / 2)
    assert animate_archive(decay_archive, output, max_frames=4) == 4
    assert _gif_frames(output) == 4


def test_frames_differ_as_the_ship_rolls(decay_archive, tmp_path):
    output = tmp_path / "frames.gif"
    animate_archive(decay_archive, output, max_frames=3)
    with Image.open(output) as image:
        first = image.convert("RGB").tobytes()
        image.seek(2)
        third = image.convert("RGB").tobytes()
    changed = sum(a != b for a, b in zip(first[::3], third[::3]))
    assert changed > 0.01 * len(first) / 3       # the hull and the tank moved, not just a title


def test_bad_suffix_names_the_allowed_ones(decay_archive, tmp_path):
    with pytest.raises(AnimationError, match=r"\.gif, \.mp4"):
        animate_archive(decay_archive, tmp_path / "decay.avi")


@pytest.mark.parametrize("keyword", [{"every": 0}, {"fps": 0}, {"max_frames": 0}])
def test_bad_counts(decay_archive, tmp_path, keyword):
    with pytest.raises(AnimationError, match=next(iter(keyword))):
        animate_archive(decay_archive, tmp_path / "decay.gif", **keyword)


def test_mp4_without_ffmpeg_says_gif_works(decay_archive, tmp_path):
    output = tmp_path / "decay.mp4"
    if manimation.writers.is_available("ffmpeg"):
        assert animate_archive(decay_archive, output, max_frames=2) == 2
        assert output.stat().st_size > 0
        return
    with pytest.raises(AnimationError) as error:
        animate_archive(decay_archive, output)
    message = str(error.value)
    assert "ffmpeg" in message and "not installed" in message and ".gif" in message
    assert "\n" not in message and not output.exists()


def test_archive_without_snapshots_says_which_can_be_animated(tmp_path):
    path = tmp_path / "quasi.h5"
    assert main(["decay", "dekat-4m", "--duration", "6", "--fluid", "quasi-static",
                 "-o", str(path)]) == 0
    output = tmp_path / "quasi.gif"
    with pytest.raises(AnimationError) as error:
        animate_archive(path, output)
    message = str(error.value)
    # the water's model is the reason, not the snapshot interval (0.5 s by default)
    assert "quasi-static" in message and "swe1d" in message and "snapshots" in message
    assert "snapshot_every_s" not in message
    assert not output.exists()
