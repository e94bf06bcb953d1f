"""``uucv agent MISSION --id K`` / ``--ids 0-999``: vehicles as participants on the bus.

One process hosts one vehicle (``--id``) or many (``--ids``, an agent host).  A host steps
its vehicles together over the vehicle axis with the same pure functions ``uucv sim`` runs,
while each vehicle stays its own participant on the wire: its own state and event keys, and
its leader's state taken from the bus when the leader lives in another process (from the
host's own rows, the same bits, when it lives here).  A host holds one liveliness token that
names its vehicles (``alive/host/<ids>/<zid>``), which the world reads as each vehicle's; a
process of one vehicle holds that vehicle's own (``alive/vehicle/<k>/<zid>``).  A follower
cannot tell where its leader runs.

Every vehicle fetches the field description from the world, loads its own controller and
rule files, and from then on knows the other vehicles only through their messages.
Lock-step at the guidance period (docs/protocol.md): at each guidance instant k the host
publishes each vehicle's state, waits for the world's clock of k (every vehicle alive has
reported k), the board's command of k and, in decentralized mode, the states of k of its
vehicles' leaders hosted elsewhere; then it runs :func:`agents.vehicle_step.guidance_update`
and :func:`agents.vehicle_step.control_period` through the period.  With a ``comms:`` link
in the mission a follower takes its leader's state messages at the leader's broadcast
instants (in either mode) and puts them through :mod:`agents.comms` (delivered later, or lost
by the seeded draw) before steering on them, as ``uucv sim`` emulates it (docs/comms.md).

If the world or the board dies or stays silent longer than the step timeout, the vehicles
brake to a stop (their own controllers, speed command 0) instead of driving blind.  A host
that dies takes all its vehicles with it: its token goes and the world loses each of them
(its followers re-link, as for a single lost vehicle).

A multi-group mission runs the same way: the board's command carries every group's mode, a
vehicle of a decentralized group waits for its leader's state (its group's only), every
group's root follows its own group's plan, and a loss re-links its own group only.
"""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from agents.comms import select_rows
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
from uucv.engine import (
    BROADCAST_COLUMNS,
    controller_config,
    initial_rows,
    link_of,
    period_steps,
    rules_path,
    vehicle_period,
)
from uucv.runtime import bus
from uucv.runtime import wire as W
from uucv.runtime.node import Node
from uucv.runtime.spec import RunSpec, check_description, format_ids, process_age_s
from uucv.runtime.wire import edges_by_vehicle, row_report
from world import state as S
from world.fields import Fields

#: Exit status of a vehicle that braked to a stop because the world or the board was lost.
EXIT_BRAKED = 3
#: Exit status of a process whose vehicles the world dropped while it lived (it was silent
#: past the step timeout: stopped, frozen or cut off) and that then heard the world again.
EXIT_DROPPED = 4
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
         watch_rules: bool = False, log: Callable[[str], None] | None = None,
         threads: int = 1) -> int:
    """Run vehicle(s) ``vehicles`` of ``spec`` on the bus ``conf`` (a ``zenoh.Config``),
    their control periods stepped in ``threads`` threads (the same bits whatever the number;
    :func:`uucv.engine.threaded_control_period`).

    Returns 0 when the run ended normally, :data:`EXIT_BRAKED` after braking to a stop,
    :data:`EXIT_DROPPED` when the world dropped every vehicle of this process.
    """
    log = log or _stderr
    ids = check_vehicle_ids(spec, vehicles)
    rules = HostedRules.load(spec.mission, ids, watching=watch_rules)  # before the bus
    with bus.open_session(conf) as session:
        agent = Agent(session, spec, vehicles, log, watch_rules=watch_rules, rules=rules)
        try:
            with stepping_pool(threads) as agent.pool:
                agent.threads = threads
                return agent.run()
        finally:
            agent.close()


