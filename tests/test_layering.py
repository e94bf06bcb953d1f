"""Imports only go down: the project's layers, declared once here, checked over the whole tree.

A module may import modules of its own layer and of the layers below it, never above, and no
import (at module level or inside a function) closes a cycle.  docs/architecture.md draws the
same order and says why each part sits where it does.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.import_graph import cycles, import_graph, layer_of, modules_under, upward_imports

ROOT = Path(__file__).resolve().parents[1]
#: The project's packages (benchmarks/ and tests/ sit above all of them and are not checked).
PACKAGES = ("fuzzylang", "uucv_common", "world", "agents", "uucv")

#: The layers, bottom first: (name, module patterns).  An exact module name beats a pattern.
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    # The rule language: a library of its own, it imports nothing else of the project.
    ("rule language", ("fuzzylang", "fuzzylang.*")),
    # What every part uses: the error type, strict YAML, atomic files, numba support, and how a
    # command's errors reach the user.
    ("base", ("uucv_common", "uucv_common.*", "uucv.guard")),
    # The world: terrain and friction fields, the vehicle's parameters, its contact dynamics.
    ("world", ("world", "world.*")),
    # The vehicles and the formation: controller, tuner, formation logic, the pure steps.
    ("agents", ("agents", "agents.*")),
    # The mission schema: reads a mission file into the parameter types below it.
    ("mission", ("uucv.mission",)),
    # The record of a run: collected pieces -> result -> metrics, files, figures, rerun.
    ("record", ("uucv.record", "uucv.record.*")),
    # The run engine (the one loop) and the sweeps that drive it.
    ("engine", ("uucv.engine", "uucv.sweep", "uucv.sweep_figure")),
    # The distributed runtime: the wire, the Zenoh bus, the run's spec, the node base class.
    ("runtime", ("uucv.runtime", "uucv.runtime.wire", "uucv.runtime.bus",
                 "uucv.runtime.configuration", "uucv.runtime.spec", "uucv.runtime.keystore",
                 "uucv.runtime.node")),
    # The nodes: the world's (fields, clock, record, rerun), the board's, the agent's.
    ("nodes", ("world.node", "world.live", "agents.board_node", "agents.node",
               "agents.rules_watch")),
    # The launcher of ``uucv run``: forks every node's main.
    ("launcher", ("uucv.runtime.launch",)),
    # The command line.
    ("command line", ("uucv", "uucv.__main__", "uucv.cli", "uucv.sim_cli", "uucv.sweep_cli",
                      "uucv.runtime_cli")),
)


@pytest.fixture(scope="module")
def graph() -> dict[str, dict[str, int]]:
    return import_graph(modules_under(ROOT, PACKAGES))


def test_every_import_goes_down(graph):
    problems = upward_imports(graph, LAYERS)
    assert not problems, "imports against the layer order:\n" + "\n".join(problems)


def test_no_import_cycle(graph):
    found = cycles({m: set(edges) for m, edges in graph.items()})
    assert not found, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in found)


def test_every_layer_holds_a_module(graph):
    used = {layer_of(m, LAYERS) for m in graph}
    assert used == set(range(len(LAYERS)))


def _write(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def test_the_checker_finds_an_upward_import_and_a_cycle(tmp_path):
    """The checks above on a made-up tree: a function-level upward import and a cycle."""
    _write(tmp_path, {
        "low/__init__.py": "",
        "low/a.py": "def f():\n    from high import b\n",
        "low/c.py": "from . import d\n",
        "low/d.py": "import importlib\nimportlib.import_module('low.c')\n",
        "high/__init__.py": "",
        "high/b.py": "from low.a import f\nfrom low import c as _c\n",
    })
    layers = (("low", ("low", "low.*")), ("high", ("high", "high.*")))
    graph = import_graph(modules_under(tmp_path, ("low", "high")))
    assert graph["high.b"] == {"low.a": 1, "low.c": 2}
    assert upward_imports(graph, layers) == [
        "low.a:2 imports high.b (low -> high, which is above)"]
    assert cycles({m: set(e) for m, e in graph.items()}) == [
        ["high.b", "low.a"], ["low.c", "low.d"]]
    assert upward_imports({"stray": {}}, layers) == ["stray: in no layer (add it to LAYERS)"]


def test_no_test_imports_benchmark_code():
    """benchmarks/ may import the tests' oracles (tests/oracles.py); a test never imports
    benchmark code, so what a test checks lives in the packages or under tests/."""
    graph = import_graph(modules_under(ROOT, (*PACKAGES, "tests", "benchmarks")))
    assert "tests.oracles" in graph
    found = [f"{m}:{line} imports {target}" for m, edges in sorted(graph.items())
             if m.startswith("tests.") for target, line in sorted(edges.items())
             if target.split(".")[0] == "benchmarks"]
    assert not found, "\n".join(found)


def test_the_checker_sees_every_form_of_import(tmp_path):
    _write(tmp_path, {
        "benchmarks/__init__.py": "", "benchmarks/previous.py": "",
        "benchmarks/bench_relink.py": "", "benchmarks/bench_controller.py": "",
        "tests/__init__.py": "", "tests/oracles.py": "",
        "tests/test_x.py": ("import benchmarks.previous\n"
                            "from benchmarks import bench_controller as bc\n"
                            "import importlib\n"
                            "def f():\n"
                            "    from benchmarks.bench_relink import g\n"
                            "    return importlib.import_module('benchmarks.bench_relink')\n"
                            "import tests.oracles\n"),
    })
    graph = import_graph(modules_under(tmp_path, ("tests", "benchmarks")))
    assert graph["tests.test_x"] == {"benchmarks.previous": 1, "benchmarks.bench_controller": 2,
                                     "benchmarks.bench_relink": 5, "tests.oracles": 7}


def test_every_imported_name_exists(graph):
    """Every ``from <project module> import name`` (inside functions too) names something
    that module has: a name moved to another module breaks the import where it is used, not
    only when that function first runs."""
    import ast
    import importlib

    missing = []
    for module, path in modules_under(ROOT, PACKAGES).items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not (isinstance(node, ast.ImportFrom) and node.level == 0 and node.module
                    and node.module.split(".")[0] in PACKAGES):
                continue
            target = importlib.import_module(node.module)
            for alias in node.names:
                if hasattr(target, alias.name) or f"{node.module}.{alias.name}" in graph:
                    continue
                missing.append(f"{module}:{node.lineno}: {node.module} has no {alias.name}")
    assert not missing, "\n".join(missing)
