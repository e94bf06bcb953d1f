"""The runtime's wire messages: compact little-endian binary, strictly validated (no zenoh here).

Every message starts with the 20-byte header of :mod:`uucv.runtime.wire` (magic, version,
kind, run digest, sender, step; its public names are re-exported here).  The bodies
(docs/protocol.md):

* :class:`StateMsg` (vehicle -> everyone): its state row at ``step``, the commands in force,
  and the trace of the period that ended there (rows at output instants, the group leader's
  yaw at each step, boundary arrivals);
* :class:`ClockMsg` (world -> everyone): "every vehicle alive reported step ``step``", the
  alive flags, and whether the run ends there;
* :class:`CommandMsg` (board -> vehicles): the board's mode, every group's mode and the
  per-vehicle commands (none once every group is decentralized);
* :class:`EventMsg` (vehicle -> world): a notable event (rules reloaded or rejected) as text.

Decoding checks everything (:class:`Expect`): size, magic, version, kind, run, sender, step
window, finiteness and ranges.  A bad message raises :class:`WireError`.
"""

from __future__ import annotations

import hashlib
import math
import re
import struct
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from agents.vehicle_step import Trace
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


_ROW = struct.Struct("<I11dddB")
#: A trace row as a numpy record (the layout of :data:`_ROW`, packed).
_ROW_DTYPE = np.dtype([("step", "<u4"), ("state", "<f8", (11,)), ("heading", "<f8"),
                       ("speed", "<f8"), ("mode", "u1")])
_STATE_HEAD = struct.Struct("<I11dddB")  # period start, state, heading, speed, mode
_BYTE = struct.Struct("<B")
_EMPTY_F = np.zeros(0)
_EMPTY_I = np.zeros(0, dtype=np.int64)
_EMPTY_ROWS = np.zeros((0, 11))
_EMPTY_MODE = np.zeros(0, dtype=np.int8)
for _a in (_EMPTY_F, _EMPTY_I, _EMPTY_ROWS, _EMPTY_MODE):
    _a.flags.writeable = False


class StateMsg(NamedTuple):
    """A vehicle's report at control step ``step`` (see the module docstring).  A named
    tuple rather than a frozen dataclass: receivers build one per vehicle per instant, and
    :func:`decode_state` builds the tuple in a tenth of a frozen dataclass's time (14 fields:
    1.0 against 10 us on the loaded machine)."""

    sender: int
    step: int
    period_start: int
    state: np.ndarray  # float[11]
    heading: float
    speed: float
    mode: int
    row_steps: np.ndarray  # int[R]
    row_states: np.ndarray  # float[R, 11]
    row_heading: np.ndarray  # float[R]
    row_speed: np.ndarray  # float[R]
    row_mode: np.ndarray  # int8[R]
    root_yaw: np.ndarray  # float[P] (empty unless the sender is the group leader)
    edges: np.ndarray  # int[E], steps whose dynamics stopped the vehicle at the boundary


@dataclass(frozen=True)
class ClockMsg:
    step: int
    end: bool
    alive: np.ndarray  # bool[N]
    start: bool = False


@dataclass(frozen=True)
class CommandMsg:
    """The board's command at ``step``: ``mode`` (1 once every group is decentralized),
    per-vehicle heading (rad), speed (ft/s) and dY (ft), and ``modes`` (int8[G], each group's
    mode; None: ``mode`` for the one group)."""

    step: int
    mode: int
    heading: np.ndarray  # float[N]
    speed: np.ndarray
    dy: np.ndarray
    modes: np.ndarray | None = None

    @property
    def group_modes(self) -> np.ndarray:
        """int8[G], each group's mode."""
        if self.modes is None:
            return np.array([self.mode], dtype=np.int8)
        return np.asarray(self.modes, dtype=np.int8)


@dataclass(frozen=True)
class EventMsg:
    sender: int
    step: int
    event: str
    text: str


# --- encoding -----------------------------------------------------------------------------------


def _header(kind: int, run: int, sender: int, step: int) -> bytes:
    return HEADER.pack(MAGIC, VERSION, kind, run, sender, step)


