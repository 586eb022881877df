"""Bit-identical archives across a code move: the same CLI commands, run from two checkouts, write
the same HDF5 archives and CSV files.

What it proves: a refactoring that only moves code (between modules, packages, layers) changes no
result. ``run`` drives the ``sloshroll`` CLI in subprocesses (``python -m coupling.app.cli``,
with the caller's environment, so ``PYTHONPATH`` picks the checkout that is exercised) through a
fixed set of short commands, each writing one archive into OUTDIR:

* ``decay CASE --duration D`` for every built-in case but ``bucket-drain`` (its ship is held
  fixed, the CLI refuses a decay of it: "use sloshroll run");
* ``run CASE --duration D`` for every built-in case (box-flooding, bucket-drain, deck-flooding,
  dekat-16m, dekat-1m, dekat-4m, dekat-intact, roro-s1, roro-s2, roro-s3); D defaults to 40 s,
  so that the Ro-Ro damage (open at 20 s) floods and the de Kat and box-barge decays have the
  four roll peaks of a decay analysis (the Ro-Ro decays, with a longer roll period, have 1-2);
* ``rao dekat-4m --periods 9,10 --no-refine --workers 1``;
* ``survival roro-s1 --hs 2.45 --seeds 2 --duration 60 --min-exposure 0 --workers 1`` (a
  check of the archive's bits, not a survival verdict);
* ``export --csv OUTDIR/csv`` of the ``run roro-s1`` archive (labelled per-compartment and
  per-opening columns).

Each command's stdout and stderr go to OUTDIR/<name>.log, the import locations of ``coupling``,
``ship`` and ``sloshing`` to OUTDIR/packages.log (and the output), the case list of
``sloshroll cases`` to OUTDIR/cases.log (a case it lists that the fixed set lacks is named in the
output). A failing command is reported with its exit code, not fatal; ``run`` exits 0 once every
command has been tried, so that a chain goes on to ``compare``, which names the archives present
on one side only. The subprocesses run in OUTDIR, so the folder they are started from (a
checkout, put first on sys.path by ``-m``) does not decide which code runs; OUTDIR must be new
or empty (a resumable sweep would otherwise resume an old archive).

``compare DIR_A DIR_B`` takes every ``*.h5``, ``*.h5.partial`` and ``*.csv`` under either folder
(by relative path) and reports, one line per difference: a file on one side only; for HDF5, the
set of groups, datasets and links, every dataset's type, shape and values (numeric data
``numpy.array_equal(..., equal_nan=True)`` and then byte for byte, so signed zeros and NaN
payloads count; strings, references and compounds by plain equality, object references as the
path of the object they name), every attribute's type, shape and value (byte for byte for
numbers), except the attributes that legitimately differ between runs and revisions: by name,
``created`` and ``creator`` exactly, and any name matching ``VOLATILE_ATTRIBUTE_PATTERN``
(wall-clock times, hosts, users, git revisions); the names actually excluded are printed. CSV
files byte for byte (the first differing line is shown). ``--added NAME`` names an attribute the
change under test adds: side B may carry it where side A has none (counted and printed, not a
difference). It exits 1 if anything differs, 0 if
all is identical.

Cost (measured on 2 cores, another job running): ``run`` about 2 minutes (22 commands of 2-9 s,
each about 1.5 s of start-up) once numba's kernel cache of the checkout is warm; the first run
in a fresh checkout compiles and caches the kernels (in its __pycache__ folders): about 5
minutes. ``compare`` a few seconds.
Run:  PYTHONPATH=/path/to/reference python validation/compare_archives.py run /tmp/a &&
      PYTHONPATH=/path/to/candidate python validation/compare_archives.py run /tmp/b &&
      python validation/compare_archives.py compare /tmp/a /tmp/b
      (determinism: a second reference run into /tmp/a2, then compare /tmp/a /tmp/a2;
      --duration S shortens or lengthens every decay and run)
"""
import argparse
import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

# The built-in cases (as ``sloshroll cases`` lists them), fixed so that both checkouts run the
# same set.
CASES = ("box-flooding", "bucket-drain", "deck-flooding", "dekat-16m", "dekat-1m", "dekat-4m",
         "dekat-intact", "roro-s1", "roro-s2", "roro-s3")
