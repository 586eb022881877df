"""Write the BEM tables of the built-in cases into the package (``ship/data/bem``), so that a
first run of any built-in case solves no BEM: the tables its ship is built on (``prepare``: the
intact ship at its roll period, the loaded ship's radiation-memory table) and those of its
``run`` scenario's waves (``coupling.run.build.bem_table_names`` names them all).

Run it from the repository root after changing a built-in case's ship or loading, a built-in
hull, or the BEM (``ship/radiation.py``, ``ship/strip_stations.py``, ``ship.strip._cleaned``:
their source is in every table's name, so a changed BEM never reads an old table)::

    python scripts/make_bem_tables.py

Tables already shipped under their current names are kept, the others solved (minutes: tens of
seconds per radiation-memory table), and shipped tables no case needs any more removed.
tests/test_shipped_tables.py fails until this has been run. It lives outside the packages
because it needs the case layer (``coupling``) to know the built-in cases, and ``ship`` may not
import it.
"""
import argparse
import logging
import os
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from coupling.case import builtin_cases, load_case  # noqa: E402
from coupling.run.build import bem_table_names, excitation_periods, prepare, sea_of  # noqa: E402
from ship import strip  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(name)s: %(message)s")
    shipped = strip.SHIPPED_TABLES
    shipped.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as cache:
        os.environ["SLOSHROLL_CACHE_DIR"] = cache     # what is not shipped is solved here
        needed = {}
        for name in builtin_cases():
            case = load_case(name)
            names = bem_table_names(case)
            print(f"{name}: {len(names)} tables")
            for table in names:
                needed.setdefault(table, name)
            if case.ship_fixed:
                continue
            prepared = prepare(case)
            sea = sea_of(case)
            if sea is not None:
                prepared.strip.excitation(excitation_periods(sea))
        solved = {path.name for path in Path(cache).glob("bem-table-*.npz")}
        unexpected = solved - set(needed)
        if unexpected:
            raise SystemExit(f"solved tables bem_table_names does not name: {sorted(unexpected)}")
        for table in sorted(solved):
            shutil.copyfile(Path(cache) / table, shipped / table)
    for path in sorted(shipped.glob("*.npz")):
        if path.name not in needed:
            print(f"removed {path.name} (no built-in case needs it)")
            path.unlink()
    missing = [table for table in needed if not (shipped / table).is_file()]
    if missing:
        raise SystemExit(f"not written: {missing}")
    size = sum(path.stat().st_size for path in shipped.glob("*.npz"))
    print(f"{len(needed)} tables in {shipped.relative_to(ROOT)} ({len(solved)} solved now), "
          f"{size / 1024:.0f} KiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
