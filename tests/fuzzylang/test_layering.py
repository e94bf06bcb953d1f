"""The inference modules depend one way: engine -> single -> plans -> the pieces below."""

from __future__ import annotations

import ast
from pathlib import Path

import fuzzylang
from fuzzylang import engine

PACKAGE = Path(fuzzylang.__file__).parent
INFERENCE = ("engine", "single", "plans", "exact", "exact_gauss", "exact_pl", "erfc", "defuzz",
             "operators", "terms", "rules", "formula", "model", "errors")


def imports_of(module: str) -> set[str]:
    """fuzzylang modules ``module`` imports anywhere (top level or inside functions)."""
    tree = ast.parse((PACKAGE / f"{module}.py").read_text())
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module == "fuzzylang":
                found |= {a.name for a in node.names}
            elif node.module.startswith("fuzzylang."):
                found.add(node.module.split(".")[1])
        elif isinstance(node, ast.Import):
            found |= {a.name.split(".")[1] for a in node.names
                      if a.name.startswith("fuzzylang.")}
    return found & set(INFERENCE)


def test_inference_modules_form_no_cycle():
    graph = {m: imports_of(m) - {m} for m in INFERENCE}
    assert "engine" not in set().union(*(graph[m] for m in INFERENCE if m != "engine"))
    done, stack = set(), []

    def visit(m):
        assert m not in stack, f"import cycle: {' -> '.join([*stack, m])}"
        if m in done:
            return
        stack.append(m)
        for dep in sorted(graph[m]):
            visit(dep)
        stack.pop()
        done.add(m)

    for m in INFERENCE:
        visit(m)


def test_compiled_system_is_built_once_and_frozen():
    source = (PACKAGE / "engine.py").read_text()
    assert "object.__setattr__" not in source
    compiled = engine.compile(fuzzylang.loads(
        "system s\ninput x in [0, 1]\n    a = triangle(0, 0.5, 1)\noutput y in [0, 1]\n"
        "    b = triangle(0, 0.5, 1)\nrules r\n    if x is a then y is b\n"))
    assert compiled.single is not None
    try:
        compiled.single = None
    except AttributeError:
        pass
    else:
        raise AssertionError("CompiledSystem is not frozen")
