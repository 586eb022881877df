"""The sloshroll command line: the built-in sloshing run and one-line errors with exit code 2."""
import math
import subprocess
import sys

import pytest

from coupling.app.cli import main


def test_slosh_runs_and_reports_units(capsys):
    assert main(["slosh", "--periods", "6", "--cells", "32"]) == 0
    out = capsys.readouterr().out
    assert "MN m per metre" in out and "real-time factor" in out and "deg" in out


@pytest.mark.parametrize("argv, field", [
    (["slosh", "--fill", "-1"], "--fill = -1 m"),
    (["slosh", "--fill", "25"], "--fill = 25 m"),
    (["slosh", "--fill", "nan"], "--fill"),
    (["slosh", "--fill", "deep"], "--fill"),
    (["slosh", "--roll-amplitude-deg", "45"], "--roll-amplitude-deg = 45"),
    (["slosh", "--period", "0"], "--period = 0"),
    (["slosh", "--cells", "2"], "--cells = 2"),
    (["slosh", "--unknown"], "unrecognized arguments"),
    (["nonsense"], "invalid choice"),
    (["slosh", "--fill", "19", "--roll-amplitude-deg", "10"], "reach the lid"),
    (["slosh", "--period", "0.5"], "normal to the deck became <= 0"),
])
def test_bad_input_is_one_line_and_exit_code_2(argv, field, capsys):
    assert main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and lines[0].startswith("sloshroll: error:")
    assert "Traceback" not in captured.err


