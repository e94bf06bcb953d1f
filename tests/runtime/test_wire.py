"""Wire codecs: round trips, and every kind of bad message rejected with its kind (no network)."""

from __future__ import annotations

import struct

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from uucv.runtime import wire as W
from world import state as S

RUN = W.run_key("test-run")
EXPECT = W.Expect(run=RUN, n_vehicles=5, field_size_ft=(500.0, 300.0), n_steps=1000)


def _state(x=100.0, y=150.0):
    row = np.zeros(S.WIDTH)
    row[[S.X, S.Y, S.Z, S.YAW, S.U, S.NORMAL_FORCE]] = [x, y, 3.0, 0.2, 1.5, 95.0]
    return row


def _state_msg(step=200, start=100, rows=(100,), yaw=True, edges=(150,)):
    r = len(rows)
    return W.StateMsg(
        sender=3, step=step, period_start=start, state=_state(), heading=0.1, speed=1.5, mode=1,
        row_steps=np.array(rows, dtype=np.int64), row_states=np.array([_state(90.0)] * r),
        row_heading=np.full(r, 0.05), row_speed=np.full(r, 1.4), row_mode=np.ones(r, np.int8),
        root_yaw=np.linspace(0, 0.1, step - start) if yaw else np.zeros(0),
        edges=np.array(edges, dtype=np.int64))


def test_state_round_trip():
    msg = _state_msg()
    out = W.decode_state(W.encode_state(RUN, msg), EXPECT, sender=3, steps=(200, 200))
    assert (out.sender, out.step, out.period_start, out.mode) == (3, 200, 100, 1)
    np.testing.assert_array_equal(out.state, msg.state)
    np.testing.assert_array_equal(out.row_states, msg.row_states)
    np.testing.assert_array_equal(out.root_yaw, msg.root_yaw)
    assert out.edges.tolist() == [150] and out.row_steps.tolist() == [100]


def test_clock_command_event_round_trip():
    alive = np.array([1, 1, 0, 1, 1], bool)
    clock = W.decode_clock(W.encode_clock(RUN, W.ClockMsg(300, True, alive)), EXPECT)
    assert clock.step == 300 and clock.end and clock.alive.tolist() == alive.tolist()
    cmd = W.CommandMsg(300, 0, np.arange(5) * 0.1, np.full(5, 2.0), np.arange(5) - 2.0)
    out = W.decode_command(W.encode_command(RUN, cmd), EXPECT, steps=(300, 300))
    np.testing.assert_array_equal(out.dy, cmd.dy)
    ev = W.decode_event(W.encode_event(RUN, W.EventMsg(2, 400, "rules_rejected", "x.fz:3:4: oops")),
                        EXPECT, sender=2)
    assert (ev.event, ev.text) == ("rules_rejected", "x.fz:3:4: oops")


def test_the_state_message_is_compact():
    # Header 20 + head 109 + a row 109 + counts 6 + 100 yaw samples + an edge: not JSON.
    assert len(W.encode_state(RUN, _state_msg())) == 20 + 109 + 2 + 109 + 2 + 800 + 2 + 4


def _reject(payload, kind, **kw):
    with pytest.raises(W.WireError) as info:
        W.decode_state(payload, EXPECT, **kw)
    assert info.value.kind == kind, info.value
    assert isinstance(info.value, W.UucvError) and "\n" not in str(info.value)


def test_each_kind_of_bad_state_is_rejected():
    good = W.encode_state(RUN, _state_msg())
    _reject(good[:10], "truncated")
    _reject(good[:-1], "truncated")
    _reject(good + b"\0", "malformed")
    _reject(b"XX" + good[2:], "magic")
    _reject(good[:2] + bytes([9]) + good[3:], "version")
    _reject(good[:3] + bytes([77]) + good[4:], "kind")
    _reject(W.encode_state(W.run_key("other"), _state_msg()), "run")
    _reject(good, "sender", sender=1)
    _reject(good, "past", steps=(300, 300))
    _reject(good, "future", steps=(100, 100))
    _reject(W.encode_state(RUN, _state_msg(step=5000, start=4900, yaw=False, rows=(),
                                           edges=())), "future")
    bad = _state_msg()
    bad.state[S.U] = np.nan
    _reject(W.encode_state(RUN, bad), "nan")
    far = _state_msg()
    far.state[S.X] = 1e9
    _reject(W.encode_state(RUN, far), "range")
    _reject(W.encode_state(RUN, _state_msg(rows=(250,))), "malformed")  # row after the step
    _reject(W.encode_state(RUN, _state_msg(edges=(90,))), "malformed")
    wrong_id = bytearray(good)
    struct.pack_into("<I", wrong_id, 12, 7)  # vehicle 7 of a 5-vehicle mission
    _reject(bytes(wrong_id), "sender")
    _reject("not bytes", "malformed")


