"""``sloshroll hull CASE``: the GZ curves of a case's ship without its tank water, with the water
frozen and with it level (the quasi-static static answer), and the hydrostatics around the
loaded draft (coupling.app.hull_report.case_report)."""
import math

import numpy as np
import pytest

from coupling.case import load_case, parse_case
from coupling.app.cli import main
from coupling.app.hull_report import SLOPE_HEEL_DEG, case_lines, case_report

RHO = 1025.0

# A box barge 60 x 16 x 10 m with two equal tanks side by side (y = -4.5 and +4.5 m, 6 m wide,
# 20 m long, floor 1 m above the keel, 1.5 m of water): loaded draft 5.456 m. Deck-edge
# immersion at 29.6 deg, bilge emergence at 34 deg, a tank floor emerging at 26.6 deg: below 25
# deg hull and tanks are wall-sided.
BOX_CASE = """
name = "box-two-tanks"
[ship]
length_m = 60.0
breadth_m = 16.0
depth_m = 10.0
mass_kg = 5.0e6
vcg_m = 4.0
roll_period_s = 8.0
[[tanks]]
breadth_m = 6.0
length_m = 20.0
height_m = 5.0
floor_above_keel_m = 1.0
fill_depth_m = 1.5
center_y_m = -4.5
[[tanks]]
breadth_m = 6.0
length_m = 20.0
height_m = 5.0
floor_above_keel_m = 1.0
fill_depth_m = 1.5
center_y_m = 4.5
"""


def _formula_correction(case, mass):
    """sum rho_w i_t / (rho V) = sum rho_w l b^3 / 12 / Delta (m): each tank's free surface
    about its own centre line."""
    return sum(t.density_kg_m3 * t.length_m * t.breadth_m ** 3 / 12.0 for t in case.tanks) / mass


@pytest.fixture(scope="module")
def reports():
    cases = {name: load_case(name) for name in ("dekat-4m", "dekat-16m")}
    cases["box"] = parse_case(BOX_CASE, "box.toml")
    return {name: (case, case_report(case)) for name, case in cases.items()}


@pytest.mark.parametrize("name", ["dekat-4m", "dekat-16m", "box"])
def test_level_water_gm_is_the_solid_gm_less_the_free_surface_correction(reports, name):
    """Reference: the textbook free-surface correction GM_fluid = GM_solid - sum rho_w i_t /
    (rho V), i_t = l b^3 / 12 (e.g. Rawson & Tupper, Basic Ship Theory, ch. 4), against the
    slope of the level-water GZ curve, which knows nothing of that formula (it clips the tank
    boxes by the level plane at every heel). The slope estimate: s(h) = GZ(h) / sin(h) =
    GM + c h^2 + O(h^4) at h = 1 and 2 deg, Richardson (4 s(1) - s(2)) / 3 removes the h^2 term;
    tolerance atol = |s(2) - s(1)| / 3, the size of the removed term at 1 deg (the O(h^4)
    remainder is ~h^2 = 3e-4 times smaller), rtol 0."""
    case, report = reports[name]
    level = report["loadings"]["quasi-static"]
    frozen = report["loadings"]["frozen"]
    correction = _formula_correction(case, level["mass"])
    assert report["free_surface_correction"] == pytest.approx(correction, rel=1e-12)
    gm_slope, h2_term = level["gm_slope"]
    assert level["gm_solid"] == pytest.approx(frozen["gm"], rel=1e-12)
    assert abs(gm_slope - (frozen["gm"] - correction)) <= h2_term
    # the effect is far above the tolerance: the check can fail
    assert correction > 100 * h2_term
    # the frozen curve's own slope gives the solid GM by the same estimate
    frozen_slope, frozen_h2 = frozen["gm_slope"]
    assert abs(frozen_slope - frozen["gm"]) <= frozen_h2


@pytest.mark.parametrize("name", ["dekat-4m", "dekat-16m"])
def test_level_water_gz_at_small_heel_is_gm_fluid_sin_heel(reports, name):
    """Reference: GZ = GM_fluid sin(heel) to first order. The next term of a wall-sided ship
    with a wall-sided tank is sin(heel) (BM - FSC) tan^2(heel) / 2 (below); the hull's sections
    are wall-sided only above the design waterline, so the tolerance is the bound
    (BM + FSC) tan^2(heel) sin(heel) / 2 at 5 deg (3.9 mm for dekat-4m, measured 3.1 mm),
    rtol 0 - while the free-surface correction itself changes GZ by FSC sin(5 deg) = 92 mm."""
    case, report = reports[name]
    level = report["loadings"]["quasi-static"]
    heel = math.radians(5.0)
    k = int(np.argmin(np.abs(level["heel"] - heel)))
    assert level["heel"][k] == pytest.approx(heel)
    bm = report["hull"].hydrostatics(level["draft"]).bm
    correction = report["free_surface_correction"]
    bound = 0.5 * (bm + correction) * math.tan(heel) ** 2 * math.sin(heel)
    assert abs(level["gz"][k] - level["gm"] * math.sin(heel)) <= bound
    assert correction * math.sin(heel) > 10 * bound


