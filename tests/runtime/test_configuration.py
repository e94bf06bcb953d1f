"""The configuration digest: a process whose mission, gains file or rule file differs from the
world's is refused at the handshake with one line naming the first item that differs."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from uucv.mission import load_mission
from uucv.runtime.configuration import (
    check_configuration,
    configuration_digest,
    configuration_items,
    first_difference,
)
from uucv.runtime.launch import free_port
from uucv_common.errors import UucvError

ROOT = Path(__file__).resolve().parents[2]


def copy_missions(to: Path) -> Path:
    """A copy of the repository's missions folder under ``to`` (edited by the tests)."""
    shutil.copytree(ROOT / "missions", to / "missions")
    return to


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


def items_of(root: Path) -> list[list[str]]:
    cwd = os.getcwd()
    os.chdir(root)  # the mission's files named as the processes name them, relative
    try:
        return configuration_items(load_mission("missions/paper.yaml"))
    finally:
        os.chdir(cwd)


def test_the_items_cover_the_values_and_the_files_contents(tmp_path):
    root = copy_missions(tmp_path)
    items = items_of(root)
    labels = [label for _, label, _ in items]
    assert labels[:2] == ["uucv version 0.1.0", "wire protocol version 2"]
    for label in ("mission seed", "mission duration_s", "mission kernel",
                  "mission formation.params.desired_spacing_ft", "mission vehicle.weight_lb",
                  "gains missions/gains/paper.yaml", "annfl missions/rules/annfl_paper.fz",
                  "rules missions/rules/formation_heading.fz"):
        assert label in labels
    assert first_difference(items, items) is None
    # A comment in a file is a change of the file: its bytes are the item.
    edit(root / "missions/gains/paper.yaml", "\n", "\n# edited\n")
    assert first_difference(items, items_of(root)) == "gains missions/gains/paper.yaml"
    assert configuration_digest(items) != configuration_digest(items_of(root))


def test_per_vehicle_rule_files_are_items(tmp_path):
    root = copy_missions(tmp_path)
    plain = items_of(root)
    with (root / "missions/paper.yaml").open("a") as fh:
        fh.write("vehicles:\n  3: {rules: rules/cautious.fz}\n")
    own = items_of(root)
    assert first_difference(plain, own) == "rules of vehicle 3 missions/rules/cautious.fz"
    assert first_difference(own, plain) == "rules of vehicle 3 missions/rules/cautious.fz"
    edit(root / "missions/rules/cautious.fz", "\n", "\n# edited\n")
    assert first_difference(own, items_of(root)) == \
        "rules of vehicle 3 missions/rules/cautious.fz"


def test_a_differing_item_is_one_line_naming_it(tmp_path):
    root = copy_missions(tmp_path)
    world = items_of(root)
    edit(root / "missions/paper.yaml", "desired_spacing_ft: 27.0", "desired_spacing_ft: 28.0")
    with pytest.raises(UucvError) as error:
        check_configuration(world, items_of(root), "agent 3")
    assert str(error.value).startswith(
        "agent 3: mission formation.params.desired_spacing_ft differs from the world's")
    assert "\n" not in str(error.value)
    for broken in (None, "x", [["a", "b"]], [[1, 2, 3]]):
        assert first_difference(broken, world) == "the configuration"


def _start(cwd: Path, *args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "uucv", *args], cwd=cwd,
                            env=dict(os.environ, RERUN_ANALYTICS="0"),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_processes_of_another_configuration_are_refused_with_one_line(tmp_path):
    """A world on the repository's missions; an agent whose gains file differs, one whose
    rule file differs and a board whose spacing differs (each from its own copy of the
    missions folder, as on another host) are each refused with one line, exit status 2."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    common = ["missions/paper.yaml", "--duration", "2", "--run", "digest-test",
              "--start-timeout", "60"]
    gains, rules, spacing = (copy_missions(tmp_path / name) for name in ("g", "r", "s"))
    edit(gains / "missions/gains/paper.yaml", "\n", "\n# tuned on another host\n")
    edit(rules / "missions/rules/formation_heading.fz", "\n", "\n# edited\n")
    edit(spacing / "missions/paper.yaml", "desired_spacing_ft: 27.0",
         "desired_spacing_ft: 30.0")
    world = _start(ROOT, "world", *common, "--out", str(tmp_path / "run"), "--quiet",
                   "--no-figures", "--listen", endpoint)
    others = [_start(gains, "agent", *common, "--id", "1", "--connect", endpoint),
              _start(rules, "agent", *common, "--id", "3", "--connect", endpoint),
              _start(spacing, "board", *common, "--connect", endpoint)]
    try:
        results = [p.communicate(timeout=90) for p in others]
    finally:
        for p in others:
            if p.poll() is None:
                p.kill()
        world.send_signal(signal.SIGINT)
        world.communicate(timeout=30)
    tail = ("differs from the world's (every process must read the same mission, gains and "
            "rule files, --seed, --duration and --kernel, with the same uucv)\n")
    assert [p.returncode for p in others] == [2, 2, 2], results
    assert [err for _, err in results] == [
        f"uucv: agent 1: gains missions/gains/paper.yaml {tail}",
        f"uucv: agent 3: rules missions/rules/formation_heading.fz {tail}",
        f"uucv: board: mission formation.params.desired_spacing_ft {tail}"]


def test_runtime_json_records_the_configuration_digest(tmp_path, uucv):
    done = uucv("run", "missions/paper.yaml", "--duration", "1", "--out", str(tmp_path),
                "--quiet", "--no-figures")
    assert done.returncode == 0, done.stderr
    runtime = json.loads((tmp_path / "runtime.json").read_text())
    items = configuration_items(load_mission(ROOT / "missions/paper.yaml").with_overrides(
        duration_s=1.0))
    assert runtime["configuration_digest"] == configuration_digest(items)
    assert runtime["configuration"]["mission duration_s"] == next(
        digest for key, _, digest in items if key == "mission duration_s")


def test_the_version_in_the_configuration_is_the_one_pyproject_gives():
    """The uucv version item is the package's ``__version__``, which must be the version
    pyproject.toml declares (a release that bumps one bumps both)."""
    import tomllib

    import uucv
    from uucv.runtime.configuration import uucv_version

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert uucv_version() == uucv.__version__ == project["version"]