def encode_state(run: int, msg: StateMsg) -> bytes:
    parts = [_header(STATE, run, msg.sender, msg.step),
             _STATE_HEAD.pack(msg.period_start, *map(float, msg.state), float(msg.heading),
                              float(msg.speed), int(msg.mode)),
             COUNT.pack(len(msg.row_steps))]
    for i, step in enumerate(msg.row_steps):
        parts.append(_ROW.pack(int(step), *map(float, msg.row_states[i]),
                               float(msg.row_heading[i]), float(msg.row_speed[i]),
                               int(msg.row_mode[i])))
    parts.append(COUNT.pack(len(msg.root_yaw)))
    parts.append(np.asarray(msg.root_yaw, dtype="<f8").tobytes())
    parts.append(COUNT.pack(len(msg.edges)))
    parts.append(np.asarray(msg.edges, dtype="<u4").tobytes())
    return b"".join(parts)


def encode_clock(run: int, msg: ClockMsg) -> bytes:
    alive = np.asarray(msg.alive, dtype=bool).astype(np.uint8)
    flags = (CLOCK_END if msg.end else 0) | (CLOCK_START if msg.start else 0)
    return (_header(CLOCK, run, WORLD, msg.step) + bytes([flags])
            + COUNT.pack(alive.size) + alive.tobytes())


def encode_command(run: int, msg: CommandMsg, *, table: bool = True) -> bytes:
    """The command's bytes; ``table=False`` leaves out the per-vehicle rows (allowed only
    once every group is decentralized: they are zeros then)."""
    modes = msg.group_modes.astype(np.uint8)
    rows = (np.column_stack([msg.heading, msg.speed, msg.dy]).astype("<f8") if table
            else np.zeros((0, 3), dtype="<f8"))
    return (_header(COMMAND, run, BOARD, msg.step) + bytes([int(msg.mode)])
            + COUNT.pack(modes.size) + modes.tobytes()
            + COUNT.pack(rows.shape[0]) + rows.tobytes())


def encode_event(run: int, msg: EventMsg) -> bytes:
    body = (msg.event + "\n" + msg.text).encode("utf-8")[:4000]
    return _header(EVENT, run, msg.sender, msg.step) + COUNT.pack(len(body)) + body


# --- decoding -----------------------------------------------------------------------------------


#: A :class:`StateMsg` from a tuple of its 14 fields in order, without the argument handling
#: of its generated ``__new__`` (1.0 us against its 4).
_new_state_msg = tuple.__new__
#: What every state message starts with: the header, the head and the count of rows.
_STATE_FIXED = struct.Struct("<2sBBQII" + "I11dddB" + "H")
_ROW_AT = _STATE_FIXED.size
_STATE_AT = HEADER.size + 4  # the state row, after the header and the period's start
_PI = math.pi


def _plausible_row(r: tuple[float, ...], x_hi: float, y_hi: float) -> bool:
    """Whether a state row passes :func:`check_state_row`, as one chain of comparisons (a
    NaN fails every comparison, an infinity every bound; ``z - z`` is 0 only when finite)."""
    x, y, z, roll, pitch, yaw, u, v, rr, nf, edge = r
    return (-1.0 <= x <= x_hi and -1.0 <= y <= y_hi and z - z == 0.0
            and -_PI <= roll <= _PI and -_PI <= pitch <= _PI
            and -ANGLE_LIMIT <= yaw <= ANGLE_LIMIT and -SPEED_LIMIT <= u <= SPEED_LIMIT
            and -SPEED_LIMIT <= v <= SPEED_LIMIT and -SPEED_LIMIT <= rr <= SPEED_LIMIT
            and -FORCE_LIMIT <= nf <= FORCE_LIMIT and (edge == 0.0 or edge == 1.0))


def _plausible_command(heading: float, speed: float, mode: int) -> bool:
    """Whether a command passes :func:`check_command` (NaN and infinities fail the bounds)."""
    return (-ANGLE_LIMIT <= heading <= ANGLE_LIMIT and -SPEED_LIMIT <= speed <= SPEED_LIMIT
            and mode <= 1)


def decode_state(payload: bytes, expect: Expect, *, sender: int | None = None,
                 steps: tuple[int | None, int | None] = (None, None)) -> StateMsg:
    """A vehicle's :class:`StateMsg` (``sender`` and the step window ``steps`` checked).

    Every message is first read on a fast path: one ``struct`` read of the fixed part,
    each row a chain of comparisons, the arrays ``numpy.frombuffer`` views of the payload
    (read-only).  Anything the fast path does not accept goes through
    :func:`decode_state_checked`, which accepts exactly the same messages and raises the
    :class:`WireError` that names what is wrong; so the fast path decides nothing alone
    (tests/runtime/test_wire.py compares the two on hostile messages)."""
    msg = _decode_state_fast(payload, expect, sender, steps)
    return msg if msg is not None else decode_state_checked(payload, expect, sender=sender,
                                                            steps=steps)