# Cases the CLI refuses for decay, with its reason.
NO_DECAY = {"bucket-drain": "its ship is held fixed (flooding.ship_motion = \"fixed\"); the CLI "
                            "refuses a decay"}
DURATION_S = 40.0
RAO_CASE, RAO_PERIODS = "dekat-4m", "9,10"
SURVIVAL_CASE, SURVIVAL_HS, SURVIVAL_SEEDS, SURVIVAL_DURATION_S = "roro-s1", "2.45", 2, 60.0
EXPORTED = "run-roro-s1"          # the archive exported to CSV
TIMEOUT_S = 1800.0                # per command

# Attributes whose values differ between runs of the same code (the time of writing) or between
# revisions (the creator string names the package version and git revision).
VOLATILE_ATTRIBUTES = ("created", "creator")
VOLATILE_ATTRIBUTE_PATTERN = re.compile(
    r"created|creator|wall_?(time|clock)|(time|clock)(_s)?_wall|hostname|host_name|username|"
    r"user_name|git_(revision|commit|hash|describe)", re.IGNORECASE)
ARCHIVE_SUFFIXES = (".h5", ".h5.partial")
CSV_SUFFIX = ".csv"


@dataclass(frozen=True)
class Command:
    name: str               # log OUTDIR/<name>.log, archive OUTDIR/<name>.h5
    arguments: tuple        # after ``python -m coupling.app.cli``


@dataclass(frozen=True)
class Outcome:
    command: Command
    returncode: int         # None: timed out
    wall_s: float
    log: Path


def commands(outdir, duration=DURATION_S):
    """The fixed command set, archives and CSV files in ``outdir`` (absolute paths)."""
    outdir = Path(outdir).resolve()
    d = f"{duration:g}"
    listed = [Command(f"decay-{case}", ("decay", case, "--duration", d,
                                        "-o", str(outdir / f"decay-{case}.h5")))
              for case in CASES if case not in NO_DECAY]
    listed += [Command(f"run-{case}", ("run", case, "--duration", d,
                                       "-o", str(outdir / f"run-{case}.h5")))
               for case in CASES]
    listed.append(Command(f"rao-{RAO_CASE}", (
        "rao", RAO_CASE, "--periods", RAO_PERIODS, "--no-refine", "--workers", "1",
        "-o", str(outdir / f"rao-{RAO_CASE}.h5"))))
    listed.append(Command(f"survival-{SURVIVAL_CASE}", (
        "survival", SURVIVAL_CASE, "--hs", SURVIVAL_HS, "--seeds", str(SURVIVAL_SEEDS),
        "--duration", f"{SURVIVAL_DURATION_S:g}", "--min-exposure", "0", "--workers", "1",
        "-o", str(outdir / f"survival-{SURVIVAL_CASE}.h5"))))
    listed.append(Command(f"export-{EXPORTED}", (
        "export", "--csv", str(outdir / "csv"), str(outdir / f"{EXPORTED}.h5"))))
    return listed


def _cli(arguments):
    return [sys.executable, "-m", "coupling.app.cli", *arguments]


def package_locations(outdir):
    """(text, returncode): where ``coupling``, ``ship`` and ``sloshing`` import from when
    started in ``outdir`` with the current environment; the text is also OUTDIR/packages.log."""
    probe = ("import coupling, ship, sloshing\n"
             "for m in (coupling, ship, sloshing): print(m.__name__, m.__file__)\n")
    result = subprocess.run([sys.executable, "-c", probe], cwd=outdir, capture_output=True,
                            text=True)
    text = (f"python {sys.executable}\nPYTHONPATH={os.environ.get('PYTHONPATH', '')}\n"
            + result.stdout + result.stderr)
    (Path(outdir) / "packages.log").write_text(text, encoding="utf-8")
    return text, result.returncode


