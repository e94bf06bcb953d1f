"""The base of the three kinds of process of a distributed run: the world, the board, an agent.

A :class:`Node` owns what every process on the bus has, in the spirit of rclpy's ``Node``: the
zenoh session it was given, the run's key expressions, a :class:`~uucv.runtime.bus.Mailbox`
that the subscriber callbacks fill with validated messages, the liveliness of the processes it
watches (:class:`~uucv.runtime.bus.Peers`), its own liveliness tokens, and everything it
declared, undeclared in :meth:`Node.close`.  The nodes themselves (``world.node``,
``agents.board_node``, ``agents.node``) only add their subscriptions and their lock-step loop.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from agents.guidance import Plan
from uucv.runtime import bus
from uucv.runtime import wire as W
from uucv.runtime.spec import RunSpec, format_ids

#: A process checks at most this many of its participants' own tokens for another holder
#: before joining (one query each, besides one for every host's token); a bigger agent
#: host's rivals of one vehicle are the world's to see.
CHECKED_TOKENS = 64


class Node:
    """A participant of run ``spec`` on ``session``.

    Attributes:
        name: how the node names itself in log lines (``world``, ``board``, ``vehicle 3``).
        k: the control step of the lock-step instant the node is at.
    """

    def __init__(self, session: Any, spec: RunSpec, log: Callable[[str], None], *, name: str,
                 watch: tuple[str, ...] | None) -> None:
        """``watch``: the processes whose liveliness this node follows (None: every one)."""
        self.session, self.spec, self.log, self.name = session, spec, log, name
        self.keys = bus.Keys(spec.run)
        self.plan = Plan.from_mission(spec.mission)
        self.expect = spec.expect()
        self.mailbox = bus.Mailbox(W.RejectCounter(log))
        self.k = 0
        #: The vehicles the run has dropped (the world's losses, the clock's flags): a state
        #: from one of them (a stopped process that resumed) is no longer the run's.
        self.vehicles_lost: frozenset[int] = frozenset()
        self.peers = bus.Peers(session, self.keys, self.mailbox.notify, watch=watch,
                               n_vehicles=spec.mission.n_vehicles)
        self.tokens: dict[str, Any] = {}
        self._declared: list[Any] = []
        #: This process's zenoh id, in its liveliness tokens' keys (``alive/<who>/<zid>``).
        self.zid = str(session.info.zid())

    # --- declarations ---------------------------------------------------------------------

    def subscribe(self, key: str, callback: Callable[[Any], None], *,
                  direct: bool = False) -> None:
        """Subscribe ``callback`` to ``key``; ``direct``: run it on zenoh's own thread
        (:func:`uucv.runtime.bus.direct`: short callbacks that never block)."""
        handler = bus.direct(callback) if direct else callback
        self._declared.append(self.session.declare_subscriber(key, handler))

    def serve(self, key: str, callback: Callable[[Any], None]) -> None:
        """Answer queries on ``key`` with ``callback``."""
        self._declared.append(self.session.declare_queryable(key, callback))

    def publisher(self, key: str) -> Any:
        """A lock-step publisher on ``key`` (:func:`uucv.runtime.bus.publisher`)."""
        publisher = bus.publisher(self.session, key)
        self._declared.append(publisher)
        return publisher

    def declare_token(self, who: str, *, carried: Any = None) -> None:
        """This node's liveliness token for ``who`` (``world``, ``board``, ``vehicle/<k>``,
        or an agent host's ``host/<ids>``), named with its zenoh id: the others see it go
        when the process dies, and the world sees a second process claiming ``who`` as a
        second token.

        ``carried``: the vehicle ids a host still carries (the world dropped the others):
        its token is replaced by ``alive/host/<ids>/<zid>/<carried>``, the new one declared
        before the old one is undeclared, so that the world never sees those vehicles
        without a token (nor twice: both are this process's)."""
        key = self.keys.token(who, self.zid)
        if carried is not None:
            key += f"/{format_ids(carried)}"
        old = self.tokens.get(who)
        self.tokens[who] = self.session.liveliness().declare_token(key)
        if old is not None:
            old.undeclare()

    def held_elsewhere(self, names: list[str]) -> list[tuple[str, str]]:
        """The participants of ``names`` whose token another live process holds already,
        each with that process's zenoh id: asked of the bus (a liveliness query each, for
        up to :data:`CHECKED_TOKENS` names, a bigger agent host's single-vehicle rivals
        being the world's to see; and one query for the agent hosts' tokens of vehicles)."""
        held = self._held_by_hosts(names) if any(
            who.startswith("vehicle/") for who in names) else {}
        if len(names) <= CHECKED_TOKENS:
            for who in names:
                if who not in held and (zid := self._held_by_another(who)):
                    held[who] = zid
        return [(who, held[who]) for who in names if who in held]

    def _held_by_hosts(self, names: list[str]) -> dict[str, str]:
        """The participants of ``names`` that another live agent host's token claims, with
        its zenoh id (one liveliness query, ``alive/host/**``)."""
        wanted, held = set(names), {}
        n = self.spec.mission.n_vehicles
        for reply in self.session.liveliness().get(self.keys.alive("host/**"), timeout=2.0):
            claim = None if reply.ok is None else self.keys.host_claim(
                str(reply.ok.key_expr), n)
            if claim is not None and claim[0] != self.zid:
                for who in wanted.intersection(claim[1]):
                    held.setdefault(who, claim[0])
        return held

    def join_as(self, names: list[str], held: list[tuple[str, str]]) -> None:
        """Declare the tokens ``names`` (participants, or an agent host's one token
        ``host/<ids>``).  When some participants were ``held`` by another process
        (:meth:`held_elsewhere`) they are declared all the same, so that the world
        sees them twice and stops the run; this process then waits for the world to go (at
        most the step timeout) and stops with :class:`uucv.runtime.bus.DuplicateParticipant`,
        naming both processes."""
        for who in names:
            self.declare_token(who)
        if not held:
            return
        self.wait_for_the_world_to_go()
        who, first = held[0]
        raise bus.DuplicateParticipant(who, (first, self.zid))

    def wait_for_the_world_to_go(self) -> None:
        """Wait (at most the step timeout) for the world to leave: it stops the run on a
        fault it sees too, and writes what it recorded."""
        deadline = time.monotonic() + self.spec.timeouts.step
        with self.mailbox.cond:
            while not self.peers.lost("world") and time.monotonic() < deadline:
                self.mailbox.cond.wait(0.05)

    def _held_by_another(self, who: str) -> str | None:
        """The zenoh id of another live process holding ``who``'s token, if any (a
        liveliness query: the tokens there now)."""
        prefix = self.keys.token(who, "")
        for reply in self.session.liveliness().get(self.keys.token(who, "*"), timeout=2.0):
            if reply.ok is not None:
                zid = str(reply.ok.key_expr).removeprefix(prefix)
                if zid != self.zid:
                    return zid
        return None

    def drop_token(self, who: str) -> None:
        token = self.tokens.pop(who, None)
        if token is not None:
            token.undeclare()

    # --- messages -------------------------------------------------------------------------

    def note_alive(self, alive: np.ndarray) -> None:
        """The clock's alive flags (bool[N]): the vehicles not alive are dropped."""
        if not alive.all():
            self.vehicles_lost = frozenset(np.flatnonzero(~alive).tolist())

    def window(self) -> tuple[int, int]:
        """The steps a message may be about now: this instant's to the next one's."""
        return self.k, self.k + self.plan.steps_per_guidance

    def on_clock(self, sample: Any) -> None:
        """File the world's clock (or its start) into the mailbox."""
        payload = sample.payload.to_bytes()

        def decode():
            msg = W.decode_clock(payload, self.expect, steps=self.window())
            return ("start" if msg.start else "clock", W.WORLD, msg.step, msg)

        self.mailbox.receive(str(sample.key_expr), decode, payload)

    def file_state(self, sample: Any) -> None:
        """File a vehicle's state message into the mailbox (its key names the sender)."""
        key = str(sample.key_expr)
        if self.vehicles_lost and self.keys.vehicle_id(key) in self.vehicles_lost:
            return  # a dropped vehicle's late state: ignored, not counted
        payload = sample.payload.to_bytes()
        self.mailbox.receive(key, lambda: bus.state_entry(self.keys, key, payload, self.expect,
                                                          self.window()), payload)

    def wait(self, keys: list[tuple[str, int, int]], timeout: float,
             interrupt: Callable[[], bool] | None = None) -> dict[tuple, Any] | None:
        """:meth:`uucv.runtime.bus.Mailbox.wait`, ended early by a second sender
        (:meth:`check_senders`: None once the world stopped the run)."""
        def stop() -> bool:
            return self.mailbox.second_sender is not None or (
                interrupt is not None and interrupt())

        got = self.mailbox.wait(keys, timeout, stop)
        return None if self.check_senders() else got

    def check_senders(self) -> bool:
        """Whether two different messages came for one participant and instant.  Then the
        world is waited for (at most the step timeout): it reads the states, the commands
        and the events too, stops the run, records it and says the one line, and this
        process sees it leave (True).  A second sender the world cannot see (a forged
        clock) raises :class:`uucv.runtime.bus.SecondSender` here (naming that
        participant's own process where this node follows its token)."""
        if self.mailbox.second_sender is None:
            return False
        error = self.second_sender_error()
        self.wait_for_the_world_to_go()
        if not self.peers.lost("world"):
            raise error
        return True

    def second_sender_error(self) -> bus.SecondSender:
        kind, sender, step = self.mailbox.second_sender
        who = bus.sender_participant(kind, sender)
        with self.peers.lock:
            zids = self.peers.present.get(who, [])
            return bus.SecondSender(who, step * self.plan.dt, zids[0] if zids else None)

    def reject(self, key: str, error: W.WireError) -> None:
        """Count a message that failed its checks (it is dropped)."""
        with self.mailbox.cond:
            self.mailbox.counter.reject(key, error)

    # --- the end --------------------------------------------------------------------------

    def close(self) -> None:
        """Undeclare everything before the session closes; report rejected messages."""
        if self.mailbox.counter.total:
            self.log(f"{self.name}: rejected messages: {self.mailbox.counter.counts}")
        for entity in [*self.tokens.values(), *self._declared]:
            entity.undeclare()
        self.tokens.clear()
        self._declared.clear()
        self.peers.undeclare()
