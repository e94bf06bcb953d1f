"""The wire's common layer: the header, the strict reader and checks, the reject counter.

Every runtime message starts with the same 20-byte header::

    magic b"UV" | version u8 | kind u8 | run u64 | sender u32 | step u32

``run`` is the 64-bit digest of the run's name (:func:`run_key`), ``sender`` the vehicle id
(or :data:`WORLD` / :data:`BOARD`), ``step`` the control step index the message is about.
The message bodies and their codecs are :mod:`uucv_common.wire`, which re-exports this
module's public names (no zenoh in either).  A bad message raises :class:`WireError`, whose
``kind`` names the problem (one of :data:`REJECT_KINDS`) so receivers can count them.
"""

from __future__ import annotations

import hashlib
import math
import re
import struct
from dataclasses import dataclass

import numpy as np

from uucv_common.errors import UucvError

MAGIC = b"UV"
#: Protocol version (2: the board's command carries every group's mode).
VERSION = 2
#: Message kinds.
STATE, CLOCK, COMMAND, EVENT = 1, 2, 3, 4
#: Sender ids of the two singleton processes (vehicles are 0 .. N-1).
WORLD = 0xFFFF_FFFF
BOARD = 0xFFFF_FFFE
#: Width of a vehicle state row (``world.state.WIDTH``; checked in the tests).
STATE_WIDTH = 11
#: Why a message was rejected (the counters' keys).
REJECT_KINDS: tuple[str, ...] = ("truncated", "magic", "version", "kind", "run", "sender",
                                 "past", "future", "nan", "range", "malformed")
#: Flags of a clock message: the run ends at this step; the run starts (handshake done).
CLOCK_END = 1
CLOCK_START = 2

#: The header, and every count of a body (u16).
HEADER = struct.Struct("<2sBBQII")
COUNT = struct.Struct("<H")
_RUN_NAME = re.compile(r"[A-Za-z0-9_-]{1,40}")
#: Limits of the values a healthy vehicle can report.
SPEED_LIMIT = 100.0  # ft/s and rad/s
ANGLE_LIMIT = 1e4  # rad (yaw is continuous)
FORCE_LIMIT = 1e6  # lb



class WireError(UucvError):
    """A rejected message; ``kind`` is one of :data:`REJECT_KINDS`."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(f"wire: {kind}: {message}")
        self.kind = kind


def run_key(run: str) -> int:
    """The 64-bit digest of a run name (letters, digits, ``_`` and ``-``; up to 40)."""
    check_run_name(run)
    return int.from_bytes(hashlib.blake2b(run.encode(), digest_size=8).digest(), "little")


def check_run_name(run: str) -> str:
    if not isinstance(run, str) or not _RUN_NAME.fullmatch(run):
        raise UucvError(f"--run: expected 1-40 letters, digits, '_' or '-', got {run!r}")
    return run


@dataclass(frozen=True)
class Expect:
    """What a receiver accepts.

    Attributes:
        run: :func:`run_key` of its run.
        n_vehicles: vehicles of the mission.
        field_size_ft: (X, Y) size of the field, ft (positions must lie on it).
        n_steps: control steps of the run (no step beyond it).
        n_groups: leader-follower groups of the mission (the board's command has a mode
            for each).
    """

    run: int
    n_vehicles: int
    field_size_ft: tuple[float, float]
    n_steps: int
    n_groups: int = 1


@dataclass(frozen=True)
class Header:
    kind: int
    run: int
    sender: int
    step: int


class Reader:
    """Reads a payload strictly: every shortfall is a ``truncated`` WireError."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.pos = 0

    def _need(self, n: int) -> None:
        if n < 0 or self.pos + n > len(self.data):
            raise WireError("truncated", f"needs {self.pos + n} bytes, got {len(self.data)}")

    def take(self, n: int) -> bytes:
        self._need(n)
        out = self.data[self.pos:self.pos + n]
        self.pos += n
        return out

    def unpack(self, fmt: struct.Struct) -> tuple:
        self._need(fmt.size)
        out = fmt.unpack_from(self.data, self.pos)
        self.pos += fmt.size
        return out

    def count(self, limit: int, what: str) -> int:
        (n,) = self.unpack(COUNT)
        if n > limit:
            raise WireError("malformed", f"{n} {what}, at most {limit}")
        return n

    def end(self) -> None:
        if self.pos != len(self.data):
            raise WireError("malformed", f"{len(self.data) - self.pos} bytes after the message")


