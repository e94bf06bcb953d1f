"""The record of a run as it is made: rows, the leader's yaw, events -> :class:`SimResult`.

Shared by the in-process run (``uucv.engine``) and the world process (``world.node``), which
receive the same :class:`agents.vehicle_step.Trace` pieces (the world gets them over the wire,
one vehicle at a time) and so write the same files byte for byte.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from agents import formation as F
from agents.guidance import Plan
from world import state as S

#: Values of :attr:`SimResult.mode`.
MODE_CENTRALIZED = 0
MODE_DECENTRALIZED = 1
MODE_NAMES = {MODE_CENTRALIZED: "centralized", MODE_DECENTRALIZED: "decentralized"}


@dataclass(frozen=True)
class SimResult:
    """The record of one run.

    Attributes:
        t: float[T], time of each guidance step, s.
        states: float[T, N, W], vehicle states at those times (columns of ``world.state``).
        heading_cmd: float[T, N], commanded heading of each vehicle, rad (from +X towards +Y).
        speed_cmd: float[T, N], commanded speed, ft/s.
        mode: int8[T, N], :data:`MODE_CENTRALIZED` or :data:`MODE_DECENTRALIZED`.
        leader: index of the group leader along the vehicle axis.
        leaders: int[N], index of each vehicle's leader (-1 for the group leader).
        desired_spacing_ft: the desired neighbour Y spacing, ft.
        fine_t: float[F], time of each control step at which the leader was sampled, s.
        fine_leader_heading_cmd: float[F], the leader's polynomial heading command, rad.
        fine_leader_yaw: float[F], the leader's actual yaw, rad.
        fields: the ``world.fields.Fields`` the run used (terrain and friction).
        summary: the ``summary.json`` dictionary (filled by ``uucv.metrics``).
        events: free-form list of notable events (mode switch, boundary stops), each a dict
            with at least ``t`` (s) and ``kind``.
    """

    t: np.ndarray
    states: np.ndarray
    heading_cmd: np.ndarray
    speed_cmd: np.ndarray
    mode: np.ndarray
    leader: int
    leaders: np.ndarray
    desired_spacing_ft: float
    fine_t: np.ndarray
    fine_leader_heading_cmd: np.ndarray
    fine_leader_yaw: np.ndarray
    fields: Any
    summary: dict[str, Any] = field(default_factory=dict)
    events: list[dict[str, Any]] = field(default_factory=list)

    @property
    def n_vehicles(self) -> int:
        return int(self.states.shape[1])


class RunRecord:
    """Collects a run's rows (one per output instant) for ``N`` vehicles."""

    def __init__(self, plan: Plan) -> None:
        self.plan = plan
        self.n = plan.n_vehicles
        self.rows: dict[int, dict[str, np.ndarray]] = {}  # step -> arrays over vehicles
        self.leader_yaw: dict[int, float] = {}  # step -> the group leader's yaw before it
        self.events: list[dict[str, Any]] = []
        self.steps_done = 0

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

    def add_trace(self, ids, trace, k0: int) -> None:
        """A vehicle (or batch) trace of the period starting at control step ``k0``."""
        for r, step in enumerate(trace.steps):
            self.add_row(int(step), ids, trace.states[r], trace.heading[r], trace.speed[r],
                         trace.mode[r])
        for i, yaw in enumerate(trace.root_yaw):
            self.leader_yaw[k0 + i] = float(yaw)

    def event(self, t: float, kind: str, **details: Any) -> None:
        self.events.append({"t": round(t, 9), "kind": kind, **details})

    def edge_events(self, edges) -> None:
        """Boundary arrivals ``(step, vehicle)`` in step then vehicle order."""
        for step, vehicle in sorted(edges):
            self.event(step * self.plan.dt, "boundary", vehicle=int(vehicle))

    def result(self, fields: Any, *, field_size_ft, run_info: dict[str, Any],
               interrupted: bool) -> SimResult:
        """The :class:`SimResult` of the rows so far, its summary filled by ``uucv.metrics``."""
        from uucv.metrics import summarize

        plan, topo = self.plan, self.plan.topology
        steps = sorted(self.rows)
        done = self.steps_done
        fine_t = np.arange(done) * plan.dt
        yaw = np.array([self.leader_yaw.get(k, np.nan) for k in range(done)], dtype=float)
        result = SimResult(
            t=np.array([k * plan.dt for k in steps]),
            states=np.array([self.rows[k]["state"] for k in steps]),
            heading_cmd=np.array([self.rows[k]["heading"] for k in steps]),
            speed_cmd=np.array([self.rows[k]["speed"] for k in steps]),
            mode=np.array([self.rows[k]["mode"] for k in steps], dtype=np.int8),
            leader=topo.leader, leaders=topo.leaders.copy(),
            desired_spacing_ft=plan.params.desired_spacing_ft, fine_t=fine_t,
            fine_leader_heading_cmd=F.leader_heading(fine_t, plan.heading_coefficients),
            fine_leader_yaw=yaw, fields=fields, events=list(self.events),
        )
        result.summary.update(summarize(result, field_size_ft=field_size_ft,
                                         footprint_ft=plan.vehicle_width_ft))
        result.summary.update(run_info)
        result.summary["interrupted"] = interrupted
        return result
