"""The record of a run as it is made: rows, the leader's yaw, events -> a ``RunResult``.

Shared by the in-process run (``uucv.engine``) and the world process (``world.node``), which
receive the same :class:`agents.vehicle_step.Trace` pieces (the world gets them over the wire,
one vehicle at a time) and so write the same files byte for byte.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from agents import formation as F
from agents.guidance import Plan
from uucv.record.metrics import summarize
from uucv.record.result import RunResult
from world import state as S

#: Order of events recorded at the same time: the board's switch, then boundary arrivals,
#: then the rest (losses, rule reloads, the interruption), each kind by vehicle.
EVENT_ORDER = {"mode_switch": 0, "boundary": 1}


class RunRecord:
    """Collects a run's rows (one per output instant) for ``N`` vehicles, and its events.

    Every run feeds it the same pieces, in any order and in any split over the vehicles:
    :meth:`add_period` for each guidance period (the board's modes before and after its first
    instant, the period's :class:`agents.vehicle_step.Trace` of some vehicles), then
    :meth:`add_final` for the state reached.  The record owns the order of its events
    (:data:`EVENT_ORDER`), so where a piece came from does not show in the result.
    """

    def __init__(self, plan: Plan) -> None:
        self.plan = plan
        self.n = plan.n_vehicles
        self.rows: dict[int, dict[str, np.ndarray]] = {}  # step -> arrays over vehicles
        self.leader_yaw: dict[int, float] = {}  # step -> the group leader's yaw before it
        self.events: list[dict[str, Any]] = []
        self.steps_done = 0
        #: guidance instant -> float[N], the instant of the leader data each follower held
        #: after it (an underwater link only; NaN: none).
        self.heard: dict[int, np.ndarray] = {}

    def _row(self, step: int) -> dict[str, np.ndarray]:
        row = self.rows.get(step)
        if row is None:
            row = {"state": np.full((self.n, S.WIDTH), np.nan), "heading": np.full(self.n, np.nan),
                   "speed": np.full(self.n, np.nan), "mode": np.zeros(self.n, dtype=np.int8)}
            self.rows[step] = row
        return row

    def add_row(self, step: int, ids, states, heading, speed, mode) -> None:
        """The rows of vehicles ``ids`` (int[M]) at control step ``step``."""
        row = self._row(step)
        row["state"][ids], row["heading"][ids] = states, heading
        row["speed"][ids], row["mode"][ids] = speed, mode

    def add_period(self, k0: int, modes_before, modes_after, ids, trace, k1: int) -> None:
        """The guidance period ``[k0, k1)``: the board's switch at ``k0`` (its modes before
        and after the instant: one int, or int8[G]) and the trace of vehicles ``ids``."""
        self.mode_switches(k0, modes_before, modes_after)
        self.add_trace(ids, trace, k0)
        self.steps_done = max(self.steps_done, k1)

    def add_trace(self, ids, trace, k0: int) -> None:
        """A trace of vehicles ``ids`` over the period starting at control step ``k0``: its
        rows, the group leader's yaw (if the trace has it) and its boundary arrivals."""
        for r, step in enumerate(trace.steps):
            self.add_row(int(step), ids, trace.states[r], trace.heading[r], trace.speed[r],
                         trace.mode[r])
        for i, yaw in enumerate(trace.root_yaw):
            self.leader_yaw[k0 + i] = float(yaw)
        for step, vehicle in trace.edges:
            self.event(step * self.plan.dt, "boundary", vehicle=int(vehicle))

    def add_heard(self, k: int, ids, instants) -> None:
        """The instant (control step) of the leader data vehicles ``ids`` held after the
        guidance instant ``k`` (float[M], NaN: none), with an underwater link."""
        row = self.heard.get(k)
        if row is None:
            row = self.heard[k] = np.full(self.n, np.nan)
        row[np.asarray(ids, dtype=np.int64)] = instants

    def leader_data_ages(self, steps: list[int]) -> np.ndarray | None:
        """float[T, N], the age of the leader data each vehicle held at each recorded step,
        s (NaN: none, or a group leader), or None without an underwater link."""
        if not self.heard:
            return None
        instants = np.array(sorted(self.heard))
        ages = np.full((len(steps), self.n), np.nan)
        for i, s in enumerate(steps):
            j = int(np.searchsorted(instants, s, side="right")) - 1
            if j >= 0:
                ages[i] = (s - self.heard[int(instants[j])]) * self.plan.dt
        return ages

    def add_final(self, k: int, ids, states, heading, speed, mode) -> None:
        """The state reached at step ``k`` (the end, or where the run stopped) and the commands
        in force then."""
        self.add_row(k, ids, states, heading, speed, mode)
        self.steps_done = k

    def mode_switches(self, k: int, before, after) -> None:
        """A ``mode_switch`` event for each group the board switched to decentralized at the
        instant ``k`` (with its ``group`` when the mission has several)."""
        before, after = np.atleast_1d(before), np.atleast_1d(after)
        several = self.plan.n_groups > 1
        for g in np.flatnonzero((after != before) & (after == F.MODE_DECENTRALIZED)):
            group = {"group": int(g)} if several else {}
            self.event(k * self.plan.dt, "mode_switch", **group,
                       **{"from": "centralized", "to": "decentralized"})

    def event(self, t: float, kind: str, **details: Any) -> None:
        self.events.append({"t": round(t, 9), "kind": kind, **details})

    def ordered_events(self, *, interrupted: bool = False) -> list[dict[str, Any]]:
        """The events by time, :data:`EVENT_ORDER` and vehicle (stable otherwise), with the
        interruption at the last step recorded when ``interrupted``."""
        events = list(self.events)
        if interrupted:
            events.append({"t": round(self.steps_done * self.plan.dt, 9), "kind": "interrupted"})
        return sorted(events, key=lambda e: (e["t"], EVENT_ORDER.get(e["kind"], 2),
                                             e.get("vehicle", -1)))

    def result(self, fields: Any, *, field_size_ft, run_info: dict[str, Any],
               interrupted: bool) -> RunResult:
        """The :class:`RunResult` of the rows so far, its summary filled by
        :func:`uucv.record.metrics.summarize`."""
        plan, topo = self.plan, self.plan.topology
        steps = sorted(self.rows)
        done = self.steps_done
        fine_t = np.arange(done) * plan.dt
        yaw = np.array([self.leader_yaw.get(k, np.nan) for k in range(done)], dtype=float)
        result = RunResult(
            t=np.array([k * plan.dt for k in steps]),
            states=np.array([self.rows[k]["state"] for k in steps]),
            heading_cmd=np.array([self.rows[k]["heading"] for k in steps]),
            speed_cmd=np.array([self.rows[k]["speed"] for k in steps]),
            mode=np.array([self.rows[k]["mode"] for k in steps], dtype=np.int8),
            leader=topo.leader, leaders=topo.leaders.copy(),
            desired_spacing_ft=plan.params.desired_spacing_ft, fine_t=fine_t,
            fine_leader_heading_cmd=F.leader_heading(fine_t, plan.heading_coefficients),
            fine_leader_yaw=yaw, fields=fields,
            events=self.ordered_events(interrupted=interrupted),
            vehicle_size_ft=plan.vehicle_size_ft, topology=topo,
            leader_data_age_s=self.leader_data_ages(steps),
        )
        result.summary.update(summarize(result, field_size_ft=field_size_ft,
                                         footprint_ft=plan.vehicle_width_ft))
        result.summary.update(run_info)
        result.summary["interrupted"] = interrupted
        return result
