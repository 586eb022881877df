"""The layers of the code: every import points down (docs/architecture.md).

Reference: the layer order below, read from the code's own imports (the AST of every module of
``sloshing``, ``ship``, ``coupling`` and ``sloshroll``, imports at any depth):

    rank 0  sloshing, ship            the water and the ship; neither imports the other
    rank 1  coupling.dynamics         the fluid ladder, the coupled time loop, trust
    rank 2  coupling.flooding         compartments, openings, the flooding graph
    rank 3  coupling.case             the case schema, its checks and parsing
            coupling.results          the HDF5 archive alone
    rank 4  coupling.survival         capsize criterion, outcomes, summaries (pure)
    rank 5  coupling.run              where a case becomes a model; the run loops and sweeps
    rank 6  coupling.views            plots, animation, export
            coupling.validation       the checks behind ``sloshroll validate``
    rank 7  coupling.app              the command line and the hull report
    rank 8  sloshroll                 the public face: load_case, run_decay, ... re-exported

A module may import a module of a lower rank, or of its own package (sub-package); never one
of a higher rank or of another package of its own rank. Besides: no import circle between
modules; no function-local import of the project's packages (they hide circles) except in the
command line, whose imports are deferred for start-up time and all point down; no private
module (``_name``) of another top-level package.

``KNOWN_VIOLATIONS`` is what the code still does wrong while the layers are being moved
into place; the test requires the found set to equal it exactly, so each fixed violation must
be struck from it and no new one can appear.
"""
import ast
from pathlib import Path

import pytest

from ship import constants as ship_constants
from sloshing import constants as sloshing_constants

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("sloshing", "ship", "coupling", "sloshroll")
RANKS = {
    "sloshing": 0, "ship": 0,
    "coupling.dynamics": 1,
    "coupling.flooding": 2,
    "coupling.case": 3, "coupling.results": 3,
    "coupling.survival": 4,
    "coupling.run": 5,
    "coupling.views": 6, "coupling.validation": 6,
    "coupling.app": 7,
    "sloshroll": 8,
}
DEFERRED_IMPORTS_ALLOWED = ("coupling.app.cli",)

KNOWN_VIOLATIONS = set()      # (kind, importing module, imported module)


def module_name(path):
    relative = path.relative_to(ROOT).with_suffix("")
    parts = relative.parts[:-1] if relative.name == "__init__" else relative.parts
    return ".".join(parts)


def modules():
    found = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            found[module_name(path)] = path
    return found


def resolve(importer, is_package, node, known):
    """The project modules an import node names (absolute, as far as they exist)."""
    targets = []
    if isinstance(node, ast.Import):
        names = [alias.name for alias in node.names]
    else:
        if node.level:
            base = importer.split(".")
            base = base if is_package else base[:-1]
            base = base[:len(base) - (node.level - 1)]
            prefix = ".".join(base + ([node.module] if node.module else []))
        else:
            prefix = node.module or ""
        # ``from package import module`` names the module; ``from module import name`` the
        # module itself.
        names = [f"{prefix}.{alias.name}" if f"{prefix}.{alias.name}" in known else prefix
                 for alias in node.names]
    for name in names:
        if name.split(".")[0] not in PACKAGES:
            continue
        # the longest known module the name lies in
        parts = name.split(".")
        while parts and ".".join(parts) not in known:
            parts.pop()
        if parts:
            targets.append(".".join(parts))
    return sorted(set(targets))


def imports():
    """(importer, imported, deferred) for every import of a project module."""
    known = modules()
    edges = set()
    for name, path in known.items():
        tree = ast.parse(path.read_text(), str(path))
        is_package = path.name == "__init__.py"
        deferred_nodes = set()
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                for inner in ast.walk(node):
                    if isinstance(inner, (ast.Import, ast.ImportFrom)):
                        deferred_nodes.add(id(inner))
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                for target in resolve(name, is_package, node, known):
                    if target != name:
                        edges.add((name, target, id(node) in deferred_nodes))
    return edges


def layer(module):
    """(rank, package) of a module: its longest entry in RANKS."""
    parts = module.split(".")
    while parts:
        key = ".".join(parts)
        if key in RANKS:
            return RANKS[key], key
        parts.pop()
    return None, None


def circles(edges):
    """Strongly connected sets of more than one module (Tarjan)."""
    graph = {}
    for source, target, _ in edges:
        graph.setdefault(source, set()).add(target)
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(node):
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in graph.get(node, ()):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            component = set()
            while True:
                item = stack.pop()
                on_stack.discard(item)
                component.add(item)
                if item == node:
                    break
            if len(component) > 1:
                found.append(component)

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def violations():
    edges = imports()
    found = set()
    for source, target, deferred in edges:
        source_rank, source_package = layer(source)
        target_rank, target_package = layer(target)
        if source_rank is not None and target_rank is not None \
                and source_package != target_package and not source_package.startswith(
                    target_package + ".") and not target_package.startswith(
                    source_package + "."):
            if target_rank > source_rank:
                found.add(("up", source, target))
            elif target_rank == source_rank:
                found.add(("across", source, target))
        if deferred and source not in DEFERRED_IMPORTS_ALLOWED:
            found.add(("deferred", source, target))
        if target.split(".")[-1].startswith("_") and target.split(".")[0] != \
                source.split(".")[0]:
            found.add(("private", source, target))
    for component in circles(edges):
        found.add(("circle", " ".join(sorted(component)), ""))
    return found


def test_every_import_points_down():
    found = violations()
    new = sorted(found - KNOWN_VIOLATIONS)
    fixed = sorted(KNOWN_VIOLATIONS - found)
    assert not new, "imports against the layers (docs/architecture.md): " + "; ".join(
        f"{kind} {source} -> {target}" for kind, source, target in new)
    assert not fixed, "fixed, strike from KNOWN_VIOLATIONS: " + "; ".join(
        f"{kind} {source} -> {target}" for kind, source, target in fixed)


@pytest.mark.parametrize("source, kind", [
    ("def f():\n    from ship import hull\n", "deferred"),
    ("from coupling.app import cli\n", "up"),
])
def test_the_walk_sees_a_wrong_import(tmp_path, source, kind, monkeypatch):
    # The walk itself, on a module written for the purpose (reference: the rules above).
    package = tmp_path / "sloshing"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "probe.py").write_text(source)
    for name in ("ship", "coupling", "coupling/app"):
        (tmp_path / name).mkdir(exist_ok=True)
        (tmp_path / name / "__init__.py").write_text("")
    (tmp_path / "ship" / "hull.py").write_text("")
    (tmp_path / "coupling" / "app" / "cli.py").write_text("")
    monkeypatch.setattr(__import__(__name__), "ROOT", tmp_path)
    assert any(k == kind and s == "sloshing.probe" for k, s, _ in violations())


def test_the_two_independent_packages_default_to_one_set_of_constants():
    """``sloshing`` cannot import ``ship`` (they share rank 0), so it holds its own defaults of
    the sea-water density and gravity; they must be the very numbers of ``ship.constants``
    (compared exactly: a default that differs in the last bit would change results)."""
    assert sloshing_constants.DENSITY == ship_constants.RHO_SEA
    assert sloshing_constants.GRAVITY == ship_constants.GRAVITY
