"""The runtime's Zenoh plumbing shared by the world, board and agent processes.

Only this module and the process modules import zenoh.  What it gives:

* :class:`Connection`: the shared connection flags (``--connect``, ``--listen``,
  ``--zenoh-config``) turned into a ``zenoh.Config`` with multicast scouting off and explicit
  loopback endpoints by default (nothing listens beyond 127.0.0.1 unless asked);
* :class:`Keys`: every key expression of a run, under the prefix ``uucv/<run>/``;
* :class:`Mailbox`: what subscriber callbacks received, validated by ``uucv.runtime.wire``,
  waited on with a timeout (callbacks only: never an undrained FIFO channel);
* :class:`Peers`: the liveliness of the other processes.
"""

from __future__ import annotations

import ipaddress
import json
import re
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from uucv.runtime import wire as W
from uucv.runtime.spec import format_ids
from uucv_common.errors import UucvError

#: Where the world listens and the others connect by default (loopback only).
DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
#: The same for a ``--secure`` run (TLS with mutual authentication).
SECURE_ENDPOINT = "tls/127.0.0.1:7447"


class BusError(UucvError):
    """A connection that cannot be made, or a peer that does not answer in time."""


class DuplicateParticipant(BusError):
    """Two live processes are one participant of a run (two ``--id 1`` agents, two boards,
    two worlds): the run cannot tell which one's messages are the vehicle's."""

    def __init__(self, who: str, zids: tuple[str, ...]) -> None:
        super().__init__(f"{participant_name(who)} joined twice: zenoh ids {zids[0]} (first) "
                         f"and {zids[1]}; the run is stopped (one process per vehicle, one "
                         "board and one world per run)")
        self.who, self.zids = who, zids


class SecondSender(DuplicateParticipant):
    """Two different messages for one participant and one instant (a state of vehicle 0
    at k, a board command of k): a second sender, which on an insecure run is a session
    without the participant's token putting on its key.  Its zenoh id cannot be known (a
    put carries none): only the participant's own process's (its token's), where the
    receiver follows it."""

    def __init__(self, who: str, t: float, zid: str | None) -> None:
        own = f"its own process, zenoh id {zid}" if zid else "its own process"
        BusError.__init__(self, f"{participant_name(who)} has two senders at t = {t:g} s "
                          f"({own}, and another); the run is stopped (another session put a "
                          "different message on its key; an unauthenticated put names no "
                          "sender: use --secure, docs/security.md)")
        self.who, self.zids, self.t = who, ((zid,) if zid else ()), t


def sender_participant(kind: str, sender: int) -> str:
    """The participant that sends messages of ``kind`` as ``sender`` (``vehicle/3``,
    ``board``, ``world``)."""
    if sender == W.WORLD:
        return "world"
    return "board" if sender == W.BOARD else f"vehicle/{sender}"


def participant_name(who: str) -> str:
    """``vehicle/3`` as ``vehicle 3``, ``board`` as ``the board``, ``world`` as ``the world``."""
    return who.replace("/", " ") if "/" in who else f"the {who}"


#: Protocols whose endpoint address is ``host:port`` (an IPv6 host in brackets).
HOST_PORT_PROTOCOLS = ("tcp", "udp", "tls", "quic", "ws")
_PROTOCOL = re.compile(r"[a-z][a-z0-9-]*")
_HOST_LABEL = re.compile(r"(?!-)[A-Za-z0-9-]{1,63}(?<!-)")


def check_port(port: int, flag: str, *, free: bool = False) -> int:
    """``port`` if it is a TCP/UDP port (1..65535; 0 too with ``free``: any free one), else a
    one-line :class:`BusError` naming ``flag``."""
    low = 0 if free else 1
    if not low <= port <= 65535:
        hint = " (0: a free one)" if free else ""
        raise BusError(f"{flag}: expected a port {low}..65535{hint}, got {port}")
    return port


