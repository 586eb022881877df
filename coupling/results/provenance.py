"""Where a result comes from: the package version and the git revision of the source tree
(``creator``), the text of every archive's ``creator`` attribute and of ``sloshroll --version``.

Standard library only, so that the command line answers ``--version`` without loading numpy or
h5py; ``coupling.results.archive`` re-exports these names.
"""
import functools
import importlib.metadata
import subprocess
from pathlib import Path


def git_revision(directory) -> str:
    """The git commit checked out in ``directory`` (abbreviated, as ``git rev-parse --short``),
    with "-dirty" after it when tracked files differ from it; "unknown" unless ``directory`` is
    the top of a git work tree (not a folder that a repository merely encloses, e.g. an
    installation inside someone's home repository) or when git cannot be run."""
    directory = Path(directory).resolve()

    def git(*command):
        return subprocess.run(["git", *command], cwd=directory, capture_output=True, text=True,
                              timeout=5.0)

    try:
        located = git("rev-parse", "--show-toplevel", "--short", "HEAD")
        lines = located.stdout.split()
        if located.returncode != 0 or len(lines) != 2 or Path(lines[0]).resolve() != directory:
            return "unknown"
        changed = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    dirty = changed.returncode == 0 and bool(changed.stdout.strip())
    return lines[1] + ("-dirty" if dirty else "")


# The source tree holding the packages: this file is <root>/coupling/results/provenance.py.
SOURCE_ROOT = Path(__file__).resolve().parents[2]


@functools.lru_cache(maxsize=1)
def creator() -> str:
    """"sloshroll <version> (git <revision>)": the installed package version and the git revision
    of the source tree holding this module (``git_revision``), each "unknown" when not
    available."""
    try:
        version = importlib.metadata.version("sloshroll")
    except importlib.metadata.PackageNotFoundError:
        version = "unknown"
    return f"sloshroll {version} (git {git_revision(SOURCE_ROOT)})"
