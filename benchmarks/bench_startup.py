"""Start-up of the command line and of a run, each in a fresh interpreter: ``sloshroll
--version`` (wall), the import of ``coupling.app.cli`` (``python -X importtime``), and building
the strip-theory ship of ``dekat-4m`` (``coupling.run.build.prepare``: its BEM tables shipped
or read from a warm cache folder, the radiation memory and the hull's GZ table), each best of
``--repeats`` runs after one warm-up run (which fills the cache folder and numba's cache).

    .venv/bin/python benchmarks/bench_startup.py                       # this tree
    .venv/bin/python benchmarks/bench_startup.py --tree /tmp/before    # also another tree

``--tree`` adds a column for another source tree (e.g. an exported older revision), timed in
the same run, interleaved with this one, so the two columns share the machine's load.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import print_table  # noqa: E402

BUILD = ("import time; t = time.perf_counter(); from coupling.case import load_case; "
         "from coupling.run.build import prepare; i = time.perf_counter(); "
         "prepare(load_case('dekat-4m')); e = time.perf_counter(); print(i - t, e - i)")


def run(tree, args, environ):
    start = time.perf_counter()
    done = subprocess.run([sys.executable, *args], cwd=tree, capture_output=True, text=True,
                          env=environ, timeout=600)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{args} in {tree}: {done.stderr.strip()}")
    return wall, done


def measures(tree, environ):
    """(--version wall s, CLI import s, ship import s, ship build s) of one fresh run each."""
    version, _ = run(tree, ["-m", "coupling.app.cli", "--version"], environ)
    _, imported = run(tree, ["-X", "importtime", "-c", "import coupling.app.cli"], environ)
    total = re.findall(r"\|\s*(\d+) \| coupling\.app\.cli$", imported.stderr, re.M)
    _, built = run(tree, ["-c", BUILD], environ)
    ship_import, build = (float(x) for x in built.stdout.split())
    return version, int(total[-1]) * 1e-6, ship_import, build


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tree", type=Path, action="append", default=[],
                        help="another source tree to time beside this one")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    trees = [ROOT, *args.tree]
    best = {}
    with tempfile.TemporaryDirectory() as cache:
        environ = {**os.environ, "SLOSHROLL_CACHE_DIR": cache, "PYTHONPATH": ""}
        for tree in trees:
            measures(tree, {**environ, "PYTHONPATH": str(tree)})      # warm-up: caches filled
        for _ in range(args.repeats):
            for tree in trees:
                now = measures(tree, {**environ, "PYTHONPATH": str(tree)})
                best[tree] = [min(a, b) for a, b in zip(best.get(tree, now), now)]
    labels = ("sloshroll --version, wall s", "import coupling.app.cli, s (importtime)",
              "import case and build layers, s", "prepare(dekat-4m), s (warm cache)")
    rows = [[label, *(f"{best[tree][k]:.3f}" for tree in trees)] for k, label in
            enumerate(labels)]
    print_table(f"Start-up, best of {args.repeats} fresh processes each",
                ["", *(str(tree) for tree in trees)], rows,
                note=f"python {sys.version.split()[0]}; nproc {os.cpu_count()}")


if __name__ == "__main__":
    main()