def is_hostname(text: str) -> bool:
    """Whether ``text`` is a DNS host name (RFC 1123 labels; the last one not all digits, so
    a malformed IPv4 address such as ``999.1.1.1`` is not taken for a name)."""
    labels = text.removesuffix(".").split(".")
    return (len(text) <= 253 and all(_HOST_LABEL.fullmatch(label) for label in labels)
            and not labels[-1].isdigit())


def check_host(host: str, where: str) -> str:
    """``host`` if it is an IP address (IPv6 in brackets) or a host name."""
    if host.startswith("[") and host.endswith("]"):
        try:
            ipaddress.IPv6Address(host[1:-1])
        except ValueError:
            raise BusError(f"{where}: {host!r} is not an IPv6 address") from None
        return host
    try:
        ipaddress.IPv4Address(host)
    except ValueError:
        if not is_hostname(host):
            raise BusError(f"{where}: {host!r} is neither an IP address nor a host name "
                           "(an IPv6 address goes in brackets: [::1])") from None
    return host


def check_endpoint(text: str, flag: str, *, free_port: bool = False) -> str:
    """``text`` if it is a zenoh endpoint ``PROTOCOL/ADDRESS[?METADATA][#CONFIG]``, checked
    before anything starts: for the host:port protocols (:data:`HOST_PORT_PROTOCOLS`) a
    port 1..65535 (0 with ``free_port``: a listener's free one) and a host that is an IP
    address or a host name.  Anything else is a one-line :class:`BusError` naming ``flag``."""
    where = f"{flag} {text[:60]!r}"
    protocol, slash, rest = text.partition("/")
    address = re.split(r"[?#]", rest, maxsplit=1)[0]
    if not slash or not _PROTOCOL.fullmatch(protocol) or not address:
        raise BusError(f"{where}: expected PROTOCOL/ADDRESS, e.g. {DEFAULT_ENDPOINT}")
    if protocol not in HOST_PORT_PROTOCOLS:
        return text
    host, colon, port = address.rpartition(":")
    if not colon or not host:
        raise BusError(f"{where}: expected {protocol}/HOST:PORT, e.g. {DEFAULT_ENDPOINT}")
    if not (port.isascii() and port.isdigit()):
        raise BusError(f"{where}: port {port[:20]!r} is not a number")
    if len(port.lstrip("0")) > 5:  # also spares int() a 5,000-digit string
        raise BusError(f"{where}: expected a port {0 if free_port else 1}..65535, "
                       f"got {port[:20]}{'...' if len(port) > 20 else ''}")
    check_port(int(port), where, free=free_port)
    check_host(host, where)
    return text


def is_loopback(endpoint: str) -> bool:
    """Whether ``endpoint`` (checked by :func:`check_endpoint`) stays on this machine: a
    host:port protocol on a loopback address or ``localhost``, or a local protocol (a Unix
    socket)."""
    protocol, _, rest = endpoint.partition("/")
    if protocol not in HOST_PORT_PROTOCOLS:
        return True
    host = re.split(r"[?#]", rest, maxsplit=1)[0].rpartition(":")[0].strip("[]")
    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def check_exposure(listen: tuple[str, ...], connect: tuple[str, ...], *,
                   insecure: bool) -> str | None:
    """For a process without ``--secure``: a :class:`BusError` when it would listen beyond
    loopback without ``insecure`` (``--insecure``); else the one-line warning to print when
    it listens or connects beyond loopback (None when it stays on the machine)."""
    exposed = [e for e in (*listen, *connect) if not is_loopback(e)]
    if not exposed:
        return None
    wide = [e for e in listen if not is_loopback(e)]
    if wide and not insecure:
        raise BusError(f"--listen {wide[0][:60]!r}: reachable beyond this machine without "
                       "authentication; use --secure DIR (uucv keys), or --insecure to "
                       "listen anyway")
    return (f"{exposed[0][:60]}: this run is unauthenticated (anyone who reaches it can "
            "read and forge its messages); use --secure DIR (docs/security.md)")


