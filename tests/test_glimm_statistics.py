"""Glimm statistics judged over sequence starts: a volume kept without the correction is a random
variable of the van der Corput sequence, so a test states its median and its range over 20
starts (sequence_start = 1..20), never one draw.

Here: test_glimm2d.py's rolling deck (``rolling_deck``) without the correction, against the
bound of a few cells' worth of its waves, |dV| < 1 % of the volume (what the correction hands
back on the same deck is judged in test_glimm2d.py::test_rolling_deck_glimm_hands_back_sampling_noise_only).
"""
import numpy as np
import pytest

from test_glimm2d import rolling_deck

STARTS = range(1, 21)
BOUND = 0.01      # of the volume: a few cells' worth of a 0.1 m wave over 173 m^3 (test_glimm2d)


def rolling_deck_volume_changes():
    """Relative volume change of the rolling deck (48 x 24 cells, 0.6 m, rolled and pitched,
    8 s) without the correction, per sequence start."""
    changes = []
    for start in STARTS:
        solver, h, u, v, motion = rolling_deck(volume_correction=False, sequence_start=start)
        volume = solver.volume(h)
        h1, _, _ = solver.run(h, u, v, 8.0, motion)
        assert solver.volume_added == 0.0
        changes.append(solver.volume(h1) / volume - 1.0)
    return np.array(changes)


@pytest.fixture(scope="module")
def deck_changes():
    return rolling_deck_volume_changes()


def test_rolling_deck_median_volume_change_without_correction(deck_changes):
    # Measured over starts 1-20: median +0.42 %.
    assert abs(np.median(deck_changes)) < BOUND


@pytest.mark.xfail(strict=True, reason="known Glimm defect: the single-sequence bound of "
                   "test_glimm2d (|dV| < 1 %) does not hold for every start: over starts 1-20 "
                   "the volume change is +0.42 % median, range [-1.36 %, +1.28 %]")
def test_rolling_deck_volume_change_without_correction_over_every_start(deck_changes):
    assert np.max(np.abs(deck_changes)) < BOUND, (deck_changes.min(), deck_changes.max())
