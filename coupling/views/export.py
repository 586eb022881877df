"""``sloshroll export FILE.h5 --csv DIR``: an archive's records as CSV files with a units header.

One file per record dimension: ``NAME-time.csv`` (a decay or run: one row per recorded time),
``NAME-period.csv`` (an RAO sweep: one row per wave period) or ``NAME-realisation.csv`` (a
survival sweep: one row per realisation); a survival sweep also gets ``NAME-summary.csv``, one
row per significant height (per KG and height with a KG axis): the realisations run, capsized,
failed and flagged unreliable, the capsize probability k/n with its exact 95 % binomial
(Clopper-Pearson) interval, the mean asymptotic height of water on deck over all and over the
survivors, and the mean time from the damage to the capsize (``coupling.survival.summary``, the
numbers of the command's own table). Variables with a label axis (the
flooding runs' per-compartment and per-opening values) become one column per label,
``compartment_volume[wing]``. Snapshots (depth across the tank or deck at a few instants) are
fields, not records, and are left to the archive.

Layout of each file: a first line starting with ``#`` naming the archive, the case, the fluid
model and the run's status; then a header row of column names and a row of their units; then
the values (``repr`` of every float, so nothing is lost). pandas reads it with
``pandas.read_csv(path, comment="#", header=[0, 1])``.

Every table is made before the folder is touched: an archive that cannot be read or has
nothing to export leaves no folder behind, and a write that fails takes back the files and the
folder it made.
"""
import csv
import math
from pathlib import Path

import numpy as np

from coupling.results.archive import ArchiveError, read_archive
from coupling.survival.summary import (CONFIDENCE, archive_rows, has_kg_axis, per_kg,
                                       summarise)
from coupling.views.labels import archive_models

RECORD_DIMENSIONS = ("time", "period", "realisation")

# The per-height table of a survival sweep: column, units, the HeightSummary field.
_SUMMARY_COLUMNS = (
    ("significant_height_m", "m", "significant_height"),
    ("runs", "1", "runs"),
    ("capsized", "1", "capsized"),
    ("failed", "1", "failed"),
    ("unreliable", "1", "unreliable"),
    ("capsize_probability", "1", "fraction"),
    (f"capsize_probability_low_{100 * CONFIDENCE:.0f}", "1", "low"),
    (f"capsize_probability_high_{100 * CONFIDENCE:.0f}", "1", "high"),
    ("deck_water_height_m", "m", "deck_height"),
    ("deck_water_height_survivors_m", "m", "deck_height_survivors"),
    ("mean_time_to_capsize_s", "s", "time_to_capsize"),
)


def _case_name(attributes):
    for line in str(attributes.get("case", "")).splitlines():
        if line.startswith("name"):
            return line.split("=", 1)[1].strip().strip('"')
    return "case"


def _columns(variables, dimension):
    """(names, units, value columns) of the variables along ``dimension`` (the coordinate
    first), labelled variables spread over their labels."""
    names, units, columns = [dimension], [variables[dimension]["units"]], \
        [np.asarray(variables[dimension]["values"])]
    for name, variable in variables.items():
        dims = variable["dims"]
        if name == dimension or not dims or dims[0] != dimension:
            continue
        values = np.asarray(variable["values"])
        if len(dims) == 1:
            names.append(name)
            units.append(variable["units"])
            columns.append(values)
        elif len(dims) == 2 and dims[1] in variables:
            for k, label in enumerate(variables[dims[1]]["values"]):
                names.append(f"{name}[{label}]")
                units.append(variable["units"])
                columns.append(values[:, k])
    return names, units, columns


def _text(value):
    if isinstance(value, (float, np.floating)):
        return "nan" if math.isnan(value) else repr(float(value))
    return str(value)


def _survival_summary(variables):
    """(names, units, value columns) of a survival sweep's table per height (per KG and
    height with a KG axis)."""
    rows = archive_rows(variables)
    groups = per_kg(rows) if has_kg_axis(rows) else [(None, rows)]
    names = [name for name, _, _ in _SUMMARY_COLUMNS]
    units = [unit for _, unit, _ in _SUMMARY_COLUMNS]
    table = []
    for kg, group in groups:
        for summary in summarise(group):
            values = [getattr(summary, field) for _, _, field in _SUMMARY_COLUMNS]
            table.append(values if kg is None else [kg, *values])
    if groups and groups[0][0] is not None:
        names, units = ["kg_m", *names], ["m", *units]
    return names, units, [list(column) for column in zip(*table)] if table else \
        [[] for _ in names]


def _tables(data, stem):
    """{file name: (names, units, value columns)} of an archive's ``data``."""
    variables, attributes = data["variables"], data["attributes"]
    tables = {}
    for dimension in RECORD_DIMENSIONS:
        if dimension in variables:
            tables[f"{stem}-{dimension}.csv"] = _columns(variables, dimension)
    if attributes.get("scenario") == "survival" and "realisation" in variables:
        tables[f"{stem}-summary.csv"] = _survival_summary(variables)
    return tables


def _write(target, first_line, names, units, columns):
    with open(target, "w", newline="", encoding="utf-8") as handle:
        handle.write(first_line)
        writer = csv.writer(handle)
        writer.writerow(names)
        writer.writerow(units)
        for row in zip(*columns):
            writer.writerow([_text(v) for v in row])


def export_csv(path, folder):
    """Write the archive's records to CSV files in ``folder`` (created if missing); returns
    their paths. ArchiveError when the archive cannot be read or holds no records, OSError
    when a file cannot be written; either way no folder or file of this call is left."""
    data = read_archive(path)
    attributes = data["attributes"]
    stem = Path(path).name.removesuffix(".partial").removesuffix(".h5")
    tables = _tables(data, stem)
    if not tables:
        raise ArchiveError(f"archive {path}: no time, period or realisation records to "
                           "export")
    status = attributes.get("status", "complete" if data["complete"] else "incomplete")
    first_line = (f"# sloshroll export of {Path(path).name}: case {_case_name(attributes)}, "
                  f"{archive_models(attributes)}, status {status}\n")
    folder = Path(folder)
    created = [f for f in (folder, *folder.parents) if not f.exists()]      # deepest first
    written = []
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for name, (names, units, columns) in tables.items():
            target = folder / name
            written.append(target)
            _write(target, first_line, names, units, columns)
    except BaseException:
        # Interrupted or failed: take back what this call wrote, the folder if it made it.
        for target in written:
            target.unlink(missing_ok=True)
        for made in created:
            if made.is_dir() and not any(made.iterdir()):
                made.rmdir()
        raise
    return written
