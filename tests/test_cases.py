"""Case files: built-ins load, the resolved TOML round-trips, bad input is named."""
import pytest

from conftest import DEKAT_4M_CASE
from coupling.case import CaseError, builtin_cases, load_case, parse_case

TANK = DEKAT_4M_CASE


def test_builtin_cases_are_the_de_kat_set():
    assert set(builtin_cases()) >= {"dekat-intact", "dekat-1m", "dekat-4m", "dekat-16m"}
    for name in builtin_cases():
        case = load_case(name)
        assert case.name == name
        if name.startswith("dekat"):
            assert case.ship.mass_kg == 202_600e3


def test_resolved_case_round_trips():
    case = load_case("dekat-4m")
    assert parse_case(case.to_toml()) == case


def test_fill_depths_and_default_models():
    assert load_case("dekat-1m").tanks[0].fill_depth_m == 1.0
    assert load_case("dekat-16m").fluid.model == "oscillator"     # deep fill: dispersion
    assert load_case("dekat-intact").tanks == ()


@pytest.mark.parametrize("change, field", [
    (TANK.replace("fill_depth_m = 4.0", "fill_depth_m = -1.0"), "tanks[0].fill_depth_m = -1"),
    (TANK.replace("fill_depth_m = 4.0", "fill_depth_m = 25.0"), "below the tank top"),
    (TANK.replace("fill_depth_m = 4.0", "fill_depth_m = nan"), "tanks[0].fill_depth_m"),
    (TANK.replace("fill_depth_m = 4.0", "fil_depth_m = 4.0"), "tanks[0].fil_depth_m: unknown"),
    (TANK.replace("fill_depth_m = 4.0", ""), "tanks[0].fill_depth_m: missing"),
    (TANK.replace("height_m = 20.87", "height_m = 30.0"), "rise above the deck"),
    (TANK.replace("breadth_m = 31.76", "breadth_m = 60.0"), "inside the ship's breadth"),
    (TANK + "[fluid]\nmodel = \"magic\"\n", "fluid.model = 'magic'"),
    (TANK + "[fluid]\ncells = 2\n", "fluid.cells = 2"),
    (TANK + "[fluid]\nmanning_s_m13 = -0.01\n", "fluid.manning_s_m13 = -0.01 s/m^(1/3)"),
    (TANK + "[fluid]\nlaminar_viscosity_m2_s = -1e-6\n",
     "fluid.laminar_viscosity_m2_s = -1e-06 m2/s"),
    (TANK + "[fluid]\nlaminar_viscosity_m2_s = nan\n", "fluid.laminar_viscosity_m2_s = nan"),
    (TANK + "[decay]\nroll0_deg = 0\n", "decay.roll0_deg = 0"),
    (TANK + "[waves]\nkind = \"tsunami\"\n", "waves.kind"),
    (TANK + "colour = \"red\"\n", "colour: unknown key"),
    (TANK.replace('builtin = "dekat-tanker"', 'builtin = "titanic"'), "ship.builtin"),
    (TANK.replace("[[tanks]]", "[[tanks]\n"), "not valid TOML"),
    ('[ship]\nlength_m = 100.0\n', "ship.breadth_m"),
])
def test_bad_case_is_named(change, field):
    with pytest.raises(CaseError, match=None) as error:
        parse_case(change)
    assert field in str(error.value)
    assert "\n" not in str(error.value)


def test_missing_case_file_is_named(tmp_path):
    with pytest.raises(CaseError, match="no such file"):
        load_case(str(tmp_path / "absent.toml"))
    with pytest.raises(CaseError, match="not a built-in case"):
        load_case("dekat-99m")


@pytest.mark.parametrize("change, field", [
    (TANK.replace("fill_depth_m = 4.0", "fill_depth_m = 20.0"), "reach the lid"),
    (TANK.replace('builtin = "dekat-tanker"', 'builtin = ["dekat-tanker"]'), "must be a string"),
    (TANK.replace('builtin = "dekat-tanker"',
                  'builtin = "dekat-tanker"\ncoefficient_period_s = 0.001'),
     "ship.coefficient_period_s = 0.001"),
    (TANK + "[waves]\nperiod_s = 100.0\n", "waves.period_s = 100"),
    # H/lambda = 6 / (9.81 x 5^2 / 2 pi) = 0.154 > 1/7: the wave breaks
    (TANK + "[waves]\nkind = \"regular\"\nheight_m = 6.0\nperiod_s = 5.0\n",
     "waves.period_s = 5 s: the 6 m wave would be steeper than breaking"),
    # a second tank on top of the first (tanks are centred on G's x)
    (TANK + TANK[TANK.index("[[tanks]]"):].split("[fluid]")[0],
     "tanks[1].center_y_m = 0.0 m: the space overlaps tanks[0]"),
    (TANK + "[[compartments]]\nname = \"c\"\nx_min_m = -10.0\nx_max_m = 10.0\n"
     "y_min_m = -5.0\ny_max_m = 5.0\nfloor_above_keel_m = 6.0\nceiling_above_keel_m = 9.0\n",
     "compartments[0].y_min_m = -5.0 m: the space overlaps tanks[0]"),
])
def test_more_bad_cases_are_named(change, field):
    with pytest.raises(CaseError) as error:
        parse_case(change)
    assert field in str(error.value)