def listed_cases(outdir):
    """(names ``sloshroll cases`` lists, returncode); its output also goes to OUTDIR/cases.log."""
    result = subprocess.run(_cli(["cases"]), cwd=outdir, capture_output=True, text=True)
    (Path(outdir) / "cases.log").write_text(result.stdout + result.stderr, encoding="utf-8")
    names = [line.split()[0] for line in result.stdout.splitlines()
             if line and not line[0].isspace() and not line.startswith("fluid models")]
    return names, result.returncode


def run_all(outdir, duration=DURATION_S):
    """Run every command of :func:`commands` in ``outdir``, one after the other; yields an
    :class:`Outcome` as each ends."""
    outdir = Path(outdir).resolve()
    for command in commands(outdir, duration):
        log = outdir / f"{command.name}.log"
        start = time.perf_counter()
        with open(log, "w", encoding="utf-8") as handle:
            handle.write("$ sloshroll " + " ".join(command.arguments) + "\n")
            handle.flush()
            try:
                returncode = subprocess.run(_cli(command.arguments), cwd=outdir, stdout=handle,
                                            stderr=subprocess.STDOUT, timeout=TIMEOUT_S,
                                            env=os.environ.copy()).returncode
            except subprocess.TimeoutExpired:
                returncode = None
        yield Outcome(command, returncode, time.perf_counter() - start, log)


# ----------------------------------------------------------------------------------- compare

def _files(folder):
    """Relative paths (str) of the archives and CSV files under ``folder``."""
    folder = Path(folder)
    return {str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file()
            and (p.name.endswith(ARCHIVE_SUFFIXES) or p.name.endswith(CSV_SUFFIX))}


def volatile(name):
    """Whether an attribute's value legitimately differs between runs (by its name)."""
    return name in VOLATILE_ATTRIBUTES or VOLATILE_ATTRIBUTE_PATTERN.search(name) is not None


def _open(path):
    try:
        return h5py.File(path, "r")
    except OSError:          # a partial archive still marked open for SWMR writing
        return h5py.File(path, "r", swmr=True, locking=False)


def _type_text(dtype):
    """An HDF5-level description of a numpy/h5py dtype (strings, references, vlen, compound)."""
    string = h5py.check_string_dtype(dtype)
    if string is not None:
        return f"string({string.encoding}, length {string.length})"
    reference = h5py.check_ref_dtype(dtype)
    if reference is not None:
        return f"reference({reference.__name__})"
    vlen = h5py.check_vlen_dtype(dtype)
    if vlen is not None:
        return f"vlen({_type_text(vlen)})"
    if dtype.fields:
        return "compound(" + ", ".join(f"{n}: {_type_text(dtype.fields[n][0])}"
                                       for n in dtype.names) + ")"
    return dtype.str


def _plain(value, file):
    """A comparable form of an HDF5 value: references as the path they name, numbers as
    (dtype, shape, bytes), arrays of objects and compounds as nested tuples."""
    if isinstance(value, h5py.Reference):
        if not value:
            return ("reference", None)
        try:
            return ("reference", file[value].name)
        except (KeyError, ValueError, OSError):
            return ("reference", "<unresolvable>")
    if isinstance(value, np.ndarray):
        if value.dtype.fields or value.dtype.kind == "O":
            return ("array", value.shape, tuple(_plain(v, file) for v in value.ravel()))
        return ("array", value.dtype.str, value.shape, value.tobytes())
    if isinstance(value, np.void) and value.dtype.fields:
        return ("record", tuple(_plain(value[n], file) for n in value.dtype.names))
    if isinstance(value, np.generic):
        return ("scalar", value.dtype.str, value.tobytes())
    if isinstance(value, float):
        return ("float", np.float64(value).tobytes())
    return value


def _readable(value, file):
    """``value`` for a message: references as "->/path", arrays as lists, numpy scalars as
    Python numbers."""
    if isinstance(value, h5py.Reference):
        return f"->{_plain(value, file)[1]}"
    if isinstance(value, np.ndarray):
        return [_readable(v, file) for v in value] if value.ndim else _readable(value[()], file)
    if isinstance(value, np.void) and value.dtype.fields:
        return tuple(_readable(value[n], file) for n in value.dtype.names)
    if isinstance(value, np.generic):
        return value.item()
    return value


