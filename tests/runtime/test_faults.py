"""Faults: a process killed (kill -9) or hung (SIGSTOP) mid-run, the launcher stopped by
Ctrl-C or SIGTERM; each test bounded in time.  The launcher's exit status says the cause
(docs/distributed.md): 3 the run did not finish (world or board lost), 4 a vehicle process
lost, 130 Ctrl-C, 143 SIGTERM."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

from uucv.record import files as record_files
from uucv_common.ports import free_port

ROOT = Path(__file__).resolve().parents[2]
PAPER = "missions/paper.yaml"


class Launch:
    """``uucv run`` in the background with its log collected line by line."""

    def __init__(self, out: Path, *args: str) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "uucv", "run", PAPER, "--out", str(out), "--no-figures",
             *args], cwd=ROOT, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
            env=dict(os.environ, RERUN_ANALYTICS="0"))
        self.lines: list[str] = []
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self) -> None:
        for line in self.proc.stderr:
            self.lines.append(line)

    @property
    def log(self) -> str:
        return "".join(self.lines)

    def pid(self, name: str) -> int:
        match = re.search(rf"{name} \(pid (\d+)\)", self.wait_for(r"\[launch\] run "))
        return int(match.group(1))

    def wait_for(self, pattern: str, timeout: float = 90.0) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for line in list(self.lines):
                if re.search(pattern, line):
                    return line
            if self.proc.poll() is not None and not self.reader.is_alive():
                break
            time.sleep(0.02)
        raise AssertionError(f"no line matching {pattern!r} in:\n{self.log}")

    def at_step(self, step: int) -> None:
        """Wait until the run has passed control step ``step``."""
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline:
            done = [int(m.group(1)) for m in re.finditer(r"step (\d+) /", self.log)]
            if done and max(done) >= step:
                return
            time.sleep(0.02)
        raise AssertionError(self.log)

    def finish(self, timeout: float = 90.0) -> int:
        try:
            code = self.proc.wait(timeout=timeout)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
        self.reader.join(timeout=5)
        return code


def _events(out: Path, kind: str) -> list[dict]:
    doc = json.loads((out / "summary.json").read_text())
    return [e for e in doc["events"] if e["kind"] == kind]


def _final_y(out: Path) -> np.ndarray:
    _, numbers, _ = record_files.read_trajectories(out / "trajectories.csv")
    last = numbers[numbers[:, 0] == numbers[-1, 0]]
    return last[:, 3]


def test_a_killed_follower_is_lost_and_its_follower_relinks(tmp_path):
    out = tmp_path / "run"
    run = Launch(out, "--duration", "20")
    pid = run.pid("agent 3")
    run.at_step(300)
    os.kill(pid, signal.SIGKILL)
    code = run.finish()
    assert code == 4, run.log  # the run completed, but a vehicle process was lost
    assert "agent 3 died (killed by signal 9)" in run.log
    assert re.search(r"\[launch\] agent 3 lost: killed by signal 9; vehicle 3 at t = ", run.log)
    lost = _events(out, "vehicle_lost")
    assert [e["vehicle"] for e in lost] == [3] and lost[0]["t"] >= 3.0
    assert "exited" in lost[0]["reason"]
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "degraded" and runtime["process_lost"] == []
    assert runtime["lost_vehicles"] == [{"vehicle": 3, "t": lost[0]["t"],
                                         "reason": lost[0]["reason"]}]
    y = _final_y(out)
    assert np.isnan(y[3])  # nothing is recorded for a lost vehicle
    assert abs((y[4] - y[2]) - 54.0) < 2.0, y  # vehicle 4 now follows 2, two spacings out
    assert abs((y[2] - y[1]) - 27.0) < 1.0, y
    doc = json.loads((out / "summary.json").read_text())
    assert [e["vehicle"] for e in doc["lost_vehicles"]] == [3]
    assert doc["metrics_over"] == "surviving vehicles"
    assert [link[:2] for link in doc["links"]] == [[0, 1], [1, 2], [4, 2]]
    assert doc["mode_switches"] == 1 and doc["vehicles_inside_field"] is True
    for key in ("spacing_error_rms_ft", "spacing_error_max_ft", "min_separation_ft",
                "along_track_drift_max_ft", "leader_heading_rms_deg"):
        assert np.isfinite(doc[key]), key


def test_a_killed_leader_hands_the_plan_to_the_next_vehicle(tmp_path):
    out = tmp_path / "run"
    run = Launch(out, "--duration", "20")
    pid = run.pid("agent 2")
    run.at_step(300)
    os.kill(pid, signal.SIGKILL)
    code = run.finish()
    assert code == 4, run.log
    assert [e["vehicle"] for e in _events(out, "vehicle_lost")] == [2]
    y = _final_y(out)
    assert abs((y[3] - y[1]) - 54.0) < 2.0, y  # 3 follows the promoted vehicle 1
    assert abs((y[1] - y[0]) - 27.0) < 1.0, y
    doc = json.loads((out / "summary.json").read_text())
    assert np.isfinite(doc["leader_heading_rms_deg"])  # vehicle 1 flies the plan
    assert [link[:2] for link in doc["links"]] == [[0, 1], [3, 1], [4, 3]]
    assert np.isfinite(doc["spacing_error_rms_ft"]) and doc["mode_switches"] == 1


def test_a_killed_world_makes_the_vehicles_brake(tmp_path):
    run = Launch(tmp_path / "run", "--duration", "8")
    pid = run.pid("world")
    run.at_step(300)
    os.kill(pid, signal.SIGKILL)
    code = run.finish()
    assert code == 3, run.log  # the run did not finish
    assert "world died (killed by signal 9)" in run.log or "world: killed by signal 9" in run.log
    assert "[launch] the run did not finish: the world was lost" in run.log
    assert run.log.count("braked to a stop") == 5, run.log
    # The world is the vehicles' router: its death takes the board's token with it.
    assert len(re.findall(r"vehicle \d: the (world is lost( \(then the board left\))?|world "
                          r"and the board are lost) at t = ", run.log)) == 5, run.log
    assert "the board is lost" not in run.log


def test_a_killed_board_makes_the_vehicles_brake_and_the_world_writes(tmp_path):
    out = tmp_path / "run"
    run = Launch(out, "--duration", "8")
    pid = run.pid("board")
    run.at_step(300)
    os.kill(pid, signal.SIGKILL)
    code = run.finish()
    assert code == 3, run.log  # the run did not finish
    assert "board died (killed by signal 9)" in run.log
    assert "[launch] the run did not finish: the board was lost" in run.log
    assert run.log.count("braked to a stop") == 5, run.log
    # No vehicle blames the world alone (the board's token may reach them only with the
    # world's, as it ends the run); the world and the launcher name the board.
    assert len(re.findall(r"vehicle \d: the (board is lost( \(then the world left\))?|world "
                          r"and the board are lost) at t = ", run.log)) == 5, run.log
    assert "the world is lost" not in run.log
    assert "[world] world: the board was lost at t = " in run.log
    lost = _events(out, "process_lost")
    assert [e["process"] for e in lost] == ["board"]
    assert json.loads((out / "summary.json").read_text())["interrupted"] is True
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "incomplete", runtime
    assert runtime["process_lost"] == [{"process": "board", "t": lost[0]["t"]}]


def test_a_stopped_follower_is_lost_as_silent_after_the_step_timeout(tmp_path):
    """SIGSTOP, never resumed: the vehicle is lost after --step-timeout with the reason
    "silent", not when zenoh's own lease (10 s by default, shorter than this timeout) would
    withdraw its token as if its process had exited; the launcher names the stopped process
    and exits 4."""
    out = tmp_path / "run"
    # 12 s: longer than zenoh's default lease (the old lost-at-10-s path shows), and long
    # enough that a healthy process starved on a loaded machine is never declared lost.
    run = Launch(out, "--duration", "5", "--step-timeout", "12")
    pid = run.pid("agent 4")
    run.at_step(300)
    code = _finish_while_stopped(run, pid)
    lost = _events(out, "vehicle_lost")
    assert [e["vehicle"] for e in lost] == [4], run.log
    assert lost[0]["reason"] == "silent for 12 s", run.log
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "degraded"
    assert runtime["lost_vehicles"] == [{"vehicle": 4, "t": lost[0]["t"],
                                         "reason": "silent for 12 s"}]
    assert code == 4, run.log  # the stopped agent's vehicle was lost: it is named
    assert re.search(rf"\[launch\] agent 4 lost: stopped \(pid {pid}\); vehicle 4 at "
                     r"t = [0-9.]+ s \(silent for 12 s\)", run.log), run.log
    y = _final_y(out)
    assert np.isnan(y[4]) and np.isfinite(y[:4]).all()


def test_a_stopped_follower_that_resumes_is_told_it_was_dropped(tmp_path):
    """SIGSTOP until the world has dropped the vehicle and gone on, then SIGCONT: the agent
    reads the clock that counts it lost and leaves with one line (exit 4); the clocks it
    missed are not counted as rejected messages, nor its last state by the others."""
    out = tmp_path / "run"
    run = Launch(out, "--duration", "20", "--step-timeout", "5")
    pid = run.pid("agent 4")
    run.at_step(300)
    os.kill(pid, signal.SIGSTOP)
    try:
        run.wait_for(r"\[world\] world: vehicle 4 lost at t = ")
        run.at_step(run_step(run) + 500)  # the run went on for 5 s (simulated) without it
    finally:
        os.kill(pid, signal.SIGCONT)
    code = run.finish()
    assert code == 4, run.log
    (lost,) = _events(out, "vehicle_lost")
    assert lost["vehicle"] == 4 and lost["reason"] == "silent for 5 s"
    agent4 = [line for line in run.lines if line.startswith("[agent 4] ")]
    assert agent4[-1:] == [
        f"[agent 4] vehicle 4: the world dropped this vehicle at t = {lost['t']:g} s (silent "
        "for more than --step-timeout, 5 s: was this process stopped?); leaving\n"], run.log
    assert "[launch] agent 4 died (exit status 4)" in run.log
    assert "rejected" not in run.log, run.log
    assert "braked" not in run.log, run.log


def run_step(run: Launch) -> int:
    """The last control step the launcher's progress line shows."""
    return max(int(m.group(1)) for m in re.finditer(r"step (\d+) /", run.log))