@dataclass(frozen=True)
class Connection:
    """How a process joins the bus.

    Attributes:
        connect: endpoints to connect to (``tcp/host:port``).
        listen: endpoints to listen on (the process then routes for the others).
        config_file: a zenoh JSON5 configuration file, applied first (flags override it).
    """

    connect: tuple[str, ...] = ()
    listen: tuple[str, ...] = ()
    config_file: str | None = None
    #: ``--secure``: zenoh's ``transport/link/tls`` settings (the run's CA, this process's
    #: certificate and key, mutual authentication); every endpoint is then ``tls/``.
    tls: dict[str, Any] | None = None
    #: A router's ``access_control`` section (``--secure``: the policy of the mission).
    access_control: dict[str, Any] | None = None

    def __post_init__(self) -> None:
        """Every endpoint checked here, before a process or a session starts."""
        for endpoint in self.connect:
            check_endpoint(endpoint, "--connect")
        for endpoint in self.listen:
            check_endpoint(endpoint, "--listen", free_port=True)
        if self.tls is not None:
            for flag, endpoints in (("--connect", self.connect), ("--listen", self.listen)):
                plain = [e for e in endpoints if not e.startswith("tls/")]
                if plain:
                    raise BusError(f"{flag} {plain[0][:60]!r}: a --secure process uses tls/ "
                                   f"endpoints only, e.g. {SECURE_ENDPOINT}")

    @property
    def default_endpoint(self) -> str:
        """Where the world listens and the others connect when no flag says."""
        return DEFAULT_ENDPOINT if self.tls is None else SECURE_ENDPOINT

    def zenoh_config(self, *, default_listen: bool = False, connect_timeout_s: float = 60.0,
                     router: bool = False, own_endpoints: bool = False,
                     lease_s: float | None = None) -> Any:
        """A ``zenoh.Config``: a router if it listens, else a client of ``connect``.

        With neither flag, the world (``default_listen``) listens on :data:`DEFAULT_ENDPOINT`
        and the others connect to it, retrying for up to ``connect_timeout_s``.  The file
        (``config_file``) is applied first, and only the flags given override it.  A
        ``router`` (``uucv router``) is always in router mode and listens on ``--listen``,
        else on the file's ``listen`` endpoints, else on :data:`DEFAULT_ENDPOINT`.
        ``own_endpoints`` (the processes ``uucv run`` starts): the flags' endpoints replace
        the file's, none given meaning none (the launcher owns the layout).  ``lease_s``: the
        link lease this process announces (``uucv.runtime.spec.Timeouts.lease``, replacing
        the file's): how long its peers keep its link, and its liveliness tokens, while it
        sends nothing; None: zenoh's (10 s).
        """
        import zenoh

        conf = zenoh.Config() if self.config_file is None else self._file_config()
        listen, connect = list(self.listen), list(self.connect)
        if self.config_file is None and not listen and not connect:
            (listen if default_listen else connect).append(self.default_endpoint)
        if router and not listen and not _sets_listen(conf):
            listen.append(self.default_endpoint)  # never zenoh's own default, every interface
        try:
            if router:
                conf.insert_json5("mode", json.dumps("router"))
            elif self.config_file is None or listen or connect or own_endpoints:
                conf.insert_json5("mode", json.dumps("router" if listen else "client"))
            conf.insert_json5("scouting/multicast/enabled", "false")
            # Nothing to scout with multicast off: do not wait for it (0.5 s by default).
            conf.insert_json5("scouting/delay", "0")
            if listen or self.config_file is None or own_endpoints:  # none unless asked
                conf.insert_json5("listen/endpoints", json.dumps(listen))
            if own_endpoints and not connect:
                conf.insert_json5("connect/endpoints", "[]")
            if lease_s is not None:
                conf.insert_json5("transport/link/tx/lease", str(max(1, round(lease_s * 1000))))
            if connect:
                conf.insert_json5("connect/endpoints", json.dumps(connect))
                conf.insert_json5("connect/timeout_ms", str(int(connect_timeout_s * 1000)))
                # Retry soon: at start-up the world's router comes up a moment after us.
                conf.insert_json5("connect/retry", "{period_init_ms: 50, period_max_ms: 500, "
                                  "period_increase_factor: 1.5}")
            if self.tls is not None:
                conf.insert_json5("transport/link/tls", json.dumps(self.tls))
            if self.access_control is not None:
                conf.insert_json5("access_control", json.dumps(self.access_control))
        except Exception as exc:
            raise BusError(f"--connect/--listen: {zenoh_message(exc)}") from None
        return conf

    def _file_config(self) -> Any:
        """The ``zenoh.Config`` of ``config_file``; a bad file is a one-line
        :class:`BusError` naming the file, the line:column and the problem."""
        import zenoh

        path = Path(self.config_file)
        if not path.is_file():
            raise BusError(f"--zenoh-config: file not found: {path}")
        try:
            return zenoh.Config.from_file(str(path))
        except Exception as exc:  # zenoh.ZError: a bad file
            problem, position = zenoh_problem(exc)
            where = f"{path}:{position[0]}:{position[1]}" if position else str(path)
            raise BusError(f"--zenoh-config: {where}: {problem}") from None