def _short(value, limit=80):
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _members(group, prefix=""):
    """{path: ("group" | "dataset" | "datatype" | "softlink -> target" | "externallink ...",
    object or None)} of everything below ``group``, links not followed."""
    found = {}
    for name in group:
        path = f"{prefix}/{name}"
        link = group.get(name, getlink=True)
        if isinstance(link, h5py.SoftLink):
            found[path] = (f"softlink -> {link.path}", None)
            continue
        if isinstance(link, h5py.ExternalLink):
            found[path] = (f"externallink -> {link.filename}:{link.path}", None)
            continue
        member = group[name]
        if isinstance(member, h5py.Group):
            found[path] = ("group", member)
            found.update(_members(member, path))
        elif isinstance(member, h5py.Dataset):
            found[path] = ("dataset", member)
        else:
            found[path] = ("datatype", member)
    return found


def _compare_attributes(a, b, path, excluded, added=frozenset()):
    """Differences between the attributes of HDF5 objects a and b; adds the names left out to
    ``excluded``. An attribute named in ``added`` may be on side B alone (the change adds it);
    where both have it, it is compared like any other."""
    differences = []
    names_a, names_b = set(a.attrs.keys()), set(b.attrs.keys())
    for name in sorted(names_a | names_b):
        if name in added and name in names_b and name not in names_a:
            excluded.add(f"{name} (added on side B)")
            continue
        if volatile(name):
            excluded.add(name)
            if (name in names_a) != (name in names_b):
                differences.append(f"{path}: attribute {name!r} (excluded from the values) on "
                                   f"side {'A' if name in names_a else 'B'} only")
            continue
        if name not in names_b or name not in names_a:
            side = "A" if name in names_a else "B"
            differences.append(f"{path}: attribute {name!r} on side {side} only")
            continue
        id_a, id_b = a.attrs.get_id(name), b.attrs.get_id(name)
        type_a, type_b = _type_text(id_a.dtype), _type_text(id_b.dtype)
        if type_a != type_b or id_a.shape != id_b.shape:
            differences.append(f"{path}: attribute {name!r}: type/shape {type_a} {id_a.shape} "
                               f"vs {type_b} {id_b.shape}")
            continue
        value_a, value_b = a.attrs[name], b.attrs[name]
        if _plain(value_a, a.file) != _plain(value_b, b.file):
            differences.append(f"{path}: attribute {name!r}: {_short(_readable(value_a, a.file))}"
                               f" vs {_short(_readable(value_b, b.file))}")
    return differences


def _compare_values(a, b, path):
    """Differences between the values of datasets a and b of the same type and shape."""
    values_a, values_b = a[()], b[()]
    if a.dtype.fields or a.dtype.kind in "OSUV":
        if _plain(values_a, a.file) == _plain(values_b, b.file):
            return []
        flat_a, flat_b = np.ravel(values_a), np.ravel(values_b)
        unequal = [k for k in range(flat_a.size) if _plain(flat_a[k], a.file)
                   != _plain(flat_b[k], b.file)]
        first = unequal[0] if unequal else 0
        return [f"{path}: {len(unequal)} of {flat_a.size} values differ, first at flat index "
                f"{first}: {_short(_readable(flat_a[first], a.file))} vs "
                f"{_short(_readable(flat_b[first], b.file))}"]
    equal_nan = a.dtype.kind in "fc"
    if np.array_equal(values_a, values_b, equal_nan=equal_nan):
        if np.asarray(values_a).tobytes() == np.asarray(values_b).tobytes():
            return []
        bits_a = np.asarray(values_a).view(np.uint8).reshape(-1, a.dtype.itemsize)
        bits_b = np.asarray(values_b).view(np.uint8).reshape(-1, a.dtype.itemsize)
        count = int(np.any(bits_a != bits_b, axis=1).sum())
        return [f"{path}: values equal but the bits of {count} differ (signed zeros or NaN "
                "payloads)"]
    flat_a, flat_b = np.ravel(values_a), np.ravel(values_b)
    unequal = flat_a != flat_b
    if equal_nan:
        unequal &= ~(np.isnan(flat_a) & np.isnan(flat_b))
    where = np.flatnonzero(unequal)
    first = int(where[0])
    text = (f"{path}: {where.size} of {flat_a.size} values differ, first at flat index {first}: "
            f"{flat_a[first].item()!r} vs {flat_b[first].item()!r}")
    if a.dtype.kind in "fiu":
        with np.errstate(invalid="ignore", over="ignore"):
            spread = np.abs(flat_a[where].astype(float) - flat_b[where].astype(float))
        largest = np.nanmax(spread) if np.any(~np.isnan(spread)) else np.nan
        text += f", largest |difference| {largest:.3e}"
    return [text]


