"""The runtime's wire messages: compact little-endian binary, strictly validated (no zenoh here).

Every message starts with the 20-byte header of :mod:`uucv_common.wire_base` (magic, version,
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

import struct
from dataclasses import dataclass

import numpy as np

from uucv_common.errors import UucvError  # noqa: F401 (re-exported)
from uucv_common.wire_base import (  # noqa: F401 (re-exported: the wire's one namespace)
    BOARD,
    CLOCK,
    CLOCK_END,
    CLOCK_START,
    COMMAND,
    COUNT,
    EVENT,
    MAGIC,
    REJECT_KINDS,
    STATE,
    STATE_WIDTH,
    VERSION,
    WORLD,
    Expect,
    Header,
    Reader,
    RejectCounter,
    WireError,
    check_command,
    check_commands,
    check_run_name,
    check_state_row,
    check_step,
    expect_kind,
    finite,
    read_header,
    run_key,
)
from uucv_common.wire_base import HEADER as _HEADER

_ROW = struct.Struct("<I11dddB")
_STATE_HEAD = struct.Struct("<I11dddB")  # period start, state, heading, speed, mode
_BYTE = struct.Struct("<B")
_EMPTY_F = np.zeros(0)
_EMPTY_I = np.zeros(0, dtype=np.int64)
_EMPTY_ROWS = np.zeros((0, 11))
_EMPTY_MODE = np.zeros(0, dtype=np.int8)
for _a in (_EMPTY_F, _EMPTY_I, _EMPTY_ROWS, _EMPTY_MODE):
    _a.flags.writeable = False


@dataclass(frozen=True)
class StateMsg:
    """A vehicle's report at control step ``step`` (see the module docstring)."""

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
    return _HEADER.pack(MAGIC, VERSION, kind, run, sender, step)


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


def decode_state(payload: bytes, expect: Expect, *, sender: int | None = None,
                 steps: tuple[int | None, int | None] = (None, None)) -> StateMsg:
    """A vehicle's :class:`StateMsg` (``sender`` and the step window ``steps`` checked)."""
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
