"""The bus helpers without a network: configurations, keys, the mailbox."""

from __future__ import annotations

import json
import re
import threading

import pytest

from uucv.runtime import bus
from uucv.runtime import wire as W


def _get(conf, key):
    return json.loads(conf.get_json(key))


def test_defaults_listen_and_connect_on_loopback_only_with_scouting_off():
    world = bus.Connection().zenoh_config(default_listen=True)
    assert _get(world, "mode") == "router"
    assert _get(world, "listen/endpoints") == ["tcp/127.0.0.1:7447"]
    assert _get(world, "scouting/multicast/enabled") is False
    agent = bus.Connection().zenoh_config()
    assert _get(agent, "mode") == "client"
    assert _get(agent, "connect/endpoints") == ["tcp/127.0.0.1:7447"]
    assert _get(agent, "listen/endpoints") == []
    assert _get(agent, "scouting/multicast/enabled") is False


def test_every_process_announces_a_lease_longer_than_the_silence_it_waits_out(tmp_path):
    """zenoh's own lease (10 s) would withdraw a stopped process's tokens before the step
    timeout (30 s) found it silent; the lease follows the timeouts, also over a file's."""
    from uucv.runtime.spec import Timeouts

    timeouts = Timeouts(step=30.0)
    assert timeouts.lease > timeouts.upstream > timeouts.step
    conf = bus.Connection().zenoh_config(lease_s=timeouts.lease)
    assert _get(conf, "transport/link/tx/lease") == round(timeouts.lease * 1000) == 122_000
    assert _get(bus.Connection().zenoh_config(), "transport/link/tx/lease") == 10_000
    own = tmp_path / "own.json5"
    own.write_text("{ transport: { link: { tx: { lease: 3000 } } } }")
    assert _get(bus.Connection(config_file=str(own)).zenoh_config(lease_s=61.0),
                "transport/link/tx/lease") == 61_000


def test_explicit_endpoints_and_bad_files(tmp_path):
    conf = bus.Connection(connect=("tcp/10.0.0.5:7447",)).zenoh_config()
    assert _get(conf, "connect/endpoints") == ["tcp/10.0.0.5:7447"]
    with pytest.raises(bus.BusError, match="--zenoh-config: file not found"):
        bus.Connection(config_file=str(tmp_path / "nope.json5")).zenoh_config()
    bad = tmp_path / "bad.json5"
    bad.write_text("{ mode: ")
    with pytest.raises(bus.BusError, match="--zenoh-config: .*bad.json5"):
        bus.Connection(config_file=str(bad)).zenoh_config()


def test_keys_live_under_the_run_prefix():
    keys = bus.Keys("r1")
    assert keys.state(3) == "uucv/r1/state/3" and keys.clock == "uucv/r1/clock"
    assert keys.alive("vehicle/2") == "uucv/r1/alive/vehicle/2"
    assert keys.id_of(keys.event(4)) == "4"


def test_mailbox_waits_counts_and_keeps_the_first_of_duplicates():
    box = bus.Mailbox(W.RejectCounter())
    assert box.wait([("state", 1, 100)], 0.01) is None
    threading.Timer(0.05, box.put, args=("state", 1, 100, "a")).start()
    assert box.wait([("state", 1, 100)], 5.0) == {("state", 1, 100): "a"}
    box.put("state", 1, 100, "b")
    assert box.items[("state", 1, 100)] == "a" and box.duplicates == 1

    def bad():
        raise W.WireError("nan", "x")

    box.receive("uucv/r/state/1", bad)
    assert box.counter.counts == {"nan": 1}
    box.drop_before(200)
    assert not box.items