def _sets_listen(conf: Any) -> bool:
    """Whether ``conf`` has listen endpoints of its own (not zenoh's built-in default)."""
    import zenoh

    return conf.get_json("listen/endpoints") != zenoh.Config().get_json("listen/endpoints")


def open_session(conf: Any) -> Any:
    """``zenoh.open(conf)`` with a one-line error when the endpoint cannot be used."""
    import zenoh

    try:
        return zenoh.open(conf)
    except Exception as exc:  # zenoh.ZError
        raise BusError(f"cannot join the bus: {zenoh_message(exc)}") from None


#: The parts of a zenoh error's text: Rust source locations, a serde ``Message``'s text and
#: position, and a JSON5 parser's ``--> line:column`` and ``= problem`` lines.
_RUST_SOURCE = re.compile(r"\s+at /\S*?\.rs:\d+\.?")
_SERDE_MESSAGE = re.compile(r'msg: "((?:[^"\\]|\\.)*)"')
_SERDE_LOCATION = re.compile(r"location: Some\(Location \{ line: (\d+), column: (\d+) \}\)")
_PARSER_POSITION = re.compile(r"-->\s*(\d+):(\d+)")
_PARSER_PROBLEM = re.compile(r"^\s*=\s*(.+?)\s*$", re.M)
_RUST_ESCAPES = {"n": "\n", "t": "\t", '"': '"', "'": "'", "\\": "\\"}


def zenoh_problem(exc: BaseException) -> tuple[str, tuple[int, int] | None]:
    """(problem, (line, column) or None) of a zenoh error: one line, without the Rust
    source location or the debug dump of the error value around it."""
    text = _RUST_SOURCE.sub("", str(exc))
    position = None
    serde = _SERDE_MESSAGE.search(text)
    if serde:
        loc = _SERDE_LOCATION.search(text)
        position = (int(loc[1]), int(loc[2])) if loc else None
        text = _RUST_SOURCE.sub("", re.sub(r"\\(.)", lambda m: _RUST_ESCAPES.get(m[1], m[0]),
                                           serde[1]))
    parser = _PARSER_POSITION.search(text)
    if parser:
        position = (int(parser[1]), int(parser[2]))
        problems = _PARSER_PROBLEM.findall(text)
        text = problems[-1] if problems else "syntax error"
    line = next((part.strip() for part in text.splitlines() if part.strip()), "")
    return (line.rstrip(" .!") or type(exc).__name__), position


def zenoh_message(exc: BaseException) -> str:
    """The problem a zenoh error states, in one line (:func:`zenoh_problem`)."""
    return zenoh_problem(exc)[0]


