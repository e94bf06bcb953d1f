"""``uucv agent MISSION --id K``: one vehicle as its own process on the bus.

The vehicle fetches the field description from the world, loads its own controller and rule
files, and from then on knows the other vehicles only through their messages.  Lock-step at
the guidance period (docs/protocol.md): at each guidance instant k it publishes its state,
waits for the world's clock of k (every vehicle alive has reported k), the board's command of
k and, in decentralized mode, its leader's state of k; then it runs
:func:`agents.vehicle_step.guidance_update` and :func:`agents.vehicle_step.control_period`
(the same functions ``uucv sim`` runs) through the period.

If the world or the board dies or stays silent longer than the step timeout, the vehicle
brakes to a stop (its own controller, speed command 0) instead of driving blind.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from agents.guidance import MODE_DECENTRALIZED, Links, Plan, relink
from agents.rules_watch import RulesWatch
from agents.setup import controller_config, initial_rows, rules_path
from agents.vehicle_step import (
    HEADING_CMD,
    MODE,
    SPEED_CMD,
    VehicleConfig,
    VehicleRows,
    commands_at,
    control_period,
    guidance_update,
)
from uucv_common import bus
from uucv_common import wire as W
from uucv_common.runtime import RunSpec, check_description, process_age_s, state_message
from world import state as S
from world.fields import Fields

#: Exit status of a vehicle that braked to a stop because the world or the board was lost.
EXIT_BRAKED = 3
#: Brake for at most this long (simulated), s.
BRAKE_LIMIT_S = 30.0
#: Speed under which a braking vehicle counts as stopped, ft/s.
STOPPED_FT_S = 0.02
#: How long a lost world or board's last messages are still waited for, s.
LOSS_GRACE_S = 0.3


def main(conf: Any, spec: RunSpec, vehicle: int, *, watch_rules: bool = False,
         log: Callable[[str], None] | None = None) -> int:
    """Run vehicle ``vehicle`` of ``spec`` on the bus ``conf`` (a ``zenoh.Config``).

    Returns 0 when the run ended normally, :data:`EXIT_BRAKED` after braking to a stop.
    """
    log = log or _stderr
    check_vehicle_id(spec, vehicle)
    with bus.open_session(conf) as session:
        agent = Agent(session, spec, vehicle, log, watch_rules=watch_rules)
        try:
            return agent.run()
        finally:
            agent.close()


def check_vehicle_id(spec: RunSpec, vehicle: int) -> None:
    count = spec.mission.formation.count
    if not 0 <= vehicle < count:
        raise W.UucvError(f"--id: vehicle {vehicle} is not in the mission (0..{count - 1})")


def _stderr(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


class Agent:
    """The vehicle's participant on the bus: subscriptions, liveliness and the lock-step loop."""

    def __init__(self, session: Any, spec: RunSpec, vehicle: int, log: Callable[[str], None],
                 *, watch_rules: bool = False) -> None:
        check_vehicle_id(spec, vehicle)
        self.session, self.spec, self.id, self.log = session, spec, vehicle, log
        self.keys = bus.Keys(spec.run)
        self.plan = Plan.from_mission(spec.mission)
        self.expect = spec.expect()
        self.mailbox = bus.Mailbox(W.RejectCounter(log))
        self.watch_rules = watch_rules
        self.k = 0
        self._root = self.plan.topology.leader  # the vehicle following the plan
        self._lost_since: float | None = None
        self._declared: list[Any] = []
        self.peers = bus.Peers(session, self.keys, self.mailbox.notify)
        self._subscribe()
        self.token = None

    # --- subscriptions --------------------------------------------------------------------

    def _subscribe(self) -> None:
        s, k = self.session, self.keys
        self._declared.append(s.declare_subscriber(k.clock, self._on_clock))
        self._declared.append(s.declare_subscriber(k.command, self._on_command))
        # The vehicle's chain up to the group leader: whom it may have to follow.
        topo = self.plan.topology
        chain = [int(topo.leaders[self.id])] if topo.leaders[self.id] >= 0 else []
        while chain and topo.leaders[chain[-1]] >= 0:
            chain.append(int(topo.leaders[chain[-1]]))
        others = set(chain) | {v for v in range(self.plan.n_vehicles) if v != self.id
                               and self._may_lead(v)}
        for v in sorted(others):
            self._declared.append(s.declare_subscriber(k.state(v), self._on_state))
        self.publisher = bus.publisher(s, k.state(self.id))
        self.event_publisher = bus.publisher(s, k.event(self.id))
        self._declared += [self.publisher, self.event_publisher]

    def _may_lead(self, v: int) -> bool:
        """Vehicles that can become this one's leader: ancestors, and the group leader's
        followers (one of them is promoted if the group leader is lost)."""
        topo = self.plan.topology
        return int(topo.leaders[v]) == topo.leader or v == topo.leader

    def _window(self) -> tuple[int, int]:
        return self.k, self.k + self.plan.steps_per_guidance

    def _on_clock(self, sample: Any) -> None:
        key = str(sample.key_expr)
        payload = sample.payload.to_bytes()

        def decode():
            msg = W.decode_clock(payload, self.expect, steps=self._window())
            return ("start" if msg.start else "clock", W.WORLD, msg.step, msg)

        self.mailbox.receive(key, decode)

    def _on_command(self, sample: Any) -> None:
        key = str(sample.key_expr)
        payload = sample.payload.to_bytes()

        def decode():
            msg = W.decode_command(payload, self.expect, steps=self._window())
            return ("command", W.BOARD, msg.step, msg)

        self.mailbox.receive(key, decode)

    def _on_state(self, sample: Any) -> None:
        key = str(sample.key_expr)
        payload = sample.payload.to_bytes()

        def decode():
            sender = _vehicle_of(self.keys.id_of(key))
            msg = W.decode_state(payload, self.expect, sender=sender, steps=self._window())
            return ("state", msg.sender, msg.step, msg)

        self.mailbox.receive(key, decode)

    # --- the run ----------------------------------------------------------------------------

    def _start(self) -> tuple[VehicleConfig, VehicleRows]:
        doc = bus.query_fields(self.session, self.keys, self.spec.timeouts.start)
        fields = Fields.from_dict(check_description(doc, self.spec, self.keys.fields),
                                  source=self.keys.fields)
        m = self.spec.mission
        controller = controller_config(m)
        own = self.id in m.vehicle_rules
        self.rules = RulesWatch(m, rules_path(m, self.id), watching=self.watch_rules,
                                field=f"vehicles.{self.id}.rules" if own else "formation.rules")
        config = VehicleConfig(controller, self.rules.system, m.vehicle, fields)
        rows = initial_rows(m, np.array([self.id]), fields, controller)
        # Declared last: the world starts the run once every token is there, and by then
        # every subscription above has reached the router.
        self.token = self.session.liveliness().declare_token(
            self.keys.alive(f"vehicle/{self.id}"))
        self.ready_age = process_age_s()
        return config, rows

    def run(self) -> int:
        config, rows = self._start()
        timeouts = self.spec.timeouts
        self.k = 0
        start = self.mailbox.wait([("start", W.WORLD, 0)], timeouts.start, self._boss_lost)
        if start is None:
            return self._brake(rows, config, "no start from the world")
        plan, total = self.plan, self.plan.n_steps
        trace, period_start = None, 0
        links_cache: dict[bytes, Links] = {}
        while True:
            heading, speed = commands_at(rows, self.k, self._root, plan)
            self._publish_state(rows, heading[0], speed[0], trace, period_start)
            got = self.mailbox.wait([("clock", W.WORLD, self.k)], timeouts.upstream,
                                    self._boss_lost)
            if got is None:
                return self._brake(rows, config, "the world is lost or silent")
            clock = got[("clock", W.WORLD, self.k)]
            if self.k == 0:
                self._log_start()
            if clock.end:
                return 0
            if not clock.alive[self.id]:
                self.log(f"vehicle {self.id}: the world counts this vehicle as lost at "
                         f"t = {self.k * plan.dt:g} s; leaving")
                return EXIT_BRAKED
            links = self._links(clock.alive, links_cache)
            got = self.mailbox.wait([("command", W.BOARD, self.k)], timeouts.upstream,
                                    self._boss_lost)
            if got is None:
                return self._brake(rows, config, "the board is lost or silent")
            command = got[("command", W.BOARD, self.k)]
            leader_nav = np.zeros((1, 3))
            lead = int(links.leaders[self.id])
            if command.mode == MODE_DECENTRALIZED and lead >= 0:
                got = self.mailbox.wait([("state", lead, self.k)], timeouts.step,
                                        self._boss_lost)
                if got is None:
                    return self._brake(rows, config, f"no state of leader {lead}")
                leader_nav = got[("state", lead, self.k)].state[[S.X, S.Y, S.YAW]][None, :]
            self._reload_rules(config)
            memory = guidance_update(rows, leader_nav, links, _as_board(command), self.k, plan,
                                     self.rules.system)
            rows = VehicleRows(rows.ids, rows.dynamics, rows.controller, memory)
            n = min(plan.steps_per_guidance, total - self.k)
            rows, trace = control_period(rows, self.k, n, links.root, plan, config)
            period_start, self.k = self.k, self.k + n
            self._root = links.root
            self.mailbox.drop_before(self.k)

    def _log_start(self) -> None:
        age = process_age_s()
        if age is not None and self.ready_age is not None:
            self.log(f"vehicle {self.id}: ready {self.ready_age:.3f} s after start, first "
                     f"step {age:.3f} s after start")

    def _links(self, alive: np.ndarray, cache: dict[bytes, Links]) -> Links:
        key = alive.tobytes()
        if key not in cache:
            cache[key] = relink(self.plan.topology, alive, self.plan.params.desired_spacing_ft)
        return cache[key]

    def _publish_state(self, rows: VehicleRows, heading: float, speed: float, trace,
                       period_start: int) -> None:
        msg = state_message(self.id, self.k, period_start, rows.dynamics[0], heading, speed,
                            int(rows.memory[0, MODE]), trace)
        self.publisher.put(W.encode_state(self.spec.key, msg))

    def _reload_rules(self, config: VehicleConfig) -> None:
        event = self.rules.poll()
        if event is None:
            return
        kind, text = event
        self.log(f"vehicle {self.id}: {text}")
        msg = W.EventMsg(self.id, self.k, kind, text)
        self.event_publisher.put(W.encode_event(self.spec.key, msg))

    def _boss_lost(self) -> bool:
        """The world or the board is gone (and was gone for a moment: what they sent just
        before leaving is still taken)."""
        if not (self.peers.lost("world") or self.peers.lost("board")):
            self._lost_since = None
            return False
        now = time.monotonic()
        self._lost_since = self._lost_since or now
        return now - self._lost_since > LOSS_GRACE_S

    def _brake(self, rows: VehicleRows, config: VehicleConfig, why: str) -> int:
        """Stop the vehicle with its own controller (speed 0, heading held)."""
        t0 = self.k * self.plan.dt
        memory = rows.memory.copy()
        memory[:, HEADING_CMD] = rows.dynamics[:, S.YAW]
        memory[:, SPEED_CMD] = 0.0
        rows = VehicleRows(rows.ids, rows.dynamics, rows.controller, memory)
        k, limit = self.k, self.k + int(round(BRAKE_LIMIT_S / self.plan.dt))
        while k < limit and abs(rows.dynamics[0, S.U]) > STOPPED_FT_S:
            rows, _ = control_period(rows, k, 10, -1, self.plan, config)
            k += 10
        self.log(f"vehicle {self.id}: {why} at t = {t0:g} s; braked to a stop in "
                 f"{(k - self.k) * self.plan.dt:g} s (u = {rows.dynamics[0, S.U]:.3f} ft/s)")
        return EXIT_BRAKED

    def close(self) -> None:
        """Undeclare everything before the session closes."""
        if self.mailbox.counter.total:
            self.log(f"vehicle {self.id}: rejected messages: {self.mailbox.counter.counts}")
        for entity in [self.token, *self._declared]:
            if entity is not None:
                entity.undeclare()
        self.peers.undeclare()


def _vehicle_of(text: str) -> int:
    if not text.isdigit():
        raise W.WireError("sender", f"state key names {text[:20]!r}, not a vehicle id")
    return int(text)


def _as_board(command: W.CommandMsg):
    from agents.board_step import BoardCommand

    return BoardCommand(command.mode, command.heading, command.speed, command.dy)