def test_console_entry_point_exit_code():
    result = subprocess.run([sys.executable, "-m", "coupling.app.cli", "slosh", "--fill", "-2"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr


# ---- decay / run / plot / cases --------------------------------------------------------------
import os  # noqa: E402
import signal  # noqa: E402
import time  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402

from conftest import DEKAT_4M_CASE  # noqa: E402
from coupling.results.archive import read_archive  # noqa: E402



def test_cases_lists_the_builtins(capsys):
    assert main(["cases"]) == 0
    out = capsys.readouterr().out
    for name in ("dekat-intact", "dekat-1m", "dekat-4m", "dekat-16m"):
        assert name in out


def test_decay_writes_a_complete_archive_and_reports_units(tmp_path, capsys):
    output = tmp_path / "decay.h5"
    assert main(["decay", "dekat-1m", "--duration", "40", "-o", str(output)]) == 0
    out = capsys.readouterr().out
    assert "period of the first two cycles" in out and " s " in out and "deg" in out
    data = read_archive(output)
    assert data["complete"] and data["attributes"]["fluid_model"] == "swe1d"
    assert 'fill_depth_m = 1.0' in data["attributes"]["case"]
    for name, variable in data["variables"].items():
        assert variable["long_name"], name
    assert data["variables"]["roll"]["units"] == "rad"
    assert main(["plot", str(output)]) == 0
    assert (tmp_path / "decay.png").stat().st_size > 10_000


def test_same_case_twice_gives_bit_identical_datasets(tmp_path):
    paths = [tmp_path / "a.h5", tmp_path / "b.h5"]
    for path in paths:
        assert main(["decay", "dekat-4m", "--duration", "30", "-o", str(path)]) == 0
    with h5py.File(paths[0]) as a, h5py.File(paths[1]) as b:
        assert set(a) == set(b)
        for name in a:
            assert a[name][...].tobytes() == b[name][...].tobytes(), name
        assert a.attrs["case"] == b.attrs["case"]


@pytest.mark.parametrize("argv_or_file, field", [
    (["decay", "nonexistent-case"], "not a built-in case"),
    (["decay", "dekat-4m", "--fluid", "magic"], "--fluid"),
    (["decay", "dekat-4m", "--duration", "-5"], "--duration = -5"),
    (["decay", "dekat-4m", "--duration", "0.01"],
     "--duration = 0.01 s: must be at least one time step (decay.time_step_s = 0.05 s)"),
    (["decay", "dekat-4m", "-o", "/nonexistent-folder/out.h5"], "does not exist"),
    (["plot", "/nonexistent-folder/out.h5"], "no such file"),
    ("fill_depth_m = -1.0", "tanks[0].fill_depth_m = -1"),
    ("fill_depth_m = 30.0", "below the tank top"),
    ("fill_depth_m = 4.0\ncolour = 1", "tanks[0].colour: unknown key"),
    ("fill_depth_m = [", "not valid TOML"),
])
def test_decay_bad_input_is_one_line_and_exit_code_2(argv_or_file, field, tmp_path, capsys):
    if isinstance(argv_or_file, str):
        case = tmp_path / "bad.toml"
        case.write_text(DEKAT_4M_CASE.replace("fill_depth_m = 4.0", argv_or_file))
        argv = ["decay", str(case), "-o", str(tmp_path / "out.h5")]
    else:
        argv = argv_or_file
    assert main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and field in lines[0], captured.err
    assert "Traceback" not in captured.err


def _rows_written(partial):
    """Rows of ``roll`` in a partial archive being written (0 while there is none): the run is
    past its set-up (kernels compiled, the hull's BEM table solved), so a signal now meets the
    time loop. Read as the README says a live partial archive is read (SWMR, no file lock)."""
    try:
        with h5py.File(partial, "r", swmr=True, locking=False) as archive:
            return archive["roll"].shape[0]
    except (OSError, KeyError):
        return 0


def test_killed_run_leaves_no_corrupt_archive(tmp_path):
    # SIGKILL mid-run: the final name never appears; the partial archive that remains is
    # readable and marked incomplete, with the rows written so far.
    output = tmp_path / "killed.h5"
    partial = tmp_path / "killed.h5.partial"
    process = subprocess.Popen([sys.executable, "-m", "coupling.app.cli", "decay", "dekat-1m",
                                "--duration", "100000", "-o", str(output)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        # Generous: a fresh machine compiles the kernels and solves the hull's BEM table
        # before the first row (the loop leaves as soon as rows are there).
        deadline = time.time() + 300
        while time.time() < deadline:
            time.sleep(0.5)
            if _rows_written(partial) > 0:
                break
        time.sleep(2.0)
    finally:
        os.kill(process.pid, signal.SIGKILL)
        process.wait(timeout=30)
    assert not output.exists()
    data = read_archive(partial)
    assert not data["complete"]
    rows = {len(v["values"]) for n, v in data["variables"].items() if v["dims"] == ("time",)}
    assert len(rows) == 1 and rows.pop() > 0
    assert np.all(np.isfinite(data["variables"]["roll"]["values"]))
    # the README's recipe for a killed run's partial file: h5py in SWMR mode, xarray through it
    import xarray
    with h5py.File(partial, "r", swmr=True, locking=False) as archive:
        dataset = xarray.open_dataset(archive, engine="h5netcdf", phony_dims="sort")
        assert dataset["roll"].attrs["units"] == "rad" and dataset.sizes["time"] > 0


def test_rao_sweep_writes_the_period_archive(tmp_path, capsys):
    output = tmp_path / "rao.h5"
    assert main(["rao", "dekat-intact", "--periods", "9,10", "--no-refine", "--workers", "1",
                 "-o", str(output)]) == 0
    out = capsys.readouterr().out
    assert "deg/m" in out and "m/m" in out
    data = read_archive(output)
    # the summary line's sweep speed is the archive's (formatted as printed)
    attributes = data["attributes"]
    assert (f"1 worker, speed-up {attributes['speed_up']:.2f}, parallel efficiency "
            f"{attributes['parallel_efficiency']:.2f}") in out
    variables = data["variables"]
    assert list(variables["period"]["values"]) == [9.0, 10.0]
    assert all(s == "done" for s in variables["status"]["values"])
    # Intact de Kat tanker near its 10 s roll resonance: the roll RAO peaks there.
    assert variables["roll_rao_deg_per_m"]["values"][1] > variables["roll_rao_deg_per_m"]["values"][0]
    assert variables["roll_rao_deg_per_m"]["units"] == "deg/m"


@pytest.mark.parametrize("argv, field", [
    (["rao", "dekat-4m", "--periods", "12:8:1"], "--periods = '12:8:1'"),
    (["rao", "dekat-4m", "--periods", "x"], "--periods = 'x'"),
    (["rao", "dekat-4m", "--wave-height", "-2"], "--wave-height = -2 m"),
    (["rao", "dekat-4m", "--workers", "0"], "--workers = 0"),
    # beyond breaking (H/lambda > 1/7, deep water): 2 m at 0.5 s is 5.1; 40 m at 8 s is 0.40
    (["rao", "dekat-4m", "--periods", "0.5"], "H/lambda = 5.124 > 1/7"),
    (["rao", "dekat-4m", "--periods", "8:10:1", "--wave-height", "40"],
     "the shortest period for that height is 13.39 s"),
])
def test_rao_bad_input_is_one_line(argv, field, capsys):
    assert main(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and field in lines[0], lines


def test_plot_bad_input_is_one_line(tmp_path, capsys):
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f["x"] = np.arange(3.0)
    archive = tmp_path / "d.h5"
    assert main(["decay", "dekat-intact", "--duration", "30", "-o", str(archive)]) == 0
    capsys.readouterr()
    for argv, field in ((["plot", str(other)], "neither a time series"),
                        (["plot", str(archive), "-o", str(tmp_path / "x.xyz")], "suffix"),
                        (["plot", str(archive), "-o", "/nonexistent-folder/x.png"],
                         "does not exist"),
                        (["plot", str(tmp_path)], "is a folder")):
        assert main(argv) == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and field in lines[0], lines


def test_bad_ship_leaves_no_file(tmp_path, capsys):
    # The ship is built before the archive opens: a ship that cannot float fails with one line
    # and leaves neither an archive nor a partial one.
    case = tmp_path / "heavy.toml"
    case.write_text(DEKAT_4M_CASE.replace('builtin = "dekat-tanker"',
                                          'builtin = "dekat-tanker"\nmass_kg = 1e12'))
    assert main(["decay", str(case), "-o", str(tmp_path / "heavy.h5")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert list(tmp_path.glob("heavy.h5*")) == []


def test_rao_plot_draws_failed_points_as_marks_not_values(tmp_path, capsys):
    """A sweep whose points all fail (a 40 m wave lifts the tanker clear of the water; the
    steepness is allowed at 14 s) plots no values, only marks, and its title counts them."""
    import matplotlib
    matplotlib.use("Agg")
    from coupling.views import plotting
    output = tmp_path / "rao.h5"
    assert main(["rao", "dekat-4m", "--fluid", "quasi-static", "--periods", "14", "--no-refine",
                 "--wave-height", "40", "--workers", "1", "-o", str(output)]) == 0
    data = read_archive(output)
    assert str(data["variables"]["status"]["values"][0]).startswith("failed")
    assert "1 failed point" in plotting._title(data)
    figure = plotting._rao(data["variables"])
    values, marks = figure.axes[0].lines
    assert values.get_xdata().size == 0 and list(marks.get_xdata()) == [14.0]


def test_a_decay_too_short_to_analyse_says_so_in_user_terms(tmp_path, capsys):
    assert main(["decay", "dekat-4m", "--duration", "0.1", "-o", str(tmp_path / "d.h5")]) == 0
    out = capsys.readouterr().out
    assert "0.1 s simulated" in out
    assert "needs at least 4 roll peaks, about two roll periods" in out
    assert "1-D arrays" not in out


def test_version_and_bare_command(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0
    assert capsys.readouterr().out.startswith("sloshroll ")
    # no command: the usage in one line on stderr, exit code 2 like any input that cannot run
    assert main([]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sloshroll: error: a command is needed")
    assert "usage: sloshroll" in lines[0] and "COMMAND" in lines[0] and captured.out == ""


def test_unwritable_figure_damaged_archive_and_bad_scheduler_are_one_line(tmp_path, capsys):
    """Each used to end in a traceback: a figure to a place that cannot be written, an archive
    cut short (a truncated copy), a scheduler address without a port."""
    archive = tmp_path / "d.h5"
    assert main(["decay", "dekat-intact", "--duration", "30", "-o", str(archive)]) == 0
    truncated = tmp_path / "t.h5"
    truncated.write_bytes(archive.read_bytes()[:50_000])
    capsys.readouterr()
    # cut anywhere: one line at once (HDF5's SWMR reader would retry a damaged file's
    # metadata for minutes, so a damaged file is never opened that way)
    for cut in (2_000, 20_000, 100_000):
        (tmp_path / "cut.h5").write_bytes(archive.read_bytes()[:cut])
        assert main(["plot", str(tmp_path / "cut.h5")]) == 2
        assert "damaged or truncated" in capsys.readouterr().err
    for argv, field in ((["plot", str(archive), "-o", "/proc/x.png"], "cannot write the figure"),
                        (["plot", str(truncated)], "damaged or truncated"),
                        (["rao", "dekat-intact", "--periods", "9,10", "--scheduler",
                          "notanaddress", "-o", str(tmp_path / "s.h5")],
                         "--scheduler notanaddress: cannot connect")):
        assert main(argv) == 2
        err = capsys.readouterr().err
        lines = [line for line in err.strip().splitlines() if "sloshroll:" in line]
        assert len(lines) == 1 and field in lines[0] and "Traceback" not in err, err


@pytest.mark.parametrize("stop, code, said", [(signal.SIGINT, 130, "(Ctrl-C, SIGINT)"),
                                               (signal.SIGTERM, 143, "(SIGTERM)")])
def test_a_stopped_decay_keeps_the_partial_archive_and_says_so_in_one_line(stop, code, said,
                                                                           tmp_path):
    """SIGINT (Ctrl-C) or SIGTERM (kill, a batch scheduler) mid-decay: exit code 128 + the
    signal's number, no traceback, one line naming the signal, the partial archive and that a
    decay starts afresh (no other line about it); the partial archive has status
    "interrupted", complete = 0, and opens with plain h5py (no SWMR mode needed)."""
    output = tmp_path / "i.h5"
    partial = tmp_path / "i.h5.partial"
    # SIGINT restored to its default in the child: a suite started in the background by a
    # shell (`pytest &`) hands its children SIGINT ignored, and Python then never raises
    # KeyboardInterrupt.
    process = subprocess.Popen([sys.executable, "-m", "coupling.app.cli", "decay", "dekat-1m",
                                "--duration", "100000", "-o", str(output)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 300
    while time.time() < deadline and _rows_written(partial) == 0:
        time.sleep(0.5)
    time.sleep(1.0)
    process.send_signal(stop)
    _, err = process.communicate(timeout=60)
    assert process.returncode == code, err
    assert "Traceback" not in err
    about = [line for line in err.splitlines()
             if "interrupt" in line or "incomplete" in line or "partial" in line]
    assert len(about) == 1, err
    assert about[0].startswith(f"sloshroll: interrupted {said}: the first ")
    assert str(partial) in about[0] and "start afresh" in about[0]
    assert not output.exists()
    with h5py.File(partial, "r") as archive:
        assert archive.attrs["status"] == "interrupted" and archive.attrs["complete"] == 0
        assert archive["roll"].shape[0] > 0


def test_progress_without_a_terminal_is_plain_lines(tmp_path):
    """stderr to a file (not a terminal): progress as whole lines at every tenth, no carriage
    returns."""
    result = subprocess.run([sys.executable, "-m", "coupling.app.cli", "decay", "dekat-intact",
                             "--duration", "60", "-o", str(tmp_path / "d.h5")],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0
    assert "\r" not in result.stderr
    assert "dekat-intact decay (no-water): 100 % (60 of 60 sim s)" in result.stderr


def test_hull_prints_the_hydrostatics_and_gz_of_a_builtin_hull(tmp_path, capsys):
    """sloshroll hull NAME: the table at the published draft meets the published particulars
    (tanker: 202,600 t at 16 m, KM 19.50 m, GM 9.50 m at KG 10 m), the GZ row starts at 0; bad
    input is one line."""
    figure = tmp_path / "hull.png"
    assert main(["hull", "dekat-tanker", "-o", str(figure)]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.strip().startswith("16.000"))
    assert "202600.0" in row and "19.500" in row
    assert "GM 9.500 m" in out and "lines not published" in out
    assert figure.stat().st_size > 10_000
    for argv, field in ((["hull", "titanic"], "builtin hull = 'titanic': unknown"),
                        (["hull", "wigley", "--kg", "3"], "--kg and --displacement-t"),
                        (["hull", "wigley", "--drafts", "5:1:1"], "--drafts = '5:1:1'")):
        assert main(argv) == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and field in lines[0], lines


def test_two_tanks_name_themselves_in_warnings_and_say_why_no_snapshots(tmp_path, caplog):
    """Two swe1d tanks: the snapshots they cannot share are not dropped silently, and each
    solver's warnings say which tank they are about."""
    text = DEKAT_4M_CASE.replace("fill_depth_m = 4.0", "fill_depth_m = 0.5")
    text = text.replace("breadth_m = 31.76", "breadth_m = 15.0\ncenter_y_m = -8.0")
    text += text[text.index("[[tanks]]"):].replace("center_y_m = -8.0", "center_y_m = 8.0")
    path = tmp_path / "two.toml"
    path.write_text(text)
    assert main(["decay", str(path), "--duration", "60", "-o", str(tmp_path / "two.h5")]) == 0
    messages = [r.getMessage() for r in caplog.records]
    assert any("depth snapshots are written for a case with one tank only" in m
               for m in messages)
    assert any(m.startswith("tanks[0]: ") for m in messages) \
        and any(m.startswith("tanks[1]: ") for m in messages)


def test_export_writes_records_as_csv_with_units(tmp_path, capsys):
    """sloshroll export: the time series as CSV, names and units in two header rows, every
    value exactly the archive's (floats written as repr); pandas reads it back."""
    import pandas
    archive = tmp_path / "d.h5"
    assert main(["decay", "dekat-intact", "--duration", "30", "-o", str(archive)]) == 0
    assert main(["export", str(archive), "--csv", str(tmp_path / "csv")]) == 0
    assert "csv: " in capsys.readouterr().out
    table = pandas.read_csv(tmp_path / "csv" / "d-time.csv", comment="#", header=[0, 1])
    assert ("roll", "rad") in table.columns and ("time", "s") in table.columns
    roll = read_archive(archive)["variables"]["roll"]["values"]
    assert len(table[("roll", "rad")]) == len(roll)
    # Exactly the archive's: Python's float() reads a repr back bit for bit (pandas' default
    # parser may land one unit in the last place off, depending on its version).
    import csv
    with open(tmp_path / "csv" / "d-time.csv") as stream:
        rows = [row for row in csv.reader(stream) if row and not row[0].startswith("#")]
    column = rows[0].index("roll")
    assert np.array_equal([float(row[column]) for row in rows[2:]], roll)
    assert main(["export", str(archive), "--csv", str(archive)]) == 2
    assert "exists and is not a folder" in capsys.readouterr().err


def test_run_summary_gives_the_irregular_sea_statistics(tmp_path, capsys):
    """A JONSWAP run's summary: the measured Hs and the significant amplitudes (the method and
    its check against the spectral prediction are in tests/test_irregular.py)."""
    path = tmp_path / "js.toml"
    path.write_text('name = "js"\n[ship]\nbuiltin = "dekat-tanker"\n[waves]\nkind = "jonswap"\n'
                    'significant_height_m = 2.0\npeak_period_s = 10.0\ncomponents = 100\n'
                    '[run]\nduration_s = 300.0\n')
    assert main(["run", str(path), "-o", str(tmp_path / "js.h5")]) == 0
    out = capsys.readouterr().out
    assert "irregular sea, from t = " in out and "measured Hs " in out
    assert "significant amplitude (2 sqrt(m0)) roll " in out


def test_animate_writes_a_gif_and_refuses_what_it_cannot_draw(tmp_path, capsys):
    archive = tmp_path / "d.h5"
    assert main(["decay", "dekat-4m", "--duration", "3", "-o", str(archive)]) == 0
    assert main(["animate", str(archive), "--every", "2"]) == 0
    assert "(4 frames" in capsys.readouterr().out             # snapshots at 0, 0.5, ..., 3 s
    assert (tmp_path / "d.gif").stat().st_size > 10_000
    assert main(["animate", str(archive), "-o", str(tmp_path / "d.avi")]) == 2
    assert "allowed suffixes are .gif, .mp4" in capsys.readouterr().err


def test_decay_archive_holds_the_fit_and_the_roll_damping(tmp_path, capsys):
    """The decay's fit and the damping it implies go into the archive (reference: the
    roll-decay relations a = pi zeta, b = (4/3) B2 / (I + A), B_e = B1 + (8 / 3 pi) omega phi_a
    B2 with omega = 2 pi / the mean period; rel 1e-12, the same arithmetic)."""
    output = tmp_path / "d.h5"
    assert main(["decay", "dekat-4m", "--duration", "120", "-o", str(output)]) == 0
    assert "equivalent linear B44 = " in capsys.readouterr().out
    a = read_archive(output)["attributes"]
    inertia = a["roll_inertia_with_added_kg_m2"]
    omega = 2 * math.pi / a["decay_period_mean_s"]
    b1 = 2 * (a["decay_a"] / math.pi) * omega * inertia
    b2 = 0.75 * a["decay_b_per_rad"] * inertia
    assert a["roll_damping_linear_N_m_s"] == pytest.approx(b1, rel=1e-12)
    assert a["roll_damping_quadratic_N_m_s2"] == pytest.approx(b2, rel=1e-12)
    assert a["roll_damping_equivalent_N_m_s"] == pytest.approx(
        b1 + 8 / (3 * math.pi) * omega * math.radians(5.0) * b2, rel=1e-12)
    assert a["decay_q_per_deg"] == pytest.approx(a["decay_b_per_rad"] * math.pi / 180, rel=1e-12)


def _survival_archive(path):
    """A finished survival archive of 2 heights x 2 seeds, the realisations made up: at
    Hs 1.5 m both survive, at 3 m the first capsizes 400 s after the damage."""
    from coupling.results.archive import ArchiveWriter
    from coupling.run.survival import survival_variables
    from coupling.run.sweep import REALISATION_DIMENSION
    variables = survival_variables()
    rows = []
    for index, (height, seed, capsized) in enumerate([(1.5, 1, 0), (1.5, 2, 0), (3.0, 1, 1),
                                                      (3.0, 2, 0)]):
        row = {name: 0.0 for name, v in variables.items() if v.kind == "float"}
        row.update(realisation=index, significant_height_m=height, seed=seed,
                   capsized=capsized, capsize_heel_sign=capsized,
                   deck_water_height_asymptotic_m=0.1 * (index + 1),
                   time_to_capsize_s=400.0 if capsized else math.nan,
                   status="capsized at 420 s" if capsized else "done")
        rows.append(row)
    with ArchiveWriter(path, dimension=REALISATION_DIMENSION, variables=variables,
                       case='name = "made-up"\n', fluid_model="swe2d", sequence_start=1,
                       attributes={"scenario": "survival"}) as writer:
        for row in rows:
            writer.append(**row)
    return rows


def _csv_rows(path):
    import csv
    with open(path, encoding="utf-8") as stream:
        return [row for row in csv.reader(stream) if row and not row[0].startswith("#")]


def test_export_writes_a_survival_sweep_per_realisation_and_per_height(tmp_path, capsys):
    """A survival archive exports as two CSV files, names and units in the two header rows:
    one row per realisation (the archive's values) and one per significant height with the
    counts, the capsize fraction k/n and its exact 95 % (Clopper-Pearson) interval. Reference
    for n = 2, k = 1: P(X >= 1 | p_low) = 0.025 and P(X <= 1 | p_high) = 0.025 give
    p_low = 1 - sqrt(0.975), p_high = sqrt(0.975); rtol 1e-9 (scipy's root finding of the
    beta quantile, far tighter in practice), atol 0."""
    archive = tmp_path / "surv.h5"
    made = _survival_archive(archive)
    folder = tmp_path / "out"
    assert main(["export", str(archive), "--csv", str(folder)]) == 0
    assert sorted(p.name for p in folder.iterdir()) == ["surv-realisation.csv",
                                                        "surv-summary.csv"]
    names, units, *values = _csv_rows(folder / "surv-realisation.csv")
    assert len(values) == 4
    column = {name: k for k, name in enumerate(names)}
    assert units[column["significant_height_m"]] == "m" and units[column["seed"]] == "1"
    assert units[column["time_to_capsize_s"]] == "s"
    assert [row[column["status"]] for row in values] == [r["status"] for r in made]
    assert [float(row[column["deck_water_height_asymptotic_m"]]) for row in values] == \
        [r["deck_water_height_asymptotic_m"] for r in made]
    names, units, *values = _csv_rows(folder / "surv-summary.csv")
    column = {name: k for k, name in enumerate(names)}
    assert units[column["significant_height_m"]] == "m"
    assert units[column["capsize_probability"]] == "1"
    assert units[column["mean_time_to_capsize_s"]] == "s"
    assert [float(row[column["significant_height_m"]]) for row in values] == [1.5, 3.0]
    assert [int(row[column["runs"]]) for row in values] == [2, 2]
    assert [int(row[column["capsized"]]) for row in values] == [0, 1]
    assert float(values[1][column["capsize_probability"]]) == 0.5
    low, high = (float(values[1][column[name]]) for name in ("capsize_probability_low_95",
                                                               "capsize_probability_high_95"))
    assert low == pytest.approx(1.0 - math.sqrt(0.975), rel=1e-9, abs=0.0)
    assert high == pytest.approx(math.sqrt(0.975), rel=1e-9, abs=0.0)
    assert float(values[1][column["mean_time_to_capsize_s"]]) == 400.0


def test_a_failed_export_leaves_no_folder(tmp_path, capsys):
    """Whatever stops an export (not an archive, a damaged one, one without records) leaves
    no folder behind that it created."""
    picture = tmp_path / "figure.png"
    picture.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(200))
    damaged = tmp_path / "damaged.h5"
    _survival_archive(damaged)
    damaged.write_bytes(damaged.read_bytes()[:800])
    for source in (picture, damaged):
        folder = tmp_path / f"csv-{source.stem}"
        assert main(["export", str(source), "--csv", str(folder)]) == 2
        assert len(capsys.readouterr().err.strip().splitlines()) == 1
        assert not folder.exists(), source


def test_the_volume_correction_warning_speaks_the_summary_s_measure(tmp_path):
    """The volume-correction warning of the quick start's decay: prefixed like every message,
    no Python attribute named, its figure in the form and on the base of the summary's
    per-body line ("volume correction +0.26 % of its water": signed, of the body's water),
    and the instant it passed the 1 % mark."""
    import re
    result = subprocess.run([sys.executable, "-m", "coupling.app.cli", "decay", "dekat-4m",
                             "--duration", "30", "-o", str(tmp_path / "d.h5")],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    warnings = [line for line in result.stderr.splitlines() if "volume correction" in line]
    assert len(warnings) == 1, result.stderr
    warning = warnings[0]
    assert warning.startswith("sloshroll: WARNING: ")
    assert not re.search(r"[A-Za-z]\w*\.[a-z_]+\b", warning.split(" (")[0]), warning
    assert "volume_added" not in warning and "Glimm1D" not in warning
    share = re.search(r"volume correction ([+-]\d+\.\d\d) % of the water by t = \d+\.\d s",
                      warning)
    assert share and abs(float(share.group(1))) > 1.0, warning
    assert re.search(r"volume correction [+-]\d+\.\d\d % of its water", result.stdout)


def _made_rao_archive(path, wave_height):
    """A finished RAO archive of one period at ``wave_height`` (m), as ``sloshroll rao``
    writes its attributes."""
    from coupling.results.archive import ArchiveWriter, RAO_VARIABLES
    with ArchiveWriter(path, dimension=("period", "s", "regular wave period"),
                       variables=RAO_VARIABLES, case='name = "dekat-intact"\n',
                       fluid_model="frozen", sequence_start=1,
                       attributes={"scenario": "rao", "wave_height_m": wave_height}) as writer:
        writer.append(period=9.0, roll_rao_deg_per_m=1.0, roll_rao_per_slope=1.0,
                      heave_rao=1.0, wave_height=wave_height, steepness=0.01, status="done")


def test_messages_name_what_is_wrong(tmp_path, capsys):
    """Each message names the field or the file at fault and what is allowed, in one line with
    exit code 2: the tank's offset (not its breadth) that pushes it out of the hull; an empty
    case file; a picture given as an archive; an RAO archive of another wave height; an
    unfinished run's archive (only its .partial there); a KG above the deck; more workers than
    cores."""
    shifted = tmp_path / "shifted.toml"
    shifted.write_text(DEKAT_4M_CASE.replace("fill_depth_m = 4.0",
                                             "fill_depth_m = 4.0\ncenter_y_m = 8.0"))
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    picture = tmp_path / "figure.png"
    picture.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(200))
    rao = tmp_path / "rao.h5"
    _made_rao_archive(rao, 2.0)
    (tmp_path / "unfinished.h5.partial").write_bytes(b"")
    too_many = len(os.sched_getaffinity(0)) + 1
    for argv, expected in (
            (["decay", str(shifted), "-o", str(tmp_path / "o.h5")],
             ["tanks[0].center_y_m = 8 m", "between -7.72 and 7.72 m", "breadth 47.2 m"]),
            (["decay", str(empty), "-o", str(tmp_path / "o.h5")],
             [f"{empty}: the case file is empty", "[ship]"]),
            (["plot", str(picture)], ["figure.png", "not an HDF5 file"]),
            (["rao", "dekat-intact", "--periods", "9", "--wave-height", "3", "-o", str(rao)],
             ["--wave-height = 3 m", "wave height 2 m", "--wave-height 2"]),
            (["plot", str(tmp_path / "unfinished.h5")],
             ["unfinished.h5.partial", "unfinished", "stopped"]),
            (["hull", "box-barge", "--kg", "12", "--displacement-t", "1000"],
             ["--kg = 12 m", "below the deck", "D = "]),
            (["survival", "roro-s1", "--workers", str(too_many), "-o", str(tmp_path / "s.h5")],
             [f"--workers = {too_many}: at most {too_many - 1}"])):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("sloshroll: error: "), err
        assert all(text in lines[0] for text in expected), lines[0]
        assert "Traceback" not in err