@dataclass(frozen=True)
class Keys:
    """The key expressions of run ``run``."""

    run: str

    @property
    def prefix(self) -> str:
        return f"uucv/{self.run}"

    def state(self, vehicle: int | str) -> str:
        return f"{self.prefix}/state/{vehicle}"

    @property
    def clock(self) -> str:
        return f"{self.prefix}/clock"

    @property
    def command(self) -> str:
        return f"{self.prefix}/command"

    def event(self, vehicle: int | str) -> str:
        return f"{self.prefix}/event/{vehicle}"

    @property
    def fields(self) -> str:
        return f"{self.prefix}/fields"

    def alive(self, who: str) -> str:
        """``world``, ``board`` or ``vehicle/<k>``."""
        return f"{self.prefix}/alive/{who}"

    def token(self, who: str, zid: str) -> str:
        """The liveliness token of participant ``who`` held by the session of zenoh id
        ``zid``: ``alive/<who>/<zid>``, so that two processes claiming one participant are
        two tokens, and each names its process."""
        return f"{self.alive(who)}/{zid}"

    def host(self, ids: Any) -> str:
        """The participant name of an agent host's one token, ``host/<ids>``: the vehicles
        ``ids`` (sorted) in the ``--ids`` spelling (``0-4999``, ``0,2,4-9``; commas and
        hyphens are allowed in a zenoh key chunk, which forbids only ``/*$?#``)."""
        return f"host/{format_ids(ids)}"

    def host_claim(self, key: str, n_vehicles: int) -> tuple[str, list[str]] | None:
        """The zenoh id and the participants (``vehicle/<k>``) a host token claims:
        ``alive/host/<ids>/<zid>`` claims ``ids``; ``alive/host/<ids>/<zid>/<carried>``, the
        token a host re-declares once the world dropped some of its vehicles, claims those
        of ``ids`` it still carries.  None for a key that is not a host token or whose ids
        are not in the ``--ids`` spelling of vehicles of the mission (it claims nothing)."""
        parts = str(key).removeprefix(self.alive("")).split("/")
        if parts[0] != "host" or len(parts) not in (3, 4):
            return None
        ids = token_ids(parts[1], n_vehicles)
        if ids is not None and len(parts) == 4:
            carried = token_ids(parts[3], n_vehicles)
            ids = None if carried is None else sorted(set(ids) & set(carried))
        if ids is None:
            return None
        return parts[2], [f"vehicle/{v}" for v in ids]

    def id_of(self, key: str) -> str:
        """The last path element of a key (a vehicle id on state and event keys)."""
        return str(key).rsplit("/", 1)[-1]

    def vehicle_id(self, key: str) -> int | None:
        """The vehicle id a state or event key names, or None.  Only the one spelling the
        keys are made with counts: ASCII decimal digits without leading zeros (``0``, ``3``,
        ``117``).  ``state/00003`` or ``state/\u0663`` (an Arabic-Indic three) name no
        vehicle, nor do ``state/\u00b2`` or ``event/\u2463``, which ``str.isdigit``
        accepts and ``int`` does not."""
        text = self.id_of(key)
        if not (0 < len(text) <= _MAX_ID_DIGITS and text.isascii() and text.isdigit()):
            return None
        if text[0] == "0" and text != "0":
            return None
        return int(text)

    def vehicle_of(self, key: str, kind: str = "state") -> int:
        """The vehicle id a ``kind`` (state, event) key names; anything else is a
        ``WireError`` (counted as ``sender``)."""
        vehicle = self.vehicle_id(key)
        if vehicle is None:
            raise W.WireError("sender", f"{kind} key names {self.id_of(key)[:20]!r}, not a "
                              "vehicle id")
        return vehicle


#: An agent process of this many vehicles or more (a host) holds one liveliness token for
#: all of them, ``alive/host/<ids>/<zid>``; a process of one vehicle holds that vehicle's
#: own, ``alive/vehicle/<k>/<zid>``, as it always has (docs/protocol.md, Keys).
HOST_TOKEN_FROM = 2
#: Most digits of a vehicle id on a key (the wire's sender is a u32).
_MAX_ID_DIGITS = 10
#: A vehicle id in a host token's key: ASCII decimal digits without leading zeros.
_TOKEN_ID = re.compile(r"0|[1-9][0-9]{0,9}")


