"""``uucv world MISSION``: the world process of a distributed run.

It builds the terrain and friction fields from the mission's seeds and serves their
description to the agents (a queryable), owns the clock, subscribes to every vehicle's state
and writes the same ``trajectories.csv``, ``summary.json`` and figures as ``uucv sim``, and
the rerun recording.  The clock, at each guidance instant k: once every vehicle still alive
has reported its state of k, publish "clock k" with the alive flags (docs/protocol.md).

A vehicle whose liveliness token disappears (its process exited or its connection closed)
or that stays silent longer than the step timeout (a hung or stopped process) is lost: an
event in the record, and the clock's alive flags tell the others, whose followers re-link up
the chain.
"""

from __future__ import annotations

import contextlib
import json
import os
import select
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agents.board_step import initial_modes
from uucv.engine import heard_log, period_steps
from uucv.record.collect import RunRecord
from uucv.runtime import bus
from uucv.runtime import wire as W
from uucv.runtime.configuration import configuration_digest
from uucv.runtime.node import Node
from uucv.runtime.spec import RunSpec, describe_run
from uucv_common.files import write_text_atomic
from uucv_common.interrupts import (
    interrupted_by,
    interrupted_status,
    interrupts_deferred,
    sigterm_as_interrupt,
)

#: Exit status when the run could not finish (the board was lost, no vehicle left).
EXIT_INCOMPLETE = 3
#: Why a vehicle whose liveliness token went away is lost.  That is all the world can know:
#: a process that exits or is killed closes its connection (its tokens go at once), and so
#: does a connection cut; a stopped or frozen one keeps its token (the bus's lease is longer
#: than the step timeout, ``uucv.runtime.spec.Timeouts.lease``) and is lost as silent.
LEFT_THE_BUS = "its process left the bus (it exited, or its connection closed)"


@dataclass(frozen=True)
class WorldOutput:
    """What the world writes at the end of the run."""

    out: Path
    figures: bool = True
    rrd: Path | None = None
    #: The URLs of the rerun viewers the run is streamed to, live (each checked before the
    #: run: ``world.live.spawn_viewer``, ``world.live.check_viewer_url``).
    viewers: tuple[str, ...] = ()
    #: Replace files in ``out`` that no uucv run wrote (``--force``, uucv.record.folder).
    force: bool = False
    #: The run's processes, role -> pid, for runtime.json (the launcher's table: see
    #: :func:`read_process_table`); None: this process only.
    processes: Callable[[], dict[str, int]] | None = None
    #: The names of a keystore the launcher made in ``out`` (``uucv run --secure``): the
    #: manifest names them with the run's files.
    keystore: tuple[str, ...] = ()

    def names(self) -> tuple[str, ...]:
        """The file names the world may write into ``out``."""
        from uucv.record.files import run_outputs

        inside = (self.rrd is not None and
                  self.rrd.parent.resolve() == Path(self.out).resolve())
        return (*run_outputs(figures=self.figures, rrd=False, runtime=True),
                *((self.rrd.name,) if inside else ()), *self.keystore)


def main(conf: Any, spec: RunSpec, output: WorldOutput, *,
         progress: Callable[[int, int], None] | None = None,
         log: Callable[[str], None] | None = None, realtime: float | None = None) -> int:
    """Run the world of ``spec`` on the bus ``conf``; returns 0, 130 (Ctrl-C), 143
    (SIGTERM: handled like Ctrl-C, what was recorded is written) or 3.  A participant that
    joined twice stops the run: what was recorded is written, then
    :class:`uucv.runtime.bus.DuplicateParticipant` is raised (``uucv: ...``, exit 2).

    ``realtime``: pace the clock to the wall clock, ``realtime`` simulated seconds per second
    (the same messages, only later); None runs as fast as the machine allows.
    """
    from uucv.record.folder import check_not_input, output_folder

    inputs = spec.mission.input_files
    if output.rrd is not None:
        check_not_input(output.rrd, inputs, "--rrd")
    with sigterm_as_interrupt() as caught:
        try:
            with output_folder(output.out, command="world", outputs=output.names(),
                               inputs=inputs, force=output.force) as folder:
                return _run_into(folder, conf, spec, output, progress, log, realtime, caught)
        except KeyboardInterrupt:
            if not caught:
                raise  # Ctrl-C outside the run: uucv.guard's "interrupted", 130
            print("uucv: terminated", file=sys.stderr, flush=True)
            return interrupted_status(caught)