def _decode_state_fast(payload: bytes, expect: Expect, sender: int | None,
                       steps: tuple[int | None, int | None]) -> StateMsg | None:
    """The message when it passes every check, else None (never an error)."""
    if type(payload) is not bytes or len(payload) < _ROW_AT:
        return None
    f = _STATE_FIXED.unpack_from(payload)
    magic, version, kind, run, who, step, start = f[:7]
    lo, hi = steps
    if not (magic == MAGIC and version == VERSION and kind == STATE and run == expect.run
            and step <= expect.n_steps and (sender is None or who == sender)
            and who < expect.n_vehicles and (lo is None or step >= lo)
            and (hi is None or step <= hi) and start <= step):
        return None
    x_hi, y_hi = expect.field_size_ft[0] + 1.0, expect.field_size_ft[1] + 1.0
    if not (_plausible_row(f[7:18], x_hi, y_hi) and _plausible_command(f[18], f[19], f[20])):
        return None
    period, n_rows = step - start, f[21]
    at = _ROW_AT + _ROW.size * n_rows
    if n_rows > period or len(payload) < at + 2:
        return None
    if n_rows:
        rows = _rows_fast(payload, n_rows, start, step, x_hi, y_hi)
        if rows is None:
            return None
    else:
        rows = (_EMPTY_I, _EMPTY_ROWS, _EMPTY_F, _EMPTY_F, _EMPTY_MODE)
    (n_yaw,) = COUNT.unpack_from(payload, at)
    at += 2
    yaw = _EMPTY_F
    if n_yaw:
        if n_yaw != period or len(payload) < at + 8 * n_yaw:
            return None
        yaw = np.frombuffer(payload, "<f8", n_yaw, at)
        if not math.isfinite(float(np.add.reduce(yaw))):
            return None  # a non-finite yaw (or finite ones whose sum overflows: checked there)
        at += 8 * n_yaw
    if len(payload) < at + 2:
        return None
    (n_edges,) = COUNT.unpack_from(payload, at)
    at += 2
    if len(payload) != at + 4 * n_edges or n_edges > period:
        return None
    edges = _EMPTY_I
    if n_edges:
        edges = np.frombuffer(payload, "<u4", n_edges, at).astype(np.int64)
        if not (start <= int(edges.min()) and int(edges.max()) < step):
            return None
    return _new_state_msg(StateMsg, (who, step, start,
                                     np.frombuffer(payload, "<f8", STATE_WIDTH, _STATE_AT),
                                     f[18], f[19], f[20], *rows, yaw, edges))


def _rows_fast(payload: bytes, n_rows: int, start: int, step: int, x_hi: float,
               y_hi: float) -> tuple | None:
    """(steps, states, heading, speed, mode) of the trace rows, or None when one fails."""
    previous = start - 1
    for row in _ROW.iter_unpack(payload[_ROW_AT:_ROW_AT + _ROW.size * n_rows]):
        if not (previous < row[0] < step and _plausible_row(row[1:12], x_hi, y_hi)
                and _plausible_command(row[12], row[13], row[14])):
            return None
        previous = row[0]
    table = np.frombuffer(payload, _ROW_DTYPE, n_rows, _ROW_AT)
    return (table["step"].astype(np.int64), table["state"], table["heading"],
            table["speed"], table["mode"].astype(np.int8))