def token_ids(chunk: str, n_vehicles: int) -> list[int] | None:
    """The vehicle ids of a host token's key chunk (``0-4999``, ``0,2,4-9``), or None when
    it is not exactly how :func:`uucv.runtime.spec.format_ids` spells ids of vehicles of the
    mission (``0..n_vehicles - 1``): ascending ranges, without leading zeros or spaces."""
    ids: list[int] = []
    for part in chunk.split(","):
        lo, sep, hi = part.partition("-")
        if not (_TOKEN_ID.fullmatch(lo) and (not sep or _TOKEN_ID.fullmatch(hi))):
            return None
        a = int(lo)
        b = int(hi) if sep else a
        if not (ids[-1] + 1 if ids else 0) <= a <= b < n_vehicles or (sep and a == b):
            return None
        ids.extend(range(a, b + 1))
    return ids if format_ids(ids) == chunk else None


def state_entry(keys: Keys, key: str, payload: bytes, expect: Any,
                window: tuple[int, int]) -> tuple[str, int, int, Any]:
    """A vehicle's state message as a :class:`Mailbox` entry ``("state", sender, step, msg)``;
    the sender is the vehicle its key names, the step must lie in ``window``."""
    msg = W.decode_state(payload, expect, sender=keys.vehicle_of(key), steps=window)
    return ("state", msg.sender, msg.step, msg)


def direct(callback: Callable[[Any], None]) -> Any:
    """``callback`` as a zenoh handler run on zenoh's own receiving thread.

    zenoh-python runs a plain Python callable in a new Python thread per subscriber
    (``Callback(..., indirect=True)``, its default): an agent that watches the 100 vehicles up
    its chain held 100 threads, and the 200 one-vehicle agents of a 200-abreast chain about
    8,800 (besides ~1,600 of zenoh's own).  The callbacks given here must be short and never
    block (decode, file into a mailbox)."""
    import zenoh

    return zenoh.handlers.Callback(callback, indirect=False)


def publisher(session: Any, key: str) -> Any:
    """A publisher for lock-step traffic: reliable, and blocking rather than dropping."""
    import zenoh

    return session.declare_publisher(key, congestion_control=zenoh.CongestionControl.BLOCK,
                                     reliability=zenoh.Reliability.RELIABLE)


#: :meth:`Mailbox.wait` polls every :data:`_POLL_S` s while more keys than this are missing.
_POLL_ABOVE = 64
_POLL_S = 0.002


@dataclass(frozen=True)
class SessionPut:
    """A key's puts through the session, with the lock-step publishers' congestion control
    (blocking; reliable, zenoh's default for puts): no declaration (cheap for thousands of
    keys), the same delivery."""

    session: Any
    key: str

    def put(self, payload: bytes) -> None:
        import zenoh

        self.session.put(self.key, payload, congestion_control=zenoh.CongestionControl.BLOCK)


