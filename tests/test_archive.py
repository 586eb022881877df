"""Result archives (coupling/results/archive.py, docs/archives.md): layout read back with h5py and
with xarray, atomic finish, the abandon path, a SIGKILLed writer, determinism, bad paths."""
import datetime
import math
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import h5py
import numpy as np
import pytest

from coupling.results import archive as archive_module
from coupling.results.archive import (PERIOD_DIMENSION, RAO_VARIABLES, TIME_DIMENSION,
                                      TIME_VARIABLES, ArchiveError, ArchiveWriter, Axis, Snapshots,
                                      Variable, read_archive)

CASE = 'name = "dekat-4m"\n[compartment]\nfill_depth = 4.0\n'
REPO = Path(__file__).resolve().parents[1]
CELLS = np.linspace(-15.0, 15.0, 8)              # cell centres, m


def decay_writer(path, **options):
    """A time-domain archive with the standard variables and a free-surface snapshot."""
    snapshots = Snapshots(cell=CELLS, variables={"surface": Variable("m", "water depth")})
    return ArchiveWriter(path, dimension=TIME_DIMENSION, variables=TIME_VARIABLES, case=CASE,
                         fluid_model="swe1d", sequence_start=7, snapshots=snapshots,
                         attributes={"roll0_deg": 10.0, "note": "test run"}, **options)


def decay_rows(n, start=0):
    """Rows whose values are known functions of the row index (a prefix can be checked)."""
    k = np.arange(start, start + n, dtype=float)
    return dict(time=0.05 * k, roll=0.1 * np.cos(k), roll_rate=-0.1 * np.sin(k), sway=1e-3 * k,
                heave=-2e-3 * k, fluid_roll_moment=1e7 * np.sin(k), fluid_volume=np.full(n, 2620.0))


def write_decay(path, rows=50, block=1, **options):
    """Append ``rows`` rows in blocks of ``block`` (1: scalars), a snapshot every 10 rows."""
    with decay_writer(path, **options) as archive:
        for start in range(0, rows, block):
            values = decay_rows(min(block, rows - start), start)
            if block == 1:
                values = {name: value[0] for name, value in values.items()}
            archive.append(**values)
            for k in range(start, min(start + block, rows)):
                if k % 10 == 0:
                    archive.append_snapshot(time_snapshot=0.05 * k, surface=np.full(8, 4.0 + k))
    return path


def write_rao(path):
    with ArchiveWriter(path, dimension=PERIOD_DIMENSION, variables=RAO_VARIABLES, case=CASE,
                       fluid_model="swe1d", sequence_start=1) as archive:
        archive.append(period=8.0, roll_rao_deg_per_m=1.5, roll_rao_per_slope=0.4, heave_rao=0.9,
                       wave_height=2.0, steepness=0.02, status="done")
        archive.append(period=[8.5, 9.0], roll_rao_deg_per_m=[1.7, math.nan],
                       roll_rao_per_slope=[0.5, math.nan], heave_rao=[0.92, math.nan],
                       wave_height=[2.0, 2.0], steepness=[0.018, 0.016],
                       status=["done", "failed: capsized at t = 312.5 s (roll 1.2 rad) – ø"])
    return path


def test_round_trip_h5py(tmp_path):
    path = write_decay(tmp_path / "decay.h5")
    expected = decay_rows(50)
    with h5py.File(path, "r") as f:
        attrs = f.attrs
        assert attrs["format_version"] == 1 and attrs["format_version"].dtype.kind == "i"
        assert attrs["complete"] == 1
        assert attrs["case"] == CASE and attrs["fluid_model"] == "swe1d"
        assert attrs["sequence_start"] == 7
        assert attrs["roll0_deg"] == 10.0 and attrs["note"] == "test run"
        assert attrs["creator"].startswith("sloshroll ")
        created = datetime.datetime.fromisoformat(attrs["created"].replace("Z", "+00:00"))
        assert created.utcoffset() == datetime.timedelta(0)
        for name, dataset in f.items():
            assert isinstance(dataset.attrs["units"], str), name
            assert isinstance(dataset.attrs["long_name"], str) and dataset.attrs["long_name"]
        assert f["time"].is_scale and f["time"].attrs["units"] == "s"
        for name, variable in TIME_VARIABLES.items():
            dataset = f[name]
            assert dataset.attrs["units"] == variable.units
            assert dataset.attrs["long_name"] == variable.long_name
            assert dataset.dims[0]["time"] == f["time"]
            # Exact: float64 values stored and read back unchanged.
            np.testing.assert_array_equal(dataset[()], expected[name])
        np.testing.assert_array_equal(f["time"][()], expected["time"])
        assert f["surface"].shape == (5, 8)
        assert f["surface"].dims[0]["time_snapshot"] == f["time_snapshot"]
        assert f["surface"].dims[1]["cell"] == f["cell"]
        np.testing.assert_array_equal(f["cell"][()], CELLS)
        np.testing.assert_array_equal(f["time_snapshot"][()], 0.05 * np.arange(0, 50, 10))
        np.testing.assert_array_equal(f["surface"][:, 0], 4.0 + np.arange(0, 50, 10))


