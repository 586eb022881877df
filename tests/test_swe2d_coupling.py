"""The swe2d fluid model (coupling.dynamics.fluids.DeckWater on sloshing.Glimm2D): its loads, volume and
energies against swe1d for water uniform along x, the coupled de Kat 4 m decay against swe1d,
the deck depth snapshots and their plot, and bad grid keys."""
import math

import numpy as np
import pytest

from conftest import DEKAT_4M_CASE, GRAVITY
from coupling.results.archive import read_archive
from coupling.case import CaseError, FluidCase, load_case, parse_case, with_overrides
from coupling.app.cli import main
from coupling.dynamics.fluids import DeckWater, SweWater, Tank
from coupling.run.analysis import amplitude_after_cycles
from coupling.run.build import fluids_for, prepare
from coupling.run.scenario import run_decay
from sloshing import TankMotion

# The de Kat compartment (conftest: floor 4.80 m below G), 4 m fill.
DEKAT_TANK = Tank(breadth=31.76, length=82.5, height=20.87, floor_z=-4.80, fill_depth=4.0)


def test_case_keys_reach_the_deck_solver():
    fluid = FluidCase()
    assert (fluid.cells_x, fluid.cells_y) == (8, 128) and fluid.cells_y == fluid.cells
    case = parse_case(DEKAT_4M_CASE + '[fluid]\nmodel = "swe2d"\ncells_x = 3\ncells_y = 40\n'
                      'sequence_start = 9\nmanning_s_m13 = 0.01\n')
    assert parse_case(case.to_toml()) == case
    (water,) = fluids_for(prepare(case))
    assert isinstance(water, DeckWater) and water.name == "swe2d"
    solver = water.solver
    assert (solver.nx, solver.ny) == (3, 40)
    assert (solver.length_x, solver.length_y) == (82.5, 31.76)
    assert solver.sequence_start == 9 and solver.manning == 0.01
    # centred on G's x (the tanks table has no longitudinal position), floor from the keel
    assert solver.center_x == 0.0 and solver.floor_z == pytest.approx(5.2 - 10.0, abs=1e-12)


def test_x_uniform_deck_water_returns_the_1d_loads_volume_and_energies():
    # Reference: SweWater (swe1d) on the same cross-section. Its loads and volume are per metre
    # times the tank length, the 2-D solver's are sums over length_x / dx identical rows, and
    # the column energies add the same way: equal to rounding, rel 1e-12 (as Glimm2D's own
    # loads test). The state: the heeled equilibrium with a sloshing velocity profile added.
    one = SweWater(DEKAT_TANK, GRAVITY, n_cells=64)
    two = DeckWater(DEKAT_TANK, GRAVITY, n_cells_x=5, n_cells_y=64)
    heel = TankMotion(roll=0.1)
    one.start(heel)
    two.start(heel)
    np.testing.assert_allclose(two.depth, np.tile(one.depth, (5, 1)), rtol=1e-12, atol=0.0)
    across = 0.4 * np.sin(np.pi * (one.solver.cell_y / DEKAT_TANK.breadth + 0.5))
    one.velocity = across
    two.velocities = (np.zeros((5, 64)), np.tile(across, (5, 1)))
    motion = TankMotion(roll=0.1, roll_rate=0.05, roll_acc=-0.02, sway_acc=0.3, heave_acc=-0.2)
    np.testing.assert_allclose(two.loads(motion), one.loads(motion), rtol=1e-12)
    assert two.volume() == pytest.approx(one.volume(), rel=1e-12)
    assert two.relative_kinetic_energy() == pytest.approx(one.relative_kinetic_energy(),
                                                          rel=1e-12)
    state = np.array([0.1, -0.05, 0.1, 0.2, 0.01, 0.05])
    assert two.energy(state) == pytest.approx(one.energy(state), rel=1e-12)
    np.testing.assert_array_equal(two.rigid_mass(0.1), one.rigid_mass(0.1))
    # Along-ship velocity only adds its kinetic energy (orthogonal to every ship motion).
    along = np.full((5, 64), 0.3)
    moving = DeckWater(DEKAT_TANK, GRAVITY, n_cells_x=5, n_cells_y=64)
    moving.depth, moving.velocities = two.depth, (along, two.velocities[1])
    extra = 0.5 * DEKAT_TANK.density * two.solver.cell_area * float(np.sum(two.depth * 0.09))
    assert moving.energy(state) == pytest.approx(two.energy(state) + extra, rel=1e-12)
    # The amidships tank's mirror symmetry about x = 0: no surge force, pitch or yaw moment
    # beyond rounding (1e-12 of the roll moment's scale).
    scale = abs(one.loads(motion)[2])
    assert np.all(np.abs(two.longitudinal_loads(motion)) <= 1e-12 * scale)


