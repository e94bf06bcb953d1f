"""The project's import graph, read from the source with ``ast`` (nothing is imported).

Every import counts, at module level or inside a function (a function-level import is still
a dependency, only a later one): ``import a.b``, ``from a import b`` (an edge to the module
``a.b`` when it is one, else to ``a``), relative imports, and ``importlib.import_module`` or
``__import__`` of a literal name.  The test modules use it for the layer order of the whole tree
(tests/test_layering.py) and for the order inside fuzzylang (tests/fuzzylang/test_layering.py).
"""

from __future__ import annotations

import ast
import fnmatch
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path


def modules_under(root: Path, packages: Iterable[str]) -> dict[str, Path]:
    """``{dotted module name: file}`` of every ``.py`` file of ``packages`` under ``root``."""
    found: dict[str, Path] = {}
    for package in packages:
        for path in sorted((root / package).rglob("*.py")):
            parts = path.relative_to(root).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join(parts)] = path
    return found


def _imported(node: ast.AST, module: str, is_package: bool) -> list[tuple[str, list[str]]]:
    """``(module, [names])`` that one import statement (or import_module call) names."""
    if isinstance(node, ast.Import):
        return [(alias.name, []) for alias in node.names]
    if isinstance(node, ast.ImportFrom):
        if node.level:
            base = module.split(".")
            base = base[:len(base) - node.level + (1 if is_package else 0)]
            target = ".".join(base + ([node.module] if node.module else []))
        else:
            target = node.module or ""
        return [(target, [alias.name for alias in node.names])]
    if (isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
            and getattr(node.func, "attr", getattr(node.func, "id", None))
            in ("import_module", "__import__")):
        return [(node.args[0].value, [])]
    return []


def import_graph(modules: Mapping[str, Path]) -> dict[str, dict[str, int]]:
    """``{module: {imported project module: line of the first such import}}``."""
    graph: dict[str, dict[str, int]] = {}
    for module, path in modules.items():
        edges: dict[str, int] = {}
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for node in ast.walk(tree):
            for target, names in _imported(node, module, path.name == "__init__.py"):
                hits = [f"{target}.{n}" for n in names if f"{target}.{n}" in modules]
                if len(hits) < len(names) or not names:
                    hits.append(target)
                for hit in hits:
                    while hit and hit not in modules:  # ``import a.b.c`` of a package a.b
                        hit = hit.rpartition(".")[0]
                    if hit and hit != module:
                        edges.setdefault(hit, node.lineno)
        graph[module] = edges
    return graph


def layer_of(module: str, layers: Sequence[tuple[str, Sequence[str]]]) -> int | None:
    """Index of the layer whose patterns match ``module`` (an exact name beats a pattern)."""
    for exact in (True, False):
        for i, (_, patterns) in enumerate(layers):
            for pattern in patterns:
                if (pattern == module) if exact else fnmatch.fnmatchcase(module, pattern):
                    return i
    return None


def upward_imports(graph: Mapping[str, Mapping[str, int]],
                   layers: Sequence[tuple[str, Sequence[str]]]) -> list[str]:
    """One line per import of a module from a higher layer (and per module in no layer)."""
    problems = []
    for module in sorted(graph):
        own = layer_of(module, layers)
        if own is None:
            problems.append(f"{module}: in no layer (add it to LAYERS)")
            continue
        for target, line in sorted(graph[module].items()):
            theirs = layer_of(target, layers)
            if theirs is not None and theirs > own:
                problems.append(f"{module}:{line} imports {target} "
                                f"({layers[own][0]} -> {layers[theirs][0]}, which is above)")
    return problems


def cycles(graph: Mapping[str, Iterable[str]]) -> list[list[str]]:
    """The import cycles of ``graph``: one path per strongly connected component of more
    than one module (Tarjan's algorithm, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found: list[list[str]] = []
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph.get(start, ()))))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return sorted(found)