def test_commands_only_from_the_board_and_for_every_vehicle():
    cmd = W.CommandMsg(300, 0, np.zeros(4), np.zeros(4), np.zeros(4))  # 4 of 5 vehicles
    with pytest.raises(W.WireError, match="malformed"):
        W.decode_command(W.encode_command(RUN, cmd), EXPECT)
    forged = bytearray(W.encode_command(RUN, W.CommandMsg(1, 0, *np.zeros((3, 5)))))
    struct.pack_into("<I", forged, 12, 3)  # a vehicle pretending to be the board
    with pytest.raises(W.WireError) as info:
        W.decode_command(bytes(forged), EXPECT)
    assert info.value.kind == "sender"
    nan = W.CommandMsg(300, 1, np.full(5, np.nan), np.zeros(5), np.zeros(5))
    with pytest.raises(W.WireError, match="nan"):
        W.decode_command(W.encode_command(RUN, nan), EXPECT)


@given(st.binary(max_size=400))
def test_random_bytes_never_escape_as_anything_but_wire_errors(data):
    for decode in (W.decode_state, W.decode_clock, W.decode_command, W.decode_event):
        try:
            decode(data, EXPECT)
        except W.WireError as exc:
            assert exc.kind in W.REJECT_KINDS


@given(st.integers(0, 1000), st.binary(min_size=1, max_size=3))
def test_any_corruption_of_a_good_message_is_caught_or_harmless(pos, junk):
    good = bytearray(W.encode_state(RUN, _state_msg()))
    pos = pos % len(good)
    good[pos:pos + len(junk)] = junk
    try:
        W.decode_state(bytes(good), EXPECT)
    except W.WireError as exc:
        assert exc.kind in W.REJECT_KINDS


def test_counter_logs_each_kind_once():
    lines = []
    counter = W.RejectCounter(lines.append)
    for _ in range(3):
        counter.reject("uucv/r/state/1", W.WireError("nan", "x"))
    counter.reject("uucv/r/state/1", W.WireError("run", "y"))
    assert counter.counts == {"nan": 3, "run": 1} and counter.total == 4 and len(lines) == 2


def test_run_names_are_checked():
    assert W.run_key("a") != W.run_key("b")
    with pytest.raises(W.UucvError, match="--run"):
        W.run_key("bad/name")
    assert W.STATE_WIDTH == S.WIDTH