def test_box_barge_gz_is_the_wall_sided_formula_with_the_tanks(reports):
    """Reference: for a wall-sided box hull and wall-sided box tanks (below 25 deg here),
    GZ = sin(heel) (GM + BM tan^2(heel) / 2) for the solid ship (the wall-sided formula, exact
    then) and, with level water, each tank's centroid shifted by b^2 tan / (12 h) across and
    b^2 tan^2 / (24 h) up, GZ = sin(heel) (GM_solid - FSC + (BM - FSC) tan^2(heel) / 2).
    atol 1e-9 m: the root-finding tolerances of the level and trim (1e-12 of the lengths),
    rtol 0."""
    case, report = reports["box"]
    level, frozen = report["loadings"]["quasi-static"], report["loadings"]["frozen"]
    bm = report["hull"].hydrostatics(level["draft"]).bm
    fsc = report["free_surface_correction"]
    heel = level["heel"]
    wall_sided = heel <= math.radians(20.0) + 1e-12
    assert np.sum(wall_sided) == 5
    phi = heel[wall_sided]
    np.testing.assert_allclose(frozen["gz"][wall_sided],
                               np.sin(phi) * (frozen["gm"] + 0.5 * bm * np.tan(phi) ** 2),
                               rtol=0, atol=1e-9)
    np.testing.assert_allclose(level["gz"][wall_sided],
                               np.sin(phi) * (frozen["gm"] - fsc
                                              + 0.5 * (bm - fsc) * np.tan(phi) ** 2),
                               rtol=0, atol=1e-9)
    # the two side tanks: each tank's own i_t (l b^3 / 12), not the inertia about the centre
    # line of the ship (which would add l b y^2 per tank)
    assert fsc == pytest.approx(2 * RHO * 20.0 * 6.0 ** 3 / 12.0 / level["mass"], rel=1e-12)


@pytest.mark.parametrize("name", ["dekat-4m", "dekat-16m", "box"])
def test_frozen_water_of_centred_tanks_gives_zero_gz_upright(reports, name):
    """Reference: with the tanks centred on the centre line (or symmetric about it) G lies on
    it, and a hull symmetric about it has B there upright: GZ(0) = 0. atol 1e-9 m (the
    equilibrium's residuals are 1e-12 of Delta L), rtol 0."""
    _, report = reports[name]
    for key in ("ship", "frozen", "quasi-static"):
        loading = report["loadings"][key]
        assert loading["heel"][0] == 0.0
        assert abs(loading["gz"][0]) <= 1e-9
        assert loading["trim"] == pytest.approx(0.0, abs=1e-9)


def test_an_off_centre_tank_moves_g_and_gz_upright():
    """Reference: G moved across by m_w y_t / Delta (the frozen water at its upright
    centroid): GZ(0) = Y_G - Y_B = m_w y_t / Delta for the symmetric hull. atol 1e-9 m."""
    one = BOX_CASE[:BOX_CASE.rindex("[[tanks]]")]          # the starboard tank alone
    case = parse_case(one, "one.toml")
    report = case_report(case)
    frozen = report["loadings"]["frozen"]
    tank = case.tanks[0]
    water = tank.density_kg_m3 * tank.breadth_m * tank.length_m * tank.fill_depth_m
    assert frozen["gz"][0] == pytest.approx(water * tank.center_y_m / frozen["mass"],
                                            rel=0, abs=1e-9)


def test_cli_prints_the_three_curves_with_units_and_draws_them(tmp_path, capsys):
    output = tmp_path / "gz.png"
    assert main(["hull", "dekat-4m", "-o", str(output)]) == 0
    out = capsys.readouterr().out
    assert "free-surface corrected GM" in out and "GZ (m, + righting)" in out
    assert "ship m" in out and "frozen m" in out and "level m" in out
    assert "draft m" in out and "GM m" in out and "trim deg" in out
    assert "swe1d and swe2d at rest" in out
    assert output.stat().st_size > 20_000
    rows = [line.split() for line in out.splitlines()
            if line.strip() and line.split()[0].isdigit() and len(line.split()) == 4]
    assert [float(r[0]) for r in rows] == list(np.arange(0.0, 91.0, 5.0))


def test_a_builtin_hull_name_is_the_hull_not_a_case(capsys):
    """Documented rule: a built-in hull's name wins (the hull report, no case lines)."""
    assert main(["hull", "box-barge"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("hull box-barge") and "loadings" not in out


@pytest.mark.parametrize("text, shown", [
    (BOX_CASE.replace("[ship]", "[ship]\nhull = \"no-such-hull\""), "ship.hull"),
    (BOX_CASE.replace("[ship]", "[ship]\nhull = \"missing-offsets.csv\""), "not found"),
])
def test_a_case_with_a_bad_hull_is_one_line_exit_2(tmp_path, capsys, text, shown):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert main(["hull", str(path)]) == 2
    _one_line(capsys, shown)


@pytest.mark.parametrize("argv, shown", [
    (["hull", "/nonexistent/case.toml"], "no such file"),
    (["hull", "no-such-name"], "nor is it a built-in case"),
    (["hull", "dekat-4m", "--kg", "3", "--displacement-t", "100"], "--kg"),
    (["hull", "bucket-drain"], "held fixed"),
])
def test_bad_names_and_flags_are_one_line_exit_2(capsys, argv, shown):
    assert main(argv) == 2
    _one_line(capsys, shown)


def _one_line(capsys, shown):
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sloshroll: error:"), captured.err
    assert shown in lines[0], lines[0]
    assert "Traceback" not in captured.err
    assert captured.out == ""


def test_the_lines_name_the_slope_heel():
    case = parse_case(BOX_CASE, "box.toml")
    text = "\n".join(case_lines(case_report(case)))
    assert f"removed at {SLOPE_HEEL_DEG:g} deg" in text
    assert "tanks[0]" in text and "tanks[1]" in text