def test_round_trip_xarray(tmp_path):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    with xr.open_dataset(write_decay(tmp_path / "decay.h5"), engine="h5netcdf") as ds:
        assert dict(ds.sizes) == {"time": 50, "time_snapshot": 5, "cell": 8}
        assert set(ds.coords) == {"time", "time_snapshot", "cell"}
        assert set(ds.data_vars) == set(TIME_VARIABLES) | {"surface"}
        assert ds["surface"].dims == ("time_snapshot", "cell")
        assert ds["time"].attrs["units"] == "s" and ds["cell"].attrs["units"] == "m"
        for name, variable in TIME_VARIABLES.items():
            assert ds[name].dims == ("time",)
            assert ds[name].attrs["units"] == variable.units
            assert ds[name].attrs["long_name"] == variable.long_name
            np.testing.assert_array_equal(ds[name].values, decay_rows(50)[name])
        np.testing.assert_array_equal(ds["cell"].values, CELLS)
        assert ds.attrs["complete"] == 1 and ds.attrs["case"] == CASE
        assert ds.attrs["sequence_start"] == 7

    with xr.open_dataset(write_rao(tmp_path / "rao.h5"), engine="h5netcdf") as ds:
        assert dict(ds.sizes) == {"period": 3}
        np.testing.assert_array_equal(ds["period"].values, [8.0, 8.5, 9.0])
        assert ds["status"].dims == ("period",)
        assert list(ds["status"].values) == [
            "done", "done", "failed: capsized at t = 312.5 s (roll 1.2 rad) – ø"]
        assert ds["roll_rao_deg_per_m"].attrs["units"] == "deg/m"
        assert np.isnan(ds["heave_rao"].values[2])


def test_grid_snapshots_round_trip(tmp_path):
    # Deck depth snapshots (swe2d): (time_snapshot, x, y) with x and y as dimension scales,
    # written in blocks and one at a time, read back exactly with h5py, xarray and read_archive.
    x, y = np.linspace(-30.0, 30.0, 3), np.linspace(-12.0, 12.0, 5)
    snapshots = Snapshots(variables={"depth": Variable("m", "water depth on the deck")},
                          axes={"x": Axis(x, "m", "cell-centre x"),
                                "y": Axis(y, "m", "cell-centre y")})
    assert snapshots.shape == (3, 5)
    depth = np.arange(4 * 3 * 5, dtype=float).reshape(4, 3, 5)
    path = tmp_path / "deck.h5"
    with ArchiveWriter(path, dimension=TIME_DIMENSION, variables=TIME_VARIABLES, case=CASE,
                       fluid_model="swe2d", sequence_start=1, snapshots=snapshots) as archive:
        archive.append(**{name: value[0] for name, value in decay_rows(1).items()})
        archive.append_snapshot(time_snapshot=0.0, depth=depth[0])
        archive.append_snapshot(time_snapshot=[0.5, 1.0, 1.5], depth=depth[1:])
        with pytest.raises(ValueError, match=r"\(3, 5\) values per row"):
            archive.append_snapshot(time_snapshot=2.0, depth=np.ones((5, 3)))
    with h5py.File(path, "r") as f:
        assert f["depth"].dims[1]["x"] == f["x"] and f["depth"].dims[2]["y"] == f["y"]
        assert f["x"].attrs["units"] == "m" and f["y"].attrs["long_name"] == "cell-centre y"
    data = read_archive(path)
    assert data["variables"]["depth"]["dims"] == ("time_snapshot", "x", "y")
    np.testing.assert_array_equal(data["variables"]["depth"]["values"], depth)
    np.testing.assert_array_equal(data["variables"]["y"]["values"], y)
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds["depth"].dims == ("time_snapshot", "x", "y")
        assert dict(ds.sizes) == {"time": 1, "time_snapshot": 4, "x": 3, "y": 5}
        np.testing.assert_array_equal(ds["x"].values, x)
    with pytest.raises(ValueError, match="either cell"):
        Snapshots(cell=x, variables={"depth": Variable("m", "d")},
                  axes={"x": Axis(x, "m", "x")})