def decode_state_checked(payload: bytes, expect: Expect, *, sender: int | None = None,
                         steps: tuple[int | None, int | None] = (None, None)) -> StateMsg:
    """:func:`decode_state` one check at a time, each raising the :class:`WireError` that
    names what is wrong (the path of every message the fast one does not accept)."""
    h, r = read_header(payload, expect)
    expect_kind(h, STATE, sender)
    if h.sender >= expect.n_vehicles:
        raise WireError("sender", f"vehicle {h.sender} is not in the mission")
    check_step(h.step, *steps)
    head = r.unpack(_STATE_HEAD)
    start, state = head[0], head[1:12]
    heading, speed, mode = head[12], head[13], head[14]
    if start > h.step:
        raise WireError("malformed", f"period starts at {start}, after step {h.step}")
    check_state_row(state, expect, "state")
    check_command(heading, speed, mode, "command")
    period = h.step - start
    n_rows = r.count(period, "rows")
    rows = [r.unpack(_ROW) for _ in range(n_rows)]
    for i, row in enumerate(rows):
        check_state_row(row[1:12], expect, f"row {i}")
        check_command(row[12], row[13], row[14], f"row {i}")
    if rows and not (all(a[0] < b[0] for a, b in zip(rows, rows[1:], strict=False))
                     and start <= rows[0][0] and rows[-1][0] < h.step):
        raise WireError("malformed", "row steps outside the period or out of order")
    n_yaw = r.count(period, "yaw samples")
    if n_yaw not in (0, period):
        raise WireError("malformed", f"{n_yaw} yaw samples for a {period}-step period")
    yaw = np.frombuffer(r.take(8 * n_yaw), dtype="<f8").astype(float) if n_yaw else _EMPTY_F
    if n_yaw:
        finite(yaw, "yaw")
    n_edges = r.count(period, "boundary arrivals")
    edges = (np.frombuffer(r.take(4 * n_edges), dtype="<u4").astype(np.int64) if n_edges
             else _EMPTY_I)
    if n_edges and not ((edges >= start) & (edges < h.step)).all():
        raise WireError("malformed", "boundary arrival outside the period")
    r.end()
    if not rows:
        return StateMsg(h.sender, h.step, start, np.array(state), heading, speed, mode,
                        _EMPTY_I, _EMPTY_ROWS, _EMPTY_F, _EMPTY_F, _EMPTY_MODE, yaw, edges)
    return StateMsg(h.sender, h.step, start, np.array(state), heading, speed, mode,
                    np.array([row[0] for row in rows], dtype=np.int64),
                    np.array([row[1:12] for row in rows], dtype=float),
                    np.array([row[12] for row in rows], dtype=float),
                    np.array([row[13] for row in rows], dtype=float),
                    np.array([row[14] for row in rows], dtype=np.int8), yaw, edges)


def decode_clock(payload: bytes, expect: Expect, *,
                 steps: tuple[int | None, int | None] = (None, None)) -> ClockMsg:
    h, r = read_header(payload, expect)
    expect_kind(h, CLOCK, WORLD)
    check_step(h.step, *steps)
    (flags,) = r.unpack(_BYTE)
    if flags & ~(CLOCK_END | CLOCK_START):
        raise WireError("malformed", f"unknown clock flags {flags:#x}")
    n = r.count(expect.n_vehicles, "alive flags")
    if n != expect.n_vehicles:
        raise WireError("malformed", f"{n} alive flags for {expect.n_vehicles} vehicles")
    alive = np.frombuffer(r.take(n), dtype=np.uint8)
    if (alive > 1).any():
        raise WireError("range", "alive flags must be 0 or 1")
    r.end()
    return ClockMsg(h.step, bool(flags & CLOCK_END), alive.astype(bool),
                    bool(flags & CLOCK_START))


def decode_command(payload: bytes, expect: Expect, *,
                   steps: tuple[int | None, int | None] = (None, None)) -> CommandMsg:
    """The board's :class:`CommandMsg`: ``expect.n_groups`` group modes consistent with the
    overall mode, and a row for every vehicle (or none once every group is decentralized;
    the rows are then zeros).  ``modes`` is None for a one-group mission."""
    h, r = read_header(payload, expect)
    expect_kind(h, COMMAND, BOARD)
    check_step(h.step, *steps)
    (mode,) = r.unpack(_BYTE)
    if mode not in (0, 1):
        raise WireError("range", f"mode {mode}")
    n_groups = r.count(expect.n_groups, "group modes")
    if n_groups != expect.n_groups:
        raise WireError("malformed", f"modes of {n_groups} groups, the mission has "
                        f"{expect.n_groups}")
    modes = np.frombuffer(r.take(n_groups), dtype=np.uint8).astype(np.int8)
    if (modes > 1).any():
        raise WireError("range", "group modes must be 0 or 1")
    if bool(mode) != bool(modes.all()):
        raise WireError("malformed", f"mode {mode} with group modes {modes[:8].tolist()}")
    n = r.count(expect.n_vehicles, "vehicles")
    if n not in (expect.n_vehicles, 0) or (n == 0 and mode == 0):
        raise WireError("malformed", f"commands for {n} vehicles, the mission has "
                        f"{expect.n_vehicles}")
    table = np.frombuffer(r.take(24 * n), dtype="<f8").reshape(n, 3).astype(float)
    r.end()
    check_commands(table, "vehicle")
    if n == 0:
        table = np.zeros((expect.n_vehicles, 3))
    return CommandMsg(h.step, mode, table[:, 0].copy(), table[:, 1].copy(), table[:, 2].copy(),
                      modes if expect.n_groups > 1 else None)