def _run_into(folder: Any, conf: Any, spec: RunSpec, output: WorldOutput,
              progress: Callable[[int, int], None] | None,
              log: Callable[[str], None] | None, realtime: float | None,
              caught: list[int]) -> int:
    """:func:`main` in the locked output folder ``folder`` (``uucv.record.folder``);
    ``caught``: the signal that stopped the run, once one did (SIGINT when empty)."""
    from uucv.engine import build_fields

    log = log or (lambda text: print(text, file=sys.stderr, flush=True))
    fields = build_fields(spec.mission)
    live = None
    if output.rrd is not None or output.viewers:
        from world.live import LiveRecording

        live = LiveRecording(rrd=output.rrd, viewers=output.viewers)
    try:
        with contextlib.ExitStack() as after_run:
            with bus.open_session(conf) as session:
                world = World(session, spec, fields, log, realtime=realtime, live=live)
                try:
                    status = _run_to_its_end(world, progress)
                    after_run.enter_context(interrupts_deferred(caught))
                finally:
                    world.close()
            if caught and status == "incomplete":
                status = "interrupted"  # the same signal took the others down first
            world.stopped_by = caught
            code = write_outputs(world, output, status, log, folder)
            if status == "duplicate":  # after writing what was recorded: uucv: ..., exit 2
                raise world.stopped_by_duplicate
            return code
    finally:
        if live is not None:
            live.discard()  # a recording not finished is not kept under its name


def _run_to_its_end(world: World, progress: Callable[[int, int], None] | None) -> str:
    """``world.run(progress)``; "interrupted" also when the signal's KeyboardInterrupt comes
    just as the run returns (a signal is handled between two Python steps: one that came
    while the world waited in zenoh's native code is handled when that call returns)."""
    try:
        return world.run(progress)
    except KeyboardInterrupt:
        return "interrupted"


