"""Multi-group missions through the distributed runtime: `uucv run` writes what `uucv sim`
writes for any split, and a lost follower re-links inside its own group only."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from uucv_common.ports import free_port

ROOT = Path(__file__).resolve().parents[2]
SWARM = ROOT / "missions" / "swarm-100.yaml"
#: A second group heading polynomial (groups 1 and 3 follow it), rad / s^i.
OTHER_PLAN = "[0.7, 0.02, -3.0e-3]"


def small_swarm(folder: Path) -> Path:
    """swarm-100 cut to 4 groups of 5 (2 x 2), two heading plans, a hillier terrain: the
    groups switch to decentralized at 2, 2, 2 and 6 s (each on its own)."""
    text = SWARM.read_text()
    for old, new in [("count: 20               # 2 rows", "count: 4                # 2 rows"),
                     ("across: 10", "across: 2"),
                     ("z_range_ft: [0.0, 30.0]", "z_range_ft: [0.0, 50.0]"),
                     ("knot_spacing_ft: 100.0", "knot_spacing_ft: 60.0"),
                     ("    pitch_x_ft: 40.0         # row to row along X\n",
                      "    pitch_x_ft: 40.0\n    leader_heading:\n      - "
                      "[0.0, 0.0, 4.92560e-4, -9.32321e-6, 6.21961e-8, -1.79360e-10, "
                      f"1.93572e-13]\n      - {OTHER_PLAN}\n")]:
        assert old in text, old
        text = text.replace(old, new)
    for rel in ("gains/paper.yaml", "rules/annfl_paper.fz", "rules/formation_heading.fz"):
        text = text.replace(f": {rel}", f": {ROOT / 'missions' / rel}")
    path = folder / "swarm-20.yaml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def swarm(tmp_path_factory):
    """(the 4-group mission, its `uucv sim` output folder for 8 s, for 14 s)."""
    folder = tmp_path_factory.mktemp("swarm")
    mission = small_swarm(folder)
    outs = []
    for duration in ("8", "14"):
        out = folder / f"sim-{duration}"
        done = subprocess.run([sys.executable, "-m", "uucv", "sim", str(mission), "--out",
                               str(out), "--quiet", "--no-figures", "--duration", duration],
                              cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stderr
        outs.append(out)
    summary = json.loads((outs[0] / "summary.json").read_text())
    switches = summary["group_switch_times_s"]
    assert switches[:3] == [2.0, 2.0, 2.0] and switches[3] > 2.0  # the groups differ
    return mission, outs[0], outs[1]


def _env() -> dict[str, str]:
    return dict(os.environ, RERUN_ANALYTICS="0", PYTHONUNBUFFERED="1")


@pytest.mark.parametrize("processes", [1, 2, 3])
def test_any_split_writes_the_same_files_as_sim(tmp_path, uucv, swarm, processes):
    mission, reference, _ = swarm
    out = tmp_path / "run"
    done = uucv("run", str(mission), "--out", str(out), "--no-figures", "--duration", "8",
                "--processes", str(processes))
    assert done.returncode == 0, done.stderr
    assert (out / "trajectories.csv").read_bytes() == \
        (reference / "trajectories.csv").read_bytes()
    assert (out / "summary.json").read_text() == (reference / "summary.json").read_text()
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "complete" and runtime["rejected_messages"] == {}
    assert done.stderr.count(" (pid ") == processes + 2


def _rows(path: Path) -> dict[tuple[str, int], str]:
    """{(t, vehicle): the line} of a trajectories.csv."""
    lines = path.read_text().splitlines()[1:]
    return {(line.split(",")[0], int(line.split(",")[1])): line for line in lines}


def test_a_killed_follower_relinks_in_its_own_group_only(tmp_path, swarm):
    """Vehicles 0-7 and 9-19 in two hosts, follower 8 (group 1: 5-9, led by 7, chain
    7 -> 8 -> 9) alone, killed at t >= 3 s.  Only vehicle 9 re-links (to 7, two spacings
    out): every other vehicle's rows are the bytes of the run without the kill."""
    mission, _, reference = swarm
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    common = [str(mission), "--duration", "14", "--run", "groups-kill", "--start-timeout",
              "60"]

    def start(*args: str) -> subprocess.Popen:
        return subprocess.Popen([sys.executable, "-m", "uucv", *args], cwd=ROOT, env=_env(),
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)

    out = tmp_path / "run"
    world = start("world", *common, "--out", str(out), "--listen", endpoint, "--no-figures",
                  "--progress-lines")
    others = [start("board", *common, "--connect", endpoint)]
    others += [start("agent", *common, who, ids, "--connect", endpoint)
               for who, ids in (("--ids", "0-7"), ("--id", "8"), ("--ids", "9-19"))]
    try:
        deadline = time.monotonic() + 120
        for line in world.stderr:  # "@progress K TOTAL" at every guidance instant
            if line.startswith("@progress") and int(line.split()[1]) >= 300:
                break
            assert time.monotonic() < deadline, "the run did not reach t = 3 s"
        others[2].send_signal(signal.SIGKILL)
        world_log = world.communicate(timeout=120)[1]
        codes = [p.wait(timeout=30) for p in others]
    finally:
        for p in [world, *others]:
            if p.poll() is None:
                p.kill()
    assert world.returncode == 0, world_log
    assert codes[0] == codes[1] == codes[3] == 0 and codes[2] == -signal.SIGKILL
    doc = json.loads((out / "summary.json").read_text())
    lost = [e for e in doc["events"] if e["kind"] == "vehicle_lost"]
    assert [e["vehicle"] for e in lost] == [8] and lost[0]["t"] >= 3.0, lost
    ours, theirs = _rows(out / "trajectories.csv"), _rows(reference / "trajectories.csv")
    assert ours.keys() == theirs.keys()
    changed = sorted({v for key, line in ours.items() if line != theirs[key]
                      for v in [key[1]]})
    assert changed == [8, 9], changed
    # The rows of a period come with the state message at its end: 8's last one is that of
    # the period before its loss; 9's rows change only once it follows 7.
    t_lost = lost[0]["t"]
    assert all(ours[key] == theirs[key] for key in ours if float(key[0]) < t_lost - 1.0)
    assert all(ours[key] == theirs[key] for key in ours if key[1] == 9
               and float(key[0]) < t_lost)
    last = max(ours, key=lambda key: float(key[0]))[0]
    y = {v: float(ours[(last, v)].split(",")[3]) for v in (5, 6, 7, 9)}
    assert ours[(last, 8)].split(",")[3] == "nan"
    assert abs((y[9] - y[7]) - 54.0) < 2.0, y  # 9 now follows 7, two spacings out
    runtime = json.loads((out / "runtime.json").read_text())
    assert [e["vehicle"] for e in runtime["lost_vehicles"]] == [8]
    assert runtime["status"] == "degraded"


def test_a_host_watches_its_small_groups_whole_and_every_groups_leader():
    """Hosts of a 4 x 5 swarm: vehicles 3-6 watch groups 0 and 1 (all but themselves); in a
    long line only the chain, the leader and its neighbours."""
    import numpy as np

    from agents import formation as F
    from agents.guidance import small_group_members, vehicles_to_watch

    group = np.repeat(np.arange(4), 5)
    assert small_group_members(group, [3, 4, 5, 6]).tolist() == [0, 1, 2, 7, 8, 9]
    leaders = np.concatenate([F.chain_leaders(5, 2) + np.where(F.chain_leaders(5, 2) < 0, 0,
                                                              5 * g) for g in range(4)])
    roots = np.array([2, 7, 12, 17])
    assert vehicles_to_watch(leaders, roots[[0, 1]], [3, 4, 5, 6]).tolist() == [1, 2, 7, 8]
    line = np.zeros(51, dtype=np.int64)
    assert small_group_members(line, [40]).size == 0  # a 51-vehicle line: too long to watch