def read_header(payload: bytes, expect: Expect) -> tuple[Header, Reader]:
    """The checked header (magic, version, run) and a reader positioned after it."""
    if not isinstance(payload, bytes | bytearray | memoryview):
        raise WireError("malformed", f"payload of type {type(payload).__name__}")
    r = Reader(payload if type(payload) is bytes else bytes(payload))
    magic, version, kind, run, sender, step = r.unpack(HEADER)
    if magic != MAGIC:
        raise WireError("magic", f"starts with {bytes(magic)!r}, not {MAGIC!r}")
    if version != VERSION:
        raise WireError("version", f"version {version}, this build speaks {VERSION}")
    if kind not in (STATE, CLOCK, COMMAND, EVENT):
        raise WireError("kind", f"unknown message kind {kind}")
    if run != expect.run:
        raise WireError("run", f"run {run:016x} is not this run's {expect.run:016x}")
    if step > expect.n_steps:
        raise WireError("future", f"step {step} is beyond the run's {expect.n_steps}")
    return Header(kind, run, sender, step), r


def check_step(step: int, lo: int | None, hi: int | None) -> None:
    if lo is not None and step < lo:
        raise WireError("past", f"step {step}, expected {lo} or later")
    if hi is not None and step > hi:
        raise WireError("future", f"step {step}, expected {hi} at the latest")


def expect_kind(h: Header, kind: int, sender: int | None) -> None:
    if h.kind != kind:
        raise WireError("kind", f"message kind {h.kind} on a kind-{kind} key")
    if sender is not None and h.sender != sender:
        raise WireError("sender", f"sender {h.sender}, expected {sender}")


def finite(values: np.ndarray, what: str) -> None:
    if not np.isfinite(values).all():
        raise WireError("nan", f"{what} is not finite")


def check_state_row(row: tuple[float, ...], expect: Expect, what: str) -> None:
    """A state row (11 floats, pure Python: cheaper than numpy at this size)."""
    if not all(map(math.isfinite, row)):
        raise WireError("nan", f"{what} is not finite")
    sx, sy = expect.field_size_ft
    x, y = row[0], row[1]
    if not (-1.0 <= x <= sx + 1.0 and -1.0 <= y <= sy + 1.0):
        raise WireError("range", f"{what}: position ({x:g}, {y:g}) ft is off the field")
    if max(abs(row[3]), abs(row[4])) > math.pi or abs(row[5]) > ANGLE_LIMIT:
        raise WireError("range", f"{what}: attitude out of range")
    if max(abs(row[6]), abs(row[7]), abs(row[8])) > SPEED_LIMIT:
        raise WireError("range", f"{what}: speed out of range")
    if abs(row[9]) > FORCE_LIMIT or row[10] not in (0.0, 1.0):
        raise WireError("range", f"{what}: normal force or edge flag out of range")


def check_command(heading: float, speed: float, mode: int, what: str) -> None:
    if not (math.isfinite(heading) and math.isfinite(speed)):
        raise WireError("nan", f"{what} is not finite")
    if abs(heading) > ANGLE_LIMIT or abs(speed) > SPEED_LIMIT:
        raise WireError("range", f"{what}: heading or speed out of range")
    if mode not in (0, 1):
        raise WireError("range", f"{what}: mode {mode}")


def check_commands(table: np.ndarray, what: str) -> None:
    """A float[N, 3] table of (heading rad, speed ft/s, dY ft), vectorized: every number
    finite, heading and speed as :func:`check_command`, dY within 1e5 ft."""
    if not np.isfinite(table).all():
        bad = int(np.flatnonzero(~np.isfinite(table).all(axis=1))[0])
        raise WireError("nan", f"{what} {bad} is not finite")
    if table.size and (np.abs(table[:, 0]).max() > ANGLE_LIMIT
                       or np.abs(table[:, 1]).max() > SPEED_LIMIT):
        raise WireError("range", f"{what}: heading or speed out of range")
    if np.abs(table[:, 2]).max(initial=0.0) > 1e5:
        raise WireError("range", "dy out of range")


class RejectCounter:
    """Counts rejected messages by kind; reports the first of each kind once (``log``)."""

    def __init__(self, log=None) -> None:
        self.counts: dict[str, int] = {}
        self.log = log

    def reject(self, key: str, error: WireError) -> None:
        first = error.kind not in self.counts
        self.counts[error.kind] = self.counts.get(error.kind, 0) + 1
        if first and self.log is not None:
            self.log(f"rejected a message on {key}: {error} (further '{error.kind}' "
                     "rejections are only counted)")

    @property
    def total(self) -> int:
        return sum(self.counts.values())
