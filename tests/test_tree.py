"""The test tree's imports go one way: tests import no benchmark code.

benchmarks/ may import the tests' oracles (tests/oracles.py, the earlier implementations); a
test may not import ``benchmarks`` or ``benchmarks.*``, at module level or inside a function,
so what a test checks is in the packages or under tests/ and a benchmark can change freely.
"""

from __future__ import annotations

import ast
from pathlib import Path

TESTS = Path(__file__).resolve().parent


def _is_benchmarks(module: str) -> bool:
    return module == "benchmarks" or module.startswith("benchmarks.")


def benchmark_imports(source: str) -> list[tuple[int, str]]:
    """``(line, module)`` of every import of benchmark code anywhere in ``source``: ``import``
    and ``from ... import`` statements at any depth, and ``importlib.import_module`` /
    ``__import__`` calls with a literal module name."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names if _is_benchmarks(a.name)]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            if _is_benchmarks(node.module):
                found.append((node.lineno, node.module))
        elif (isinstance(node, ast.Call) and node.args
              and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)
              and _is_benchmarks(node.args[0].value)
              and ast.unparse(node.func) in ("importlib.import_module", "import_module",
                                             "__import__")):
            found.append((node.lineno, node.args[0].value))
    return sorted(found)


def test_the_import_finder_sees_every_form():
    source = ("import benchmarks.previous\n"
              "from benchmarks import bench_controller as bc\n"
              "import importlib\n"
              "def f():\n"
              "    from benchmarks.bench_controller_tracking import pattern_errors\n"
              "    return importlib.import_module('benchmarks.bench_relink')\n"
              "import benchmarks_other, tests.oracles\n"
              "from tests import benchmarks\n")
    assert benchmark_imports(source) == [
        (1, "benchmarks.previous"), (2, "benchmarks"), (5, "benchmarks.bench_controller_tracking"),
        (6, "benchmarks.bench_relink")]


def test_no_test_imports_benchmark_code():
    files = sorted(TESTS.rglob("*.py"))
    assert TESTS / "oracles.py" in files
    found = [f"{path.relative_to(TESTS.parent)}:{line}: imports {module}"
             for path in files for line, module in benchmark_imports(path.read_text())]
    assert not found, "\n".join(found)
