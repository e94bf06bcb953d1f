"""``uucv board MISSION``: the central command control board as its own process.

At each guidance instant k it waits for the world's clock of k (which lists the vehicles still
alive), reads their states of k, runs :func:`agents.board_step.board_step` (eq. 3.1-3.5 and
the switch rule; the same function ``uucv sim`` runs) and publishes its command of k.  After
the switch the command only says "decentralized" (the vehicles still wait for it: it is how
they know the board is there).

A multi-group mission: every group has its own mode (``board_step`` on all groups at once,
as ``uucv sim``), the command carries every group's mode, and the board reads the states of
the vehicles of the groups still centralized only (the others' are not decoded: once every
group is decentralized the board reads no state at all and its command has no rows).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

import numpy as np

from agents.board_step import board_step, initial_modes
from agents.formation import MODE_CENTRALIZED, MODE_DECENTRALIZED
from agents.guidance import links_for
from uucv.engine import period_steps
from uucv.runtime import bus
from uucv.runtime import wire as W
from uucv.runtime.node import Node
from uucv.runtime.spec import RunSpec, check_description
from world import state as S

#: Exit status when the world was lost (the run could not finish).
EXIT_WORLD_LOST = 3


def main(conf: Any, spec: RunSpec, *, log: Callable[[str], None] | None = None) -> int:
    """Run the board of ``spec`` on the bus ``conf`` (a ``zenoh.Config``)."""
    log = log or (lambda text: print(text, file=sys.stderr, flush=True))
    with bus.open_session(conf) as session:
        board = Board(session, spec, log)
        try:
            return board.run()
        finally:
            board.close()


class Board(Node):
    """The board node: reads the centralized vehicles' states, publishes its command."""

    def __init__(self, session: Any, spec: RunSpec, log: Callable[[str], None]) -> None:
        super().__init__(session, spec, log, name="board", watch=("world",))
        held = self.held_elsewhere(["board"])
        if held:  # a second board: it shows itself (the world stops the run) and stops
            self.join_as(["board"], held)
        #: bool[N], the vehicles whose states the board still reads (centralized groups).
        self.reading = np.ones(self.plan.n_vehicles, dtype=bool)
        self.subscribe(self.keys.clock, self.on_clock)
        self.subscribe(self.keys.state("*"), self._on_state)
        self.command = self.publisher(self.keys.command)
        # The links with everyone alive, before joining (at 10,000 vehicles not free).
        self.links_cache: dict[bytes, object] = {}
        links_for(self.plan, np.ones(self.plan.n_vehicles, dtype=bool), self.links_cache)
        # Joins only a world of the same configuration (one line naming what differs).
        check_description(bus.query_fields(session, self.keys, spec.timeouts.start), spec,
                          "board")
        self.join_as(["board"], [])

    def _on_state(self, sample: Any) -> None:
        v = self.keys.vehicle_id(str(sample.key_expr))
        if v is not None and v < self.reading.size and not self.reading[v]:
            return  # a vehicle of a decentralized group: the board no longer reads it
        self.file_state(sample)  # the others, a key naming no vehicle too (counted there)

    def _world_lost(self) -> bool:
        return self.peers.lost("world")

    def run(self) -> int:
        plan, timeouts = self.plan, self.spec.timeouts
        if self.wait([("start", W.WORLD, 0)], timeouts.start, self._world_lost) is None:
            self.log("board: no start from the world")
            return EXIT_WORLD_LOST
        mode = initial_modes(plan)
        group = plan.topology.group_of
        nav = np.zeros((plan.n_vehicles, 3))
        while True:
            got = self.wait([("clock", W.WORLD, self.k)], timeouts.upstream,
                                    self._world_lost)
            if got is None:
                why = ("lost" if self._world_lost() else
                       f"silent (nothing for {timeouts.upstream:g} s)")
                self.log(f"board: the world is {why} at t = {self.k * plan.dt:g} s")
                return EXIT_WORLD_LOST
            clock = got[("clock", W.WORLD, self.k)]
            if clock.end:
                return 0
            self.note_alive(clock.alive)
            alive = np.flatnonzero(clock.alive & self.reading)
            keys = [("state", int(v), self.k) for v in alive]
            got = self.wait(keys, timeouts.step, self._world_lost)
            if got is None:
                t = self.k * plan.dt
                self.log(f"board: the world is lost at t = {t:g} s" if self._world_lost()
                         else f"board: vehicle states of t = {t:g} s missing")
                return EXIT_WORLD_LOST
            for (_, v, _), msg in got.items():
                nav[v] = msg.state[[S.X, S.Y, S.YAW]]
            links = links_for(plan, clock.alive, self.links_cache)
            command = board_step(mode, nav, links, self.k, plan)
            mode = command.mode if command.modes is None else command.modes
            self.reading = np.asarray(mode)[group] == MODE_CENTRALIZED if np.ndim(mode) else (
                np.full(plan.n_vehicles, mode == MODE_CENTRALIZED))
            self.command.put(W.encode_command(self.spec.key, W.CommandMsg(
                self.k, command.mode, command.heading, command.speed, command.dy,
                command.modes), table=command.mode != MODE_DECENTRALIZED))
            self.k += period_steps(plan, self.k)
            self.mailbox.drop_before(self.k)