def stepping_pool(threads: int):
    """A pool of ``threads`` threads for the hosted vehicles' control periods, or (one thread)
    a context of None: the period stepped in the calling thread."""
    if threads > 1:
        return ThreadPoolExecutor(threads, thread_name_prefix="uucv-step")
    return contextlib.nullcontext()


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


@dataclass(frozen=True)
class HostedRules:
    """The heading rules of an agent's vehicles: each vehicle's rule file (``paths``), one
    :class:`RulesWatch` per file (``watches``) and the system the vehicle step calls
    (``system``: one for all, or per vehicle)."""

    paths: dict[int, Path]
    watches: dict[Path, RulesWatch]
    system: Any

    @classmethod
    def load(cls, mission, ids: np.ndarray, *, watching: bool = False) -> HostedRules:
        """Load (and check) every rule file of vehicles ``ids``: a broken one is the usual
        one-line error with its position, before the process touches the bus."""
        paths = {int(v): rules_path(mission, int(v)) for v in ids}
        watches = {p: RulesWatch(mission, p, watching=watching,
                                 field=_rules_field(mission, p, paths))
                   for p in dict.fromkeys(paths.values())}
        systems = {p: w.system for p, w in watches.items()}  # one bound method per file
        if len(systems) == 1:
            return cls(paths, watches, next(iter(systems.values())))
        default = systems.get(Path(mission.formation.rules), next(iter(systems.values())))
        return cls(paths, watches,
                   RulesByVehicle(default, {v: systems[p] for v, p in paths.items()}))


