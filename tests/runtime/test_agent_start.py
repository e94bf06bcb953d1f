"""What ``uucv agent`` loads, from a fresh interpreter to the end of its run.

One agent process starts per vehicle, so every package it imports is paid once per vehicle
(docs/benchmarks.md, "Start-up"): the agent imports numpy and zenoh and the project's own
packages, and nothing else outside the standard library.  It reads its mission, gains and
rule files from the on-disk caches (yaml_cache, fuzzylang's system cache) once those were
filled, so neither PyYAML nor lark is loaded.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from uucv import cli, runtime_cli
from uucv.runtime.launch import free_port

ROOT = Path(__file__).resolve().parents[2]

#: The top-level packages outside the standard library an agent may import.  Growing this
#: list costs every vehicle's process its import time (scipy alone ~150 ms).
AGENT_PACKAGES = frozenset({"numpy", "zenoh", "cython_runtime",
                            "agents", "fuzzylang", "uucv", "uucv_common", "world"})
#: Modules of the project an agent never needs: other commands, the parser (lark).
NOT_IN_AN_AGENT = ("agents.tune", "agents.tune_cli", "uucv.sweep", "uucv.sweep_cli",
                   "uucv.sweep_figure", "fuzzylang.cli", "fuzzylang.parser",
                   "uucv.record.figures", "uucv.record.rerun", "world.live")

#: ``python -c AGENT_WITH_REPORT OUT agent ...``: ``uucv agent ...``, writing to OUT at exit
#: the modules it imported beyond the bare interpreter's.
AGENT_WITH_REPORT = """
import atexit, json, sys
out, sys.argv = sys.argv[1], ["uucv", *sys.argv[2:]]
bare = set(sys.modules)
def report():
    with open(out, "w") as fh:
        json.dump(sorted(set(sys.modules) - bare), fh)
atexit.register(report)
from uucv.cli import main
sys.exit(main())
"""


def _fill_caches(monkeypatch, folder: Path) -> None:
    """Read the paper mission, its gains and rule files once, filling the caches in
    ``folder`` (what an earlier run on this machine leaves behind)."""
    from uucv.engine import controller_config, heading_rules
    from uucv.mission import load_mission

    monkeypatch.setenv("UUCV_PARSER_CACHE", str(folder))
    mission = load_mission(ROOT / "missions" / "paper.yaml")
    controller_config(mission)
    heading_rules(mission)


def test_an_agent_imports_only_numpy_zenoh_and_the_project(tmp_path, monkeypatch):
    _fill_caches(monkeypatch, tmp_path / "caches")
    env = dict(os.environ, RERUN_ANALYTICS="0", UUCV_PARSER_CACHE=str(tmp_path / "caches"))
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    common = ["missions/paper.yaml", "--duration", "0.5", "--run", "agent-start"]
    report = tmp_path / "modules.json"

    def start(*args: str, how: tuple[str, ...] = ("-m", "uucv")) -> subprocess.Popen:
        return subprocess.Popen([sys.executable, *how, *args], cwd=ROOT, env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    procs = [start("world", *common, "--out", str(tmp_path / "run"), "--quiet",
                   "--no-figures", "--listen", endpoint),
             start("board", *common, "--connect", endpoint),
             start(str(report), "agent", *common, "--ids", "0-4", "--connect", endpoint,
                   how=("-c", AGENT_WITH_REPORT))]
    try:
        logs = [p.communicate(timeout=120)[0] for p in procs]
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    assert [p.returncode for p in procs] == [0, 0, 0], logs
    modules = json.loads(report.read_text())
    outside = {m.split(".")[0] for m in modules} - set(sys.stdlib_module_names)
    outside = {m for m in outside if not m.startswith("_")}  # extensions' private modules
    assert outside <= AGENT_PACKAGES, sorted(outside - AGENT_PACKAGES)
    assert {"numpy", "zenoh", "agents", "world"} <= outside  # it did run
    assert not [m for m in modules if m.startswith(NOT_IN_AN_AGENT)]
    assert "yaml" not in outside and "lark" not in outside  # the caches were read


def test_the_runtime_commands_are_the_ones_the_runtime_module_defines():
    import argparse

    sub = argparse.ArgumentParser().add_subparsers()
    runtime_cli.add_parser(sub)
    assert set(sub.choices) == set(cli.RUNTIME_COMMANDS)
    assert cli.command_modules(["agent", "x.yaml"]) == (runtime_cli,)
    assert len(cli.command_modules(["sim"])) == len(cli.command_modules(None)) > 1