def _finish_while_stopped(run: Launch, pid: int) -> int:
    """SIGSTOP process ``pid`` of ``run`` and let the run end; SIGCONT it after (if it is
    still there), whatever happened.  The launcher's exit status."""
    os.kill(pid, signal.SIGSTOP)
    try:
        return run.finish()
    finally:
        if _exists(pid):
            os.kill(pid, signal.SIGCONT)


def _exists(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except OSError:
        return False
    return True


def test_ctrl_c_stops_everything_and_writes_what_was_recorded(tmp_path):
    out = tmp_path / "run"
    run = Launch(out, "--duration", "60")
    line = run.wait_for(r"\[launch\] run ")
    pids = [int(p) for p in re.findall(r"\(pid (\d+)\)", line)]
    run.at_step(300)
    run.proc.send_signal(signal.SIGINT)
    code = run.finish()
    assert code == 130, run.log
    doc = json.loads((out / "summary.json").read_text())
    assert doc["interrupted"] is True and 3.0 <= doc["duration_s"] < 60.0
    assert doc["interrupted_by"] == "SIGINT"
    assert _events(out, "interrupted")
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "interrupted" and runtime["interrupted_by"] == "SIGINT"
    _, numbers, _ = record_files.read_trajectories(out / "trajectories.csv")
    assert numbers.shape[0] >= 4 * 5 and np.isfinite(numbers).all()
    # As uucv sim ends an interrupted run: the last row is the state where it stopped, at the
    # time of the interruption.
    (stopped,) = _events(out, "interrupted")
    assert numbers[-1, 0] == doc["duration_s"] == stopped["t"]
    time.sleep(0.5)
    assert [p for p in pids if _exists(p)] == []  # no orphans


def test_sigterm_stops_everything_and_writes_what_was_recorded(tmp_path):
    """SIGTERM (what timeout, systemd, docker and CI runners send) as Ctrl-C: the world is
    stopped first and writes the record; the launcher exits 128 + 15.  During the run each
    child carries its own name for top and ps, and runtime.json lists every pid."""
    out = tmp_path / "run"
    run = Launch(out, "--duration", "60")
    line = run.wait_for(r"\[launch\] run ")
    pids = {name: int(pid) for name, pid in re.findall(r"(\w+ \d|world|board) \(pid (\d+)\)",
                                                        line)}
    assert sorted(pids) == ["agent 0", "agent 1", "agent 2", "agent 3", "agent 4", "board",
                            "world"], line
    run.at_step(300)
    names = {name: Path(f"/proc/{pid}/comm").read_text().strip() for name, pid in pids.items()}
    assert names == {"world": "uucv-world", "board": "uucv-board",
                     **{f"agent {v}": f"uucv-agent-{v}" for v in range(5)}}
    run.proc.send_signal(signal.SIGTERM)
    code = run.finish()
    assert code == 143, run.log
    assert "[launch] terminated (SIGTERM): stopping the world first" in run.log
    doc = json.loads((out / "summary.json").read_text())
    assert doc["interrupted"] is True and doc["interrupted_by"] == "SIGTERM"
    assert 3.0 <= doc["duration_s"] < 60.0
    assert len(_events(out, "interrupted")) == 1
    _, numbers, _ = record_files.read_trajectories(out / "trajectories.csv")
    # Every vehicle's rows up to where it stopped, nothing missing and nothing after.
    assert np.isfinite(numbers).all() and numbers[-1, 0] == doc["duration_s"]
    times = np.unique(numbers[:, 0])
    assert times[0] == 0.0 and numbers.shape[0] == 5 * times.size
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "interrupted" and runtime["interrupted_by"] == "SIGTERM"
    assert runtime["processes"] == pids
    time.sleep(0.5)
    assert [p for p in pids.values() if _exists(p)] == []  # no orphans


def test_sigterm_to_a_world_started_by_hand_ends_it_like_ctrl_c(tmp_path):
    """``uucv world`` alone, waiting for the others: SIGTERM ends it at once, status 143,
    no traceback (it would write what was recorded, as under the launcher)."""
    from uucv_common.ports import free_port

    proc = subprocess.Popen(
        [sys.executable, "-m", "uucv", "world", PAPER, "--out", str(tmp_path / "w"),
         "--quiet", "--run", "byhand", "--listen", f"tcp/127.0.0.1:{free_port()}"],
        cwd=ROOT, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
        env=dict(os.environ, RERUN_ANALYTICS="0"))
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None and not (
                (tmp_path / "w").exists() and _comm(proc.pid) == "uucv-world"):
            time.sleep(0.05)
        time.sleep(0.5)  # into its wait for the others
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143, err
    assert "world: nothing was recorded" in err and "Traceback" not in err


def _comm(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/comm").read_text().strip()
    except OSError:
        return ""


def test_a_hung_world_makes_the_vehicles_brake(tmp_path):
    """SIGSTOP to the world, their router: the others find it silent after 2 x 6 + 1 s
    (longer than zenoh's default lease of 10 s, which would have cut them off first)."""
    run = Launch(tmp_path / "run", "--duration", "20", "--step-timeout", "6")
    pid = run.pid("world")
    run.at_step(300)
    os.kill(pid, signal.SIGSTOP)
    try:
        for k in range(5):
            run.wait_for(rf"agent {k} died \(exit status 3\)", timeout=30)
    finally:
        os.kill(pid, signal.SIGCONT)
    run.finish()
    # The board notices first (it waits for the clock only) and leaves; every vehicle
    # brakes to a stop after 2 x 6 + 1 s of silence (the board's token may go first).
    assert "board: the world is silent (nothing for 13 s) at t = " in run.log, run.log
    assert run.log.count("braked to a stop") == 5, run.log
    assert "the world is lost" not in run.log, run.log


def test_a_stopped_board_is_found_silent_and_the_vehicles_are_not_blamed(tmp_path):
    """SIGSTOP to the board: the vehicles wait for its command, so after --step-timeout the
    world records the board lost (not every vehicle silent), and the launcher names it."""
    out = tmp_path / "run"
    run = Launch(out, "--duration", "20", "--step-timeout", "5")
    pid = run.pid("board")
    run.at_step(300)
    code = _finish_while_stopped(run, pid)
    assert code == 3, run.log
    assert re.search(r"\[world\] world: the board is silent \(no command of t = [0-9.]+ s "
                     r"for 5 s\)", run.log), run.log
    assert f"[launch] the run did not finish: the board is stopped (pid {pid})" in run.log
    assert _events(out, "vehicle_lost") == []
    (lost,) = _events(out, "process_lost")
    assert lost["process"] == "board"
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "incomplete" and runtime["lost_vehicles"] == []
    assert runtime["process_lost"] == [{"process": "board", "t": lost["t"]}]


def test_a_killed_host_loses_all_its_vehicles_and_the_rest_relink(tmp_path):
    """paper.yaml over 3 processes: {0, 1}, {2, 3}, {4}.  Killing the host of the group
    leader 2 and of 3 loses both; 1 takes over the plan and 4 (in its own process) follows
    it, three spacings out."""
    out = tmp_path / "run"
    run = Launch(out, "--duration", "12", "--processes", "3")
    pid = run.pid("agents 2-3")
    run.at_step(300)
    os.kill(pid, signal.SIGKILL)
    code = run.finish()
    assert code == 4, run.log
    assert "agents 2-3 died (killed by signal 9)" in run.log
    lost = _events(out, "vehicle_lost")
    assert sorted(e["vehicle"] for e in lost) == [2, 3], lost
    assert len({e["t"] for e in lost}) == 1 and lost[0]["t"] >= 3.0
    runtime = json.loads((out / "runtime.json").read_text())
    assert [e["vehicle"] for e in runtime["lost_vehicles"]] == [2, 3]
    y = _final_y(out)
    assert np.isnan(y[2]) and np.isnan(y[3])
    assert abs((y[4] - y[1]) - 81.0) < 2.0, y
    assert abs((y[1] - y[0]) - 27.0) < 1.0, y


#: ``uucv run`` in a child interpreter whose world answers the fields query with bytes that
#: are not JSON (the launcher's forked world inherits the patch).
NOT_JSON_WORLD = """
import sys
from uucv import cli
from world import node

node.World._on_query = lambda self, query: query.reply(self.keys.fields, b"{not json")
sys.exit(cli.main(sys.argv[1:]))
"""


def _bad_input_run(argv: list[str], tmp_path: Path) -> tuple[int, list[str]]:
    """A ``uucv run`` that must stop on a process's bad input: its exit status and log,
    every pid it names gone once it returns."""
    done = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, RERUN_ANALYTICS="0"))
    lines = done.stderr.splitlines()
    pids = [int(p) for p in re.findall(r"\(pid (\d+)\)", done.stderr)]
    assert pids and [p for p in pids if _exists(p)] == [], done.stderr
    assert lines[0].startswith("[launch] run "), done.stderr
    return done.returncode, lines[1:]


