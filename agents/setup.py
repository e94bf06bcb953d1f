"""A vehicle's start: its controller, rule files and rows, from the mission (once per run)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from agents.controller import ControllerConfig, PlantModel, init_controller
from agents.heading_rules import HeadingRulesError
from agents.heading_rules import load_heading_system as _load_rules
from agents.vehicle_step import RulesByVehicle, VehicleRows, initial_memory
from uucv_common.mission import Mission, MissionError
from world import state as S


def controller_config(mission: Mission) -> ControllerConfig:
    """The vehicle's controller: it knows its own build, never the friction field."""
    return ControllerConfig.from_files(mission.gains, mission.annfl,
                                       plant=PlantModel.from_vehicle(mission.vehicle))


def rules_path(mission: Mission, vehicle: int | None = None) -> Path:
    """The heading rule file of ``vehicle`` (its own if the mission gives one)."""
    own = mission.vehicle_rules
    return Path(own.get(vehicle, mission.formation.rules))


def load_heading_system(mission: Mission, path=None, *, field: str = "formation.rules"
                        ) -> Callable[[np.ndarray], np.ndarray]:
    """The Table 3.1 system of ``formation.rules`` (or ``path``, the mission's ``field``) as
    ``float[F, 2] -> float[F]`` (see :mod:`agents.heading_rules`)."""
    path = mission.formation.rules if path is None else path
    try:
        return _load_rules(path, field=f"{mission.path}: {field}")
    except HeadingRulesError as exc:
        raise MissionError(str(exc)) from None


def heading_rules(mission: Mission) -> Callable[[np.ndarray], np.ndarray] | RulesByVehicle:
    """The heading system of every vehicle: one for all, or per vehicle (``vehicles:``)."""
    default = load_heading_system(mission)
    own = mission.vehicle_rules
    if not own:
        return default
    return RulesByVehicle(default, {k: load_heading_system(mission, p, field=f"vehicles.{k}.rules")
                                    for k, p in own.items()})


def initial_rows(mission: Mission, ids: np.ndarray, fields, controller: ControllerConfig
                 ) -> VehicleRows:
    """Vehicles ``ids`` at rest at their start positions; guidance not yet evaluated."""
    x, y = mission.start_positions()
    ids = np.asarray(ids, dtype=np.int64)
    dynamics = S.make_state(x=x[ids], y=y[ids], yaw=mission.formation.start_heading_rad,
                            fields=fields, weight_lb=mission.vehicle.weight_lb)
    return VehicleRows(ids, dynamics, init_controller(ids.size, controller),
                       initial_memory(ids.size))
