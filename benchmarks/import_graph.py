"""The intra-package import graph of vbictl, measured.

Parses every ``vbictl/**/*.py`` with :mod:`ast` (nothing is imported) and prints

- the number of modules (files; a package's ``__init__.py`` is the package itself);
- the imports that run *back up*: from a module of a lower layer to one of a higher layer;
- the import circles: strongly connected components of more than one module;
- the package imports made inside functions (counted apart from module-level ones);
- the private names (``_x``) a module takes from another room (a top-level module or
  subpackage: ``profiles/*`` share their private names freely, ``simulate`` and
  ``coupling`` do not).

Levels are the layers of DESIGN.md 1 (and ``docs/api.md``), in the order data flows::

    0 units        units, _validation, _backend, _numba_codegen, _lti, _format, vbictl
                   (the package face: it loads names by ``importlib``, no static import)
    1 models       vehicles, bridges, modal, _opensees, _grillage, examples
    2 profiles     profiles/*, datasets (the profiles' reference data)
    3 crossing     _crossing (the simulation layer's base: grid, tables, start state and
                   the one contact kinematics, which coupling and the engine both use)
    4 coupling     coupling
    5 analysis     frequency (pure LTI), metrics (static references, DAF windows)
    6 simulation   simulate, _engine, _engine_numba, _jit, _linear_crossing
    7 studies      studies, events, calibration, remedies
    8 main job     assessment
    9 presentation plotting/*, cli/*

Analysis sits below simulation in the import graph although DESIGN.md's data flow reads
"simulation -> metrics": a crossing's result measures its DAF with the metrics' windows
and references, and the frequency tools analyse the LTI models without simulating, so
neither imports a simulator (a speed map, which runs crossings, is a study).

An import from level ``a`` to level ``b > a`` runs back up. One kind is by design and is
counted apart: a compute module importing :mod:`vbictl.plotting` inside a function (the
``.plot()`` methods, DESIGN.md 1: "compute modules import it only inside ``.plot()``"), so
numerical code stays importable without matplotlib. Circles are computed on the graph
without those sanctioned edges (with them every result type would form a circle with
plotting); ``importlib.import_module`` calls (the namespace, the CLI's command table, the
JIT's compile specs) are dynamic and not in the graph. Imports under ``if TYPE_CHECKING:``
never run and are left out.

Run from the project root: ``python benchmarks/import_graph.py [--edges]``.
"""

from __future__ import annotations

import argparse
import ast
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "vbictl"

LAYERS = (
    ("units", ("units", "_validation", "_backend", "_numba_codegen", "_lti", "_format", "")),
    ("models", ("vehicles", "bridges", "modal", "_opensees", "_grillage", "examples")),
    ("profiles", ("profiles", "datasets")),
    ("crossing", ("_crossing",)),
    ("coupling", ("coupling",)),
    ("analysis", ("frequency", "metrics")),
    ("simulation", ("simulate", "_engine", "_engine_numba", "_jit", "_linear_crossing")),
    ("studies", ("studies", "events", "calibration", "remedies")),
    ("main job", ("assessment",)),
    ("presentation", ("plotting", "cli")),
)
LEVEL = {name: level for level, (_, names) in enumerate(LAYERS) for name in names}


def module_name(path: Path) -> str:
    parts = ("vbictl",) + path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def room(module: str) -> str:
    """The top-level module or subpackage a module belongs to (``vbictl.profiles.io`` ->
    ``profiles``): private names are shared freely inside a room."""
    return module.split(".")[1] if "." in module else ""


def level(module: str) -> int:
    head = module.split(".")[1] if "." in module else ""
    if head not in LEVEL:
        raise SystemExit(f"{module}: no layer for {head!r}; add it to LAYERS")
    return LEVEL[head]


def _type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def imports(path: Path, modules: set[str]):
    """``(target, in_function, lineno, private_name)`` for each intra-package import in ``path``."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _type_checking(child):
                continue
            inner = in_function or isinstance(
                child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")
                    base = base[: len(base) - (child.level - 1)]
                    source = ".".join(base + ([child.module] if child.module else []))
                else:
                    source = child.module or ""
                if source.split(".")[0] != "vbictl":
                    continue
                for alias in child.names:
                    sub = f"{source}.{alias.name}"
                    target = sub if sub in modules else source
                    private = alias.name if target == source and alias.name.startswith("_") \
                        and alias.name != "__version__" else None
                    yield target, in_function, child.lineno, private
            elif isinstance(child, ast.Import):
                for alias in child.names:
                    if alias.name.split(".")[0] == "vbictl":
                        yield alias.name, in_function, child.lineno, None
            yield from visit(child, inner)

    yield from visit(tree, False)


def strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def connect(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            out.append(sorted(component))

    sys.setrecursionlimit(10_000)
    for v in sorted(graph):
        if v not in index:
            connect(v)
    return [c for c in out if len(c) > 1]


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--edges", action="store_true", help="list every import")
    args = parser.parse_args(argv)

    paths = sorted(ROOT.rglob("*.py"))
    modules = {module_name(p) for p in paths}
    edges = []  # (source, target, in_function, lineno)
    private = []  # (source, target, name, lineno): a private name taken across rooms
    for path in paths:
        source = module_name(path)
        for target, in_function, lineno, name in imports(path, modules):
            if target != source:
                edges.append((source, target, in_function, lineno))
            if name and room(source) != room(target):
                private.append((source, target, name, lineno))

    def plotting_lazy(e):
        return e[2] and level(e[1]) > level(e[0]) and e[1].startswith("vbictl.plotting") \
            and not e[0].startswith("vbictl.plotting")

    back_up = [e for e in edges if level(e[1]) > level(e[0]) and not plotting_lazy(e)]
    lazy_plot = [e for e in edges if plotting_lazy(e)]
    graph = defaultdict(set)
    for e in edges:
        if not plotting_lazy(e):
            graph[e[0]].add(e[1])
    circles = strongly_connected(graph)
    function_level = [e for e in edges if e[2]]

    print(f"modules: {len(modules)}  (layers: {len(LAYERS)}; levels in use: "
          f"{len({level(m) for m in modules})})")
    print(f"imports: {len(edges)} ({len(edges) - len(function_level)} module-level, "
          f"{len(function_level)} inside functions)")
    print(f"imports running back up: {len(back_up)}"
          f" (+ {len(lazy_plot)} sanctioned lazy plotting imports)")
    for s, t, f, n in back_up:
        print(f"    {s}:{n} -> {t}  [{LAYERS[level(s)][0]} -> {LAYERS[level(t)][0]}"
              f"{', in function' if f else ''}]")
    print(f"circles: {len(circles)}")
    for c in circles:
        print("    " + " <-> ".join(c))
    print(f"package imports inside functions: {len(function_level)}"
          f" ({len(function_level) - len(lazy_plot)} besides the lazy plotting imports)")
    print(f"private names taken from another room: {len(private)}"
          f" ({sum(level(t) > level(s) for s, t, _, _ in private)} from a higher layer)")
    for s, t, name, n in private:
        print(f"    {s}:{n} takes {t}.{name}")
    if args.edges:
        for s, t, f, n in sorted(edges):
            print(f"  {s}:{n} -> {t}{'  (function)' if f else ''}")


if __name__ == "__main__":
    main()