def _mission_with_a_broken_rule_file(tmp_path: Path) -> tuple[Path, list[str]]:
    """A copy of the paper's mission whose vehicle 3 has a rule file that does not parse,
    and the three lines of its error (as ``uucv sim`` gives them)."""
    import shutil

    shutil.copytree(ROOT / "missions", tmp_path / "m")
    mission = tmp_path / "m" / "paper.yaml"
    (tmp_path / "m" / "bad.fz").write_text("system broken\n input x in [0,\n")
    mission.write_text(mission.read_text() + "vehicles:\n  3:\n    rules: bad.fz\n")
    return mission, [f"uucv: {tmp_path / 'm' / 'bad.fz'}:2:16: unexpected end of line; "
                     "expected a number", " input x in [0,", " " * 15 + "^"]


def test_a_broken_rule_file_of_one_vehicle_stops_the_run_before_any_process_starts(tmp_path):
    mission, error = _mission_with_a_broken_rule_file(tmp_path)
    done = subprocess.run(
        [sys.executable, "-m", "uucv", "run", str(mission), "--out", str(tmp_path / "run"),
         "--duration", "2", "--no-figures", "--quiet"],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
        env=dict(os.environ, RERUN_ANALYTICS="0"))
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == error  # the error once, no "[launch] run" line
    assert not (tmp_path / "run").exists()


def test_an_agent_with_a_broken_rule_file_says_so_without_waiting_for_a_world(tmp_path):
    """By hand (another host's copy of a rule file): the agent checks its own inputs before
    it asks the bus for the world, so the error comes at once, not after the start timeout."""
    mission, error = _mission_with_a_broken_rule_file(tmp_path)
    done = subprocess.run(
        [sys.executable, "-m", "uucv", "agent", str(mission), "--id", "3",
         "--connect", f"tcp/127.0.0.1:{free_port()}", "--start-timeout", "600"],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
        env=dict(os.environ, RERUN_ANALYTICS="0"))
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == error


def test_a_fields_description_that_is_not_json_stops_the_run_with_one_line(tmp_path):
    code, lines = _bad_input_run(
        [sys.executable, "-c", NOT_JSON_WORLD, "run", PAPER, "--out", str(tmp_path / "run"),
         "--duration", "2", "--no-figures", "--quiet", "--run", "notjson"], tmp_path)
    assert code == 2, lines
    assert lines == ["uucv: uucv/notjson/fields: the world's field description is not JSON"]