def test_read_archive(tmp_path):
    data = read_archive(write_rao(tmp_path / "rao.h5"))
    assert data["complete"] is True
    assert data["attributes"]["fluid_model"] == "swe1d"
    assert data["attributes"]["format_version"] == 1
    assert data["dimensions"] == {"period": 3}
    status = data["variables"]["status"]
    assert status["dims"] == ("period",) and status["values"].dtype.kind == "U"
    assert status["values"][2].startswith("failed: capsized")
    rao = data["variables"]["roll_rao_deg_per_m"]
    assert rao["units"] == "deg/m" and rao["long_name"] == RAO_VARIABLES[
        "roll_rao_deg_per_m"].long_name
    np.testing.assert_array_equal(rao["values"][:2], [1.5, 1.7])
    assert data["variables"]["period"]["units"] == "s"


def test_finish_is_atomic(tmp_path):
    path = tmp_path / "decay.h5"
    path.write_bytes(b"previous archive")
    partial = tmp_path / "decay.h5.partial"
    archive = decay_writer(path)
    archive.append(**decay_rows(5))
    assert partial.is_file()
    assert path.read_bytes() == b"previous archive"   # untouched until finish()
    assert archive.finish() == path
    assert not partial.exists()
    data = read_archive(path)
    assert data["complete"] and data["dimensions"]["time"] == 5
    with pytest.raises(ValueError, match="finished"):
        archive.append(**decay_rows(1))


def test_exception_leaves_partial_marked_incomplete(tmp_path):
    path = tmp_path / "decay.h5"
    with pytest.raises(RuntimeError, match="solver blew up"):
        with decay_writer(path, flush_interval=math.inf) as archive:
            archive.append(**decay_rows(12))           # buffered: abandon() must still write it
            raise RuntimeError("solver blew up")
    assert not path.exists()
    data = read_archive(tmp_path / "decay.h5.partial")
    assert data["complete"] is False
    assert data["dimensions"]["time"] == 12
    np.testing.assert_array_equal(data["variables"]["roll"]["values"], decay_rows(12)["roll"])


def test_buffered_rows_reach_the_file_on_flush(tmp_path):
    path = tmp_path / "decay.h5"
    archive = decay_writer(path, flush_interval=math.inf, buffer_rows=100)
    archive.append(**decay_rows(10))
    depth = np.full(8, 4.0)
    archive.append_snapshot(time_snapshot=0.0, surface=depth)
    depth[:] = -1.0                                 # the buffer holds a copy
    # The writer is live: read_archive reads it in SWMR mode.
    assert read_archive(archive.partial_path)["dimensions"]["time"] == 0
    archive.flush()
    assert read_archive(archive.partial_path)["dimensions"]["time"] == 10
    archive.append(**decay_rows(99, start=10))
    assert read_archive(archive.partial_path)["dimensions"]["time"] == 10
    archive.append(**decay_rows(1, start=109))      # 100 rows waiting = buffer_rows: written
    assert read_archive(archive.partial_path)["dimensions"]["time"] == 110
    archive.finish()
    np.testing.assert_array_equal(read_archive(path)["variables"]["surface"]["values"],
                                  np.full((1, 8), 4.0))


KILLED_WRITER = textwrap.dedent("""
    import sys
    import numpy as np
    from coupling.results.archive import ArchiveWriter, Variable
    names = ["roll", "roll_rate", "sway", "heave", "fluid_roll_moment", "fluid_volume"]
    variables = {name: Variable("1", name) for name in names}
    variables["status"] = Variable("", "row label", kind="str")
    archive = ArchiveWriter(sys.argv[1], dimension=("time", "s", "time"), variables=variables,
                            case="", fluid_model="swe1d", sequence_start=1, flush_interval=0)
    k = 0
    while True:
        archive.append(time=0.5 * k, status=f"row {k}",
                       **{name: k + j for j, name in enumerate(names)})
        k += 1
        if k == 100:
            print("running", flush=True)
""")


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL (POSIX)")
def test_sigkilled_writer_leaves_readable_incomplete_prefix(tmp_path):
    path = tmp_path / "killed.h5"
    environment = dict(os.environ, PYTHONPATH=str(REPO))
    child = subprocess.Popen([sys.executable, "-c", KILLED_WRITER, str(path)],
                             stdout=subprocess.PIPE, text=True, env=environment)
    try:
        assert child.stdout.readline() == "running\n"
        os.kill(child.pid, signal.SIGKILL)          # while it appends (and flushes) rows
    finally:
        child.kill()
        child.wait(timeout=10)
        child.stdout.close()
    assert not path.exists()
    partial = tmp_path / "killed.h5.partial"
    with pytest.raises(OSError):
        h5py.File(partial, "r").close()             # still marked open by a SWMR writer
    with h5py.File(partial, "r", swmr=True) as f:
        assert f.attrs["complete"] == 0
        lengths = {name: f[name].shape[0] for name in f}
    data = read_archive(partial)
    rows = data["dimensions"]["time"]
    assert rows >= 100 and rows == min(lengths.values())
    assert data["complete"] is False
    values = data["variables"]
    np.testing.assert_array_equal(values["time"]["values"], 0.5 * np.arange(rows))
    for j, name in enumerate(["roll", "roll_rate", "sway", "heave", "fluid_roll_moment",
                              "fluid_volume"]):
        np.testing.assert_array_equal(values[name]["values"], np.arange(rows) + j)
    assert list(values["status"]["values"]) == [f"row {k}" for k in range(rows)]