def decode_event(payload: bytes, expect: Expect, *, sender: int | None = None) -> EventMsg:
    h, r = read_header(payload, expect)
    expect_kind(h, EVENT, sender)
    if h.sender >= expect.n_vehicles:
        raise WireError("sender", f"vehicle {h.sender} is not in the mission")
    n = r.count(4000, "bytes of text")
    try:
        text = bytes(r.take(n)).decode("utf-8")
    except UnicodeDecodeError:
        raise WireError("malformed", "event text is not UTF-8") from None
    r.end()
    event, _, detail = text.partition("\n")
    if event not in ("rules_reloaded", "rules_rejected"):
        raise WireError("malformed", f"unknown event {event[:20]!r}")
    return EventMsg(h.sender, h.step, event, detail)


def edges_by_vehicle(edges) -> dict[int, list[int]]:
    """{vehicle id: [steps]} of a trace's boundary arrivals."""
    out: dict[int, list[int]] = {}
    for step, v in edges:
        out.setdefault(int(v), []).append(int(step))
    return out


def row_report(vehicle: int, row: int, k: int, period_start: int, dynamics: np.ndarray,
               heading: float, speed: float, mode: int, trace, period_root: int,
               edges: dict[int, list[int]]) -> StateMsg:
    """Vehicle ``vehicle`` (row ``row`` of the batch)'s state message at step ``k``.

    ``trace`` is the batch's trace of the period ``[period_start, k)`` (None before the first
    period); the group leader's yaw goes with the message of ``period_root`` only.
    """
    empty = np.zeros(0)
    if trace is None:
        return StateMsg(vehicle, k, period_start, dynamics, heading, speed, mode,
                          np.zeros(0, np.int64), np.zeros((0, STATE_WIDTH)), empty, empty,
                          np.zeros(0, np.int8), empty, np.zeros(0, np.int64))
    root_yaw = trace.root_yaw if vehicle == period_root else empty
    return StateMsg(vehicle, k, period_start, dynamics, heading, speed, mode, trace.steps,
                      trace.states[:, row], trace.heading[:, row], trace.speed[:, row],
                      trace.mode[:, row], root_yaw,
                      np.array(edges.get(vehicle, []), dtype=np.int64))


def traces_of(reports: list[StateMsg]) -> list[tuple[np.ndarray, Trace, int]]:
    """The vehicles' traces in ``reports`` (the state messages of one lock-step instant) as
    ``(ids, trace, period_start)`` batches, one per period the reports cover (one, in a run
    that keeps its lock-step): the inverse of :func:`row_report`, so the world's
    :class:`uucv.record.RunRecord` takes the pieces ``uucv sim`` gives it."""
    periods: dict[tuple[int, bytes], list[StateMsg]] = {}
    for msg in sorted(reports, key=lambda m: m.sender):
        periods.setdefault((msg.period_start, msg.row_steps.tobytes()), []).append(msg)
    out = []
    for (start, _), msgs in periods.items():
        root_yaw = next((m.root_yaw for m in msgs if m.root_yaw.size), np.zeros(0))
        edges = tuple((int(step), m.sender) for m in msgs for step in m.edges.tolist())
        trace = Trace(msgs[0].row_steps,
                      np.stack([m.row_states for m in msgs], axis=1),
                      np.stack([m.row_heading for m in msgs], axis=1),
                      np.stack([m.row_speed for m in msgs], axis=1),
                      np.stack([m.row_mode for m in msgs], axis=1), root_yaw, edges)
        out.append((np.array([m.sender for m in msgs], dtype=np.int64), trace, start))
    return out