class World(Node):
    """The world node: serves the fields, drives the clock, records every vehicle's trace."""

    def __init__(self, session: Any, spec: RunSpec, fields: Any, log: Callable[[str], None],
                 *, realtime: float | None = None, live: Any = None) -> None:
        super().__init__(session, spec, log, name="world", watch=None)
        self.fields, self.live, self.realtime = fields, live, realtime
        self.wall_start = 0.0
        self.period_start = 0  # the instant the period now being stepped started at
        self.last_reports: list = []  # the vehicles' reports of the last instant collected
        self.record = RunRecord(self.plan)
        self.heard = heard_log(spec.mission, self.plan)  # an underwater link's data ages
        self.alive = np.ones(self.plan.n_vehicles, dtype=bool)
        self.board_modes: dict[int, np.ndarray] = {}  # step -> int8[G], each group's mode
        #: (event, sender, step) -> the bytes of the event recorded there.
        self.events_seen: dict[tuple[str, int, int], bytes] = {}
        #: step -> the bytes of the board's command taken at that step.
        self.command_payloads: dict[int, bytes] = {}
        self.modes_before = np.atleast_1d(initial_modes(self.plan)).astype(np.int8)
        self.description = json.dumps(describe_run(spec, fields)).encode()
        k = self.keys
        self.serve(k.fields, self._on_query)
        self.subscribe(k.state("*"), self.file_state)
        self.subscribe(k.command, self._on_command)
        self.subscribe(k.event("*"), self._on_event)
        self.clock = self.publisher(k.clock)
        self.declare_token("world")
        #: The signal that stopped the run (SIGINT when empty), for its exit status.
        self.stopped_by: list[int] = []
        #: What stopped the run as a duplicate (:meth:`stopped_early`), raised at the end.
        self.stopped_by_duplicate: bus.DuplicateParticipant | None = None

    # --- callbacks --------------------------------------------------------------------------

    def _on_query(self, query: Any) -> None:
        query.reply(self.keys.fields, self.description)

    def _on_command(self, sample: Any) -> None:
        payload = sample.payload.to_bytes()
        try:
            # The board's command of the instant just clocked (k - one period, the world
            # having moved on) or of this one (k): the same window as every receiver's.
            period = self.plan.steps_per_guidance
            msg = W.decode_command(payload, self.expect,
                                   steps=(self.k - period, self.k + period))
        except W.WireError as exc:
            self.reject(str(sample.key_expr), exc)
            return
        with self.mailbox.cond:
            first = self.command_payloads.setdefault(msg.step, payload)
            if self.mailbox.same_sender(("command", W.BOARD, msg.step), payload, first):
                self.board_modes.setdefault(msg.step, msg.group_modes)
            self.mailbox.cond.notify_all()

    def _on_event(self, sample: Any) -> None:
        key = str(sample.key_expr)
        payload = sample.payload.to_bytes()
        try:
            msg = W.decode_event(payload, self.expect,
                                 sender=self.keys.vehicle_of(key, "event"))
        except W.WireError as exc:
            self.reject(key, exc)
            return
        with self.mailbox.cond:
            # The first per (kind, sender, step), as for every message; the same bytes
            # again counted, other bytes a second sender.
            seen = (msg.event, msg.sender, msg.step)
            if seen in self.events_seen:
                if self.mailbox.same_sender(("event", msg.sender, msg.step), payload,
                                            self.events_seen[seen]):
                    self.mailbox.duplicates += 1
                return
            self.events_seen[seen] = payload
            self.record.event(msg.step * self.plan.dt, msg.event, vehicle=msg.sender,
                              detail=msg.text)
        self.log(f"world: vehicle {msg.sender}: {msg.text}")

    # --- the run ----------------------------------------------------------------------------

    def _wait_for_everyone(self) -> bool:
        """Wait for the board's and every vehicle's token (every 20 ms, removing those seen
        from the set still missing: 10,000 tokens arrive in a burst from agent hosts)."""
        deadline = time.monotonic() + self.spec.timeouts.start
        missing = {"board", *(f"vehicle/{v}" for v in range(self.plan.n_vehicles))}
        while True:
            with self.peers.lock:
                missing.difference_update(self.peers.present)
            if self.peers.duplicate is not None or self.mailbox.second_sender is not None:
                return False
            if not missing:
                return True
            if time.monotonic() > deadline:
                names = sorted(missing, key=lambda n: (len(n), n))
                shown = ", ".join(names[:20]) + (f" and {len(names) - 20} more"
                                                 if len(names) > 20 else "")
                self.log(f"world: not joined after {self.spec.timeouts.start:g} s: {shown}")
                return False
            time.sleep(0.02)

    def run(self, progress: Callable[[int, int], None] | None) -> str:
        """Drive the clock to the end; returns "done", "interrupted", "incomplete" or
        "duplicate" (a participant joined twice: :meth:`stopped_early`)."""
        plan = self.plan
        try:
            if not self._wait_for_everyone():
                return self.stopped_early()
            self.wall_start = time.monotonic()
            self._tick(0, start=True)
            while True:
                if progress is not None:
                    progress(self.k, plan.n_steps)
                if not self._collect_states():
                    return self.stopped_early()
                end = self.k == plan.n_steps
                self._tick(self.k, end=end)
                if end:
                    self._wait_for_everyone_to_leave()
                    return "done" if self.mailbox.second_sender is None else (
                        self.stopped_early())
                self.period_start = self.k
                self.k += period_steps(plan, self.k)
                self.mailbox.drop_before(self.k)
        except KeyboardInterrupt:
            return "interrupted"

    def stopped_early(self) -> str:
        """Why the run stops before its end: "duplicate" when a participant holds two live
        tokens, or two different messages came for one participant and instant (a second
        sender: its own process's zenoh id is known, the other's is not), recorded as a
        ``duplicate_participant`` event; else "incomplete"."""
        error = self.duplicate_error()
        if error is None:
            return "incomplete"
        self.stopped_by_duplicate = error
        t = getattr(error, "t", self.k * self.plan.dt)
        extra = {} if self.peers.duplicate is not None else {
            "message": self.mailbox.second_sender[0]}
        self.record.event(t, "duplicate_participant",
                          participant=bus.participant_name(error.who),
                          zenoh_ids=list(error.zids), **extra)
        return "duplicate"

    def duplicate_error(self) -> bus.DuplicateParticipant | None:
        """The fault that stops the run as a duplicate: two live tokens of one participant
        first, else a second sender (:class:`uucv.runtime.bus.SecondSender`); None."""
        if self.peers.duplicate is not None:
            return bus.DuplicateParticipant(*self.peers.duplicate)
        if self.mailbox.second_sender is not None:
            return self.second_sender_error()
        return None

    def _tick(self, k: int, *, start: bool = False, end: bool = False) -> None:
        """Publish the clock of instant ``k`` (paced to the wall clock with ``realtime``)."""
        if self.realtime is not None and not start:
            lag = self.wall_start + k * self.plan.dt / self.realtime - time.monotonic()
            if lag > 0:
                time.sleep(lag)
        msg = W.ClockMsg(k, end, self.alive.copy(), start)
        self.clock.put(W.encode_clock(self.spec.key, msg))

    def _collect_states(self) -> bool:
        """Wait for the state of instant k from every vehicle alive (losing the dead).

        Every 50 ms the vehicles still missing (only those) are checked for a lost token or
        the step timeout.  While the board's command of the instant before is missing the
        vehicles are waiting for it, not silent: the step timeout is then the board's."""
        step_timeout = self.spec.timeouts.step
        started = time.monotonic()
        deadline = started + step_timeout
        pending = [("state", int(v), self.k) for v in np.flatnonzero(self.alive)]
        while True:
            if self.peers.duplicate is not None or self.mailbox.second_sender is not None:
                return False
            if self.peers.lost("board"):
                self.log(f"world: the board was lost at t = {self.k * self.plan.dt:g} s")
                self.record.event(self.k * self.plan.dt, "process_lost", process="board")
                return False
            if self.mailbox.wait(pending, 0.05) is not None:
                wanted = [("state", int(v), self.k) for v in np.flatnonzero(self.alive)]
                self._record_instant(self.mailbox.wait(wanted, 0.0))
                return True
            awaited = self.k > 0 and self.period_start not in self.board_modes
            if awaited and time.monotonic() > started + step_timeout:
                self.log(f"world: the board is silent (no command of t = "
                         f"{self.period_start * self.plan.dt:g} s for {step_timeout:g} s)")
                self.record.event(self.k * self.plan.dt, "process_lost", process="board")
                return False
            if awaited:
                deadline = time.monotonic() + step_timeout  # from the command, once it comes
            pending = self.mailbox.missing(pending)
            for _, v, _ in pending:
                if self.peers.lost(f"vehicle/{v}"):
                    self._lose(v, LEFT_THE_BUS)
                elif time.monotonic() > deadline:
                    self._lose(v, f"silent for {step_timeout:g} s")
            pending = [key for key in pending if self.alive[key[1]]]
            if not self.alive.any():
                return False

    def _lose(self, v: int, why: str) -> None:
        t = self.k * self.plan.dt
        self.alive[v] = False
        self.vehicles_lost = self.vehicles_lost | {int(v)}
        self.log(f"world: vehicle {v} lost at t = {t:g} s ({why})")
        self.record.event(t, "vehicle_lost", vehicle=int(v), reason=why)

    def _record_instant(self, got: dict[tuple, Any]) -> None:
        """The vehicles' reports of instant k into the record: the period that ended at k
        (with the board's switch at its start), and at the end the state reached."""
        reports = list(got.values())
        if self.k > 0:
            after = self._board_modes_at(self.period_start)
            self.record.mode_switches(self.period_start, self.modes_before, after)
            self.modes_before = after
            for ids, trace, k0 in W.traces_of(reports):
                self.record.add_trace(ids, trace, k0)
        self.record.steps_done = self.k
        if self.heard is not None:
            ids = np.array(sorted(m.sender for m in reports), dtype=np.int64)
            states = np.array([got[("state", int(v), self.k)].state for v in ids])
            self.heard.instant(self.record, self.k, ids, states.reshape(ids.size, -1),
                               self.alive)
        self.last_reports = reports
        if self.k == self.plan.n_steps:
            self.record_reached()
        if self.live is not None:
            self.live.rows(self.record, self.fields)

    def record_reached(self) -> None:
        """The state reached at the last instant collected, and the commands in force then:
        the record's last row at the end, or where the run stopped (as ``uucv sim`` ends an
        interrupted run)."""
        final = sorted(self.last_reports, key=lambda m: m.sender)
        if final:
            self.record.add_final(self.record.steps_done, np.array([m.sender for m in final]),
                                  np.array([m.state for m in final]),
                                  np.array([m.heading for m in final]),
                                  np.array([m.speed for m in final]),
                                  np.array([m.mode for m in final]))

    def _board_modes_at(self, k: int) -> np.ndarray:
        """Every group's mode after the board's instant ``k`` (int8[G]).  The vehicles
        stepped on that command, so it was sent; it is waited for briefly (it may still be on
        its way), then taken as unchanged (the board was lost)."""
        deadline = time.monotonic() + min(2.0, self.spec.timeouts.step)
        with self.mailbox.cond:
            while k not in self.board_modes and time.monotonic() < deadline:
                if self.peers.lost("board"):
                    break
                self.mailbox.cond.wait(0.02)
            return np.asarray(self.board_modes.get(k, self.modes_before), dtype=np.int8)

    def _wait_for_everyone_to_leave(self, timeout: float = 5.0) -> None:
        """Stay (and route) until the others got the last clock and left, briefly."""
        names = ["board"] + [f"vehicle/{v}" for v in np.flatnonzero(self.alive)]
        deadline = time.monotonic() + timeout
        with self.mailbox.cond:
            while any(self.peers.alive(n) for n in names) and time.monotonic() < deadline:
                self.mailbox.cond.wait(0.02)