def _dataset_bytes(path):
    with h5py.File(path, "r") as f:
        return {name: (f[name].asstr()[()].tolist() if h5py.check_string_dtype(f[name].dtype)
                       else f[name][()].tobytes()) for name in f}


def _file_bytes_without_created(path):
    with h5py.File(path, "r") as f:
        created = f.attrs["created"].encode()
    return path.read_bytes().replace(created, b"#" * len(created))


def test_identical_input_gives_identical_datasets_and_files(tmp_path):
    first = write_decay(tmp_path / "first.h5", flush_interval=math.inf)
    second = write_decay(tmp_path / "second.h5", flush_interval=math.inf)
    assert _dataset_bytes(first) == _dataset_bytes(second)
    # Same writes in the same order: the whole files differ only in the `created` time.
    assert _file_bytes_without_created(first) == _file_bytes_without_created(second)
    # Written in other blocks, each written and flushed at once: same dataset bytes.
    third = write_decay(tmp_path / "third.h5", block=7, flush_interval=0)
    assert _dataset_bytes(first) == _dataset_bytes(third)


def test_bad_output_paths_raise_archive_error(tmp_path):
    def writer(path):
        return ArchiveWriter(path, dimension=TIME_DIMENSION, variables=TIME_VARIABLES,
                             case=CASE, fluid_model="swe1d", sequence_start=1)

    missing = tmp_path / "no_such_dir" / "out.h5"
    with pytest.raises(ArchiveError, match="does not exist") as error:
        writer(missing)
    assert str(missing) in str(error.value)
    with pytest.raises(ArchiveError, match="is a directory") as error:
        writer(tmp_path)
    assert str(tmp_path) in str(error.value)
    a_file = tmp_path / "plain.txt"
    a_file.write_text("x")
    with pytest.raises(ArchiveError, match="is not a directory"):
        writer(a_file / "out.h5")
    (tmp_path / "busy.h5.partial").mkdir()
    with pytest.raises(ArchiveError, match="temporary name .* is a directory"):
        writer(tmp_path / "busy.h5")
    assert issubclass(ArchiveError, ValueError)
    # Nothing was created by the refused writers.
    assert sorted(tmp_path.iterdir()) == sorted([a_file, tmp_path / "busy.h5.partial"])


def test_unwritable_directory_raises_archive_error(tmp_path, monkeypatch):
    # Root may write anywhere, so the permission check is simulated as well as exercised.
    monkeypatch.setattr(archive_module.os, "access", lambda path, mode: False)
    with pytest.raises(ArchiveError, match="is not writable") as error:
        ArchiveWriter(tmp_path / "out.h5", dimension=TIME_DIMENSION, variables=TIME_VARIABLES,
                      case=CASE, fluid_model="swe1d", sequence_start=1)
    assert str(tmp_path / "out.h5") in str(error.value)


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0,
                    reason="root ignores directory permissions")
