"""What a run produces: the record that metrics, figures, CSV and rerun logging read.

:class:`uucv.record.collect.RunRecord` makes a :class:`RunResult` from the pieces of a run;
everything downstream (``metrics``, ``figures``, ``files``, ``rerun``) only reads it.  Arrays
have a leading time axis ``T`` (one row per output instant) and a vehicle axis ``N``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class RunResult:
    """The record of one run.

    Attributes:
        t: float[T], time of each guidance step, s.
        states: float[T, N, W], vehicle states at those times (columns of ``world.state``).
        heading_cmd: float[T, N], commanded heading of each vehicle, rad (from +X towards +Y).
        speed_cmd: float[T, N], commanded speed, ft/s.
        mode: int8[T, N], ``agents.formation.MODE_CENTRALIZED`` or ``MODE_DECENTRALIZED``.
        leader: index of the group leader along the vehicle axis.
        leaders: int[N], index of each vehicle's leader (-1 for the group leader).
        desired_spacing_ft: the desired neighbour Y spacing, ft.
        fine_t: float[F], time of each control step at which the leader was sampled, s.
        fine_leader_heading_cmd: float[F], the leader's polynomial heading command, rad.
        fine_leader_yaw: float[F], the leader's actual yaw, rad.
        fields: the ``world.fields.Fields`` the run used (terrain and friction).
        summary: the ``summary.json`` dictionary (filled by ``uucv.record.metrics``).
        events: free-form list of notable events (mode switch, boundary stops), each a dict
            with at least ``t`` (s) and ``kind``.
        vehicle_size_ft: the mission's hull (length, width, height), ft (the default is the
            paper's vehicle, for results made by hand).
        topology: the mission's ``agents.formation.Topology`` at the start positions (each
            follower's side of its leader); None (results made by hand): built from each
            vehicle's first recorded row.
        leader_data_age_s: see the attribute.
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
    #: The vehicles' hull (length, width, height), ft: the recording's boxes.
    vehicle_size_ft: tuple[float, float, float] = (2.3, 2.0, 1.0)
    topology: Any = None
    #: float[T, N], the age of the leader data each follower held, s (NaN: none), with an
    #: underwater link (``comms:``) only; None otherwise.
    leader_data_age_s: np.ndarray | None = None

    @property
    def n_vehicles(self) -> int:
        return int(self.states.shape[1])