def write_outputs(world: World, output: WorldOutput, status: str,
                  log: Callable[[str], None], folder: Any) -> int:
    """The record's files (the same as ``uucv sim``'s) into the locked output ``folder``
    (``uucv.record.folder``: noted in its manifest, stale files removed); returns the exit
    status."""
    from uucv.engine import run_info
    from uucv.record import files
    from uucv.record.files import RUNTIME_FILE, SUMMARY_FILE, TRAJECTORIES_FILE, write_extras

    rec = world.record
    if status != "done" and rec.rows:
        world.record_reached()  # where the run stopped: its last row, as uucv sim writes it
    if not rec.rows:
        log("world: nothing was recorded")
        return (interrupted_status(world.stopped_by) if status == "interrupted"
                else EXIT_INCOMPLETE)
    result = rec.result(world.fields, field_size_ft=world.spec.mission.field.size_ft,
                        run_info=run_info(world.spec.mission), interrupted=status != "done")
    if status == "interrupted":
        result.summary["interrupted_by"] = interrupted_by(world.stopped_by)
    out = output.out
    written: list[Path] = []
    for write in (lambda: files.write_trajectories(result, out / TRAJECTORIES_FILE),
                  lambda: files.write_summary(result, out / SUMMARY_FILE),
                  lambda: _write_runtime(world, out / RUNTIME_FILE, status, output)):
        written.append(write())
        folder.wrote(written[-1:])
    written += write_extras(result, out, figures=output.figures, rrd=False, err=sys.stderr,
                            wrote=folder.wrote)
    if world.live is not None:
        rrd = world.live.finish(result)
        if rrd is not None:
            written.append(rrd)
            folder.wrote([rrd])
    folder.wrote([out / name for name in output.keystore])
    folder.finish(sys.stderr, continued=output.keystore)
    log(f"world: wrote {len(written)} files to {out}/: " + ", ".join(p.name for p in written))
    if status == "interrupted":
        return interrupted_status(world.stopped_by)
    return 0 if status == "done" else EXIT_INCOMPLETE