def _decay(model, duration, output=None, **fluid):
    case = with_overrides(load_case("dekat-4m"), decay__duration_s=duration,
                          fluid__model=model, **{f"fluid__{k}": v for k, v in fluid.items()})
    return run_decay(case, output)


# With x-uniform water the 2-D x-sweeps are trivial, so swe2d is the 1-D scheme with its own
# time-step rule (the split step's) and, for Glimm, its own sampling ((7, 3) on the y-sweeps
# instead of (5, 3)). The conservative scheme has no sampling: the two decays agree to rounding
# (measured: period and amplitude to 1e-14; allowed 1e-9 s and 1e-9 deg, the rounding of some
# 1e5 steps of 128 cells). Glimm's decays are random-choice statistics: compared over 20
# sequence starts, median and range. Measured (12 starts, an earlier kernel): swe1d period std
# 0.014 s, amplitude after two cycles std 0.029 deg; two independent medians of 20 differ with
# std sqrt(2/20) times those, so the median tolerances below (0.02 s, 0.04 deg) are 4.5 of
# those; the ranges (max - min) of 20 draws, ~3.7 std each, within 0.06 s and 0.12 deg.
CELLS = 128
STARTS = range(1, 21)


def test_x_uniform_conservative_deck_water_reproduces_the_swe1d_coupled_decay(tmp_path):
    line = _decay("swe1d", 60.0, cells=CELLS, scheme="conservative")
    output = tmp_path / "swe2d.h5"
    deck = _decay("swe2d", 60.0, output, cells_x=2, cells_y=CELLS, scheme="conservative")
    assert line.decay is not None and deck.decay is not None
    assert deck.history.status == "done"
    assert deck.decay.period == pytest.approx(line.decay.period, abs=1e-9)
    assert math.degrees(amplitude_after_cycles(deck.decay)) == pytest.approx(
        math.degrees(amplitude_after_cycles(line.decay)), abs=1e-9)
    np.testing.assert_array_equal(deck.history.time, line.history.time)
    roll_difference = np.abs(deck.history.state[:, 2] - line.history.state[:, 2])
    assert math.degrees(roll_difference.max()) < 1e-9
    # The water really sloshed (bores across the tank), and it stayed uniform along x exactly:
    # the forcing is the same at every x, so every row of the deck is the same row.
    data = read_archive(output)
    depth = data["variables"]["depth"]
    assert depth["dims"] == ("time_snapshot", "x", "y") and depth["units"] == "m"
    assert depth["values"].shape == (121, 2, CELLS)             # every 0.5 s, 0 to 60 s
    assert np.ptp(depth["values"], axis=1).max() == 0.0
    assert np.ptp(depth["values"], axis=2).max() > 1.0        # > 1 m across, at some time
    for axis, length in (("x", 82.5), ("y", 31.76)):
        coordinate = data["variables"][axis]
        assert coordinate["units"] == "m" and "ship axes" in coordinate["long_name"]
        assert coordinate["values"].sum() == pytest.approx(0.0, abs=1e-9)    # centred on G
        assert np.ptp(coordinate["values"]) == pytest.approx(
            length * (1.0 - 1.0 / len(coordinate["values"])), rel=1e-12)
    assert data["attributes"]["fluid_model"] == "swe2d"
    roll_moment = np.abs(data["variables"]["fluid_roll_moment"]["values"]).max()
    for name in ("fluid_force_x", "fluid_pitch_moment", "fluid_yaw_moment"):
        # mirror symmetry about x = 0 (previous test): rounding only
        assert np.abs(data["variables"][name]["values"]).max() <= 1e-12 * roll_moment, name


@pytest.mark.slow
def test_x_uniform_glimm_deck_water_reproduces_the_swe1d_decay_statistics():
    statistics = {}
    for model, grid in (("swe1d", {"cells": CELLS}), ("swe2d", {"cells_x": 2,
                                                                 "cells_y": CELLS})):
        periods, amplitudes = [], []
        for start in STARTS:
            result = _decay(model, 60.0, scheme="glimm", sequence_start=start, **grid)
            assert result.decay is not None and result.history.status == "done"
            periods.append(result.decay.period)
            amplitudes.append(math.degrees(amplitude_after_cycles(result.decay)))
        statistics[model] = np.array(periods), np.array(amplitudes)
    (line_periods, line_amplitudes), (deck_periods, deck_amplitudes) = statistics.values()
    assert np.median(deck_periods) == pytest.approx(np.median(line_periods), abs=0.02)
    assert np.median(deck_amplitudes) == pytest.approx(np.median(line_amplitudes), abs=0.04)
    assert np.ptp(deck_periods) == pytest.approx(np.ptp(line_periods), abs=0.06)
    assert np.ptp(deck_amplitudes) == pytest.approx(np.ptp(line_amplitudes), abs=0.12)


