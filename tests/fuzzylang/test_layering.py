"""fuzzylang imports nothing else of the project, and its inference modules depend one way:
engine -> single -> plans -> the pieces below."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import fuzzylang
from fuzzylang import engine
from tests.import_graph import cycles, import_graph, modules_under

PACKAGE = Path(fuzzylang.__file__).parent
ROOT = PACKAGE.parent
#: The project's other top-level packages: fuzzylang must import none of them.
PROJECT_PACKAGES = ("uucv", "uucv_common", "agents", "world", "benchmarks", "tests")
INFERENCE = ("engine", "single", "plans", "exact", "exact_gauss", "exact_pl", "erfc", "defuzz",
             "operators", "terms", "rules", "formula", "model", "errors")


def fuzzylang_graph() -> dict[str, dict[str, int]]:
    """The import graph of fuzzylang and the project's other packages (tests/import_graph.py,
    the checker of the whole tree's layer order)."""
    return import_graph(modules_under(ROOT, ("fuzzylang", *PROJECT_PACKAGES)))


def test_inference_modules_form_no_cycle():
    inference = {f"fuzzylang.{m}" for m in INFERENCE}
    graph = {m: set(edges) & inference for m, edges in fuzzylang_graph().items()
             if m in inference}
    assert "fuzzylang.engine" not in set().union(*(graph[m] for m in graph
                                                   if m != "fuzzylang.engine"))
    assert cycles(graph) == []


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


def project_imports(graph: dict[str, dict[str, int]]) -> list[str]:
    """``module:line: imported`` for every import of another project package by fuzzylang."""
    return [f"{m}:{line}: {target}" for m, edges in sorted(graph.items())
            if m.split(".")[0] == "fuzzylang" for target, line in sorted(edges.items())
            if target.split(".")[0] != "fuzzylang"]


def test_fuzzylang_imports_no_other_project_package():
    graph = fuzzylang_graph()
    assert len([m for m in graph if m.startswith("fuzzylang.")]) > 20
    assert project_imports(graph) == []


def test_the_import_check_sees_imports_inside_functions(tmp_path):
    for package in ("fuzzylang", "uucv_common", "world", "agents"):
        (tmp_path / package).mkdir()
        (tmp_path / package / "__init__.py").write_text("")
    (tmp_path / "uucv_common" / "errors.py").write_text("")
    (tmp_path / "world" / "state.py").write_text("")
    (tmp_path / "agents" / "gains.py").write_text("")
    (tmp_path / "fuzzylang" / "terms.py").write_text("")
    (tmp_path / "fuzzylang" / "mod.py").write_text(
        "import numpy\nfrom fuzzylang import terms\nfrom . import terms\n\n"
        "def f():\n    from uucv_common.errors import UucvError\n    import world.state\n"
        "    __import__('fuzzylang.terms')\n"
        "    return importlib.import_module('agents.gains')\n")
    graph = import_graph(modules_under(tmp_path, ("fuzzylang", "uucv_common", "world",
                                                  "agents")))
    assert project_imports(graph) == ["fuzzylang.mod:9: agents.gains",
                                      "fuzzylang.mod:6: uucv_common.errors",
                                      "fuzzylang.mod:7: world.state"]


#: Every fuzzylang module imported, then the library and ``uucv fuzzy``'s commands run (so the
#: imports inside functions happen too); prints the project modules that got imported.
USE_EVERYTHING = """
import argparse, contextlib, importlib, importlib.util, io, json, pkgutil, sys
import fuzzylang
from fuzzylang import cli, fll

RULES, OUT = sys.argv[1], sys.argv[2]
for info in pkgutil.walk_packages(fuzzylang.__path__, "fuzzylang."):
    importlib.import_module(info.name)
system = fuzzylang.loads(open(RULES, encoding="utf-8").read(), RULES)
compiled = fuzzylang.compile(system)
fuzzylang.infer(compiled, [[0.3, 1.0], [float("nan"), 0.0]])
fuzzylang.infer_one(compiled, [0.3, 1.0])
fuzzylang.loads(fuzzylang.dumps(system))
fll.loads(fll.dumps(system))
try:
    fuzzylang.loads("system s\\ninput x in [0, 1]\\n    a = nope(1)\\n")
    raise SystemExit("a bad rule file was accepted")
except fuzzylang.FuzzyError:
    pass
parser = argparse.ArgumentParser()
cli.add_parser(parser.add_subparsers())
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    for argv in (["fuzzy", "check", RULES], ["fuzzy", "convert", RULES, OUT],
                 ["fuzzy", "eval", OUT, "--set", "dY=0.3", "--set", "RtY=1"],
                 *([["fuzzy", "plot", RULES, "-o", OUT + ".png"]]
                   if importlib.util.find_spec("matplotlib") else [])):
        args = parser.parse_args(argv)
        args.func(args)
    try:
        args = parser.parse_args(["fuzzy", "check", OUT + ".missing.fz"])
        args.func(args)
        raise SystemExit("a missing file was accepted")
    except fuzzylang.FuzzyError:
        pass
project = set(json.loads(sys.argv[3]))
print(json.dumps(sorted(m for m in sys.modules if m.split(".")[0] in project)))
"""


def test_using_fuzzylang_imports_no_module_of_the_project(tmp_path):
    path = os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH"))))
    env = dict(os.environ, PYTHONPATH=path, UUCV_PARSER_CACHE="off")  # parse, write no cache
    proc = subprocess.run(
        [sys.executable, "-c", USE_EVERYTHING, str(ROOT / "missions/rules/formation_heading.fz"),
         str(tmp_path / "heading.fll"), json.dumps(PROJECT_PACKAGES)],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout.strip().splitlines()[-1]) == []
    assert (tmp_path / "heading.fll").is_file()
