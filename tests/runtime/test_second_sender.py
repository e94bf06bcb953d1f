"""A second sender for one participant on an insecure run, with real zenoh on 127.0.0.1: a
session without any token of its own puts a well-formed, different state for vehicle 0 on
its key; the receivers see two different messages for one (kind, sender, step) and the run
stops with one line naming the vehicle, the instant and its own process's zenoh id (the
forger's cannot be known).  The same bytes again (a replay of the real messages) are a
counted duplicate and change nothing (docs/security.md, docs/distributed.md)."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from tests.runtime.conftest import ROOT, uucv_env
from tests.runtime.test_flood import _Sample, nodes  # noqa: F401 (nodes: the fixture)
from uucv.runtime import bus
from uucv.runtime import wire as W
from uucv.runtime.launch import free_port

PAPER = "missions/paper.yaml"
TWO_SENDERS = (r"uucv: vehicle 0 has two senders at t = ([0-9.]+) s \(its own process, "
               r"zenoh id ([0-9a-f]{1,32}), and another\); the run is stopped \(.*--secure.*\)")


def _forged_states(run: str) -> list[tuple[str, bytes]]:
    """Well-formed states of vehicle 0 (3 ft off its start) for the guidance instants at 2
    and 3 s (the paper's period is 100 steps of 0.01 s: each is taken once the instant
    before it is reached, after the run has recorded its first period)."""
    key = W.run_key(run)
    state = np.zeros(11)
    state[[0, 1]] = (53.0, 180.0)
    out = []
    for step in range(200, 400, 100):
        msg = W.StateMsg(0, step, step - 100, state, 0.0, 1.5, 0,
                         np.zeros(0, np.int64), np.zeros((0, 11)), np.zeros(0), np.zeros(0),
                         np.zeros(0, np.int8), np.zeros(0), np.zeros(0, np.int64))
        out.append((f"uucv/{run}/state/0", W.encode_state(key, msg)))
    return out


def _run_with(out: Path, run: str, act) -> tuple[int, str]:
    """``uucv run`` of the paper's mission (4 s) on a fixed port while ``act(session, stop)``
    uses a plain zenoh client session of the test on its bus; (exit status, its stderr)."""
    port = free_port()
    launcher = subprocess.Popen(
        [sys.executable, "-m", "uucv", "run", PAPER, "--duration", "4", "--out", str(out),
         "--quiet", "--no-figures", "--port", str(port), "--run", run], cwd=ROOT,
        env=uucv_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        conf = bus.Connection(connect=(f"tcp/127.0.0.1:{port}",)).zenoh_config(
            connect_timeout_s=60)
        with bus.open_session(conf) as session:
            act(session, lambda: launcher.poll() is not None)
        err = launcher.communicate(timeout=120)[1]
    finally:
        if launcher.poll() is None:
            launcher.kill()
    return launcher.returncode, err


def test_a_forged_state_for_a_vehicle_stops_the_run_naming_it(tmp_path):
    out = tmp_path / "run"

    def forge(session, over):
        messages = _forged_states("forged0")
        for _ in range(20_000):  # bounded; the run takes a few seconds
            if over():
                return
            for key, payload in messages:
                session.put(key, payload)
            time.sleep(0.002)

    code, err = _run_with(out, "forged0", forge)
    assert code == 2, err
    lines = [line for line in err.splitlines() if re.fullmatch(TWO_SENDERS, line)]
    assert len(lines) == 1, err  # the world's, the launcher's own; the others brake
    assert "board: vehicle states" not in err and "no state of leader" not in err, err
    said = re.fullmatch(TWO_SENDERS, lines[0])
    assert (out / "runtime.json").is_file(), err
    summary = json.loads((out / "summary.json").read_text())
    runtime = json.loads((out / "runtime.json").read_text())
    assert summary["interrupted"] is True and runtime["status"] == "incomplete"
    assert runtime["duplicate_participants"] == [
        {"participant": "vehicle 0", "t": float(said[1]), "zenoh_ids": [said[2]],
         "message": "state"}]
    (event,) = [e for e in summary["events"] if e["kind"] == "duplicate_participant"]
    assert event["zenoh_ids"] == [said[2]]


def test_a_replay_of_the_real_states_is_a_counted_duplicate(tmp_path, sim_out):
    out = tmp_path / "run"

    def replay(session, over):
        seen: list[tuple[str, bytes]] = []
        subscriber = session.declare_subscriber(
            "uucv/replayed/state/*",
            lambda s: seen.append((str(s.key_expr), s.payload.to_bytes())))
        sent = 0
        for _ in range(20_000):  # bounded; the run takes a few seconds
            if over():
                break
            while sent < len(seen):  # every real state again, the same bytes
                session.put(*seen[sent])
                sent += 1
            time.sleep(0.002)
        subscriber.undeclare()
        assert sent > 0

    code, err = _run_with(out, "replayed", replay)
    assert code == 0, err
    assert "two senders" not in err
    runtime = json.loads((out / "runtime.json").read_text())
    assert runtime["status"] == "complete" and runtime["duplicate_participants"] == []
    assert runtime["duplicate_messages"] > 0
    reference = sim_out(ROOT / PAPER, "--duration", "4")
    for name in ("trajectories.csv", "summary.json"):
        assert (out / name).read_bytes() == (reference / name).read_bytes()


def _command(spec, step: int, mode: int) -> bytes:
    return W.encode_command(spec.key, W.CommandMsg(step, mode, *np.zeros((3, 5))))


def test_the_world_keeps_the_first_command_and_event_and_notes_a_second_sender(nodes):  # noqa: F811
    spec, world, _, _ = nodes
    period = world.plan.steps_per_guidance
    world.k = period
    real = _command(spec, period, 1)
    for _ in range(2):  # the second time a re-delivery
        world._on_command(_Sample(world.keys.command, real))
    assert world.mailbox.second_sender is None
    world._on_command(_Sample(world.keys.command, _command(spec, period, 0)))
    assert world.mailbox.second_sender == ("command", W.BOARD, period)
    assert list(world.board_modes[period]) == [1]  # the first command stays
    assert world.stopped_early() == "duplicate"
    (event,) = world.record.events
    assert (event["kind"], event["participant"], event["message"], event["t"]) == (
        "duplicate_participant", "the board", "command", period * world.plan.dt)
    assert isinstance(world.stopped_by_duplicate, bus.SecondSender)


def test_an_event_with_other_text_for_one_instant_is_a_second_sender(nodes):  # noqa: F811
    spec, world, _, _ = nodes
    for text in ("heading.fz", "heading.fz", "forged"):
        world._on_event(_Sample(world.keys.event(3), W.encode_event(
            spec.key, W.EventMsg(3, 100, "rules_reloaded", text))))
    assert world.mailbox.duplicates == 1
    assert world.mailbox.second_sender == ("event", 3, 100)
    assert [e["detail"] for e in world.record.events] == ["heading.fz"]


def test_an_agent_notes_a_second_board_command(nodes):  # noqa: F811
    spec, _, _, agent = nodes
    for mode in (1, 1, 0):
        agent._on_command(_Sample(agent.keys.command, _command(spec, 0, mode)))
    assert agent.mailbox.duplicates == 1
    assert agent.mailbox.second_sender == ("command", W.BOARD, 0)
    assert agent.mailbox.items[("command", W.BOARD, 0)].mode == 1