def test_mailbox_counts_the_same_bytes_again_and_notes_other_bytes_as_a_second_sender():
    box = bus.Mailbox(W.RejectCounter())
    box.put("state", 0, 30, "real", payload=b"real bytes")
    box.put("state", 0, 30, "again", payload=b"real bytes")  # a re-delivery (a replay)
    assert (box.duplicates, box.second_sender) == (1, None)
    woke = threading.Event()

    def wait_for_the_next_instant():
        box.wait([("state", 0, 40)], 5.0, lambda: box.second_sender is not None)
        woke.set()

    waiter = threading.Thread(target=wait_for_the_next_instant)
    waiter.start()
    box.put("state", 0, 30, "forged", payload=b"forged bytes")
    waiter.join(timeout=5.0)
    assert woke.is_set()  # the wait was ended by the second sender, not its timeout
    # The first message stays; the other bytes are a second sender, not a duplicate.
    assert box.items[("state", 0, 30)] == "real" and box.duplicates == 1
    assert box.second_sender == ("state", 0, 30)
    box.put("command", W.BOARD, 40, "x", payload=b"one")
    box.put("command", W.BOARD, 40, "y", payload=b"two")
    assert box.second_sender == ("state", 0, 30)  # the first one is kept
    box.drop_before(100)
    assert not box.items and not box.payloads


def test_a_second_sender_is_named_as_its_participant_with_its_own_zenoh_id():
    assert bus.sender_participant("state", 3) == "vehicle/3"
    assert bus.sender_participant("command", W.BOARD) == "board"
    assert bus.sender_participant("clock", W.WORLD) == "world"
    error = bus.SecondSender("vehicle/0", 3.0, "a1b2")
    assert str(error).startswith("vehicle 0 has two senders at t = 3 s (its own process, "
                                 "zenoh id a1b2, and another); the run is stopped (")
    assert isinstance(error, bus.DuplicateParticipant) and error.zids == ("a1b2",)
    assert "(its own process, and another)" in str(bus.SecondSender("board", 2.0, None))

@pytest.mark.parametrize("endpoint", [
    "tcp/127.0.0.1:7447", "tcp/localhost:1", "udp/[::1]:65535", "tcp/host-1.example.org.:80",
    "tcp/0.0.0.0:7447#iface=lo", "tls/example.org:7447?prio=1", "unixsock-stream//tmp/z.sock"])
def test_endpoints_of_the_zenoh_syntax_are_accepted(endpoint):
    assert bus.Connection(connect=(endpoint,)).connect == (endpoint,)


@pytest.mark.parametrize(("flag", "endpoint", "why"), [
    ("--listen", "tcp/999.1.1.1:1", "'999.1.1.1' is neither an IP address nor a host name"),
    ("--listen", "tcp/127.0.0.1:70000", "expected a port 0..65535"),
    ("--connect", "tcp/127.0.0.1:0", "expected a port 1..65535, got 0"),
    ("--connect", "tcp/127.0.0.1:-1", "port '-1' is not a number"),
    ("--connect", "tcp/127.0.0.1:" + "9" * 5000, "expected a port 1..65535, got 999"),
    ("--connect", "tcp/127.0.0.1", "expected tcp/HOST:PORT"),
    ("--connect", "127.0.0.1:7447", "expected PROTOCOL/ADDRESS"),
    ("--connect", "tcp/under_score:7447", "neither an IP address nor a host name"),
    ("--connect", "tcp/[::zz]:7447", "'[::zz]' is not an IPv6 address"),
])
def test_bad_endpoints_name_their_flag_before_any_session(flag, endpoint, why):
    kwargs = {"connect": (endpoint,)} if flag == "--connect" else {"listen": (endpoint,)}
    with pytest.raises(bus.BusError) as error:
        bus.Connection(**kwargs)
    message = str(error.value)
    assert message.startswith(f"{flag} {endpoint[:60]!r}: ") and why in message
    assert "\n" not in message and len(message) < 200


@pytest.mark.parametrize(("payload", "why"), [
    (b"{not json", "is not JSON"), (b"\xff\xfe", "is not JSON"),
    (b"[" * 100_000 + b"]" * 100_000, "is not JSON"),  # deeper than the parser goes
    (b"[1, 2]", "is not a JSON object"), (b"null", "is not a JSON object")])
def test_a_field_description_that_is_not_a_json_object_is_one_line(payload, why):
    with pytest.raises(bus.BusError) as error:
        bus.field_description(bus.Keys("r"), payload)
    assert str(error.value) == f"uucv/r/fields: the world's field description {why}"


