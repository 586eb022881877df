"""``sloshroll export FILE.h5 --csv DIR``: an archive's records as CSV files with a units header.

One file per record dimension: ``NAME-time.csv`` (a decay or run: one row per recorded time) or
``NAME-period.csv`` (an RAO sweep: one row per wave period). Variables with a label axis (the
flooding runs' per-compartment and per-opening values) become one column per label,
``compartment_volume[wing]``. Snapshots (depth across the tank or deck at a few instants) are
fields, not records, and are left to the archive.

Layout of each file: a first line starting with ``#`` naming the archive, the case, the fluid
model and the run's status; then a header row of column names and a row of their units; then
the values (``repr`` of every float, so nothing is lost). pandas reads it with
``pandas.read_csv(path, comment="#", header=[0, 1])``.
"""
import csv
import math
from pathlib import Path

import numpy as np

from coupling.results.archive import ArchiveError, read_archive
from coupling.views.labels import archive_models

RECORD_DIMENSIONS = ("time", "period")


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


def export_csv(path, folder):
    """Write the archive's records to CSV files in ``folder``; returns their paths."""
    data = read_archive(path)
    variables, attributes = data["variables"], data["attributes"]
    folder = Path(folder)
    stem = Path(path).name.removesuffix(".partial").removesuffix(".h5")
    written = []
    for dimension in RECORD_DIMENSIONS:
        if dimension not in variables:
            continue
        names, units, columns = _columns(variables, dimension)
        target = folder / f"{stem}-{dimension}.csv"
        with open(target, "w", newline="", encoding="utf-8") as handle:
            handle.write(f"# sloshroll export of {Path(path).name}: case {_case_name(attributes)}, "
                         f"{archive_models(attributes)}, status "
                         f"{attributes.get('status', 'complete' if data['complete'] else 'incomplete')}\n")
            writer = csv.writer(handle)
            writer.writerow(names)
            writer.writerow(units)
            for row in zip(*columns):
                writer.writerow([_text(v) for v in row])
        written.append(target)
    if not written:
        raise ArchiveError(f"archive {path}: no time or period records to export")
    return written
