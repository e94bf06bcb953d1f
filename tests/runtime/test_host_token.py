"""An agent host's one liveliness token, ``alive/host/<ids>/<zid>``: on real zenoh (127.0.0.1)
it makes each of its vehicles present at the world, its process's death loses each of them,
a vehicle it claims that another process claims too is a duplicate, and once the world
dropped some of its vehicles the host's token claims only the others (docs/protocol.md)."""

from __future__ import annotations

import json
import os
import re
import signal
import time
from pathlib import Path

import numpy as np
import pytest

from tests.runtime.conftest import ROOT
from tests.runtime.test_duplicates import JOINED_TWICE, run_with_a_second_agent_for_vehicle_1
from tests.runtime.test_faults import Launch
from uucv.runtime import bus
from uucv.runtime.launch import free_port

PAPER = ROOT / "missions" / "paper.yaml"
LEFT = "its process left the bus (it exited, or its connection closed)"


def _until(condition, timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "not within the time given"
        time.sleep(0.02)


def _sessions(count: int) -> list:
    """A listening session (the router) and ``count - 1`` connected to it, on 127.0.0.1."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    sessions = [bus.open_session(bus.Connection(listen=(endpoint,)).zenoh_config())]
    return sessions + [bus.open_session(bus.Connection(connect=(endpoint,)).zenoh_config())
                       for _ in range(count - 1)]


def _spec(run: str):
    from uucv.mission import load_mission
    from uucv.runtime.spec import RunSpec, Timeouts

    return RunSpec(load_mission(PAPER), run, Timeouts(step=0.5))


def _tokens(session, keys: bus.Keys) -> list[str]:
    """The keys of every live token of the run, after ``alive/``."""
    replies = session.liveliness().get(keys.alive("**"), timeout=2.0)
    return sorted(str(r.ok.key_expr).removeprefix(keys.alive("")) for r in replies
                  if r.ok is not None)


@pytest.mark.parametrize(("chunk", "ids"), [
    ("0", [0]), ("0-4", [0, 1, 2, 3, 4]), ("0,2,4", [0, 2, 4]), ("1-2,4", [1, 2, 4]),
    ("00", None), ("01-3", None), ("0-0", None), ("2,1", None), ("0-2,3", None),
    ("1,2", None), ("0-5", None), ("5", None), ("", None), ("0,,1", None), ("-1", None),
    (" 1", None), ("+1", None), ("\u0663", None), ("0-4294967295", None), ("1-x", None),
])
def test_a_host_token_names_its_vehicles_in_the_ids_spelling_only(chunk, ids):
    assert bus.token_ids(chunk, 5) == ids


def test_the_claim_of_a_host_token_and_of_its_replacement():
    keys = bus.Keys("r")
    assert keys.host(np.array([0, 1, 2, 4])) == "host/0-2,4"
    assert keys.host_claim(keys.token("host/0-2,4", "ab1"), 5) == (
        "ab1", ["vehicle/0", "vehicle/1", "vehicle/2", "vehicle/4"])
    carried = keys.token("host/0-2,4", "ab1") + "/1,4"
    assert keys.host_claim(carried, 5) == ("ab1", ["vehicle/1", "vehicle/4"])
    assert keys.host_claim(keys.token("host/0-5", "ab1"), 5) is None
    assert keys.host_claim(keys.token("vehicle/1", "ab1"), 5) is None


def test_the_longest_host_key_carries_every_other_vehicle_of_ten_thousand():
    """A host of every other vehicle of 10,000 (no two ids in a range): its key is about
    24,000 characters, and the world sees each of its 5,000 vehicles come and go with it."""
    keys = bus.Keys("long-key")
    sessions = _sessions(2)
    try:
        peers = bus.Peers(sessions[0], keys, lambda: None, n_vehicles=10_000)
        who = keys.host(np.arange(0, 10_000, 2))
        assert len(keys.token(who, str(sessions[1].info.zid()))) > 24_000
        token = sessions[1].liveliness().declare_token(
            keys.token(who, str(sessions[1].info.zid())))
        _until(lambda: len(peers.present) == 5_000)
        assert peers.alive("vehicle/9998") and not peers.alive("vehicle/1")
        token.undeclare()
        _until(lambda: not peers.present)
        assert len(peers.gone) == 5_000 and peers.lost("vehicle/0")
        peers.undeclare()
    finally:
        for session in reversed(sessions):
            session.close()


def test_a_vehicle_in_a_host_token_and_in_another_process_is_a_duplicate():
    """A host of 0-2, then a process of vehicle 1 alone: its check before joining names the
    host, and the world stops on vehicle 1 with both zenoh ids; a second host claiming 2
    finds the first host too."""
    from uucv.runtime.node import Node

    spec = _spec("dup-host")
    sessions = _sessions(4)
    try:
        world, host, single, other = (
            Node(s, spec, lambda _: None, name=n, watch=w) for s, n, w in
            zip(sessions, ("world", "host", "single", "other"), (None, (), (), ()),
                strict=True))
        host.join_as([host.keys.host([0, 1, 2])], [])
        _until(lambda: all(world.peers.alive(f"vehicle/{v}") for v in range(3)))
        assert not world.peers.alive("vehicle/3") and world.peers.duplicate is None
        assert other.held_elsewhere(["vehicle/2", "vehicle/3"]) == [("vehicle/2", host.zid)]
        held = single.held_elsewhere(["vehicle/1"])
        assert held == [("vehicle/1", host.zid)]
        with pytest.raises(bus.DuplicateParticipant) as caught:
            single.join_as(["vehicle/1"], held)  # waits for the world to go (0.5 s)
        assert caught.value.zids == (host.zid, single.zid)
        _until(lambda: world.peers.duplicate is not None)
        assert world.peers.duplicate == ("vehicle/1", (host.zid, single.zid))
        for node in (other, single, host, world):
            node.close()
    finally:
        for session in reversed(sessions):
            session.close()


def test_a_host_whose_vehicles_were_partly_dropped_claims_only_the_others():
    """The world's clock counts vehicles 2 and 4 of a host of 0-4 lost: the host replaces its
    token by one that carries 0, 1 and 3, and the world sees 2 and 4 go and the others stay,
    never gone nor held twice in between; then 1 too; then the host leaves."""
    from agents.node import Agent
    from agents.vehicle_step import VehicleRows
    from uucv.runtime.node import Node

    spec = _spec("partial-drop")
    sessions = _sessions(2)
    try:
        world = Node(sessions[0], spec, lambda _: None, name="world", watch=None)
        host = Agent(sessions[1], spec, range(5), lambda _: None)
        host.inbox = None
        host.join_as(host._token_names(), host.held)
        zid = host.zid
        _until(lambda: all(world.peers.alive(f"vehicle/{v}") for v in range(5)))
        assert _tokens(sessions[0], world.keys) == [f"host/0-4/{zid}"]
        rows = VehicleRows(np.arange(5), np.zeros((5, 11)), np.zeros((5, 1)),
                           np.zeros((5, 1)))
        alive = np.ones(5, dtype=bool)
        alive[[2, 4]] = False
        rows = host._drop_lost(rows, alive)
        assert rows.ids.tolist() == [0, 1, 3]
        _until(lambda: world.peers.lost("vehicle/2") and world.peers.lost("vehicle/4"))
        assert world.peers.gone == {"vehicle/2", "vehicle/4"}
        assert _tokens(sessions[0], world.keys) == [f"host/0-4/{zid}/0-1,3"]
        assert world.peers.duplicate is None
        assert {v: world.peers.present[f"vehicle/{v}"] for v in (0, 1, 3)} == {
            0: [zid], 1: [zid], 3: [zid]}
        alive[1] = False
        rows = host._drop_lost(rows, alive)
        _until(lambda: world.peers.lost("vehicle/1"))
        assert _tokens(sessions[0], world.keys) == [f"host/0-4/{zid}/0,3"]
        assert world.peers.gone == {"vehicle/1", "vehicle/2", "vehicle/4"}
        assert host._leave_dropped() == 4
        _until(lambda: not world.peers.present)
        assert world.peers.gone == {f"vehicle/{v}" for v in range(5)}
        assert world.peers.duplicate is None
        for node in (host, world):
            node.close()
    finally:
        for session in reversed(sessions):
            session.close()


def test_a_host_holds_one_token_and_its_death_loses_each_of_its_vehicles(tmp_path):
    """paper.yaml over 3 processes ({0, 1}, {2, 3}, {4}): the hosts hold one token each, the
    one-vehicle agent its vehicle's own; killing the host of 2-3 by its pid loses 2 and 3,
    each with the reason of a process that left the bus."""
    out, port, run_name = tmp_path / "run", free_port(), "host-token-kill"
    run = Launch(out, "--duration", "12", "--processes", "3", "--run", run_name,
                 "--port", str(port))
    pid = run.pid("agents 2-3")
    run.at_step(300)
    spy = bus.open_session(bus.Connection(connect=(f"tcp/127.0.0.1:{port}",)).zenoh_config())
    try:
        tokens = _tokens(spy, bus.Keys(run_name))
    finally:
        spy.close()
    shapes = sorted(t.rsplit("/", 1)[0] for t in tokens)
    assert shapes == ["board", "host/0-1", "host/2-3", "vehicle/4", "world"], tokens
    os.kill(pid, signal.SIGKILL)
    code = run.finish()
    assert code == 4, run.log
    summary = json.loads((out / "summary.json").read_text())
    lost = [e for e in summary["events"] if e["kind"] == "vehicle_lost"]
    assert [(e["vehicle"], e["reason"]) for e in lost] == [(2, LEFT), (3, LEFT)], lost
    assert len({e["t"] for e in lost}) == 1
    for v in (2, 3):
        assert f"world: vehicle {v} lost at t = {lost[0]['t']:g} s ({LEFT})" in run.log


def test_a_single_agent_for_a_vehicle_of_a_host_stops_uucv_run(tmp_path):
    """``uucv run --processes 2`` (hosts 0-2 and 3-4), then ``uucv agent --id 1``: the world
    and the second agent say the one line naming the host's and the agent's zenoh ids."""
    out = tmp_path / "run"
    run, second, code = run_with_a_second_agent_for_vehicle_1(out, "dup-host-run",
                                                              "--processes", "2")
    assert code == 2, run.lines
    assert second.lines and re.fullmatch(
        JOINED_TWICE.format(who="vehicle 1"), second.lines[-1]), second.lines
    runtime = json.loads((Path(out) / "runtime.json").read_text())
    (dup,) = runtime["duplicate_participants"]
    assert dup["participant"] == "vehicle 1" and len(set(dup["zenoh_ids"])) == 2


def test_a_hosts_certificate_may_hold_its_own_ids_token_only():
    from uucv.runtime import keystore as K

    rules = K.role_rules(K.agent_role([0, 1, 2, 4]))
    assert [k for k in rules["liveliness_token"] if "/host/" in k] == [
        "uucv/*/alive/host/0-2,4/*", "uucv/*/alive/host/0-2,4/*/*"]
    assert "uucv/*/alive/host/**" in rules["liveliness_query"]
    single = K.role_rules(K.agent_role([3]))
    assert single["liveliness_token"] == ["uucv/*/alive/vehicle/3/*"]


def test_a_secure_run_through_hosts_writes_the_sim_bytes(tmp_path, uucv, sim_out):
    """The router of ``--secure`` lets each host's certificate hold its one token: the run
    starts and writes what ``uucv sim`` writes."""
    done = uucv("run", "missions/paper.yaml", "--duration", "3", "--out", str(tmp_path),
                "--quiet", "--no-figures", "--secure", "--processes", "2")
    assert done.returncode == 0, done.stderr
    reference = sim_out(PAPER, "--duration", "3")
    for name in ("trajectories.csv", "summary.json"):
        assert (tmp_path / name).read_bytes() == (reference / name).read_bytes()