def compare_archives(path_a, path_b, excluded, added=frozenset()):
    """One text per difference between two HDF5 files; ``excluded`` collects the names of the
    attributes left out as volatile or as ``added`` on side B. Returns (differences, number of
    datasets compared)."""
    with _open(path_a) as a, _open(path_b) as b:
        differences = _compare_attributes(a, b, "/", excluded, added)
        members_a, members_b = _members(a), _members(b)
        compared = 0
        for path in sorted(set(members_a) | set(members_b)):
            if path not in members_b or path not in members_a:
                side, kind = ("A", members_a[path][0]) if path in members_a \
                    else ("B", members_b[path][0])
                differences.append(f"{path}: {kind} on side {side} only")
                continue
            (kind_a, object_a), (kind_b, object_b) = members_a[path], members_b[path]
            if kind_a != kind_b:
                differences.append(f"{path}: {kind_a} vs {kind_b}")
                continue
            if object_a is None:
                continue
            differences += _compare_attributes(object_a, object_b, path, excluded, added)
            if kind_a != "dataset":
                continue
            compared += 1
            type_a, type_b = _type_text(object_a.dtype), _type_text(object_b.dtype)
            if type_a != type_b or object_a.shape != object_b.shape:
                differences.append(f"{path}: type/shape {type_a} {object_a.shape} vs {type_b} "
                                   f"{object_b.shape}")
                continue
            differences += _compare_values(object_a, object_b, path)
    return differences, compared


def compare_csv(path_a, path_b):
    """[] if the two files are byte-identical, else one text naming the first differing line."""
    data_a, data_b = Path(path_a).read_bytes(), Path(path_b).read_bytes()
    if data_a == data_b:
        return []
    lines_a, lines_b = data_a.splitlines(), data_b.splitlines()
    for number, (line_a, line_b) in enumerate(zip(lines_a, lines_b), start=1):
        if line_a != line_b:
            return [f"line {number} differs: {_short(line_a)} vs {_short(line_b)}"]
    return [f"{len(lines_a)} vs {len(lines_b)} lines (bytes {len(data_a)} vs {len(data_b)})"]


def compare_folders(folder_a, folder_b, added=frozenset()):
    """(differences as (file, text), files compared, datasets compared, {excluded attribute
    name: number of files it was left out of}); ``added``: attribute names side B may carry
    alone."""
    files_a, files_b = _files(folder_a), _files(folder_b)
    differences, excluded_in, files, datasets = [], {}, 0, 0
    for name in sorted(files_a | files_b):
        if name not in files_b or name not in files_a:
            differences.append((name, f"on side {'A' if name in files_a else 'B'} only"))
            continue
        files += 1
        path_a, path_b = Path(folder_a) / name, Path(folder_b) / name
        if name.endswith(CSV_SUFFIX):
            differences += [(name, text) for text in compare_csv(path_a, path_b)]
            continue
        excluded = set()
        try:
            found, compared = compare_archives(path_a, path_b, excluded, added)
        except OSError as error:
            differences.append((name, f"cannot be read ({error})"))
            continue
        differences += [(name, text) for text in found]
        datasets += compared
        for attribute in excluded:
            excluded_in[attribute] = excluded_in.get(attribute, 0) + 1
    return differences, files, datasets, excluded_in


# ------------------------------------------------------------------------------------- main

