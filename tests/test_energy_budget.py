"""The energy budget of a coupled run (coupling.dynamics.coupled.CoupledShip.energies,
coupling.run.analysis.energy_budget): energy at the start plus the waves' work = what the ship's
damping took out + what the water dissipated + what is left.

References: energy conservation. Water that moves with the ship as a rigid block (frozen)
dissipates nothing, so its share must vanish to the accuracy of the budget's own quadrature
(the trapezoid over 0.05 s steps of the damping power: measured 5e-8 of the start energy over
300 s with single-period coefficients, 2.5e-6 with radiation memory, whose force is not a
smooth function of the step; atol 1e-4 of it, still 100 times below the 1 % a real dissipation
of interest would show). In regular waves the waves' work enters the same way (measured
2.7e-6 of that work over 120 s; atol 1e-4 of it). Shallow water at 4 m, resonant, dissipates in
bores a share of the order of the ship's (the reason for its fast decay): more than 20 % of the
start energy over 300 s (measured 54 %, the ship's damping 46 %).
"""
import pytest

from conftest import DEKAT_4M_CASE
from coupling.case import parse_case, with_overrides
from coupling.run.analysis import energy_budget
from coupling.run.scenario import run_decay, run_scenario
from coupling.results.archive import read_archive

CASE = parse_case(DEKAT_4M_CASE.replace('builtin = "dekat-tanker"',
                                        'builtin = "dekat-tanker"\nradiation = "single-period"'))


def closes(budget):
    return (budget["initial"] + budget["wave_work"]
            - budget["ship_damping"] - budget["water"] - budget["final"])


def test_rigid_water_dissipates_nothing_and_the_ship_takes_it_all(tmp_path):
    case = with_overrides(CASE, fluid__model="frozen", decay__duration_s=300.0)
    result = run_decay(case, tmp_path / "frozen.h5")
    budget = energy_budget(result.history)
    assert budget["initial"] > 1e8                                   # 10 deg heel: ~3e8 J
    assert abs(budget["water"]) < 1e-4 * budget["initial"]
    assert budget["ship_damping"] == pytest.approx(budget["initial"] - budget["final"],
                                                   rel=1e-4)
    assert closes(budget) == pytest.approx(0.0, abs=1e-6 * budget["initial"])
    data = read_archive(tmp_path / "frozen.h5")
    for name in ("ship_damping_dissipation", "wave_work", "water_dissipation"):
        assert data["variables"][name]["units"] == "J"
    assert data["attributes"]["energy_ship_damping_J"] == budget["ship_damping"]
    assert "left out of the model's water energy: all motion of the water relative" in \
        data["attributes"]["energy_budget"]
    assert data["variables"]["water_dissipation"]["values"][-1] == pytest.approx(
        budget["water"], rel=1e-12)


def test_the_waves_work_enters_the_budget(tmp_path):
    case = with_overrides(CASE, fluid__model="frozen", run__duration_s=120.0,
                          waves__kind="regular", waves__height_m=2.0, waves__period_s=10.0)
    result = run_scenario(case, tmp_path / "waves.h5")
    budget = energy_budget(result.history)
    assert budget["wave_work"] > 0.0
    assert abs(budget["water"]) < 1e-4 * budget["wave_work"]


def test_resonant_shallow_water_dissipates_in_bores():
    case = with_overrides(CASE, decay__duration_s=300.0)             # swe1d, 4 m
    budget = energy_budget(run_decay(case).history)
    assert budget["water"] > 0.2 * budget["initial"]
    assert budget["ship_damping"] > 0.2 * budget["initial"]
    assert budget["final"] < 0.01 * budget["initial"]
