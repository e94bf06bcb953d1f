"""Garbage on every key of a running mission: rejected and counted, the result byte-identical."""

from __future__ import annotations

import json
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from uucv.runtime import wire as W
from uucv_common.ports import free_port

ROOT = Path(__file__).resolve().parents[2]
PAPER = "missions/paper.yaml"
N_STEPS = 300  # --duration 3 at dt 0.01 s


def _bad_messages(run: int) -> dict[str, list[bytes]]:
    """Suffix of the key -> payloads that must all be rejected."""
    good_state = W.encode_state(run, W.StateMsg(
        0, 100, 0, np.array([50.0, 102.0, 1.0] + [0.0] * 6 + [95.0, 0.0]), 0.0, 1.5, 0,
        np.zeros(0, np.int64), np.zeros((0, 11)), np.zeros(0), np.zeros(0), np.zeros(0, np.int8),
        np.zeros(0), np.zeros(0, np.int64)))
    nan_state = bytearray(good_state)
    struct.pack_into("<d", nan_state, 24, float("nan"))  # X of the state row
    nan_states = []  # at every instant: one is always inside a receiver's window
    for step in range(0, N_STEPS + 1, 100):
        struct.pack_into("<I", nan_state, 16, step)
        nan_states.append(bytes(nan_state))
    future = bytearray(good_state)
    struct.pack_into("<I", future, 16, N_STEPS + 50)
    wrong_version = good_state[:2] + bytes([7]) + good_state[3:]
    wrong_run = W.encode_state(W.run_key("another-run"), W.decode_state(
        good_state, W.Expect(run, 5, (500.0, 300.0), N_STEPS)))
    a_clock = W.encode_clock(run, W.ClockMsg(100, False, np.ones(5, bool)))  # on a state key
    clock_wrong_size = W.encode_clock(run, W.ClockMsg(100, True, np.ones(3, bool)))
    clock_far = bytearray(W.encode_clock(run, W.ClockMsg(100, True, np.ones(5, bool))))
    struct.pack_into("<I", clock_far, 16, 10**6)
    command_nan = W.encode_command(run, W.CommandMsg(100, 1, np.full(5, np.nan), np.zeros(5),
                                                     np.zeros(5)))
    forged_board = bytearray(W.encode_command(run, W.CommandMsg(100, 1, *np.zeros((3, 5)))))
    struct.pack_into("<I", forged_board, 12, 2)  # a vehicle's id as the sender
    junk = [b"", b"\x00" * 7, b"hello world", np.random.default_rng(1).bytes(300)]
    return {
        "state/1": [good_state, bytes(nan_state), bytes(future), wrong_version, wrong_run,
                    good_state[:-3], *junk],  # good_state says vehicle 0: wrong sender here
        "state/0": [*nan_states, bytes(future), wrong_version, *junk],
        "state/2": [*nan_states, *junk], "state/3": [a_clock, *junk], "state/4": junk,
        "state/77": [good_state], "state/x": [good_state],
        "clock": [clock_wrong_size, bytes(clock_far), *junk],
        "command": [command_nan, bytes(forged_board), *junk],
        "event/0": [b"UV" + b"\x01" * 30, *junk], "event/x": junk,
    }


def _flood(port: int, run: str, stop: threading.Event, sent: list) -> None:
    try:
        _flood_until_stopped(port, run, stop, sent)
    except Exception as exc:  # reported by the test
        sent.append(exc)


def _flood_until_stopped(port: int, run: str, stop: threading.Event, sent: list) -> None:
    import zenoh

    conf = zenoh.Config()
    conf.insert_json5("mode", '"client"')
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("connect/endpoints", json.dumps([f"tcp/127.0.0.1:{port}"]))
    conf.insert_json5("connect/timeout_ms", "60000")
    conf.insert_json5("connect/retry", "{period_init_ms: 50, period_max_ms: 200}")
    bad = _bad_messages(W.run_key(run))
    with zenoh.open(conf) as session:
        pubs = {key: session.declare_publisher(f"uucv/{run}/{key}") for key in bad}
        deadline = time.monotonic() + 120
        while not stop.is_set() and time.monotonic() < deadline:
            for key, payloads in bad.items():
                for payload in payloads:
                    pubs[key].put(payload)
                    sent[0] += 1
            time.sleep(0.01)
        for pub in pubs.values():
            pub.undeclare()


def test_a_flood_of_bad_messages_changes_nothing(tmp_path, uucv, sim_out):
    port, run = free_port(), "flood-test"
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "uucv", "run", PAPER, "--out", str(out), "--duration", "3",
         "--no-figures", "--port", str(port), "--run", run],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env=dict(__import__("os").environ, RERUN_ANALYTICS="0"))
    stop, sent = threading.Event(), [0]
    flooder = threading.Thread(target=_flood, args=(port, run, stop, sent), daemon=True)
    flooder.start()
    try:
        _, err = proc.communicate(timeout=120)
    finally:
        stop.set()
        flooder.join(timeout=10)
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    assert len(sent) == 1 and sent[0] > 200, sent
    reference = sim_out(ROOT / PAPER, "--duration", "3")
    assert (out / "trajectories.csv").read_bytes() == \
        (reference / "trajectories.csv").read_bytes()
    assert (out / "summary.json").read_text() == (reference / "summary.json").read_text()
    counts = json.loads((out / "runtime.json").read_text())["rejected_messages"]
    for kind in ("truncated", "magic", "version", "run", "sender", "nan", "future", "kind"):
        assert counts.get(kind, 0) > 0, counts
    # Every process counted its own rejections, and logged each kind once, not per message.
    for name in ("board", "agent 0", "agent 4"):
        assert f"[{name}] " in err and "rejected messages: {" in err, err
    assert err.count("rejected a message on uucv/flood-test/state/1: wire: nan") <= 7


