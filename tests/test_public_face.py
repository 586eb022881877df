"""The public face ``sloshroll``: each name is the very object of its home (no second copy to
drift), and the README's example runs through it."""
import math

import sloshroll
from coupling.case import load_case, with_overrides
from coupling.results.archive import read_archive
from coupling.run.scenario import run_decay, run_scenario
from coupling.run.sweep import run_sweep


def test_every_public_name_is_its_homes_object():
    homes = {"load_case": load_case, "with_overrides": with_overrides,
             "read_archive": read_archive, "run_decay": run_decay,
             "run_scenario": run_scenario, "run_sweep": run_sweep}
    for name, obj in homes.items():
        assert getattr(sloshroll, name) is obj
    assert set(sloshroll.__all__) >= set(homes)
    assert all(hasattr(sloshroll, name) for name in sloshroll.__all__)


def test_a_short_decay_through_the_public_face(tmp_path):
    """A 2 s decay of the built-in intact tanker: the archive holds the roll it started from
    (decay.roll0_deg, to rounding of the stored float: rtol 1e-12)."""
    case = sloshroll.with_overrides(sloshroll.load_case("dekat-intact"), decay__duration_s=2.0)
    result = sloshroll.run_decay(case, output=tmp_path / "decay.h5")
    roll = sloshroll.read_archive(tmp_path / "decay.h5")["variables"]["roll"]
    assert roll["units"] == "rad"
    assert math.isclose(roll["values"][0], math.radians(case.decay.roll0_deg), rel_tol=1e-12)
    assert result.history.time[-1] > 1.9
