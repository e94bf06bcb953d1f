"""Two live processes for one participant (a second ``uucv agent --id 1``, a second board)
stop the run with one line naming both processes' zenoh ids, under ``uucv run`` and by hand;
what was recorded is written, runtime.json says why (docs/distributed.md, the fault table)."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

from tests.runtime.conftest import ROOT, uucv_env
from uucv.runtime.launch import free_port

PAPER = "missions/paper.yaml"
#: The line every process that knows says (the world, the launcher, the second process).
JOINED_TWICE = (r"uucv: {who} joined twice: zenoh ids ([0-9a-f]{{1,32}}) \(first\) and "
                r"([0-9a-f]{{1,32}}); the run is stopped \(one process per vehicle, one board "
                r"and one world per run\)")


class Process:
    """``uucv ARGS`` in the background, its stderr collected line by line."""

    def __init__(self, *args: str) -> None:
        self.proc = subprocess.Popen([sys.executable, "-m", "uucv", *args], cwd=ROOT,
                                     env=uucv_env(), stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE, text=True)
        self.lines: list[str] = []
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self) -> None:
        for line in self.proc.stderr:
            self.lines.append(line.rstrip("\n"))

    def wait_for(self, pattern: str, timeout: float = 120.0) -> None:
        deadline = time.monotonic() + timeout
        while not any(re.search(pattern, line) for line in list(self.lines)):
            assert time.monotonic() < deadline and self.proc.poll() is None, self.lines
            time.sleep(0.05)

    def finish(self, timeout: float = 120.0) -> int:
        try:
            return self.proc.wait(timeout=timeout)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
            self.reader.join(timeout=5)


def _records(out: Path) -> tuple[dict, dict]:
    return (json.loads((out / "summary.json").read_text()),
            json.loads((out / "runtime.json").read_text()))


def _check_records(out: Path, who: str, zids: tuple[str, str]) -> None:
    summary, runtime = _records(out)
    assert summary["interrupted"] is True
    (event,) = [e for e in summary["events"] if e["kind"] == "duplicate_participant"]
    assert event["participant"] == who and event["zenoh_ids"] == list(zids)
    assert runtime["status"] == "incomplete"
    assert runtime["duplicate_participants"] == [
        {"participant": who, "t": event["t"], "zenoh_ids": list(zids)}]


def run_with_a_second_agent_for_vehicle_1(out: Path, run_name: str, *run_flags: str
                                          ) -> tuple[Process, Process, int]:
    """``uucv run`` of the paper mission (``run_flags`` added) into ``out``, then, once it
    steps, ``uucv agent --id 1`` on its bus, which must exit 2: (the run, the second agent,
    the run's exit status); both stopped by their PID if a check fails."""
    port = free_port()
    run = Process("run", PAPER, "--out", str(out), "--no-figures", "--duration", "30",
                  "--run", run_name, "--port", str(port), *run_flags)
    second = None
    try:
        run.wait_for(r"step [2-9]00 / ")
        second = Process("agent", PAPER, "--id", "1", "--duration", "30", "--run", run_name,
                         "--connect", f"tcp/127.0.0.1:{port}")
        assert second.finish() == 2, second.lines
        return run, second, run.finish()
    finally:
        for p in (run, second):
            if p is not None and p.proc.poll() is None:
                p.proc.kill()


def test_a_second_agent_for_a_vehicle_stops_uucv_run(tmp_path):
    out = tmp_path / "run"
    run, second, code = run_with_a_second_agent_for_vehicle_1(out, "dup-run")
    assert code == 2, run.lines
    said = re.fullmatch(JOINED_TWICE.format(who="vehicle 1"), run.lines[-1])
    assert said, run.lines
    zids = (said[1], said[2])
    assert zids[0] != zids[1]
    assert second.lines == [run.lines[-1]]  # the second agent says the same, and only that
    assert sum(bool(re.search(r"zenoh ids", line)) for line in run.lines) == 1, run.lines
    _check_records(out, "vehicle 1", zids)


def test_a_second_board_by_hand_stops_the_run(tmp_path):
    """The world, the board and five agents started by hand on 127.0.0.1, then a second
    board: the world stops the run, writes what it recorded and says why (exit 2)."""
    out, port = tmp_path / "run", free_port()
    common = [PAPER, "--duration", "30", "--run", "dup-hand"]
    connect = ["--connect", f"tcp/127.0.0.1:{port}"]
    world = Process("world", *common, "--out", str(out), "--no-figures", "--quiet",
                    "--listen", f"tcp/127.0.0.1:{port}")
    others = [Process("board", *common, *connect)]
    others += [Process("agent", *common, *connect, "--id", str(k)) for k in range(5)]
    second = None
    try:
        others[1].wait_for(r"vehicle 0: ready ")  # the run has started
        second = Process("board", *common, *connect)
        assert second.finish() == 2, second.lines
        code = world.finish()
        codes = [p.finish() for p in others]
    finally:
        for p in (world, *others, second):
            if p is not None and p.proc.poll() is None:
                p.proc.kill()
    assert code == 2, world.lines
    said = re.fullmatch(JOINED_TWICE.format(who="the board"), world.lines[-1])
    assert said, world.lines
    assert second.lines == [world.lines[-1]]
    assert codes == [3] * 6, [p.lines for p in others]  # the world left: they brake
    _check_records(out, "the board", (said[1], said[2]))


def test_the_world_sees_two_tokens_of_one_participant_with_their_zenoh_ids():
    """Real zenoh sessions on a loopback port: tokens are ``alive/<who>/<zid>``, so a second
    process claiming vehicle 1 is a second token, and a newcomer learns who holds it."""
    from uucv.mission import load_mission
    from uucv.runtime import bus
    from uucv.runtime.node import Node
    from uucv.runtime.spec import RunSpec, Timeouts

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    spec = RunSpec(load_mission(ROOT / PAPER), "dup-peers", Timeouts(step=0.5))
    sessions = [bus.open_session(bus.Connection(listen=(endpoint,)).zenoh_config())]
    sessions += [bus.open_session(bus.Connection(connect=(endpoint,)).zenoh_config())
                 for _ in range(2)]
    try:
        world, first, second = (Node(s, spec, lambda _: None, name=n, watch=w) for s, n, w in
                                zip(sessions, ("world", "one", "two"), (None, (), ()),
                                    strict=True))
        first.join_as(["vehicle/1", "vehicle/2"], first.held_elsewhere(["vehicle/1"]))
        deadline = time.monotonic() + 10  # its tokens are on the bus (the router has them)
        while not world.peers.alive("vehicle/1") and time.monotonic() < deadline:
            time.sleep(0.02)
        held = second.held_elsewhere(["vehicle/1", "vehicle/3"])
        assert held == [("vehicle/1", first.zid)]
        try:
            second.join_as(["vehicle/1"], held)  # waits for the world to go (0.5 s here)
        except bus.DuplicateParticipant as exc:
            assert exc.zids == (first.zid, second.zid)
            assert str(exc).startswith(f"vehicle 1 joined twice: zenoh ids {first.zid} "
                                       f"(first) and {second.zid}; the run is stopped")
        else:
            raise AssertionError("a second holder of vehicle 1 joined")
        deadline = time.monotonic() + 10
        while world.peers.duplicate is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert world.peers.duplicate == ("vehicle/1", (first.zid, second.zid))
        assert world.peers.alive("vehicle/2") and not world.peers.alive("vehicle/3")
        second.close()
        first.drop_token("vehicle/2")
        while world.peers.alive("vehicle/2") and time.monotonic() < deadline:
            time.sleep(0.02)
        assert world.peers.lost("vehicle/2") and world.peers.alive("vehicle/1")
        for node in (first, world):
            node.close()
    finally:
        for session in reversed(sessions):
            session.close()
