"""Per-vehicle rule files and live rule reloading (--watch-rules)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from uucv.mission import MissionError, load_mission
from uucv.runtime.configuration import file_digest

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "missions" / "paper.yaml"


def _mission_copy(tmp_path: Path, extra: str = "", rules: str | None = None) -> Path:
    """paper.yaml in tmp_path with absolute paths (and its rule file copied when asked)."""
    text = PAPER.read_text()
    for rel in ("gains/paper.yaml", "rules/annfl_paper.fz"):
        text = text.replace(f": {rel}", f": {ROOT / 'missions' / rel}")
    heading = ROOT / "missions" / "rules" / "formation_heading.fz"
    if rules is not None:
        copy = tmp_path / rules
        copy.write_text(heading.read_text())
        heading = copy
    text = text.replace("rules: rules/formation_heading.fz", f"rules: {heading}")
    path = tmp_path / "mission.yaml"
    path.write_text(text + extra)
    return path


@pytest.mark.parametrize("processes", [(), ("--processes", "2")])
def test_a_vehicle_may_have_its_own_rules(tmp_path, uucv, processes):
    """Also with agent hosts: vehicle 3 shares a host {3, 4} with a vehicle of other rules."""
    cautious = ROOT / "missions" / "rules" / "cautious.fz"
    mission = _mission_copy(tmp_path, f"vehicles:\n  3:\n    rules: {cautious}\n")
    m = load_mission(mission)
    assert m.vehicle_rules == {3: cautious}
    sim = uucv("sim", str(mission), "--out", str(tmp_path / "sim"), "--duration", "6",
               "--quiet", "--no-figures")
    run = uucv("run", str(mission), "--out", str(tmp_path / "run"), "--duration", "6",
               "--no-figures", *processes)
    assert sim.returncode == 0 and run.returncode == 0, run.stderr
    assert ("agents 3-4 (pid" in run.stderr) == bool(processes)
    ours = (tmp_path / "run" / "trajectories.csv").read_bytes()
    assert ours == (tmp_path / "sim" / "trajectories.csv").read_bytes()
    plain = uucv("sim", str(PAPER.relative_to(ROOT)), "--out", str(tmp_path / "plain"),
                 "--duration", "6", "--quiet", "--no-figures")
    assert plain.returncode == 0
    assert ours != (tmp_path / "plain" / "trajectories.csv").read_bytes()  # rules did matter


@pytest.mark.parametrize(("extra", "message"), [
    ("vehicles:\n  9:\n    rules: x.fz\n", "vehicles: expected vehicle indices 0..4, got 9"),
    ("vehicles:\n  1:\n    rules: nowhere.fz\n", "vehicles.1.rules: file not found"),
    ("vehicles:\n  1:\n    rule: x.fz\n", "vehicles.1.rules: required field is missing"),
    ("vehicles: [1, 2]\n", "vehicles: expected a mapping"),
])
def test_bad_vehicle_settings_name_the_field(tmp_path, extra, message):
    with pytest.raises(MissionError, match=message):
        load_mission(_mission_copy(tmp_path, extra))


def _save(path: Path, text: str) -> None:
    """Replace a file at once, as editors do (a reader never sees half of it)."""
    part = path.with_suffix(".part")
    part.write_text(text)
    os.replace(part, path)


def test_a_broken_edit_is_rejected_in_one_line_and_the_rules_kept(tmp_path):
    from agents.rules_watch import RULES_REJECTED, RulesWatch

    mission = load_mission(_mission_copy(tmp_path, rules="heading.fz"))
    rules = tmp_path / "heading.fz"
    watch = RulesWatch(mission, rules, watching=True)
    x = np.array([[0.3, 1.0], [-2.0, 0.5]])
    before = watch.system(x)
    for broken in (rules.read_text().replace("NL  = triangle", "NL  = trianglex", 1),  # fuzzylang
                   "system s\ninput dY in [0, 1]\n    a = triangle(0, 0.5, 1)\n"  # 1 input
                   "output y in [0, 1]\n    b = triangle(0, 0.5, 1)\nrules r\n"
                   "    if dY is a then y is b\n"):
        _save(rules, broken)
        os.utime(rules, ns=(0, os.stat(rules).st_mtime_ns + 1))  # a new stamp, however fast
        kind, detail = watch.poll()
        assert kind == RULES_REJECTED and "\n" not in detail
        assert detail.endswith("(keeping the last good rules)") and str(rules) in detail
        assert np.array_equal(watch.system(x), before)


def test_watch_rules_reloads_and_keeps_the_last_good_rules(tmp_path):
    mission = _mission_copy(tmp_path, rules="heading.fz")
    rules = tmp_path / "heading.fz"
    good = rules.read_text()
    proc = subprocess.Popen(
        [sys.executable, "-m", "uucv", "run", str(mission), "--out", str(tmp_path / "run"),
         "--duration", "12", "--no-figures", "--watch-rules"],
        cwd=ROOT, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
        env=dict(os.environ, RERUN_ANALYTICS="0"))
    lines = []
    try:
        for line in proc.stderr:
            lines.append(line)
            if "step 300 /" in line:  # a broken edit: an unknown term on line 3 of the rules
                _save(rules, good.replace("NL  = triangle", "NL  = trianglex", 1))
            if "step 800 /" in line:  # a good edit: the cautious outputs
                _save(rules, (ROOT / "missions" / "rules" / "cautious.fz").read_text())
        proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    err = "".join(lines)
    assert proc.returncode == 0, err
    events = json.loads((tmp_path / "run" / "summary.json").read_text())["events"]
    rejected = [e for e in events if e["kind"] == "rules_rejected"]
    reloaded = [e for e in events if e["kind"] == "rules_reloaded"]
    assert sorted(e["vehicle"] for e in rejected) == [0, 1, 2, 3, 4]  # each vehicle, once
    assert all(f"{rules}:" in e["detail"] and "keeping the last good rules" in e["detail"]
               for e in rejected)
    line, col = rejected[0]["detail"].split(f"{rules}:")[1].split(":")[:2]
    assert int(line) > 1 and int(col) > 1  # file:line:column
    assert sorted(e["vehicle"] for e in reloaded) == [0, 1, 2, 3, 4]
    assert min(e["t"] for e in reloaded) > max(e["t"] for e in rejected)
    # Each reload names the new contents' digest, and runtime.json lists every change.
    cautious = file_digest(ROOT / "missions" / "rules" / "cautious.fz", "rules")
    assert all(e["detail"] == f"{rules}: reloaded (digest {cautious})" for e in reloaded)
    changes = json.loads((tmp_path / "run" / "runtime.json").read_text())["rules_changes"]
    assert sorted((c["kind"], c["vehicle"], c["t"], c["detail"]) for c in changes) == sorted(
        (e["kind"], e["vehicle"], e["t"], e["detail"]) for e in rejected + reloaded)
    assert "keeping the last good rules" in err
    assert np.isfinite(json.loads((tmp_path / "run" / "summary.json").read_text())
                       ["spacing_error_max_ft"])