@dataclass
class Mailbox:
    """Validated messages by (kind, sender, step), filled from callbacks; waits with timeouts.

    The first message per key is kept.  A later one with the same bytes is a re-delivery
    (counted in :attr:`duplicates`); one with other bytes is a second sender for that
    participant and instant (:attr:`second_sender`, the first such key): the payload's bytes
    are kept with the first message and compared only on a repeated key."""

    counter: W.RejectCounter
    items: dict[tuple[str, int, int], Any] = field(default_factory=dict)
    cond: threading.Condition = field(default_factory=threading.Condition)
    duplicates: int = 0
    payloads: dict[tuple[str, int, int], bytes] = field(default_factory=dict)
    second_sender: tuple[str, int, int] | None = None

    def put(self, kind: str, sender: int, step: int, msg: Any,
            payload: bytes | None = None) -> None:
        """Keep ``msg`` at (kind, sender, step) unless one is there; ``payload``: its bytes,
        compared with a later message's at that key."""
        with self.cond:
            key = (kind, sender, step)
            if key in self.items:
                if self.same_sender(key, payload, self.payloads.get(key)):
                    self.duplicates += 1
                return
            self.items[key] = msg
            if payload is not None:
                self.payloads[key] = payload
            self.cond.notify_all()

    def same_sender(self, key: tuple[str, int, int], payload: bytes | None,
                    first: bytes | None) -> bool:
        """Whether ``payload`` for ``key`` is the bytes ``first`` kept there again; if not,
        ``key`` is noted as :attr:`second_sender` (the first one) and the waits woken.
        Called with :attr:`cond` held."""
        if payload is None or first is None or payload == first:
            return True
        if self.second_sender is None:
            self.second_sender = key
        self.cond.notify_all()
        return False

    def receive(self, key_expr: str,
                decode: Callable[[], tuple[str, int, int, Any] | None],
                payload: bytes | None = None) -> None:
        """Run ``decode`` (which raises ``WireError``) and store its message, or count it;
        ``decode`` returns None for a valid message that is not for the mailbox.
        ``payload``: the message's bytes (see :meth:`put`)."""
        try:
            entry = decode()
        except W.WireError as exc:
            with self.cond:
                self.counter.reject(key_expr, exc)
            return
        if entry is not None:
            self.put(*entry, payload=payload)

    def wait(self, keys: list[tuple[str, int, int]], timeout: float,
             interrupt: Callable[[], bool] | None = None) -> dict[tuple, Any] | None:
        """The messages at ``keys`` once all have arrived; None on timeout or ``interrupt()``."""
        deadline = time.monotonic() + timeout
        missing = list(keys)
        with self.cond:
            while True:
                missing = [k for k in missing if k not in self.items]  # only shrinks
                if not missing:
                    return {k: self.items[k] for k in keys}
                left = deadline - time.monotonic()
                if left <= 0 or (interrupt is not None and interrupt()):
                    return None
                if len(missing) > _POLL_ABOVE:
                    # Many keys (an agent host's or the world's 10,000 vehicles): look again
                    # every few ms rather than on every arrival (which costs N^2 per instant).
                    self.cond.release()
                    try:
                        time.sleep(min(left, _POLL_S))
                    finally:
                        self.cond.acquire()
                else:
                    self.cond.wait(min(left, 0.05))

    def missing(self, keys: list[tuple[str, int, int]]) -> list[tuple[str, int, int]]:
        with self.cond:
            return [k for k in keys if k not in self.items]

    def drop_before(self, step: int) -> None:
        """Forget messages about steps before ``step`` (the window moved on)."""
        with self.cond:
            for key in [k for k in self.items if k[2] < step]:
                del self.items[key]
                self.payloads.pop(key, None)

    def notify(self) -> None:
        with self.cond:
            self.cond.notify_all()


class Peers:
    """Which processes of the run are alive (liveliness tokens ``alive/<who>/<zid>``, and an
    agent host's one token ``alive/host/<ids>/<zid>`` for each of its vehicles), with change
    callbacks; two processes with live tokens of one participant are a duplicate
    (:attr:`duplicate`)."""

    def __init__(self, session: Any, keys: Keys, on_change: Callable[[], None],
                 watch: tuple[str, ...] | None = None, *, n_vehicles: int = 0) -> None:
        """``watch``: the processes to follow (``("world", "board")``); None: everyone.
        ``n_vehicles``: the mission's, the ids a host token may name.

        Only the world needs every vehicle's token: a liveliness subscriber on ``alive/**``
        in every process costs each of them a callback per vehicle token, and made the
        declaration of 10,000 tokens 4x slower (2.4 ms instead of 0.6 ms each)."""
        self.keys, self.n_vehicles = keys, n_vehicles
        #: participant -> the zenoh ids of its live tokens, in the order they came (one id
        #: twice while a host replaces its token: :meth:`uucv.runtime.node.Node.declare_token`).
        self.present: dict[str, list[str]] = {}
        self.gone: set[str] = set()
        #: The first participant seen with two live tokens, and their zenoh ids.
        self.duplicate: tuple[str, tuple[str, str]] | None = None
        #: Every live token's key -> the zenoh id of its process and what it claims.
        self.claims: dict[str, tuple[str, list[str]]] = {}
        self.lock = threading.Lock()
        self.on_change = on_change
        names = ("**",) if watch is None else tuple(f"{name}/*" for name in watch)
        self.subscribers = [session.liveliness().declare_subscriber(
            keys.alive(name), self._sample, history=True) for name in names]

    def claim(self, key: str) -> tuple[str, list[str]]:
        """The zenoh id and the participants of token ``key``: each vehicle of a host token
        (:meth:`Keys.host_claim`), else the one participant the key names."""
        host = self.keys.host_claim(key, self.n_vehicles)
        if host is not None:
            return host
        who, _, zid = key.removeprefix(self.keys.alive("")).rpartition("/")
        return zid, ([] if who.startswith("host/") else [who])

    def _sample(self, sample: Any) -> None:
        import zenoh

        key = str(sample.key_expr)
        with self.lock:
            if sample.kind == zenoh.SampleKind.PUT:
                if key not in self.claims:  # once per token, however often it is told
                    self.claims[key] = self.claim(key)
                    self._hold(*self.claims[key])
            elif key in self.claims:
                self._release(*self.claims.pop(key))
        self.on_change()

    def _hold(self, zid: str, names: list[str]) -> None:
        for who in names:
            zids = self.present.setdefault(who, [])
            zids.append(zid)
            if self.duplicate is None and zid != zids[0]:
                self.duplicate = (who, (zids[0], zid))

    def _release(self, zid: str, names: list[str]) -> None:
        for who in names:
            zids = self.present.get(who, [])
            if zid in zids:
                zids.remove(zid)
            if not zids:
                self.present.pop(who, None)
                self.gone.add(who)

    def alive(self, who: str) -> bool:
        with self.lock:
            return who in self.present

    def lost(self, who: str) -> bool:
        with self.lock:
            return who in self.gone and who not in self.present

    def undeclare(self) -> None:
        for subscriber in self.subscribers:
            subscriber.undeclare()