def test_the_pure_core_and_the_codecs_import_no_zenoh_or_rerun():
    import json
    import subprocess
    import sys
    from pathlib import Path

    code = ("import sys, json; import agents.vehicle_step, agents.board_step, agents.guidance, "
            "uucv.runtime.wire, uucv.runtime.spec, uucv.engine, uucv.cli; "
            "print(json.dumps([m for m in ('zenoh', 'rerun') if m in sys.modules]))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=Path(__file__).resolve().parents[2], timeout=60)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == []


GROUPS = W.Expect(run=RUN, n_vehicles=6, field_size_ft=(500.0, 300.0), n_steps=1000,
                  n_groups=3)


def test_a_command_carries_every_groups_mode():
    modes = np.array([1, 0, 1], np.int8)
    cmd = W.CommandMsg(200, 0, np.arange(6) * 0.1, np.full(6, 1.5), np.zeros(6), modes)
    out = W.decode_command(W.encode_command(RUN, cmd), GROUPS, steps=(200, 200))
    assert out.modes.tolist() == [1, 0, 1] and out.mode == 0
    np.testing.assert_array_equal(out.heading, cmd.heading)
    # Once every group is decentralized the rows may be left out: 20 + 1 + 2 + 3 + 2 bytes.
    done = W.CommandMsg(300, 1, *np.zeros((3, 6)), np.ones(3, np.int8))
    payload = W.encode_command(RUN, done, table=False)
    assert len(payload) == 28
    out = W.decode_command(payload, GROUPS)
    assert out.modes.tolist() == [1, 1, 1] and out.speed.tolist() == [0.0] * 6
    one = W.decode_command(W.encode_command(RUN, W.CommandMsg(1, 1, *np.zeros((3, 5)))), EXPECT)
    assert one.modes is None and one.group_modes.tolist() == [1]


@pytest.mark.parametrize(("mode", "modes", "table", "expect", "kind"), [
    (0, [0, 0], True, GROUPS, "malformed"),          # 2 group modes, the mission has 3
    (1, [1, 0, 1], True, GROUPS, "malformed"),       # decentralized, but group 1 is not
    (0, [1, 1, 1], True, GROUPS, "malformed"),       # centralized, but every group is not
    (0, [0, 1, 1], False, GROUPS, "malformed"),      # no rows while a group is centralized
    (0, [0, 2, 1], True, GROUPS, "range"),           # a mode other than 0/1
    (2, [1, 1, 1], True, GROUPS, "range"),
    (0, [0, 0, 0], True, EXPECT, "malformed"),       # 3 groups sent to a 1-group receiver
])
def test_inconsistent_group_modes_are_rejected(mode, modes, table, expect, kind):
    n = expect.n_vehicles
    cmd = W.CommandMsg(200, mode, *np.zeros((3, n)), np.array(modes, np.int8))
    with pytest.raises(W.WireError) as info:
        W.decode_command(W.encode_command(RUN, cmd, table=table), expect)
    assert info.value.kind == kind, info.value


def test_wire_version_2():
    payload = W.encode_command(RUN, W.CommandMsg(1, 1, *np.zeros((3, 5))))
    assert payload[:3] == b"UV\x02"


def _outcome(decode, payload, **kw):
    """What a decoder makes of ``payload``: its fields (arrays as lists and dtypes), or the
    kind and text of its WireError."""
    try:
        msg = decode(payload, EXPECT, **kw)
    except W.WireError as exc:
        return ("rejected", exc.kind, str(exc))
    return tuple((v.tolist(), v.dtype.str, v.shape) if isinstance(v, np.ndarray) else
                 (v, type(v).__name__) for v in msg)


def _mutants(payload: bytes, rng: np.random.Generator):
    """Truncations, extra bytes, flipped bytes, and every f64 slot set to NaN, +-inf, a
    huge finite value and values just past each bound."""
    yield payload[:-1]
    yield payload + b"\0"
    for n in (0, 20, 130, 131, 133):
        yield payload[:n]
    for _ in range(60):
        b = bytearray(payload)
        b[int(rng.integers(len(b)))] ^= int(rng.integers(1, 256))
        yield bytes(b)
    for at in range(24, len(payload) - 7, 4):
        for value in (np.nan, np.inf, -np.inf, 1e308, -1.0000001, np.pi + 1e-9, 100.0001,
                      1e4 + 1, 1e6 + 1, 0.5):
            b = bytearray(payload)
            b[at:at + 8] = struct.pack("<d", value)
            yield bytes(b)


@pytest.mark.parametrize("shape", [
    dict(rows=(), yaw=False, edges=()), dict(rows=(100,), yaw=False, edges=()),
    dict(rows=(100, 150, 199), yaw=True, edges=(100, 150, 199)),
    dict(step=0, start=0, rows=(), yaw=False, edges=())])
def test_the_fast_state_decoder_decides_exactly_as_the_checked_one(shape):
    rng = np.random.default_rng(7)
    payload = W.encode_state(RUN, _state_msg(**shape))
    assert W._decode_state_fast(payload, EXPECT, None, (None, None)) is not None  # it is used
    tried = rejected = 0
    for mutant in [payload, *_mutants(payload, rng)]:
        for kw in ({}, {"sender": 3, "steps": (shape.get("step", 200), 300)},
                   {"sender": 2}, {"steps": (201, None)}):
            fast, checked = (_outcome(W.decode_state, mutant, **kw),
                             _outcome(W.decode_state_checked, mutant, **kw))
            assert fast == checked, (mutant.hex(), kw)
            tried += 1
            rejected += fast[0] == "rejected"
    assert 0 < rejected < tried
