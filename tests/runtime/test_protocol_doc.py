"""A decoder written from docs/protocol.md alone (its struct formats, its field order) reads
the messages ``uucv.runtime.wire`` encodes: the document is enough to talk to a run."""

from __future__ import annotations

import hashlib
import struct

import numpy as np

from uucv.runtime import wire as W

# As docs/protocol.md states them.
HEADER = "<2sBBQII"
STATE_HEAD = ROW = "<I11dddB"
COLUMNS = ("x", "y", "z", "roll", "pitch", "yaw", "u", "v", "r", "normal_force", "edge")


def header(data: bytes) -> tuple[dict, int]:
    magic, version, kind, run, sender, step = struct.unpack_from(HEADER, data)
    return {"magic": magic, "version": version, "kind": kind,
            "run": struct.pack("<Q", run), "sender": sender, "step": step}, \
        struct.calcsize(HEADER)


def decode_state(data: bytes) -> dict:
    msg, at = header(data)
    start, *head = struct.unpack_from(STATE_HEAD, data, at)
    at += struct.calcsize(STATE_HEAD)
    msg |= {"period_start": start, "state": dict(zip(COLUMNS, head[:11], strict=True)),
            "heading": head[11], "speed": head[12], "mode": head[13], "rows": []}
    (count,) = struct.unpack_from("<H", data, at)
    at += 2
    for _ in range(count):
        step, *row = struct.unpack_from(ROW, data, at)
        at += struct.calcsize(ROW)
        msg["rows"].append((step, row[:11], row[11], row[12], row[13]))
    (count,) = struct.unpack_from("<H", data, at)
    msg["yaw"] = list(struct.unpack_from(f"<{count}d", data, at + 2))
    at += 2 + 8 * count
    (count,) = struct.unpack_from("<H", data, at)
    msg["edges"] = list(struct.unpack_from(f"<{count}I", data, at + 2))
    assert at + 2 + 4 * count == len(data)
    return msg


def decode_clock(data: bytes) -> dict:
    msg, at = header(data)
    flags, count = struct.unpack_from("<BH", data, at)
    alive = list(data[at + 3:at + 3 + count])
    assert at + 3 + count == len(data)
    return msg | {"end": bool(flags & 1), "start": bool(flags & 2), "alive": alive}


def decode_command(data: bytes) -> dict:
    msg, at = header(data)
    mode, groups = struct.unpack_from("<BH", data, at)
    at += 3
    modes = list(data[at:at + groups])
    at += groups
    (count,) = struct.unpack_from("<H", data, at)
    rows = [struct.unpack_from("<3d", data, at + 2 + 24 * i) for i in range(count)]
    assert at + 2 + 24 * count == len(data)
    return msg | {"mode": mode, "modes": modes, "rows": rows}


RUN = "doc-run"
DIGEST = hashlib.blake2b(RUN.encode(), digest_size=8).digest()


def test_the_documented_state_layout_decodes_a_state_message():
    state = np.arange(11, dtype=float) * 1.5
    rows = np.stack([state + 100.0, state + 200.0])
    msg = W.StateMsg(sender=3, step=200, period_start=100, state=state, heading=0.25,
                     speed=1.5, mode=1, row_steps=np.array([100, 150]), row_states=rows,
                     row_heading=np.array([0.1, 0.2]), row_speed=np.array([1.4, 1.6]),
                     row_mode=np.array([0, 1], dtype=np.int8),
                     root_yaw=np.array([0.5, 0.75]), edges=np.array([120]))
    got = decode_state(W.encode_state(W.run_key(RUN), msg))
    assert (got["magic"], got["version"], got["kind"]) == (b"UV", W.VERSION, 1)
    assert got["run"] == DIGEST  # blake2b with digest_size=8, its bytes in order
    assert (got["sender"], got["step"], got["period_start"]) == (3, 200, 100)
    assert list(got["state"].values()) == state.tolist()
    assert got["state"]["yaw"] == state[5] and got["state"]["edge"] == state[10]
    assert (got["heading"], got["speed"], got["mode"]) == (0.25, 1.5, 1)
    assert [r[0] for r in got["rows"]] == [100, 150]
    assert [r[1] for r in got["rows"]] == rows.tolist()
    assert [r[2:] for r in got["rows"]] == [(0.1, 1.4, 0), (0.2, 1.6, 1)]
    assert got["yaw"] == [0.5, 0.75] and got["edges"] == [120]


def test_the_documented_clock_and_command_layouts_decode_their_messages():
    key = W.run_key(RUN)
    start = decode_clock(W.encode_clock(key, W.ClockMsg(0, False, np.ones(5, bool), True)))
    assert (start["kind"], start["sender"], start["step"]) == (2, 0xFFFFFFFF, 0)
    assert start["start"] and not start["end"] and start["alive"] == [1] * 5
    last = decode_clock(W.encode_clock(key, W.ClockMsg(
        24000, True, np.array([1, 1, 0, 1, 1], bool))))
    assert last["end"] and not last["start"] and last["alive"] == [1, 1, 0, 1, 1]
    command = W.CommandMsg(step=300, mode=0, heading=np.array([0.1, 0.2]),
                           speed=np.array([1.5, 1.6]), dy=np.array([-0.5, 0.5]),
                           modes=np.array([0, 1], dtype=np.int8))
    got = decode_command(W.encode_command(key, command))
    assert (got["kind"], got["sender"], got["step"], got["run"]) == (3, 0xFFFFFFFE, 300, DIGEST)
    assert got["mode"] == 0 and got["modes"] == [0, 1]
    assert got["rows"] == [(0.1, 1.5, -0.5), (0.2, 1.6, 0.5)]


def test_the_decoder_above_is_what_the_document_says():
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "protocol.md").read_text()
    for text in (f"`{HEADER}`", f"`{STATE_HEAD}`", "`<3d`", "digest_size=8",
                 "`CLOCK` 0 twice", "0 centralized, 1 decentralized",
                 ", ".join(f"`{c}`" for c in COLUMNS[:3])):
        assert text in doc, text
    assert all(f"`{c}`" in doc for c in COLUMNS)