#: A query that ends this soon (s) without an answer was not waited on: the session knew no
#: queryable for the key (none declared yet, or none this session has learnt of).
ANSWERED_AT_ONCE_S = 0.1


def query_fields(session: Any, keys: Keys, timeout: float) -> dict[str, Any]:
    """The world's field description (JSON), retried until it answers or ``timeout`` s pass.
    When none comes, the error says how many queries were sent and how many of them ended at
    once (the session knew no world to ask) rather than by waiting (a world that did not
    reply): the two have different causes."""
    deadline = time.monotonic() + timeout
    sent = at_once = 0
    while time.monotonic() < deadline:
        sent += 1
        start = time.monotonic()
        for reply in session.get(keys.fields, timeout=min(2.0, timeout)):
            if reply.ok is None:
                continue
            return field_description(keys, reply.ok.payload.to_bytes())
        at_once += time.monotonic() - start < ANSWERED_AT_ONCE_S
        time.sleep(0.05)
    raise BusError(f"no world answered on {keys.fields} within {timeout:g} s "
                   f"({sent} {'query' if sent == 1 else 'queries'}, {at_once} ended at once, "
                   "with no world known to the session; is `uucv world` running with the same "
                   "--run and endpoints?)")


def field_description(keys: Keys, payload: bytes) -> dict[str, Any]:
    """The world's field description from its reply: a JSON object, else a one-line
    :class:`BusError` naming the key (not UTF-8, not JSON, nested past the parser's depth,
    or JSON but not an object: an answer that is not the world's description)."""
    try:
        doc = json.loads(payload)
    except (ValueError, RecursionError):  # UnicodeDecodeError is a ValueError
        raise BusError(f"{keys.fields}: the world's field description is not JSON") from None
    if not isinstance(doc, dict):
        raise BusError(f"{keys.fields}: the world's field description is not a JSON object")
    return doc


def router_main(conf: Any, *, log: Callable[[str], None] | None = None,
                stop: threading.Event | None = None) -> int:
    """A plain zenoh router (``uucv router``): routes for runs on several hosts until Ctrl-C
    (or ``stop``).  Any zenoh router (``zenohd``) does the same job."""
    stop = stop or threading.Event()
    with open_session(conf):
        try:  # from the line on: Ctrl-C right after "router: up" is a normal stop too
            if log is not None:
                log("router: up")
            while not stop.wait(0.2):
                pass
        except KeyboardInterrupt:
            pass
    return 0