def run_status(world: World, status: str) -> str:
    """What runtime.json says of the run: ``complete`` (it reached its end with every
    vehicle), ``degraded`` (it reached its end, some vehicles lost), ``interrupted`` (Ctrl-C
    or SIGTERM) or ``incomplete`` (it ended early: the board lost, no vehicle left, a
    participant joined twice)."""
    if status == "done":
        return "complete" if world.alive.all() else "degraded"
    return "incomplete" if status == "duplicate" else status


def _write_runtime(world: World, path: Path, status: str, output: WorldOutput) -> Path:
    """``runtime.json``: what only a distributed run has (run name, how it ended, the
    vehicles and processes lost with when and why, a participant that joined twice with its
    processes' zenoh ids, the processes' pids, rejections)."""
    events = world.record.events
    processes = {"world": os.getpid()} if output.processes is None else output.processes()
    doc = {"run": world.spec.run, "status": run_status(world, status),
           "steps_done": world.record.steps_done,
           "lost_vehicles": [{"vehicle": e["vehicle"], "t": e["t"], "reason": e["reason"]}
                             for e in events if e["kind"] == "vehicle_lost"],
           "process_lost": [{"process": e["process"], "t": e["t"]}
                            for e in events if e["kind"] == "process_lost"],
           "duplicate_participants": [
               {"participant": e["participant"], "t": e["t"], "zenoh_ids": e["zenoh_ids"],
                **({"message": e["message"]} if "message" in e else {})}
               for e in events if e["kind"] == "duplicate_participant"],
           "processes": processes,
           "configuration_digest": configuration_digest(world.spec.configuration),
           "configuration": {label: digest for _, label, digest in world.spec.configuration},
           # --watch-rules: the rules each vehicle took up (or refused) after the start.
           "rules_changes": [{"vehicle": e["vehicle"], "t": e["t"], "kind": e["kind"],
                              "detail": e["detail"]}
                             for e in events if e["kind"] in ("rules_reloaded",
                                                              "rules_rejected")],
           "rejected_messages": dict(sorted(world.mailbox.counter.counts.items())),
           "duplicate_messages": world.mailbox.duplicates}
    if status == "interrupted":
        doc["interrupted_by"] = interrupted_by(world.stopped_by)
    return write_text_atomic(path, json.dumps(doc, indent=2) + "\n")


def read_process_table(fd: int, *, timeout: float = 2.0) -> dict[str, int]:
    """The launcher's table of the run's processes (one JSON line, role -> pid, written to
    the pipe ``fd`` once every process was started); this process's own pid alone when
    nothing arrives within ``timeout`` s."""
    data = b""
    deadline = time.monotonic() + timeout
    while not data.endswith(b"\n"):
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            break
        chunk = os.read(fd, 65536)
        if not chunk:
            break
        data += chunk
    try:
        table = {str(k): int(v) for k, v in json.loads(data.decode() or "{}").items()}
    except (ValueError, AttributeError, TypeError):
        table = {}
    return table or {"world": os.getpid()}
