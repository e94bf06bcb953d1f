"""``uucv agent MISSION --id K`` / ``--ids 0-999``: vehicles as participants on the bus.

One process hosts one vehicle (``--id``) or many (``--ids``, an agent host).  A host steps
its vehicles together over the vehicle axis with the same pure functions ``uucv sim`` runs,
while each vehicle stays its own participant on the wire: its own state and event keys, its
own liveliness token, and its leader's state taken from the bus when the leader lives in
another process (from the host's own rows, the same bits, when it lives here).  A follower
cannot tell where its leader runs.

Every vehicle fetches the field description from the world, loads its own controller and
rule files, and from then on knows the other vehicles only through their messages.
Lock-step at the guidance period (docs/protocol.md): at each guidance instant k the host
publishes each vehicle's state, waits for the world's clock of k (every vehicle alive has
reported k), the board's command of k and, in decentralized mode, the states of k of its
vehicles' leaders hosted elsewhere; then it runs :func:`agents.vehicle_step.guidance_update`
and :func:`agents.vehicle_step.control_period` through the period.

If the world or the board dies or stays silent longer than the step timeout, the vehicles
brake to a stop (their own controllers, speed command 0) instead of driving blind.  A host
that dies takes all its vehicles with it: their tokens go together and the world loses each
of them (its followers re-link, as for a single lost vehicle).

A multi-group mission runs the same way: the board's command carries every group's mode, a
vehicle of a decentralized group waits for its leader's state (its group's only), every
group's root follows its own group's plan, and a loss re-links its own group only.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from agents.formation import MODE_DECENTRALIZED
from agents.guidance import Links, links_for, small_group_members, vehicles_to_watch
from agents.rules_watch import RulesWatch
from agents.vehicle_step import (
    HEADING_CMD,
    MODE,
    SPEED_CMD,
    RulesByVehicle,
    VehicleConfig,
    VehicleRows,
    commands_at,
    control_period,
)
from uucv.engine import controller_config, initial_rows, period_steps, rules_path, vehicle_period
from uucv.runtime import bus
from uucv.runtime import wire as W
from uucv.runtime.node import Node
from uucv.runtime.spec import RunSpec, check_description, format_ids, process_age_s
from uucv.runtime.wire import edges_by_vehicle, row_report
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
#: Up to this many other vehicles' state keys are subscribed one by one; beyond, one
#: wildcard subscriber whose callback ignores the vehicles not watched.  Hosts of up to this
#: many vehicles also declare a publisher per vehicle.
KEYED_SUBSCRIPTIONS = 64


def main(conf: Any, spec: RunSpec, vehicles: int | Sequence[int], *,
         watch_rules: bool = False, log: Callable[[str], None] | None = None) -> int:
    """Run vehicle(s) ``vehicles`` of ``spec`` on the bus ``conf`` (a ``zenoh.Config``).

    Returns 0 when the run ended normally, :data:`EXIT_BRAKED` after braking to a stop (or
    when the world counted every vehicle of this process as lost).
    """
    log = log or _stderr
    check_vehicle_ids(spec, vehicles)
    with bus.open_session(conf) as session:
        agent = Agent(session, spec, vehicles, log, watch_rules=watch_rules)
        try:
            return agent.run()
        finally:
            agent.close()


def check_vehicle_ids(spec: RunSpec, vehicles: int | Sequence[int]) -> np.ndarray:
    """Sorted unique ids of ``vehicles``, checked against the mission (before joining)."""
    count = spec.mission.n_vehicles
    if not isinstance(vehicles, np.ndarray):  # Python ints (--id) may not fit in an int64
        listed = [vehicles] if isinstance(vehicles, int | np.integer) else list(vehicles)
        outside = [int(v) for v in listed if not 0 <= v < count]
        if outside:
            raise W.UucvError(f"--id: vehicle {outside[0]} is not in the mission "
                              f"(0..{count - 1})")
    ids = np.unique(np.atleast_1d(np.asarray(vehicles, dtype=np.int64)))
    bad = ids[(ids < 0) | (ids >= count)]
    if ids.size == 0 or bad.size:
        shown = int(bad[0]) if bad.size else "none"
        raise W.UucvError(f"--id: vehicle {shown} is not in the mission (0..{count - 1})")
    return ids


def _stderr(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


class Agent(Node):
    """The participants of the hosted vehicles: subscriptions, one token and one pair of
    publishers per vehicle, and the lock-step loop over all of them at once."""

    def __init__(self, session: Any, spec: RunSpec, vehicles: int | Sequence[int],
                 log: Callable[[str], None], *, watch_rules: bool = False) -> None:
        ids = check_vehicle_ids(spec, vehicles)
        name = f"vehicle {int(ids[0])}" if ids.size == 1 else f"vehicles {format_ids(ids)}"
        super().__init__(session, spec, log, name=name, watch=("world", "board"))
        self.ids = ids
        self.watch_rules = watch_rules
        self._roots = self.plan.topology.group_roots  # every group's vehicle following its plan
        self._lost_since: float | None = None
        self._first_lost: str | None = None  # "world" or "board", once one was lost
        self._lost_together = False  # both were first seen lost at once
        self._subscribe()

    # --- subscriptions --------------------------------------------------------------------

    def _subscribe(self) -> None:
        k = self.keys
        self.subscribe(k.clock, self.on_clock, direct=True)
        self.subscribe(k.command, self._on_command, direct=True)
        topo = self.plan.topology
        my_groups = np.unique(topo.group_of[self.ids])
        watched = np.union1d(
            vehicles_to_watch(topo.leaders, topo.group_roots[my_groups], self.ids),
            small_group_members(topo.group_of, self.ids))
        self.watched = frozenset(int(v) for v in watched)
        if watched.size <= KEYED_SUBSCRIPTIONS:
            for v in watched:
                self.subscribe(k.state(int(v)), self._on_state, direct=True)
        else:
            self.subscribe(k.state("*"), self._on_state, direct=True)
        # A declared publisher per vehicle costs about 1 ms to declare (10 s for a host of
        # 10,000), and saves about 1.5 us per message: big hosts put through the session.
        if self.ids.size <= KEYED_SUBSCRIPTIONS:
            self.publishers = {int(v): self.publisher(k.state(int(v))) for v in self.ids}
        else:
            self.publishers = {int(v): bus.SessionPut(self.session, k.state(int(v)))
                               for v in self.ids}

    def _on_command(self, sample: Any) -> None:
        payload = sample.payload.to_bytes()

        def decode():
            msg = W.decode_command(payload, self.expect, steps=self.window())
            return ("command", W.BOARD, msg.step, msg)

        self.mailbox.receive(str(sample.key_expr), decode)

    def _on_state(self, sample: Any) -> None:
        v = self.keys.vehicle_id(str(sample.key_expr))
        if v is not None and v not in self.watched:
            return  # a wildcard subscription: a vehicle this host never follows (or its own)
        self.file_state(sample)  # the others, a key naming no vehicle too (counted there)

    # --- the run ----------------------------------------------------------------------------

    def _start(self) -> tuple[VehicleConfig, VehicleRows]:
        doc = bus.query_fields(self.session, self.keys, self.spec.timeouts.start)
        who = (f"agent {int(self.ids[0])}" if self.ids.size == 1
               else f"agents {format_ids(self.ids)}")
        fields = Fields.from_dict(check_description(doc, self.spec, who),
                                  source=self.keys.fields)
        m = self.spec.mission
        controller = controller_config(m)
        self._load_rules()
        config = VehicleConfig(controller, self.heading_system, m.vehicle, fields, m.kernel)
        rows = initial_rows(m, self.ids, fields, controller)
        self.links_cache: dict[bytes, Links] = {}
        links_for(self.plan, np.ones(self.plan.n_vehicles, dtype=bool), self.links_cache)
        # Declared last: the world starts the run once every token is there, and by then
        # every subscription above has reached the router.
        for v in self.ids:
            self.declare_token(f"vehicle/{int(v)}")
        self.ready_age = process_age_s()
        return config, rows

    def _load_rules(self) -> None:
        """One :class:`RulesWatch` per rule file of the hosted vehicles."""
        m = self.spec.mission
        self.rule_paths = {int(v): rules_path(m, int(v)) for v in self.ids}
        self.rules = {p: RulesWatch(m, p, watching=self.watch_rules,
                                    field=_rules_field(m, p, self.rule_paths))
                      for p in dict.fromkeys(self.rule_paths.values())}
        systems = {p: w.system for p, w in self.rules.items()}  # one bound method per file
        if len(systems) == 1:
            self.heading_system = next(iter(systems.values()))
        else:
            default = systems.get(Path(m.formation.rules), next(iter(systems.values())))
            self.heading_system = RulesByVehicle(
                default, {v: systems[p] for v, p in self.rule_paths.items()})

    def run(self) -> int:
        config, rows = self._start()
        timeouts = self.spec.timeouts
        self.k = 0
        start = self.mailbox.wait([("start", W.WORLD, 0)], timeouts.start, self._boss_lost)
        if start is None:
            return self._brake(rows, config, "no start from the world")
        plan = self.plan
        trace, period_start, period_root = None, 0, int(self._roots[0])
        while True:
            heading, speed = commands_at(rows, self.k, self._roots, plan)
            self._publish_states(rows, heading, speed, trace, period_start, period_root)
            got = self.mailbox.wait([("clock", W.WORLD, self.k)], timeouts.upstream,
                                    self._boss_lost)
            if got is None:
                return self._brake(rows, config, self._stopped_waiting_for("world"))
            clock = got[("clock", W.WORLD, self.k)]
            if self.k == 0:
                self._log_start()
            if clock.end:
                return 0
            rows = self._drop_lost(rows, clock.alive)
            if rows.ids.size == 0:
                return EXIT_BRAKED
            links = links_for(self.plan, clock.alive, self.links_cache)
            got = self.mailbox.wait([("command", W.BOARD, self.k)], timeouts.upstream,
                                    self._boss_lost)
            if got is None:
                return self._brake(rows, config, self._stopped_waiting_for("board"))
            command = _as_board(got[("command", W.BOARD, self.k)])
            leader_nav = self._leader_nav(rows, links, command)
            if leader_nav is None:
                return self._brake(rows, config, self._lost_boss() or "no state of a leader")
            self._reload_rules()
            rows, trace = self._period(rows, command, leader_nav, links, config)
            period_start, period_root = self.k, links.root
            self.k += period_steps(plan, self.k)
            self._roots = links.all_roots
            self.mailbox.drop_before(self.k)

    def _period(self, rows: VehicleRows, command, leader_nav: np.ndarray, links: Links,
                config: VehicleConfig):
        """The hosted vehicles' period from the instant k (:func:`uucv.engine.vehicle_period`,
        as ``uucv sim`` steps it); the trace's yaw is that of ``links.root`` (the first
        group's), as ``uucv sim`` records it."""
        sample = np.flatnonzero(rows.ids == links.root)
        rows, trace = vehicle_period(rows, self.k, command, leader_nav, links, self.plan,
                                     config, sample_yaw=sample)
        return rows, replace(trace, root_yaw=trace.root_yaw.reshape(-1))

    def _leader_nav(self, rows: VehicleRows, links: Links, command) -> np.ndarray | None:
        """float[N, 3], each row's leader's navigation data at k, for the rows of
        decentralized groups (zeros where not read): from this host's own rows when the
        leader is here, else from its state message."""
        nav = np.zeros((rows.ids.size, 3))
        decentralized = command.vehicle_modes(self.plan.topology.group_of[rows.ids]) == (
            MODE_DECENTRALIZED)
        if not decentralized.any():
            return nav
        leads = np.where(decentralized, links.leaders[rows.ids], -1)
        here = np.searchsorted(rows.ids, leads).clip(0, rows.ids.size - 1)
        local = (leads >= 0) & (rows.ids[here] == leads)
        nav[local] = rows.dynamics[here[local]][:, [S.X, S.Y, S.YAW]]
        remote = np.flatnonzero((leads >= 0) & ~local)
        if remote.size == 0:
            return nav
        wanted = [("state", int(v), self.k) for v in np.unique(leads[remote])]
        got = self.mailbox.wait(wanted, self.spec.timeouts.step, self._boss_lost)
        if got is None:
            missing = [v for _, v, _ in self.mailbox.missing(wanted)]
            self.log(f"{self.name}: no state of leader(s) {missing[:5]} at t = "
                     f"{self.k * self.plan.dt:g} s")
            return None
        for i in remote:
            nav[i] = got[("state", int(leads[i]), self.k)].state[[S.X, S.Y, S.YAW]]
        return nav

    def _drop_lost(self, rows: VehicleRows, alive: np.ndarray) -> VehicleRows:
        """Leave out the vehicles the world counts as lost (they leave the bus)."""
        keep = alive[rows.ids]
        if keep.all():
            return rows
        for v in rows.ids[~keep]:
            self.log(f"vehicle {int(v)}: the world counts this vehicle as lost at "
                     f"t = {self.k * self.plan.dt:g} s; leaving")
            self.drop_token(f"vehicle/{int(v)}")
        return VehicleRows(rows.ids[keep], rows.dynamics[keep], rows.controller[keep],
                           rows.memory[keep])

    def _log_start(self) -> None:
        age = process_age_s()
        if age is not None and self.ready_age is not None:
            self.log(f"{self.name}: ready {self.ready_age:.3f} s after start, first "
                     f"step {age:.3f} s after start")

    def _publish_states(self, rows: VehicleRows, heading: np.ndarray, speed: np.ndarray,
                        trace, period_start: int, period_root: int) -> None:
        """Each vehicle's own state message, on its own key."""
        edges = edges_by_vehicle(trace.edges) if trace is not None else {}
        modes = rows.memory[:, MODE].astype(int)
        for i, v in enumerate(rows.ids.tolist()):
            msg = row_report(v, i, self.k, period_start, rows.dynamics[i], float(heading[i]),
                             float(speed[i]), int(modes[i]), trace, period_root, edges)
            self.publishers[v].put(W.encode_state(self.spec.key, msg))

    def _reload_rules(self) -> None:
        for path, watch in self.rules.items():
            event = watch.poll()
            if event is None:
                continue
            kind, text = event
            hosted = [v for v, p in self.rule_paths.items()
                      if p == path and f"vehicle/{v}" in self.tokens]
            for v in hosted:
                self.log(f"vehicle {v}: {text}")
                msg = W.EventMsg(v, self.k, kind, text)  # rare: no declared publisher
                bus.SessionPut(self.session, self.keys.event(v)).put(
                    W.encode_event(self.spec.key, msg))

    def _boss_lost(self) -> bool:
        """The world or the board is gone (and was gone for a moment: what they sent just
        before leaving is still taken)."""
        lost = [who for who in ("world", "board") if self.peers.lost(who)]
        if not lost:
            self._lost_since = None
            return False
        if self._first_lost is None:
            self._first_lost, self._lost_together = lost[0], len(lost) > 1
        now = time.monotonic()
        self._lost_since = self._lost_since or now
        return now - self._lost_since > LOSS_GRACE_S

    def _lost_boss(self) -> str | None:
        """Which of the world and the board is lost (its token gone), as the log says it:
        the one lost first (a world that lost the board ends the run and leaves too)."""
        lost = [who for who in ("world", "board") if self.peers.lost(who)]
        if not lost:
            return None
        if len(lost) == 1:
            return f"the {lost[0]} is lost"
        first = self._first_lost
        if first is None or self._lost_together:
            # Seen in one go (a killed board's token may reach the vehicles only with the
            # world's, when the world ends the run): the world's log says which it was.
            return "the world and the board are lost"
        return f"the {first} is lost (then the {'board' if first == 'world' else 'world'} left)"

    def _stopped_waiting_for(self, who: str) -> str:
        """Why the wait for ``who``'s message (``world``: the clock, ``board``: the command)
        ended: the process that is lost, else ``who`` silent for the upstream timeout."""
        return self._lost_boss() or (
            f"the {who} is silent (nothing for {self.spec.timeouts.upstream:g} s)")

    def _brake(self, rows: VehicleRows, config: VehicleConfig, why: str) -> int:
        """Stop the vehicles with their own controllers (speed 0, heading held)."""
        t0 = self.k * self.plan.dt
        memory = rows.memory.copy()
        memory[:, HEADING_CMD] = rows.dynamics[:, S.YAW]
        memory[:, SPEED_CMD] = 0.0
        rows = VehicleRows(rows.ids, rows.dynamics, rows.controller, memory)
        k, limit = self.k, self.k + int(round(BRAKE_LIMIT_S / self.plan.dt))
        while k < limit and np.abs(rows.dynamics[:, S.U]).max() > STOPPED_FT_S:
            rows, _ = control_period(rows, k, 10, -1, self.plan, config)
            k += 10
        self.log(f"{self.name}: {why} at t = {t0:g} s; braked to a stop in "
                 f"{(k - self.k) * self.plan.dt:g} s "
                 f"(|u| <= {np.abs(rows.dynamics[:, S.U]).max():.3f} ft/s)")
        return EXIT_BRAKED


def _rules_field(mission, path: Path, paths: dict[int, Path]) -> str:
    """The mission field that names rule file ``path`` (for its error messages)."""
    own = [v for v, p in paths.items() if p == path and v in mission.vehicle_rules]
    return f"vehicles.{own[0]}.rules" if own else "formation.rules"


def _as_board(command: W.CommandMsg):
    from agents.board_step import BoardCommand

    return BoardCommand(command.mode, command.heading, command.speed, command.dy,
                        command.modes)