# --- forged keys and messages, straight into the nodes' callbacks ---------------------------


class _Sample:
    """What a zenoh subscriber callback gets: a key expression and a payload."""

    def __init__(self, key: str, payload: bytes) -> None:
        self.key_expr, self._payload = key, payload

    @property
    def payload(self):
        return self

    def to_bytes(self) -> bytes:
        return self._payload


@pytest.fixture
def nodes():
    """The world, the board and vehicle 4's agent of the paper's mission, on one loopback
    session (nothing is run: the tests call their callbacks)."""
    from agents.board_node import Board
    from agents.node import Agent
    from uucv.engine import build_fields
    from uucv.mission import load_mission
    from uucv.runtime import bus
    from uucv.runtime.spec import RunSpec
    from world.node import World

    mission = load_mission(ROOT / PAPER)
    spec = RunSpec(mission, "forged")
    session = bus.open_session(bus.Connection(listen=(f"tcp/127.0.0.1:{free_port()}",))
                               .zenoh_config())
    made = []
    try:
        made.append(World(session, spec, build_fields(mission), lambda text: None))
        made.append(Board(session, spec, lambda text: None))
        made.append(Agent(session, spec, [4], lambda text: None))
        yield spec, *made
    finally:
        for node in made:
            node.close()
        session.close()


def _state(spec, vehicle: int, step: int) -> bytes:
    return W.encode_state(spec.key, W.StateMsg(
        vehicle, step, 0, np.array([50.0, 102.0, 1.0] + [0.0] * 6 + [95.0, 0.0]), 0.0, 1.5, 0,
        np.zeros(0, np.int64), np.zeros((0, 11)), np.zeros(0), np.zeros(0), np.zeros(0, np.int8),
        np.zeros(0), np.zeros(0, np.int64)))


#: Keys that str.isdigit() takes for numbers: only the first of each spelling is a vehicle.
FORGED_IDS = ["00003", "03", "\u0663", "\u00b2", "\u2463", "3\u0663", "", "-3", "+3", " 3"]


def test_a_key_names_a_vehicle_only_in_canonical_ascii_decimal():
    from uucv.runtime import bus

    keys = bus.Keys("r")
    assert [keys.vehicle_id(keys.state(v)) for v in ("0", "3", "117", "4294967295")] == [
        0, 3, 117, 4294967295]
    assert [keys.vehicle_id(keys.state(text)) for text in FORGED_IDS] == [None] * 10
    assert keys.vehicle_id(keys.state("9" * 5000)) is None  # no int() of 5,000 digits
    with pytest.raises(W.WireError, match="event key names '0003', not a vehicle id"):
        keys.vehicle_of(keys.event("0003"), "event")


def test_forged_state_keys_are_counted_by_every_receiver_and_never_filed(nodes):
    spec, world, board, agent = nodes
    three = _state(spec, 3, 100)  # vehicle 3's state, in every receiver's window
    leader = next(iter(agent.watched))
    for node in (world, board, agent):
        receive = node.file_state if node is world else node._on_state
        for text in FORGED_IDS:
            receive(_Sample(node.keys.state(text), three))
        assert node.mailbox.counter.counts == {"sender": len(FORGED_IDS)}, node.name
        assert node.mailbox.items == {}, node.name
    world.file_state(_Sample(world.keys.state(3), three))
    board._on_state(_Sample(board.keys.state(3), three))
    agent._on_state(_Sample(agent.keys.state(leader), _state(spec, leader, 100)))
    assert list(world.mailbox.items) == list(board.mailbox.items) == [("state", 3, 100)]
    assert list(agent.mailbox.items) == [("state", leader, 100)]


def test_forged_event_keys_are_counted_and_each_event_is_recorded_once(nodes):
    spec, world, _, _ = nodes
    event = W.encode_event(spec.key, W.EventMsg(3, 100, "rules_reloaded", "heading.fz"))
    for text in FORGED_IDS:
        world._on_event(_Sample(world.keys.event(text), event))
    assert world.mailbox.counter.counts == {"sender": len(FORGED_IDS)}
    for _ in range(5):  # the same event again and again: recorded once, the rest counted
        world._on_event(_Sample(world.keys.event(3), event))
    later = W.encode_event(spec.key, W.EventMsg(3, 200, "rules_reloaded", "heading.fz"))
    world._on_event(_Sample(world.keys.event(3), later))
    assert [(e["t"], e["kind"], e["vehicle"]) for e in world.record.events] == [
        (1.0, "rules_reloaded", 3), (2.0, "rules_reloaded", 3)]
    assert world.mailbox.duplicates == 4


def test_the_world_takes_the_boards_command_only_inside_its_window(nodes):
    spec, world, _, _ = nodes
    period = world.plan.steps_per_guidance

    def command(step: int) -> bytes:
        return W.encode_command(spec.key, W.CommandMsg(step, 1, *np.zeros((3, 5))))

    world.k = 2 * period
    for step in (world.k + period + 1, world.k + 2 * period, spec.mission.n_steps):
        world._on_command(_Sample(world.keys.command, command(step)))
    assert world.board_modes == {}
    assert world.mailbox.counter.counts == {"future": 3}
    for step in (world.k - period, world.k, world.k + period):
        world._on_command(_Sample(world.keys.command, command(step)))
    assert sorted(world.board_modes) == [period, 2 * period, 3 * period]
