"""fuzzylang imports nothing else of the project, and its inference modules depend one way:
engine -> single -> plans -> the pieces below."""

from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import fuzzylang
from fuzzylang import engine

PACKAGE = Path(fuzzylang.__file__).parent
ROOT = PACKAGE.parent
#: The project's other top-level packages: fuzzylang must import none of them.
PROJECT_PACKAGES = ("uucv", "uucv_common", "agents", "world", "benchmarks", "tests")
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


def project_imports(path: Path) -> list[str]:
    """``file:line: name`` for every import of another project package in ``path``: module
    level or inside functions, ``import x``, ``from x import y`` and ``importlib.import_module``
    or ``__import__`` of a literal name."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        elif (isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant)
              and isinstance(node.args[0].value, str)
              and getattr(node.func, "attr", getattr(node.func, "id", None))
              in ("import_module", "__import__")):
            names = [node.args[0].value]
        else:
            continue
        found += [f"{path.name}:{node.lineno}: {name}" for name in names
                  if name.split(".")[0] in PROJECT_PACKAGES]
    return found


def test_fuzzylang_imports_no_other_project_package():
    modules = sorted(PACKAGE.rglob("*.py"))
    assert len(modules) > 20
    assert [hit for path in modules for hit in project_imports(path)] == []


def test_the_import_check_sees_imports_inside_functions(tmp_path):
    module = tmp_path / "mod.py"
    module.write_text("import numpy\nfrom fuzzylang import model\nfrom . import terms\n\n"
                      "def f():\n    from uucv_common.errors import UucvError\n"
                      "    import world.state\n"
                      "    return importlib.import_module('agents.gains')\n")
    assert project_imports(module) == ["mod.py:6: uucv_common.errors", "mod.py:7: world.state",
                                       "mod.py:8: agents.gains"]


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