def test_a_router_keeps_the_files_listen_endpoints_unless_a_flag_overrides_them(tmp_path):
    conf_file = tmp_path / "router.json5"
    conf_file.write_text('{\n  listen: {endpoints: ["tcp/127.0.0.1:17461"]},\n}\n')
    from_file = bus.Connection(config_file=str(conf_file)).zenoh_config(
        default_listen=True, router=True)
    assert _get(from_file, "mode") == "router"
    assert _get(from_file, "listen/endpoints") == ["tcp/127.0.0.1:17461"]
    flag = bus.Connection(listen=("tcp/127.0.0.1:17462",), config_file=str(conf_file)
                          ).zenoh_config(default_listen=True, router=True)
    assert _get(flag, "listen/endpoints") == ["tcp/127.0.0.1:17462"]
    # A file that says nothing of listening: loopback, never zenoh's every-interface default.
    silent = tmp_path / "silent.json5"
    silent.write_text("{ scouting: { delay: 10 } }\n")
    conf = bus.Connection(config_file=str(silent)).zenoh_config(default_listen=True,
                                                                router=True)
    assert _get(conf, "mode") == "router"
    assert _get(conf, "listen/endpoints") == [bus.DEFAULT_ENDPOINT]


@pytest.mark.parametrize(("text", "where", "problem"), [
    ('{\n  mode: "router"\n  listen: {},\n}\n', "2:9", "expected boolean or null"),
    ('{\n  listen: {endpoints: "x"},\n}\n', "2:23",
     'invalid type: string "x", expected list of endpoints'),
    ("{\n  nosuchkey: 3,\n}\n", "2:3", "unknown field `nosuchkey`, expected one of `id`"),
])
def test_a_bad_zenoh_file_is_one_line_naming_the_file_the_position_and_the_problem(
        tmp_path, text, where, problem):
    bad = tmp_path / "bad.json5"
    bad.write_text(text)
    with pytest.raises(bus.BusError) as caught:
        bus.Connection(config_file=str(bad)).zenoh_config()
    message = str(caught.value)
    assert message.startswith(f"--zenoh-config: {bad}:{where}: {problem}"), message
    assert "\n" not in message and "Message {" not in message and ".rs:" not in message


def test_a_zenoh_error_on_a_value_is_its_problem_alone():
    import zenoh

    with pytest.raises(Exception) as caught:  # zenoh.ZError, a Rust debug dump
        zenoh.Config().insert_json5("connect/endpoints", '["garbage"]')
    assert "Json5Err(Message" in str(caught.value)
    assert bus.zenoh_message(caught.value) == (
        "Endpoints must be of the form <protocol>/<address>[?<metadata>][#<config>]: garbage")


def test_a_process_started_by_hand_announces_the_lease_of_its_step_timeout():
    import argparse
    from pathlib import Path

    from uucv import runtime_cli

    parser = argparse.ArgumentParser()
    runtime_cli.add_parser(parser.add_subparsers())
    mission = Path(__file__).resolve().parents[2] / "missions" / "paper.yaml"
    args = parser.parse_args(["board", str(mission), "--step-timeout", "7"])
    conf = runtime_cli._conf(args, runtime_cli._spec(args), "board")
    assert _get(conf, "transport/link/tx/lease") == 2 * (2 * 7 + 1) * 1000


def _world_session(port: int):
    return bus.open_session(bus.Connection(listen=(f"tcp/127.0.0.1:{port}",)).zenoh_config(
        default_listen=True))


def test_no_world_to_ask_is_told_from_a_world_that_does_not_answer():
    """The fields query's error says whether its queries ended at once (the session knew no
    queryable: no world, or one this session never learnt of) or waited for a world that did
    not reply: two different faults."""
    from uucv_common.ports import free_port

    keys = bus.Keys("r1")
    with _world_session(free_port()) as session:
        with pytest.raises(bus.BusError) as nobody:
            bus.query_fields(session, keys, 0.5)
        held = []  # a query is answered (empty) once dropped: a mute world keeps it open
        silent = session.declare_queryable(keys.fields, held.append)
        try:
            with pytest.raises(bus.BusError) as mute:
                bus.query_fields(session, keys, 0.5)
        finally:
            silent.undeclare()
            held.clear()
    sent, at_once = map(int, re.search(r"\((\d+) queries, (\d+) ended at once", str(nobody.value))
                        .groups())
    assert sent > 1 and at_once == sent
    assert re.search(r"\(1 query, 0 ended at once", str(mute.value))