def test_cells_along_x_only_add_identical_rows():
    # With x-uniform water the cells along x change nothing but rounding in the sums over the
    # rows (measured 4e-16 rad of roll over 30 s at 2 against 5 cells): atol 1e-12 rad.
    two = _decay("swe2d", 20.0, cells_x=2, cells_y=64)
    five = _decay("swe2d", 20.0, cells_x=5, cells_y=64)
    np.testing.assert_allclose(five.history.state, two.history.state, rtol=0.0, atol=1e-12)


@pytest.mark.parametrize("key, value, shown", [
    ("cells_x", "0", "fluid.cells_x = 0: must lie in 2..100000"),
    ("cells_x", "-3", "fluid.cells_x = -3: must lie in 2..100000"),
    ("cells_x", "2.5", "fluid.cells_x = 2.5: must be an integer"),
    ("cells_x", '"a"', "fluid.cells_x = 'a': must be a number"),
    ("cells_y", "4", "fluid.cells_y = 4: must lie in 8..100000"),
    ("cells_y", "100000\ncells_x = 100", "fluid.cells_x * fluid.cells_y = 1e+07: must be at most"),
])
def test_bad_deck_grid_is_one_line_and_exit_code_2(key, value, shown, tmp_path, capsys):
    case = tmp_path / "bad.toml"
    case.write_text(DEKAT_4M_CASE + f'[fluid]\nmodel = "swe2d"\n{key} = {value}\n')
    output = tmp_path / "out.h5"
    assert main(["decay", str(case), "-o", str(output)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sloshroll: error:"), captured.err
    assert shown in lines[0], lines[0]
    assert "Traceback" not in captured.err
    assert list(tmp_path.glob("out.h5*")) == []
    with pytest.raises(CaseError):
        parse_case(case.read_text())


def test_cli_decay_and_plot_of_a_swe2d_archive(tmp_path, capsys):
    output = tmp_path / "deck.h5"
    assert main(["decay", "dekat-4m", "--fluid", "swe2d", "--duration", "12", "-o",
                 str(output)]) == 0
    assert "water: tank swe2d" in capsys.readouterr().out
    data = read_archive(output)
    assert data["complete"] and data["variables"]["depth"]["values"].shape == (25, 8, 128)
    assert main(["plot", str(output)]) == 0
    assert (tmp_path / "deck.png").stat().st_size > 50_000
    assert main(["plot", str(output), "--times", "0,3.1,6", "-o", str(tmp_path / "t.png")]) == 0
    assert (tmp_path / "t.png").stat().st_size > 50_000
    capsys.readouterr()
    line = tmp_path / "line.h5"
    assert main(["decay", "dekat-4m", "--duration", "2", "-o", str(line)]) == 0
    capsys.readouterr()
    for argv, shown in ((["plot", str(output), "--times", "20"], "span 0 to 12 s"),
                        (["plot", str(output), "--times", "1,x"], "--times = '1,x'"),
                        (["plot", str(output), "--times", "nan"], "finite"),
                        (["plot", str(output), "--times", ",".join("123456789")], "at most 8"),
                        (["plot", str(line), "--times", "5"], "span 0 to 2 s")):
        assert main(argv) == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and shown in lines[0], lines


def test_cases_and_help_list_swe2d(capsys):
    assert main(["cases"]) == 0
    assert "swe2d" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["decay", "--help"])
    assert "swe2d" in capsys.readouterr().out


def test_decay_snapshot_interval_is_the_case_s(tmp_path):
    """decay.snapshot_every_s sets the interval of the deck depth snapshots (default 0.5 s); a
    negative one is refused with its name."""
    case = with_overrides(load_case("dekat-4m"), fluid__model="swe2d", fluid__cells_x=2,
                          fluid__cells_y=32, decay__duration_s=4.0, decay__snapshot_every_s=2.0)
    run_decay(case, tmp_path / "d.h5")
    depth = read_archive(tmp_path / "d.h5")["variables"]["depth"]["values"]
    assert depth.shape == (3, 2, 32)               # at 0, 2 and 4 s
    with pytest.raises(CaseError, match="decay.snapshot_every_s"):
        with_overrides(case, decay__snapshot_every_s=-1.0)