class Agent(Node):
    """The participants of the hosted vehicles: subscriptions, a publisher per vehicle, the
    liveliness token (the vehicle's own, or one for all of a host's), and the lock-step loop
    over all of them at once."""

    def __init__(self, session: Any, spec: RunSpec, vehicles: int | Sequence[int],
                 log: Callable[[str], None], *, watch_rules: bool = False,
                 rules: HostedRules | None = None) -> None:
        ids = check_vehicle_ids(spec, vehicles)
        rules = rules or HostedRules.load(spec.mission, ids, watching=watch_rules)
        name = f"vehicle {int(ids[0])}" if ids.size == 1 else f"vehicles {format_ids(ids)}"
        super().__init__(session, spec, log, name=name, watch=("world", "board"))
        self.ids = ids
        #: Each hosted vehicle's rule file, one watch per file, the heading system they make.
        self.rule_paths, self.rules = rules.paths, rules.watches
        self.heading_system = rules.system
        self.watch_rules = watch_rules
        #: The thread pool of the control periods (None: stepped in this thread) and the
        #: number of blocks of rows (:func:`main` sets both for the run).
        self.pool: ThreadPoolExecutor | None = None
        self.threads = 1
        self._roots = self.plan.topology.group_roots  # every group's vehicle following its plan
        self._lost_since: float | None = None
        self._first_lost: str | None = None  # "world" or "board", once one was lost
        self._lost_together = False  # both were seen lost within LOSS_GRACE_S
        #: The vehicles this process still drives (those the world has not dropped).
        self.hosted = ids
        #: The first instant whose clock counts every hosted vehicle lost, once one came:
        #: the world dropped them (and may have gone on without them).
        self.dropped_at: int | None = None
        #: Its vehicles another process holds already: then it only shows itself (the world
        #: stops the run) and stops, subscribing to nothing.
        self.held = self.held_elsewhere(self._participants())
        if not self.held:
            self._subscribe()

    def _participants(self) -> list[str]:
        return [f"vehicle/{int(v)}" for v in self.ids]

    def _token_names(self) -> list[str]:
        """The tokens this process declares: a vehicle's own (``vehicle/<k>``) for one
        vehicle, as always; one for all of a host's (``host/<ids>``), since the router
        hands the world about 2,000 token declarations a second: a host of 5,000 vehicles
        is then one declaration, not 2.5 s of them (docs/protocol.md, Start)."""
        if self.ids.size < bus.HOST_TOKEN_FROM:
            return self._participants()
        return [self.keys.host(self.ids)]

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

    def on_clock(self, sample: Any) -> None:
        """File the world's clock, as every node does; a clock that counts every vehicle of
        this process lost says the world dropped them: noted (:attr:`dropped_at`), and one
        after the window is then the world gone on without them, not a ``future`` message."""
        if self.dropped_at is not None:
            return  # the world dropped us: what it says next is not for us
        payload = sample.payload.to_bytes()

        def decode():
            lo, hi = self.window()
            msg = W.decode_clock(payload, self.expect, steps=(lo, None))
            if not msg.alive[self.hosted].any():
                self._note_dropped(msg.step)
                if msg.step > hi:
                    return None
            W.check_step(msg.step, lo, hi)
            return ("start" if msg.start else "clock", W.WORLD, msg.step, msg)

        self.mailbox.receive(str(sample.key_expr), decode, payload)

    def _note_dropped(self, step: int) -> None:
        with self.mailbox.cond:
            if self.dropped_at is None or step < self.dropped_at:
                self.dropped_at = step
            self.mailbox.cond.notify_all()

    def _on_command(self, sample: Any) -> None:
        if self.dropped_at is not None:
            return
        payload = sample.payload.to_bytes()

        def decode():
            msg = W.decode_command(payload, self.expect, steps=self.window())
            return ("command", W.BOARD, msg.step, msg)

        self.mailbox.receive(str(sample.key_expr), decode, payload)

    def _on_state(self, sample: Any) -> None:
        if self.dropped_at is not None:
            return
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
        config = VehicleConfig(controller, self.heading_system, m.vehicle, fields, m.kernel)
        rows = initial_rows(m, self.ids, fields, controller)
        #: The underwater link (``comms:``): each hosted vehicle's inbox of its leader's
        #: broadcasts, the same model ``uucv sim`` emulates, applied to the real messages.
        self.link = link_of(m, self.plan)
        self.inbox = None if self.link is None else self.link.empty_inbox(rows.ids.size)
        self.links_cache: dict[bytes, Links] = {}
        links_for(self.plan, np.ones(self.plan.n_vehicles, dtype=bool), self.links_cache)
        # Declared last: the world starts the run once every token is there, and by then
        # every subscription above has reached the router.
        self.join_as(self._token_names(), self.held)
        self.ready_age = process_age_s()
        return config, rows

    def run(self) -> int:
        if self.held:
            self.join_as(self._token_names(), self.held)  # raises DuplicateParticipant
        config, rows = self._start()
        timeouts = self.spec.timeouts
        self.k = 0
        start = self.wait([("start", W.WORLD, 0)], timeouts.start, self._stop_waiting)
        if start is None:
            return self._brake(rows, config, "no start from the world")
        plan = self.plan
        trace, period_start, period_root = None, 0, int(self._roots[0])
        while True:
            heading, speed = commands_at(rows, self.k, self._roots, plan)
            self._publish_states(rows, heading, speed, trace, period_start, period_root)
            got = self.wait([("clock", W.WORLD, self.k)], timeouts.upstream,
                                    self._stop_waiting)
            if got is None:
                return self._leave_dropped() if self.dropped_at is not None else (
                    self._brake(rows, config, self._stopped_waiting_for("world")))
            clock = got[("clock", W.WORLD, self.k)]
            if self.k == 0:
                self._log_start()
            self.note_alive(clock.alive)
            rows = self._drop_lost(rows, clock.alive)
            if rows.ids.size == 0:
                return self._leave_dropped()
            if clock.end:
                return 0
            links = links_for(self.plan, clock.alive, self.links_cache)
            got = self.wait([("command", W.BOARD, self.k)], timeouts.upstream,
                                    self._stop_waiting)
            if got is None:
                return self._leave_dropped() if self.dropped_at is not None else (
                    self._brake(rows, config, self._stopped_waiting_for("board")))
            command = _as_board(got[("command", W.BOARD, self.k)])
            heard: dict = {}
            if self.link is None:
                leader_nav = self._leader_nav(rows, links, command)
            else:
                leader_nav, heard = self._heard(rows, links)
            if leader_nav is None:
                if self.dropped_at is not None:
                    return self._leave_dropped()
                return self._brake(rows, config, self._lost_boss() or "no state of a leader")
            self._reload_rules()
            rows, trace = self._period(rows, command, leader_nav, links, config, heard)
            period_start, period_root = self.k, links.root
            self.k += period_steps(plan, self.k)
            self._roots = links.all_roots
            self.mailbox.drop_before(self.k)

    def _period(self, rows: VehicleRows, command, leader_nav: np.ndarray, links: Links,
                config: VehicleConfig, heard: dict):
        """The hosted vehicles' period from the instant k (:func:`uucv.engine.vehicle_period`,
        as ``uucv sim`` steps it); the trace's yaw is that of ``links.root`` (the first
        group's), as ``uucv sim`` records it."""
        sample = np.flatnonzero(rows.ids == links.root)
        rows, trace = vehicle_period(rows, self.k, command, leader_nav, links, self.plan,
                                     config, sample_yaw=sample, pool=self.pool,
                                     parts=self.threads, **heard)
        return rows, replace(trace, root_yaw=trace.root_yaw.reshape(-1))

    def _leader_nav(self, rows: VehicleRows, links: Links, command) -> np.ndarray | None:
        """float[N, 3], each row's leader's navigation data at k, for the rows of
        decentralized groups (zeros where not read): from this host's own rows when the
        leader is here, else from its state message."""
        decentralized = command.vehicle_modes(self.plan.topology.group_of[rows.ids]) == (
            MODE_DECENTRALIZED)
        if not decentralized.any():
            return np.zeros((rows.ids.size, 3))
        leads = np.where(decentralized, links.leaders[rows.ids], -1)
        return self._leader_states(rows, leads, [S.X, S.Y, S.YAW])

    def _leader_states(self, rows: VehicleRows, leads: np.ndarray, columns: list[int]
                       ) -> np.ndarray | None:
        """float[N, len(columns)], the state columns of each row's vehicle ``leads`` (-1:
        none, zeros) at k: from this host's own rows when it is here, else from its state
        message (waited for); None when a message did not come."""
        out = np.zeros((rows.ids.size, len(columns)))
        here = np.searchsorted(rows.ids, leads).clip(0, rows.ids.size - 1)
        local = (leads >= 0) & (rows.ids[here] == leads)
        out[local] = rows.dynamics[here[local]][:, columns]
        remote = np.flatnonzero((leads >= 0) & ~local)
        if remote.size == 0:
            return out
        wanted = [("state", int(v), self.k) for v in np.unique(leads[remote])]
        got = self.wait(wanted, self.spec.timeouts.step, self._stop_waiting)
        if got is None:
            if self.mailbox.second_sender is not None:
                return None  # the world stopped the run (the line is the world's)
            missing = [v for _, v, _ in self.mailbox.missing(wanted)]
            self.log(f"{self.name}: no state of leader(s) {missing[:5]} at t = "
                     f"{self.k * self.plan.dt:g} s")
            return None
        for i in remote:
            out[i] = got[("state", int(leads[i]), self.k)].state[columns]
        return out

    def _heard(self, rows: VehicleRows, links: Links) -> tuple[np.ndarray | None, dict]:
        """With an underwater link: the leaders' broadcasts of k (their real state messages)
        into the rows' inbox, by the link's delays and seeded losses
        (:func:`agents.comms.receive`, as ``uucv sim`` emulates it), and what each row makes
        of its leader: (navigation data, the keywords of :func:`uucv.engine.vehicle_period`)."""
        link = self.link
        leaders = links.leaders[rows.ids]
        sending = leaders >= 0
        sending[sending] = link.schedule.broadcasts(leaders[sending], self.k)
        data = self._leader_states(rows, np.where(sending, leaders, -1), BROADCAST_COLUMNS)
        if data is None:
            return None, {}
        self.inbox = link.receive(self.inbox, self.k, rows.ids, rows.dynamics[:, [S.X, S.Y]],
                                  leaders, data)
        view = link.view(self.inbox, self.k)
        return view.nav, {"silent": view.silent,
                          "silence_speed_ft_s": link.model.silence_speed_ft_s}

    def _drop_lost(self, rows: VehicleRows, alive: np.ndarray) -> VehicleRows:
        """Leave out the vehicles the world counts as lost (they leave the bus); all of them
        is :meth:`_leave_dropped`'s to say."""
        keep = alive[rows.ids]
        if keep.all():
            return rows
        dropped = rows.ids[~keep]
        if self.ids.size >= bus.HOST_TOKEN_FROM and keep.any():
            # The host's token claims only the vehicles it still carries.
            self.declare_token(self.keys.host(self.ids), carried=rows.ids[keep])
        for v in dropped:
            self.drop_token(f"vehicle/{int(v)}")
        if self.inbox is not None:
            self.inbox = select_rows(self.inbox, keep)
        self.hosted = rows.ids[keep]
        if keep.any():
            self.log(f"{_vehicles(dropped)}: the world counts {_them(dropped)} as lost at "
                     f"t = {self.k * self.plan.dt:g} s; leaving, the others go on")
        return VehicleRows(rows.ids[keep], rows.dynamics[keep], rows.controller[keep],
                           rows.memory[keep])

    def _leave_dropped(self) -> int:
        """Every vehicle of this process was dropped by the world (silent past the step
        timeout while this process lived: it was stopped, frozen or cut off): one line, and
        :data:`EXIT_DROPPED` (nothing to brake: the run is no longer theirs)."""
        step = self.k if self.dropped_at is None else self.dropped_at
        ids = self.ids
        self.log(f"{self.name}: the world dropped {_them(ids)} at t = "
                 f"{step * self.plan.dt:g} s (silent for more than --step-timeout, "
                 f"{self.spec.timeouts.step:g} s: was this process stopped?); leaving")
        for who in list(self.tokens):
            self.drop_token(who)
        return EXIT_DROPPED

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
            carried = set(self.hosted.tolist())
            hosted = [v for v, p in self.rule_paths.items() if p == path and v in carried]
            for v in hosted:
                self.log(f"vehicle {v}: {text}")
                msg = W.EventMsg(v, self.k, kind, text)  # rare: no declared publisher
                bus.SessionPut(self.session, self.keys.event(v)).put(
                    W.encode_event(self.spec.key, msg))

    def _stop_waiting(self) -> bool:
        """Whether a wait ends early: the world dropped this process's vehicles, or the
        world or the board is lost (:meth:`_boss_lost`)."""
        return self.dropped_at is not None or self._boss_lost()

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
        if now - self._lost_since <= LOSS_GRACE_S:
            return False
        # Both gone within the grace: one cause that this process cannot tell apart (the
        # world is the vehicles' router: its end takes the board's token with it, in either
        # order); the world's log says which it was.
        self._lost_together = self._lost_together or len(lost) > 1
        return True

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


def _vehicles(ids: np.ndarray) -> str:
    """``vehicle 3`` or ``vehicles 2-3`` (log lines)."""
    return f"vehicle {int(ids[0])}" if ids.size == 1 else f"vehicles {format_ids(ids)}"


def _them(ids: np.ndarray) -> str:
    return "this vehicle" if ids.size == 1 else "these vehicles"


def _rules_field(mission, path: Path, paths: dict[int, Path]) -> str:
    """The mission field that names rule file ``path`` (for its error messages)."""
    own = [v for v, p in paths.items() if p == path and v in mission.vehicle_rules]
    return f"vehicles.{own[0]}.rules" if own else "formation.rules"


def _as_board(command: W.CommandMsg):
    from agents.board_step import BoardCommand

    return BoardCommand(command.mode, command.heading, command.speed, command.dy,
                        command.modes)
