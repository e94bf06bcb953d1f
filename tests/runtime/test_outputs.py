"""The distributed runtime's output folder: only files a uucv run wrote are removed or
replaced (the manifest of ``uucv.record.folder``), the files appear whole under their final
names or not at all, and ``--rrd`` never creates a folder or replaces a file for nothing."""

from __future__ import annotations

import errno
import fcntl
import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from tests.runtime.conftest import ROOT, uucv_env
from uucv.record.folder import LOCK, MANIFEST
from uucv_common.ports import free_port

RUN = ("--duration", "2", "--no-figures", "--quiet")


def test_run_removes_the_earlier_runs_files_it_does_not_write_and_sim_its_runtime_json(
        tmp_path, uucv):
    out = tmp_path / "out"
    assert uucv("sim", "missions/paper.yaml", "--out", str(out), *RUN, "--rrd").returncode == 0
    (out / "notes.txt").write_text("the user's")
    done = uucv("run", "missions/paper.yaml", "--out", str(out), *RUN)
    assert done.returncode == 0, done.stderr
    assert f"uucv: removed {out / 'recording.rrd'}: from an earlier uucv run" in done.stderr
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "notes.txt", "runtime.json",
                                                     "summary.json", "trajectories.csv"]
    done = uucv("sim", "missions/paper.yaml", "--out", str(out), *RUN)
    assert done.returncode == 0, done.stderr
    assert f"uucv: removed {out / 'runtime.json'}: from an earlier uucv run" in done.stderr
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "notes.txt", "summary.json",
                                                     "trajectories.csv"]


def test_run_refuses_to_replace_a_users_runtime_json_before_starting(tmp_path, uucv):
    out = tmp_path / "out"
    out.mkdir()
    (out / "runtime.json").write_text('{"mine": true}')
    done = uucv("run", "missions/paper.yaml", "--out", str(out), *RUN)
    assert done.returncode == 2
    assert done.stderr == (f"uucv: --out: {out / 'runtime.json'} exists and no uucv run wrote "
                           f"it (no {MANIFEST} names it): move it away, choose another folder, "
                           "or pass --force to replace it\n")
    assert sorted(p.name for p in out.iterdir()) == ["runtime.json"]
    done = uucv("run", "missions/paper.yaml", "--out", str(out), *RUN, "--force")
    assert done.returncode == 0, done.stderr
    assert f"uucv: replaced {out / 'runtime.json'}: not written by uucv; --force" in done.stderr


def _world(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    """``uucv world`` alone (no board, no agents): it gives up after a 1 s start timeout."""
    return subprocess.run(
        [sys.executable, "-m", "uucv", "world", "missions/paper.yaml", "--duration", "2",
         "--no-figures", "--quiet", "--listen", f"tcp/127.0.0.1:{free_port()}",
         "--start-timeout", "1", "--run", "outputs", *args],
        cwd=ROOT, env=uucv_env(), capture_output=True, text=True, timeout=60)


def test_world_rrd_into_a_missing_folder_creates_nothing(tmp_path):
    target = tmp_path / "nonexist" / "dir" / "x.rrd"
    done = _world(tmp_path, "--out", str(tmp_path / "out"), "--rrd", str(target))
    assert done.returncode == 2
    assert done.stderr.splitlines() == [
        f"uucv: --rrd: {target}: cannot write: No such file or directory"]
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # neither nonexist/ nor out/


def test_world_rrd_that_records_nothing_keeps_the_users_file(tmp_path):
    target = tmp_path / "mine.rrd"
    target.write_bytes(b"the user's recording")
    done = _world(tmp_path, "--out", str(tmp_path / "out"), "--rrd", str(target))
    assert done.returncode == 3, done.stderr  # nobody joined: nothing recorded
    assert "world: nothing was recorded" in done.stderr
    assert target.read_bytes() == b"the user's recording"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.rrd"]


def test_run_launcher_killed_mid_run_its_world_writes_the_whole_record_so_far(tmp_path):
    """kill -9 of the launcher: every child gets SIGTERM at once (the parent-death signal);
    the world handles it as Ctrl-C and writes what it recorded, whole (the recording with its
    summary, never one without the other), although nobody reads its output any more and its
    vehicles vanish in the same instant."""
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "uucv", "run", "missions/paper.yaml", "--out", str(out),
         "--no-figures", "--rrd", "--duration", "60", "--realtime", "4"],
        cwd=ROOT, env=uucv_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        text=True)
    seen = ""
    try:
        for line in proc.stderr:  # the world's progress: rows of a few periods are recorded
            step = re.search(r"step (\d+) / ", line)
            if step and int(step.group(1)) >= 300:
                seen = line
                break
        proc.send_signal(signal.SIGKILL)  # the launcher; its children get SIGTERM with it
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert seen, "the run never got going"
    _wait_until_unlocked(out / LOCK)
    assert sorted(p.name for p in out.iterdir()) == [
        MANIFEST, "recording.rrd", "runtime.json", "summary.json", "trajectories.csv"]
    summary = json.loads((out / "summary.json").read_text())
    runtime = json.loads((out / "runtime.json").read_text())
    assert (summary["interrupted"], summary["interrupted_by"]) == (True, "SIGTERM")
    assert (runtime["status"], runtime["interrupted_by"]) == ("interrupted", "SIGTERM")
    assert runtime["steps_done"] > 0
    assert (out / "recording.rrd").read_bytes()[:4] == b"RRF2"  # rerun's file header


def _wait_until_unlocked(lock: Path, timeout: float = 30.0) -> None:
    """Until the world (which held the folder's lock) has exited."""
    deadline = time.monotonic() + timeout
    while lock.exists() and time.monotonic() < deadline:
        with open(lock) as fh:
            try:
                fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
                return
            except OSError:
                time.sleep(0.05)


def test_runtime_json_is_written_whole_or_not_at_all(tmp_path, monkeypatch):
    from uucv_common import files
    from world import node

    path = tmp_path / "runtime.json"
    path.write_text('{"complete": "earlier"}\n')

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    def truncate_then_fail(self, *args, **kwargs):  # what a plain write does on a full disk
        open(self, "w").close()
        full()

    monkeypatch.setattr(Path, "write_text", truncate_then_fail)
    monkeypatch.setattr(files.os, "fsync", full)
    world = SimpleNamespace(spec=SimpleNamespace(run="r", configuration=[]),
                            alive=np.ones(3, dtype=bool),
                            record=SimpleNamespace(events=[], steps_done=3),
                            mailbox=SimpleNamespace(counter=SimpleNamespace(counts={}),
                                                    duplicates=0))
    with pytest.raises(OSError):
        node._write_runtime(world, path, "done", node.WorldOutput(tmp_path))
    assert json.loads(path.read_text()) == {"complete": "earlier"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runtime.json"]
