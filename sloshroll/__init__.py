"""sloshroll: water that moves inside a rolling ship, solved with the ship.

The public face for scripts and notebooks; everything here is also importable from its home
(docs/architecture.md names them):

* ``load_case(name_or_path)``, ``with_overrides(case, section__key=value, ...)``: a built-in
  case by name or a TOML file, validated (``CaseError`` names the key, the value and what is
  allowed);
* ``run_decay(case, output=None)``, ``run_scenario(case, output=None)``: the coupled ship and
  its water, a roll decay or the case's own waves and flooding; a ``RunResult`` (history,
  trust, decay analysis or statistics), the HDF5 archive written as the run goes;
* ``run_sweep(point, points, output, ...)`` with ``rao_point_function(case, wave_height)``: an
  RAO sweep over wave periods, resumable, on worker processes; ``run_survival``: a survival
  sweep over significant wave heights and seeds;
* ``read_archive(path)``: every variable of an archive with its units and long name, and the
  root attributes.

Example::

    from sloshroll import load_case, read_archive, run_decay, with_overrides
    case = with_overrides(load_case("dekat-4m"), decay__duration_s=120.0)
    result = run_decay(case, output="decay.h5")
    print(result.status, result.decay.first_period)          # s
    roll = read_archive("decay.h5")["variables"]["roll"]      # values in rad, with units
"""
from coupling.case import CaseError, load_case, with_overrides
from coupling.results.archive import read_archive
from coupling.run.rao import rao_point_function
from coupling.run.scenario import RunResult, run_decay, run_scenario
from coupling.run.survival import run_survival
from coupling.run.sweep import SweepError, run_sweep

__all__ = ["CaseError", "RunResult", "SweepError", "load_case", "rao_point_function",
           "read_archive", "run_decay", "run_scenario", "run_survival", "run_sweep",
           "with_overrides"]