def test_read_only_directory_raises_archive_error(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        with pytest.raises(ArchiveError, match="not writable"):
            ArchiveWriter(locked / "out.h5", dimension=TIME_DIMENSION,
                          variables=TIME_VARIABLES, case=CASE, fluid_model="swe1d",
                          sequence_start=1)
    finally:
        locked.chmod(0o700)


def test_second_writer_on_the_same_path_is_refused(tmp_path):
    first = decay_writer(tmp_path / "out.h5")
    with pytest.raises(ArchiveError, match="another run is writing"):
        decay_writer(tmp_path / "out.h5")
    first.finish()
    decay_writer(tmp_path / "out.h5").finish()      # free again once the first has finished


def test_append_checks_names_shapes_and_types(tmp_path):
    archive = decay_writer(tmp_path / "out.h5")
    row = {name: value[0] for name, value in decay_rows(1).items()}
    with pytest.raises(ValueError, match="missing fluid_volume") as error:
        archive.append(**{k: v for k, v in row.items() if k != "fluid_volume"})
    assert "expected exactly" in str(error.value)
    with pytest.raises(ValueError, match="unknown pitch"):
        archive.append(pitch=0.0, **row)
    with pytest.raises(ValueError, match="same number of rows"):
        archive.append(**dict(row, roll=[0.1, 0.2]))
    with pytest.raises(ValueError, match="roll: values must be float"):
        archive.append(**dict(row, roll="0.1"))
    with pytest.raises(ValueError, match="must be finite"):
        archive.append(**dict(row, time=math.nan))
    with pytest.raises(ValueError, match="8 values per row"):
        archive.append_snapshot(time_snapshot=0.0, surface=np.ones(7))
    with pytest.raises(ValueError, match="missing surface"):
        archive.append_snapshot(time_snapshot=0.0)
    archive.append(**row)                           # the failed calls left nothing behind
    archive.finish()
    assert read_archive(tmp_path / "out.h5")["dimensions"]["time"] == 1


def test_writer_arguments_are_checked(tmp_path):
    common = dict(dimension=TIME_DIMENSION, variables=TIME_VARIABLES, case=CASE,
                  fluid_model="swe1d")
    with pytest.raises(ValueError, match="sequence_start"):
        ArchiveWriter(tmp_path / "a.h5", sequence_start=1.5, **common)
    with pytest.raises(ValueError, match="attribute complete"):
        ArchiveWriter(tmp_path / "a.h5", sequence_start=1, attributes={"complete": 1}, **common)
    with pytest.raises(ValueError, match="used twice"):
        ArchiveWriter(tmp_path / "a.h5", sequence_start=1,
                      **dict(common, variables={"time": Variable("s", "again")}))
    with pytest.raises(ValueError, match="kind"):
        Variable("m", "depth", kind="complex")
    assert list(tmp_path.iterdir()) == []           # checked before the file is touched


def test_creator_names_version_and_revision():
    assert archive_module.creator().startswith("sloshroll ")
    assert " (git " in archive_module.creator() and archive_module.creator().endswith(")")


def _git(directory, *command):
    return subprocess.run(["git", *command], cwd=directory, capture_output=True, text=True,
                          check=True).stdout.strip()


def test_version_names_the_git_commit_of_the_checkout_it_runs_from():
    """``sloshroll --version`` run from this checkout names its commit (``git rev-parse
    --short HEAD``), "-dirty" after it when tracked files differ from that commit."""
    commit = _git(REPO, "rev-parse", "--short", "HEAD")
    dirty = bool(_git(REPO, "status", "--porcelain", "--untracked-files=no"))
    result = subprocess.run([sys.executable, "-m", "coupling.app.cli", "--version"], cwd=REPO,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert f"(git {commit}{'-dirty' if dirty else ''})" in result.stdout, result.stdout


def test_git_revision_of_a_repository_a_plain_folder_and_without_git(tmp_path, monkeypatch):
    """The revision of a folder that is the top of a git repository: its commit, "-dirty" once
    a tracked file is changed; "unknown" for a folder that is not one, or when git cannot be
    run."""
    repository = tmp_path / "repo"
    repository.mkdir()
    _git(repository, "init", "-q")
    (repository / "file.txt").write_text("one\n")
    _git(repository, "add", "file.txt")
    _git(repository, "-c", "user.name=t", "-c", "user.email=t@example.org", "commit", "-q",
         "-m", "first")
    commit = _git(repository, "rev-parse", "--short", "HEAD")
    assert archive_module.git_revision(repository) == commit
    (repository / "file.txt").write_text("two\n")
    assert archive_module.git_revision(repository) == f"{commit}-dirty"
    inner = repository / "inner"               # inside the repository, but not its top
    inner.mkdir()
    assert archive_module.git_revision(inner) == "unknown"
    plain = tmp_path / "plain"
    plain.mkdir()
    assert archive_module.git_revision(plain) == "unknown"
    monkeypatch.setenv("PATH", str(tmp_path / "no-such-bin"))
    assert archive_module.git_revision(repository) == "unknown"