def main():
    parser = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    commands_parser = parser.add_subparsers(dest="command", required=True)
    run_parser = commands_parser.add_parser(
        "run", help="run the fixed command set of the CLI, archives into OUTDIR")
    run_parser.add_argument("outdir", metavar="OUTDIR", type=Path,
                            help="new or empty folder for the archives, CSV files and logs")
    run_parser.add_argument("--duration", type=float, default=DURATION_S, metavar="S",
                            help=f"simulated time of every decay and run, s (default "
                                 f"{DURATION_S:g})")
    compare_parser = commands_parser.add_parser(
        "compare", help="compare the archives and CSV files of two run folders")
    compare_parser.add_argument("folder_a", metavar="DIR_A", type=Path)
    compare_parser.add_argument("folder_b", metavar="DIR_B", type=Path)
    compare_parser.add_argument("--added", action="append", default=[], metavar="NAME",
                                help="an attribute the change adds: side B may carry it where "
                                     "side A has none (repeatable); reported, not a difference")
    args = parser.parse_args()

    if args.command == "run":
        outdir = args.outdir.resolve()
        if outdir.exists() and (not outdir.is_dir() or any(outdir.iterdir())):
            parser.error(f"OUTDIR {outdir} exists and is not an empty folder: give a new one "
                         "(a sweep would resume its old archive)")
        outdir.mkdir(parents=True, exist_ok=True)
        text, returncode = package_locations(outdir)
        print(f"packages imported from (see {outdir / 'packages.log'}):")
        print("\n".join("  " + line for line in text.splitlines()))
        if returncode != 0:
            print("the packages cannot be imported: nothing run")
            return 2
        names, returncode = listed_cases(outdir)
        if returncode != 0:
            print(f"sloshroll cases: exit code {returncode} (see {outdir / 'cases.log'})")
        else:
            unknown = sorted(set(names) - set(CASES))
            missing = sorted(set(CASES) - set(names))
            if unknown:
                print(f"note: sloshroll cases lists {', '.join(unknown)}, not in the fixed set "
                      "(not run)")
            if missing:
                print(f"note: the fixed set names {', '.join(missing)}, which sloshroll cases "
                      "does not list")
        for case, reason in NO_DECAY.items():
            print(f"skipped: decay {case}: {reason}")
        failed, start = [], time.perf_counter()
        for outcome in run_all(outdir, args.duration):
            status = "timed out" if outcome.returncode is None else \
                f"exit code {outcome.returncode}"
            print(f"{outcome.command.name:28s} {outcome.wall_s:6.1f} s  "
                  f"{'ok' if outcome.returncode == 0 else 'FAILED, ' + status}")
            if outcome.returncode != 0:
                failed.append(f"{outcome.command.name} ({status}, log {outcome.log})")
        total = time.perf_counter() - start
        count = len(commands(outdir, args.duration))
        print(f"{count} commands in {total:.0f} s ({total / 60:.1f} min), {len(failed)} failed; "
              f"archives and logs in {outdir}")
        for line in failed:
            print(f"  failed: {line}")
        return 0

    for folder in (args.folder_a, args.folder_b):
        if not folder.is_dir():
            parser.error(f"{folder} is not a folder")
    differences, files, datasets, excluded = compare_folders(args.folder_a, args.folder_b,
                                                             frozenset(args.added))
    print(f"A = {args.folder_a}\nB = {args.folder_b}")
    print(f"attributes excluded by name (exactly {', '.join(VOLATILE_ATTRIBUTES)}, or matching "
          f"/{VOLATILE_ATTRIBUTE_PATTERN.pattern}/): found "
          + (", ".join(f"{name} (files: {n})" for name, n in sorted(excluded.items()))
             or "none"))
    for name, text in differences:
        print(f"DIFFERS {name}: {text}")
    if differences:
        print(f"{len(differences)} differences in {len({name for name, _ in differences})} "
              f"files ({files} files on both sides, {datasets} datasets compared)")
        return 1
    if files == 0:
        print("no archives or CSV files in either folder: nothing compared")
        return 1
    print(f"identical: {files} files ({datasets} datasets, every attribute but the excluded "
          "ones, CSV byte for byte)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
